// The run directory's declarations (app/run_dir.hpp) against what froth run writes: the
// tables' headers are the schemas the readers look columns up in, every row has a cell for
// every column, and a damaged table is a message, not a crash.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "app/run_dir.hpp"
#include "geometry/errors.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using froth::test::ScratchDir;
using namespace froth::cli;

namespace {

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

size_t cells(const std::string& line) {
  size_t n = 1;
  for (char c : line) n += c == ',';
  return n;
}

// A short run with topological processes (80 bubbles at D = 1 down to 60): every table has rows.
fs::path small_run(const ScratchDir& dir) {
  const std::string out = dir.file("run");
  const std::string cmd = std::string(FROTH_EXE) + " run " + FROTH_SOURCE_DIR +
                          "/data/scenes/demo.ini -o " + out +
                          " --set froth.bubbles=80 --set froth.lloyd=0 --set froth.mean-area=10 --set model.D=1"
                          " --set integrator.threads=1 --set stop.t_tilde=0 --set stop.bubbles=60"
                          " --set output.snapshot_t_tilde= > " + dir.file("log.txt") + " 2>&1";
  const int raw = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << cmd;
  return out;
}

}  // namespace

TEST(RunDir, ColumnNamesAreTheSchemasNames) {
  const CsvSchema& s = SeriesCsv::schema();
  ASSERT_EQ(s.columns.size(), SeriesCsv::kCounters + froth::kCounters);
  EXPECT_EQ(s.columns[SeriesCsv::step], "step");
  EXPECT_EQ(s.columns[SeriesCsv::t_tilde], "t_tilde");
  EXPECT_EQ(s.columns[SeriesCsv::bubbles], "bubbles");
  EXPECT_EQ(s.columns[SeriesCsv::mean_area], "mean_area");
  EXPECT_EQ(s.columns[SeriesCsv::energy_ratio], "energy_ratio");
  EXPECT_EQ(s.columns[SeriesCsv::mu2], "mu2");
  EXPECT_EQ(s.columns[SeriesCsv::wall_s], "wall_s");
  for (size_t i = 0; i < froth::kCounters; ++i)
    EXPECT_EQ(s.columns[SeriesCsv::kCounters + i], froth::kCounterNames[i]);
  const CsvSchema& e = EventsCsv::schema();
  ASSERT_EQ(e.columns.size(), EventsCsv::kColumns);
  EXPECT_EQ(e.columns[EventsCsv::t_tilde], "t_tilde");
  EXPECT_EQ(e.columns[EventsCsv::kind], "kind");
  EXPECT_EQ(e.columns[EventsCsv::sides_at_ell], "sides_at_ell");
  EXPECT_EQ(e.columns[EventsCsv::macroscopic], "macroscopic");
  EXPECT_EQ(e.columns[EventsCsv::repair], "repair");
  const CsvSchema& c = StructureCsv::schema();
  ASSERT_EQ(c.columns.size(), StructureCsv::kColumns);
  EXPECT_EQ(c.columns[StructureCsv::row], "row");
  EXPECT_EQ(c.columns[StructureCsv::n], "n");
  EXPECT_EQ(c.columns[StructureCsv::dtheta], "dtheta");
  EXPECT_EQ(c.columns[StructureCsv::dndt_von_neumann], "dndt_von_neumann");
  EXPECT_EQ(c.columns[StructureCsv::ell2], "ell2");
}

TEST(RunDir, TheTablesARunWritesAreWhatTheReadersExpect) {
  ScratchDir dir("run_dir_schemas");
  const fs::path run = small_run(dir);
  for (const char* name : run_file::kAll) {
    if (std::string(name) != run_file::kFailure) EXPECT_TRUE(fs::exists(run / name)) << name;
  }
  struct Table {
    const char* file;
    const CsvSchema& schema;
  };
  for (const Table& t : {Table{run_file::kSeries, SeriesCsv::schema()}, Table{run_file::kEvents, EventsCsv::schema()},
                         Table{run_file::kStructure, StructureCsv::schema()}}) {
    const std::vector<std::string> lines = lines_of(run / t.file);
    ASSERT_GE(lines.size(), 2u) << t.file << ": no rows";
    EXPECT_EQ(lines[0], t.schema.header()) << t.file;
    for (size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(cells(lines[i]), t.schema.columns.size()) << t.file << ": " << lines[i];
    // The reader finds every column where the writer put it.
    const CsvTable table = CsvTable::read(run / t.file, true);
    for (size_t c = 0; c < t.schema.columns.size(); ++c) EXPECT_EQ(table.find(t.schema, c), c) << t.file;
    EXPECT_EQ(read_lines(run / t.file, t.schema, "table", true).size(), lines.size() - 1);
  }
  const CsvTable series = CsvTable::read(run / run_file::kSeries, true);
  EXPECT_EQ(series.number(0, series.find(SeriesCsv::schema(), SeriesCsv::bubbles)), 80.0);
}

TEST(RunDir, DamagedTablesAreMessages) {
  ScratchDir dir("run_dir_damaged");
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const froth::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const fs::path f = dir.file("t.csv");
  std::ofstream(f) << "step,t\n1,2\n3\n4,x\n";
  const CsvTable t = CsvTable::read(f, true);
  EXPECT_NE(message([&] { t.find(SeriesCsv::schema(), SeriesCsv::t_tilde); }).find("no column 't_tilde'"),
            std::string::npos);
  EXPECT_EQ(t.number(0, 1), 2.0);
  EXPECT_NE(message([&] { t.number(1, 0); }).find("a short row"), std::string::npos);
  EXPECT_NE(message([&] { t.number(2, 1); }).find("'x' is not a number"), std::string::npos);
  EXPECT_NE(message([&] { read_lines(f, SeriesCsv::schema(), "time series", true); }).find("not a froth time series"),
            std::string::npos);
  EXPECT_NE(message([&] { CsvTable::read(dir.file("none.csv"), true); }).find("cannot read"), std::string::npos);
  EXPECT_TRUE(CsvTable::read(dir.file("none.csv"), false).header.empty());
  EXPECT_TRUE(read_lines(dir.file("none.csv"), EventsCsv::schema(), "event log", false).empty());
  std::ofstream(dir.file("empty.csv")).flush();
  EXPECT_NE(message([&] { CsvTable::read(dir.file("empty.csv"), false); }).find("empty"), std::string::npos);
}

TEST(RunDir, NamesOfSamplesAndSnapshots) {
  EXPECT_EQ(sample_name(7), "sample_007");
  EXPECT_EQ(sample_name(1234), "sample_1234");
  EXPECT_EQ(sample_log(3), "sample_003.log");
  EXPECT_EQ(sample_name(0).rfind(kSamplePrefix, 0), 0u);
  EXPECT_EQ(snapshot_name(12), "s0012.h5");
}

// The run directory's declarations (app/run_dir.hpp) against what froth run writes: the
// tables' headers are the schemas the readers look columns up in, every row has a cell for
// every column, and a damaged table is a message, not a crash.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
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
  for (const char* name : run_file::kAll)
    EXPECT_TRUE(std::string(name) == run_file::kFailure || fs::exists(run / name)) << name;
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
  EXPECT_EQ(snapshot_name(12.5), "t0000012.50000.h5");
  EXPECT_EQ(snapshot_name(0.0), "t0000000.00000.h5");
  // Names sort as their times do (fixed width), across decades.
  EXPECT_LT(snapshot_name(9.99999), snapshot_name(10.0));
  EXPECT_LT(snapshot_name(999.5), snapshot_name(1000.0));
  EXPECT_LT(snapshot_name(0.01), snapshot_name(0.0126));
}

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const froth::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(RunDir, TheSummaryReadsBackAsItWasWritten) {
  ScratchDir scratch("run_dir_summary");
  const fs::path dir = scratch.file("run");
  fs::create_directories(dir);
  EXPECT_FALSE(read_summary(dir).has_value());
  EXPECT_EQ(run_status(dir), "");
  RunSummary s;
  s.status = kWallBudget;
  s.reason = "a \"quoted\" reason\nover two lines \\ with a backslash";
  s.resumed = true;
  s.step = 123456789012;
  s.t = 0.1;
  s.t_tilde = 1.0 / 3.0;
  s.bubbles = 17;
  s.mean_area = 1e300;
  s.energy_ratio = std::nan("");  // written as null
  s.mu2 = -0.0;
  s.gas_total = std::numeric_limits<double>::infinity();  // null too
  s.area_error = 5e-324;
  s.wall_s = 12.5;
  s.cpu_s = 0.30000000000000004;
  for (size_t i = 0; i < froth::kCounters; ++i) s.counts.n[i] = static_cast<int64_t>(10 * i + 1);
  s.contact_full = 1;
  s.contact_after_processes = 2;
  s.contact_bubbles = 3;
  s.contact_exact_pairs = 4;
  s.contact_steps_taken_back = 5;
  for (size_t i = 0; i < s.stage_seconds.size(); ++i) s.stage_seconds[i] = 0.25 * static_cast<double>(i);
  s.integrator = "multirate";
  s.dt = 0.2;
  write_summary(dir, s);
  const std::string text = read_text(dir / run_file::kSummary);
  EXPECT_NE(text.find("\"status\": \"wall_budget\""), std::string::npos) << text;  // as scripts grep it
  EXPECT_NE(text.find("\"energy_ratio\": null"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_EQ(text.find("inf"), std::string::npos) << text;
  const std::optional<RunSummary> b = read_summary(dir);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->status, s.status);
  EXPECT_EQ(b->reason, s.reason);
  EXPECT_EQ(b->resumed, s.resumed);
  EXPECT_EQ(b->step, s.step);
  // Every number to the bit; the ones that are not finite come back as NaN.
  for (auto m : {&RunSummary::t, &RunSummary::t_tilde, &RunSummary::mean_area, &RunSummary::mu2,
                 &RunSummary::area_error, &RunSummary::wall_s, &RunSummary::cpu_s, &RunSummary::dt})
    EXPECT_EQ(std::bit_cast<uint64_t>((*b).*m), std::bit_cast<uint64_t>(s.*m));
  EXPECT_TRUE(std::isnan(b->energy_ratio));
  EXPECT_TRUE(std::isnan(b->gas_total));
  EXPECT_EQ(b->bubbles, s.bubbles);
  EXPECT_EQ(b->counts.n, s.counts.n);
  EXPECT_EQ(b->contact_full, 1);
  EXPECT_EQ(b->contact_after_processes, 2);
  EXPECT_EQ(b->contact_bubbles, 3);
  EXPECT_EQ(b->contact_exact_pairs, 4);
  EXPECT_EQ(b->contact_steps_taken_back, 5);
  EXPECT_EQ(b->stage_seconds, s.stage_seconds);
  EXPECT_EQ(b->integrator, s.integrator);
  EXPECT_EQ(run_status(dir), kWallBudget);
}

TEST(RunDir, ASummaryOfAnOlderFrothReadsWithWhatItHas) {
  ScratchDir scratch("run_dir_old_summary");
  const fs::path dir = scratch.file("run");
  fs::create_directories(dir);
  std::ofstream(dir / run_file::kSummary) << "{\"status\": \"finished\", \"reason\": \"reached stop.t_tilde\", "
                                                 "\"step\": 10, \"bubbles\": 40, \"wall_s\": 2.5, \"t1_total\": 3}\n";
  const std::optional<RunSummary> s = read_summary(dir);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->status, kFinished);
  EXPECT_EQ(s->bubbles, 40);
  EXPECT_EQ(s->wall_s, 2.5);
  EXPECT_EQ(s->counts[froth::Counter::T1Total], 3);
  EXPECT_EQ(s->counts[froth::Counter::Flatten], 0);
  EXPECT_TRUE(std::isnan(s->cpu_s));
  EXPECT_TRUE(std::isnan(s->stage_seconds[0]));
}

TEST(RunDir, ADamagedSummaryIsAMessageNamingTheFile) {
  ScratchDir scratch("run_dir_bad_summary");
  const fs::path dir = scratch.file("run");
  fs::create_directories(dir);
  const std::string file = (dir / run_file::kSummary).string();
  struct Case {
    std::string text, message;
  };
  for (const Case& c : {Case{"", "not JSON"}, Case{"{\"status\": \"finished\",", "not JSON"},
                        Case{"[1, 2]", "no status"}, Case{"{\"reason\": \"x\"}", "no status"},
                        Case{"{\"status\": 3}", "status is not text"},
                        Case{"{\"status\": \"finished\", \"cpu_s\": \"fast\"}", "cpu_s is not a number"},
                        Case{"{\"status\": \"finished\", \"step\": 1.5}", "step is not a whole number"},
                        Case{"{\"status\": \"finished\", \"contact_checks\": 7}", "contact_checks is not an object"},
                        Case{"{\"status\": \"finished\", \"resumed\": 1}", "resumed is not true or false"}}) {
    std::ofstream(file, std::ios::trunc) << c.text;
    const std::string e = error_of([&] { read_summary(dir); });
    EXPECT_NE(e.find(file), std::string::npos) << c.text << ": " << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.text << ": " << e;
  }
}

TEST(RunDir, ADamagedSampleSummaryStopsAnalyzeAndEnsembleWithStatusTwo) {
  ScratchDir dir("run_dir_bad_sample");
  std::ofstream(dir.file("e.ini")) << "[froth]\nbubbles = 60\nseed = 5\n[model]\nD = 1\n[integrator]\nthreads = 1\n"
                                      "[stop]\nt_tilde = 0\nbubbles = 50\n";
  const std::string ens = dir.file("ens");
  const auto froth = [&](const std::string& args) {
    const std::string cmd = std::string(FROTH_EXE) + " " + args + " > " + dir.file("out.txt") + " 2> " + dir.file("err.txt");
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  ASSERT_EQ(froth("ensemble " + dir.file("e.ini") + " --samples 2 -o " + ens), 0);
  std::ofstream(ens + "/sample_001/" + run_file::kSummary, std::ios::trunc) << "{\"status\": ";
  for (const std::string& args : {"ensemble " + dir.file("e.ini") + " --samples 2 -o " + ens,
                                  "analyze --no-figures " + ens + " -o " + dir.file("ana")}) {
    EXPECT_EQ(froth(args), 2) << args;
    const std::string err = read_text(dir.file("err.txt"));
    EXPECT_NE(err.find("sample_001/summary.json: not JSON"), std::string::npos) << err;
  }
}

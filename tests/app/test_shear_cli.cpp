// froth shear (app/cmd_shear.cpp): the command a user runs for quasi-static shear, its files
// and its refusals. The physics is tested in tests/dynamics/test_quasistatic.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using froth::test::froth_command;
using froth::test::ScratchDir;
using froth::test::slurp;

namespace {

std::vector<std::vector<double>> numbers_of(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(ShearCli, WritesTheTableTheSnapshotsAndAValidFinalFroth) {
  ScratchDir dir("shear_cli");
  ASSERT_EQ(froth_command("generate --bubbles 12 --lattice hex --mean-area 1 -o " + dir.file("hex.h5"), dir).status, 0);
  const auto r = froth_command("shear " + dir.file("hex.h5") + " --to 0.3 --increment 0.1 --snapshots 0.2 -o " +
                                   dir.file("out") + " --set integrator.dt=0.002 --set integrator.threads=1",
                               dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(dir.file("out/shear.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "strain,energy,energy_ratio,stress_xy,n1,t1,relax_steps");
  const auto rows = numbers_of(csv);
  ASSERT_EQ(rows.size(), 4u);  // strain 0 (relaxed), 0.1, 0.2, 0.3
  for (size_t k = 0; k < rows.size(); ++k) {
    const double s = rows[k][0];
    EXPECT_NEAR(s, 0.1 * static_cast<double>(k), 1e-12);
    // The hexagonal froth's law (MODEL.md §8) to the default force tolerance 1e-8.
    EXPECT_NEAR(rows[k][2], std::sqrt(1.0 + s * s / 4.0), 1e-10);
    EXPECT_EQ(rows[k][5], 0.0);  // no T1 before strain 2/sqrt(3)
  }
  EXPECT_NEAR(froth::read_snapshot(dir.file("out/strain_0.2.h5")).strain, 0.2, 1e-12);
  const froth::Froth f = froth::read_snapshot(dir.file("out/final.h5"));
  EXPECT_NEAR(f.strain, 0.3, 1e-12);
  EXPECT_NEAR(f.box.tilt, 0.3 * f.box.Ly, 1e-12);
  EXPECT_TRUE(froth::validate(f).valid());
  // The chart of the table (scripts/plots/plot_shear.py), where Debian's matplotlib is.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2> /dev/null") == 0) {
    const std::string chart = std::string("/usr/bin/python3 ") + FROTH_SOURCE_DIR + "/scripts/plots/plot_shear.py " +
                              dir.file("out/shear.csv") + " " + dir.file("shear.png") + " --hexagonal 1";
    EXPECT_EQ(std::system(chart.c_str()), 0);
    EXPECT_GT(fs::file_size(dir.file("shear.png")), 1000u);
  }
  // Again into the same directory: refused without --force, the table untouched.
  const auto again = froth_command("shear " + dir.file("hex.h5") + " --to 0.1 --increment 0.1 -o " + dir.file("out"), dir);
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(dir.file("out/shear.csv")), csv);
}

TEST(ShearCli, BadInputIsAMessageAndWritesNothing) {
  ScratchDir dir("shear_cli_bad");
  ASSERT_EQ(froth_command("generate --bubbles 12 --lattice hex -o " + dir.file("hex.h5"), dir).status, 0);
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"--to 1 --increment 0", "increment"},
      {"--to 1 --increment -0.1", "increment"},
      {"--to nan --increment 0.1", "--to"},
      {"--to 1 --increment 0.1 --force-tolerance 0", "force tolerance"},
      {"--to 1 --increment 0.1 --snapshots 0.5,0.2", "increasing"},
      {"--to 1 --increment 0.1 --snapshots x", "--snapshots"},
      {"--to 1 --increment 0.1 --set model.sgima=2", "sgima"},
  };
  for (const Case& c : cases) {
    const auto r = froth_command("shear " + dir.file("hex.h5") + " " + c.args + " -o " + dir.file("o"), dir);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.file("o"))) << c.args;
  }
  const auto missing = froth_command("shear " + dir.file("none.h5") + " --to 1 --increment 0.1 -o " + dir.file("o"), dir);
  EXPECT_EQ(missing.status, 2);
  EXPECT_FALSE(fs::exists(dir.file("o")));
}

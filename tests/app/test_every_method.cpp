// Measurements that must not depend on the method that stepped the froth (docs/methods.md):
// what each integrator, at its own steps, reports of the same physical events.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "app/run_dir.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace {

using froth::test::ScratchDir;
using froth::test::slurp;

// The rows of events.csv that name bubble `id` first (the bubble a T2 removes) or among the
// four of a T1, split into cells.
std::vector<std::vector<std::string>> events_of(const std::string& csv, const std::string& id) {
  std::vector<std::vector<std::string>> out;
  for (const std::string& row : froth::cli::split(csv, '\n')) {
    const std::vector<std::string> c = froth::cli::split(row, ',');
    if (c.size() < 12 || c[0] == "step") continue;
    for (const std::string& b : froth::cli::split(c[6], ';'))
      if (b == id) {
        out.push_back(c);
        break;
      }
  }
  return out;
}

}  // namespace

// The side number of a vanishing bubble is the one it had when its area first fell below
// ell^2 (MODEL.md §5). tests/data/t1_in_the_step_of_ell_crossing.h5: 300 random bubbles at
// D = 1, t~ = 66 of forward Euler at dt = 0.001 from seed 8. Bubble 25 is four-sided and
// shrinking; its area falls below ell^2 and then, 0.443 later, a T1 on one of its films takes a
// side (4 -> 3), and it vanishes 0.11 after that as a triangle that was four-sided at ell^2:
// T2_4. A multirate step ends in the substep where that film falls below rc, the same step in
// which the area crossed ell^2; the side number was taken after the step's processes and gave
// 3 at every slow step from 0.1 to 1 (the triangle bias of multirate's T2_3 share). Every
// method must give Euler's 4, with the T1 and the T2 on the same bubbles at Euler's times
// (within 0.01: the methods' steps near the events are 0.001-0.01, multirate's end on the
// trigger's substep; measured within 0.003).
TEST(EveryMethod, GivesTheSidesAtEll2OfABubbleWhoseT1EndsTheStepOfItsCrossing) {
  ScratchDir dir("ell_crossing");
  const std::string start = std::string(FROTH_SOURCE_DIR) + "/tests/data/t1_in_the_step_of_ell_crossing.h5";
  std::ofstream(dir.file("s.ini")) << "[froth]\ninput = " << start << "\n[model]\nD = 1\n"
                                   << "[integrator]\nthreads = 1\n[stop]\nt_tilde = 1\nbubbles = 0\n"
                                   << "[output]\nseries_first = 100\nvalidate_steps = 1\n";
  struct Method {
    const char* name;
    const char* dt;
  };
  const Method reference{"euler", "0.001"};
  std::vector<std::vector<std::string>> ref;
  for (const Method& m : {reference, Method{"euler", "0.01"}, Method{"heun", "0.01"}, Method{"adaptive", "0.01"},
                          Method{"multirate", "0.1"}, Method{"multirate", "0.2"}, Method{"multirate", "0.4"},
                          Method{"multirate", "1"}}) {
    const std::string label = std::string(m.name) + " " + m.dt, out = dir.file(std::string(m.name) + "_" + m.dt);
    const froth::test::CommandResult r = froth::test::froth_command(
        "run " + dir.file("s.ini") + " -o " + out + " --set integrator.method=" + m.name + " --set integrator.dt=" + m.dt,
        dir);
    ASSERT_EQ(r.status, 0) << label << ": " << r.err;
    const auto ev = events_of(slurp(out + "/events.csv"), "25");
    ASSERT_EQ(ev.size(), 2u) << label << "\n" << slurp(out + "/events.csv");
    // The T1 on one of bubble 25's films, 4 sides before and 3 after (its place in the list of
    // four is the first: the bubbles on either side of the film come first).
    EXPECT_EQ(ev[0][3], "T1") << label;
    EXPECT_EQ(ev[0][6].substr(0, 3), "25;") << label;
    EXPECT_EQ(ev[0][10].substr(0, 2), "4;") << label;
    EXPECT_EQ(ev[0][11].substr(0, 2), "3;") << label;
    // Its T2: three-sided now, four-sided at ell^2.
    EXPECT_EQ(ev[1][3], "T2") << label;
    EXPECT_EQ(ev[1][6].substr(0, 3), "25;") << label;
    EXPECT_EQ(ev[1][4], "3") << label;
    EXPECT_EQ(ev[1][5], "4") << label << ": the sides at ell^2";
    if (ref.empty()) ref = ev;
    for (size_t k = 0; k < 2; ++k)
      EXPECT_NEAR(std::stod(ev[k][1]), std::stod(ref[k][1]), 0.01) << label << " event " << k << " time";
    EXPECT_TRUE(froth::validate(froth::read_snapshot(out + "/final.h5")).valid()) << label;
  }
}

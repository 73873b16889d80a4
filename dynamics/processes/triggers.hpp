// The thresholds of MODEL.md §4, in one place: what makes a film or a bubble due for a
// topological process, which films are exempt, and the lengths the resolutions try.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "dynamics/model_params.hpp"
#include "geometry/stats.hpp"

namespace froth {

// Limits that end a run whose processes do not converge: more topological processes in one
// step, or more contacts without a step, than a froth ever needs (the campaigns' largest
// counts are far below them) mean the resolution loops, and the run stops loudly.
inline constexpr int64_t kMaxProcessesPerStep = 10000;
inline constexpr int64_t kMaxContactsPerStep = 1000;
// A method whose steps may vary (multirate, adaptive) retakes a step that met contacts this
// many times in a row at a quarter of its length, and again a quarter at every further such
// run of contacts (stages.cpp, handle_contact): a step too long for the films' curvature
// relaxation bulges flattened films back into the same contact each time it is retaken.
inline constexpr int64_t kContactsBeforeShorterStep = 8;
// A triangle whose films touch in this many contacts in a row without a step, every one of
// them its own (their flattening bulged back by every step, after a method with variable
// steps has shortened its step twice), is pinched off: it goes as its T2 (MODEL.md §4, "a
// bubble pinched off"), as a film of it shorter than rc would take it. (A needle-thin
// triangle left by the blocked T1s of model.t1 = microscopic, two long films 0.01 apart at
// its base and meeting at a hairline angle, is one.)
inline constexpr int64_t kContactsBeforePinch = 3 * kContactsBeforeShorterStep;

// The curvature ladder: the factors by which films in the way are flattened, in turn, when
// their curvatures are what keeps a process or a contact from a valid froth (the walls of a
// T1 whose splits all fail, topology.hpp; the two films of an adjacent contact,
// resolve_contact.hpp, which start one rung down: their froth at the first rung is the one
// before the contact). Chords and gas are kept; areas change by the segment areas.
inline constexpr std::array<double, 6> kCurvatureLadder = {1.0, 0.5, 0.25, 0.125, 0.0625, 0.0};

struct Thresholds {
  // T1: a film whose chord is shorter than rc.
  double t1_length = 0.0;
  // T2: a bubble whose area is below 10 rc^2.
  double t2_area = 0.0;
  // A film made by a resolution is exempt from the T1 trigger for fresh_time of model time
  // (ModelParams::fresh_time, scene key model.fresh_time) unless its chord falls below
  // fresh_floor = rc / 4, so that a new film cannot flip back and forth.
  double fresh_time = 0.0;
  double fresh_floor = 0.0;
  // The resolutions try new films of length rc, then of the short-film repair rc / 4
  // (topology.hpp).
  double new_film = 0.0;
  double short_new_film = 0.0;
  double rc = 0.0;

  explicit Thresholds(const ModelParams& m)
      : t1_length(m.rc),
        t2_area(10.0 * m.rc * m.rc),
        fresh_time(m.fresh_time),
        fresh_floor(0.25 * m.rc),
        new_film(m.rc),
        short_new_film(0.25 * m.rc),
        rc(m.rc) {}

  // ell^2 = rc L(t) (geometry/stats.hpp, vanishing_area).
  double ell2(double box_area, int64_t bubbles) const { return vanishing_area(rc, box_area, bubbles); }
  // Whether a film of chord d made at a process is still exempt from the T1 trigger at time t.
  bool fresh(double t, double fresh_until, double d) const {
    return t < fresh_until && d >= fresh_floor;
  }
};

}  // namespace froth

// The structure of a froth by side number (MODEL.md §5), measured at one instant from the
// froth and the model's own rates at that instant (no finite differences):
//   count, p(n), Lewis <A_n>/<A>, Aboav-Weaire m(n) (the mean over n-sided bubbles of their
//   neighbours' mean side number), the mean corner-angle deviation <Delta_theta_n> (signed,
//   radians; theta is the interior angle between the tangents of a bubble's two films at a
//   corner, Delta_theta = theta - 2 pi / 3), the mean area rate <dA/dt>_n and gas rate
//   <dN/dt>_n, and two predictions of the gas rate beside the measured one:
//     von Neumann        D sigma (pi / 3)(n - 6)
//     angle-corrected    D sigma [(pi / 3)(n - 6) - n <Delta_theta_n>]
//   The second is exact when every film's curvature is at its Laplace value (sigma kappa =
//   the pressure jump): then dN_b/dt = -D sigma (total turning of the films of b), and the
//   turning-angle theorem gives the bracket. With finite vertex mobility the corners are not
//   at 120 degrees and the measured rates leave von Neumann's law by the angle term.
//   Bubble by bubble too: the root mean square over the class's bubbles of dN_b/dt less each
//   law for that bubble (von Neumann's, and D sigma [(pi / 3)(n - 6) - its own sum of corner
//   deviations]); the second is 0 when the films are at their Laplace curvatures, and what
//   it is otherwise measures how far they lag (under shear, for instance).
// The rates are over the class's *untouched* bubbles, those no topological process has touched
// since the last series row (all of them at the first row): right after a process a bubble's
// corners are far from balance and its vertices move fast, so the model's instantaneous rate
// there is a transient that a row taken just after processes (the end of a long step that
// ended on a trigger) would see far more often than a row of small steps. Beside the
// instantaneous <dA/dt>_n, the rate along the trajectory, dadt_track: the mean over the
// untouched bubbles of (A_b now - A_b at the last row) / (the time between the rows), from the
// areas the froth keeps from that row (Froth::bubble_row_area); NaN at the first row.
// Also ell^2 = rc L(t), L = sqrt(<A>), and the number of n-sided bubbles below it.
// Plain types only: the rates come in as the arrays of a rate evaluation (dynamics/rates.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/froth.hpp"

namespace froth {

struct SideClass {
  int n = 0;
  int64_t count = 0;
  double p = 0, area_ratio = 0, aboav_m = 0, dtheta = 0;
  double dadt = 0, dndt = 0, dndt_von_neumann = 0, dndt_angle = 0;
  double dndt_von_neumann_rms = 0, dndt_angle_rms = 0;  // bubble by bubble
  int64_t below_ell = 0;
  int64_t untouched = 0;  // the bubbles the rates are over
  double dadt_track = 0;  // <dA/dt>_n along the trajectory since the last row (NaN: none)
};

struct Structure {
  double ell2 = 0;
  std::vector<SideClass> classes;  // by increasing n, only the side numbers present
};

// The rates: vertex velocities vx, vy (per vertex), curvature rates dkappa (per film) and gas
// rates dgas (per bubble), as evaluated for this froth.
struct RateView {
  const double* vx = nullptr;
  const double* vy = nullptr;
  const double* dkappa = nullptr;
  const double* dgas = nullptr;
};

Structure measure_structure(const Froth& f, const RateView& rates, double sigma, double D, double rc);

// Parts, for tests and other measurements:
// the interior angle at the corner of bubble b where half-edge h (of b) leaves its origin;
double corner_angle(const Froth& f, int32_t h);
// dA_b/dt from the vertex velocities and curvature rates (polygon of chords plus segments).
double area_rate(const Froth& f, const RateView& rates, int32_t b);

}  // namespace froth

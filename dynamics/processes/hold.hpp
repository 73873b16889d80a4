// Blocked films held (model.t1 = microscopic, MODEL.md §9). A T1 trigger whose T1 would be
// macroscopic is resolved to the topology it came from (TopologyEngine::t1), its new film a
// hair longer than rc (kBlockedLength rc, so that round-off never takes it back below the
// trigger); from then on the film is held at that length: while its chord is shorter than
// kHoldLength rc and its T1 would still be blocked, the part of its two vertices' velocities
// that would shorten it is taken out, half from each (a rod of length rc under compression,
// which is what a blocked four-fold junction is). Without the hold the film's own tension
// pulls its vertices together at about gamma sigma, and it is blocked again every
// 3 rc / (4 gamma sigma) of model time (its exemption ends below rc / 4): hundreds of blocks per
// unit time of every held film. Rotation and sliding of the pair are left as they are.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dynamics/model_params.hpp"
#include "geometry/edit.hpp"
#include "geometry/froth.hpp"

namespace froth {

inline constexpr double kBlockedLength = 1.0 + 1e-6;  // the new film of a blocked T1, in rc
inline constexpr double kHoldLength = 1.0 + 1e-3;     // films shorter than this (in rc) may be held

// Whether film e's T1 would be blocked: model.t1 = microscopic, neither of its two sides is a
// triangle (there the trigger is a T2 of the triangle, MODEL.md §4, which goes on under every
// rule), and its four bubbles (its two sides and the two at its ends) all have areas above
// ell2 (area(b) per bubble index).
template <class Area>
bool t1_would_be_blocked(const ModelParams& p, const Froth& f, int32_t e, Area&& area, double ell2) {
  if (p.t1 != T1Rule::Microscopic) return false;
  const int32_t A = f.he_bubble[2 * e], B = f.he_bubble[2 * e + 1];
  if (f.sides(A) == 3 || f.sides(B) == 3) return false;
  int32_t a2, a1, b2, b1;
  others_ccw(f, 2 * e, a2, a1);
  others_ccw(f, 2 * e + 1, b2, b1);
  for (int32_t b : {A, B, f.he_bubble[a2], f.he_bubble[b2]})
    if (!(area(b) > ell2)) return false;
  return true;
}

// The hold on one film from vertex u to vertex v with chord (cx, cy) (u to v): their
// velocities' approach along the chord, if any, taken out half from each. Returns the rate of
// shortening it took out (0 if none).
inline double hold_film(double cx, double cy, double& ux, double& uy, double& vx, double& vy) {
  const double d = std::sqrt(cx * cx + cy * cy);
  if (!(d > 0.0)) return 0.0;
  const double nx = cx / d, ny = cy / d;
  const double s = (vx - ux) * nx + (vy - uy) * ny;  // rate of change of the chord's length
  if (!(s < 0.0)) return 0.0;
  ux += 0.5 * s * nx;
  uy += 0.5 * s * ny;
  vx -= 0.5 * s * nx;
  vy -= 0.5 * s * ny;
  return -s;
}

// The hold on every film of a list at once: held films that share a vertex (the short films
// of one small bubble) each undo part of the other's hold, so the list is swept again until
// no film is shortened faster than 1e-12 speed (projections onto the half-spaces of the
// constraints, which converge: standing still holds them all), at most kHoldSweeps times.
// hold(i) holds the list's i-th film (hold_film) and returns what it took out.
inline constexpr int kHoldSweeps = 100;
template <class Hold>
void hold_all(size_t films, double speed, Hold&& hold) {
  for (int sweep = 0; sweep < kHoldSweeps; ++sweep) {
    double most = 0.0;
    for (size_t i = 0; i < films; ++i) most = std::max(most, hold(i));
    if (!(most > 1e-12 * speed)) return;
  }
}

}  // namespace froth

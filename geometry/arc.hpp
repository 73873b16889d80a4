// Geometry of one film: a circular arc of signed curvature kappa over a chord c (MODEL.md §2).
//
// Orientation: the film runs from tail a to head b, c = b - a (minimum image), d = |c|,
// u = c/d, right normal n = (u_y, -u_x). kappa > 0 bulges to the right (the centre of
// curvature is on the left), as a higher pressure on the left makes it.
//   alpha = asin(kappa d / 2)              half the turning angle, |alpha| <= pi/2
//   s     = d alpha / sin(alpha)           arc length
//   t_a   =  cos(alpha) u + sin(alpha) n   unit tangent at a, pointing into the film
//   t_b   = -cos(alpha) u + sin(alpha) n   unit tangent at b, pointing into the film
//   S     = (alpha - sin(alpha)cos(alpha)) / kappa^2   segment area, signed like kappa
//   h     = (1 - cos(alpha)) / kappa       sagitta (signed): the arc midpoint is a + c/2 + h n
// For |kappa d| small the ratios are evaluated by series, so kappa = 0 is exact (s = d,
// S = 0, tangents along the chord).
#pragma once

#include <algorithm>
#include <cmath>

#include "geometry/box.hpp"

namespace froth {

struct ArcGeometry {
  double d = 0.0;      // chord length
  double alpha = 0.0;  // half-angle (radians), signed like kappa
  double s = 0.0;      // arc length
  double S = 0.0;      // signed segment area between chord and arc
  double h = 0.0;      // signed sagitta along n
  Vec2 u{};            // unit chord direction
  Vec2 n{};            // right normal of the chord
  Vec2 ta{};           // tangent at the tail, into the film
  Vec2 tb{};           // tangent at the head, into the film
  double kappa = 0.0;  // the curvature it was computed for
};

// Largest |kappa| d / 2 allowed: a semicircle. Beyond it asin is undefined; arc_geometry then
// reports beyond_semicircle and clamps alpha to +-pi/2 so callers can report the film.
constexpr double kSemicircle = 1.0;

// Computes the arc of curvature kappa over chord c. Sets *beyond_semicircle (if given) when
// |kappa| d / 2 > 1.
ArcGeometry arc_geometry(Vec2 c, double kappa, bool* beyond_semicircle = nullptr);

// The two shape ratios of an arc with x = sin(alpha) = kappa d / 2 in [-1, 1]:
//   length  alpha / x                             (s = d * length)
//   area    (alpha - x cos(alpha)) / x^3          (S = (d^2 / 4) x * area)
// both even in x, 1 and 2/3 at x = 0. For u = x^2 <= kArcSeriesU they are summed as power
// series in u, which is exact at x = 0 and free of the cancellation in alpha - x cos(alpha):
//   length = sum_n c_n u^n / (2n + 1),  area = sum_n 2 c_n u^n / (2n + 3),  c_n = C(2n, n) / 4^n
// (the area series is the integral of 2 t^2 / sqrt(1 - t^2)). With 18 terms the first
// omitted ones are below 1e-17 relative at u = 0.15 (|x| = 0.387, a film turning by 46
// degrees); beyond it the closed forms lose at most a factor 10 of round-off to cancellation.
// Inline: it is in the hot loop of every rate evaluation, where 99.9% of films measured in
// coarsening runs have |x| < 0.35, so the asin and the division are rarely needed.
struct ArcRatios {
  double length, area;
};
constexpr double kArcSeriesU = 0.15;
inline ArcRatios arc_ratios(double x);

// The coefficients of the two series, c_n / (2n + 1) and 2 c_n / (2n + 3) (also summed lane
// by lane in the vectorised film pass, dynamics/film_pass.cpp).
inline constexpr double kArcLengthSeries[18] = {
    1.0,
    0.16666666666666666,
    0.075,
    0.044642857142857144,
    0.030381944444444444,
    0.022372159090909092,
    0.017352764423076924,
    0.01396484375,
    0.011551800896139705,
    0.009761609529194078,
    0.008390335809616815,
    0.0073125258735988454,
    0.006447210311889649,
    0.005740037670841924,
    0.005153309682319905,
    0.004660143486915096,
    0.004240907093679363,
    0.003880964558837669};
inline constexpr double kArcAreaSeries[18] = {
    0.6666666666666666,
    0.2,
    0.10714285714285714,
    0.06944444444444445,
    0.04971590909090909,
    0.03786057692307692,
    0.030078125,
    0.024643841911764705,
    0.02067164370888158,
    0.017663864862351192,
    0.015321482782778532,
    0.013455047607421874,
    0.011939278355351201,
    0.010688346007774616,
    0.009641676179824336,
    0.008755421096628363,
    0.007997139090938228,
    0.007342365381584779};

// Both series at once: the coefficient pairs are summed as two-lane vectors (SSE2 on
// x86-64, scalar pairs elsewhere) by Estrin's scheme, a dependency chain of five
// multiply-adds instead of seventeen.
inline ArcRatios arc_ratios_series(double u) {
  using Pair = double __attribute__((vector_size(16)));
  static constexpr Pair c[18] = {
#define FROTH_ARC_PAIR(i) {kArcLengthSeries[i], kArcAreaSeries[i]}
      FROTH_ARC_PAIR(0),  FROTH_ARC_PAIR(1),  FROTH_ARC_PAIR(2),  FROTH_ARC_PAIR(3),  FROTH_ARC_PAIR(4),
      FROTH_ARC_PAIR(5),  FROTH_ARC_PAIR(6),  FROTH_ARC_PAIR(7),  FROTH_ARC_PAIR(8),  FROTH_ARC_PAIR(9),
      FROTH_ARC_PAIR(10), FROTH_ARC_PAIR(11), FROTH_ARC_PAIR(12), FROTH_ARC_PAIR(13), FROTH_ARC_PAIR(14),
      FROTH_ARC_PAIR(15), FROTH_ARC_PAIR(16), FROTH_ARC_PAIR(17),
#undef FROTH_ARC_PAIR
  };

  const double u2 = u * u, u4 = u2 * u2, u8 = u4 * u4;
  const Pair p1{u, u}, p2{u2, u2}, p4{u4, u4}, p8{u8, u8}, p16{u8 * u8, u8 * u8};
  Pair q[9];
  for (int i = 0; i < 9; ++i) q[i] = c[2 * i] + c[2 * i + 1] * p1;
  const Pair r0 = q[0] + q[1] * p2, r1 = q[2] + q[3] * p2, r2 = q[4] + q[5] * p2,
             r3 = q[6] + q[7] * p2;
  const Pair sum = (r0 + r1 * p4) + (r2 + r3 * p4) * p8 + q[8] * p16;
  return {sum[0], sum[1]};
}

inline ArcRatios arc_ratios(double x) {
  const double u = x * x;
  if (u <= kArcSeriesU) return arc_ratios_series(u);
  const double alpha = std::asin(std::clamp(x, -1.0, 1.0));
  const double cosa = std::sqrt(std::max(0.0, 1.0 - u));
  return {alpha / x, (alpha - x * cosa) / (u * x)};
}

// The formulas above, once, for every code that computes an arc's parts without building an
// ArcGeometry (the passes of a rate evaluation, the multirate substeps, the measurements).
// With x = sin(alpha) = kappa d / 2 in [-1, 1]:
//   cos(alpha), 0 for a semicircle;
inline double arc_cos(double x) { return std::sqrt(std::max(0.0, 1.0 - x * x)); }
//   the unit tangents into the film at the tail, t_a = cos u + x n, and at the head,
//   t_b = -cos u + x n, for the unit chord direction u = (ux, uy), n = (uy, -ux);
struct ArcTangents {
  double ax, ay, bx, by;
};
inline ArcTangents arc_tangents(double ux, double uy, double x, double cosa) {
  return {cosa * ux + x * uy, cosa * uy - x * ux, -cosa * ux + x * uy, -cosa * uy - x * ux};
}
//   the arc length s and the signed segment area S over a chord of length d;
struct ArcMeasure {
  double s, S;
};
inline ArcMeasure arc_measure(double d, double x) {
  const ArcRatios r = arc_ratios(x);
  return {d * r.length, 0.25 * d * d * x * r.area};
}
//   the slope of the segment area with the curvature, dS/dkappa = (d^3 / 4) arc_area_slope(x),
//   arc_area_slope = 1 / cos(alpha) - area ratio (from S = (d^2 / 4) x area(x)): 1/3 at x = 0;
inline double arc_area_slope(double x) { return 1.0 / arc_cos(x) - arc_ratios(x).area; }
//   the same to within 1% (a Jacobian's accuracy, integrate/laplace.cpp): the series
//   1/3 + 3 x^2 / 10 below |x| = 0.3, the closed form above with cos(alpha) kept from 0.
inline double arc_area_slope_estimate(double x) {
  const double u = x * x;
  return u < 0.09 ? 1.0 / 3.0 + 0.3 * u : 1.0 / std::max(1e-6, std::sqrt(1.0 - u)) - arc_ratios(x).area;
}
// The vectorised film pass (dynamics/film_pass.cpp) does the same lane by lane, with the
// same operations in the same order.

// Offset from the tail of the point at arc length l along the film (0 <= l <= s); exact on
// straight films, without cancellation for small kappa l.
Vec2 arc_point(const ArcGeometry& g, double l);

// Number of equal pieces so that each piece's chord is within tol of its arc (at least 1).
int arc_pieces(const ArcGeometry& g, double tol);

}  // namespace froth

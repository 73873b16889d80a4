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

// alpha / sin(alpha) for alpha = asin(x), x = kappa d / 2 in [-1, 1]; 1 at x = 0.
double arc_length_ratio(double x);
// (alpha - sin(alpha) cos(alpha)) / alpha^3 for |alpha| <= pi/2, by series near 0 (2/3 at 0).
// Inline: it is in the hot loop of every rate evaluation.
inline double segment_area_ratio(double alpha, double sin_alpha, double cos_alpha);
inline double segment_area_ratio(double alpha) {
  return segment_area_ratio(alpha, std::sin(alpha), std::cos(alpha));
}
// The same with sin(alpha) and cos(alpha) already known (the rate evaluation has them).
inline double segment_area_ratio(double alpha, double sin_alpha, double cos_alpha) {
  // alpha - sin(2 alpha)/2 = sum_{k>=1} (-1)^(k+1) (2 alpha)^(2k+1) / (2 (2k+1)!); over alpha^3
  // the k-th coefficient is (-1)^(k+1) 4^k / (2k+1)!, a polynomial in a = alpha^2. Below
  // |alpha| = 0.25 eight terms reach round-off (the ninth is below 1e-20 relative).
  if (alpha < 0.25 && alpha > -0.25) {
    const double a = alpha * alpha, a2 = a * a, a4 = a2 * a2;
    constexpr double c1 = 4.0 / 6.0, c2 = -16.0 / 120.0, c3 = 64.0 / 5040.0,
                     c4 = -256.0 / 362880.0, c5 = 1024.0 / 39916800.0,
                     c6 = -4096.0 / 6227020800.0, c7 = 16384.0 / 1307674368000.0,
                     c8 = -65536.0 / 355687428096000.0;
    // Estrin's scheme: the same polynomial with a short dependency chain.
    return ((c1 + a * c2) + a2 * (c3 + a * c4)) + a4 * ((c5 + a * c6) + a2 * (c7 + a * c8));
  }
  // Above 0.25 the cancellation in alpha - sin cos costs at most a factor 24 of round-off.
  return (alpha - sin_alpha * cos_alpha) / (alpha * alpha * alpha);
}

// Offset from the tail of the point at arc length l along the film (0 <= l <= s); exact on
// straight films, without cancellation for small kappa l.
Vec2 arc_point(const ArcGeometry& g, double l);

// Number of equal pieces so that each piece's chord is within tol of its arc (at least 1).
int arc_pieces(const ArcGeometry& g, double tol);

}  // namespace froth

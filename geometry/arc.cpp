#include "geometry/arc.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace froth {

ArcGeometry arc_geometry(Vec2 c, double kappa, bool* beyond_semicircle) {
  ArcGeometry g;
  g.d = norm(c);
  g.kappa = kappa;
  if (beyond_semicircle) *beyond_semicircle = false;
  if (g.d == 0.0) return g;  // a degenerate film; validate() reports it
  g.u = {c.x / g.d, c.y / g.d};  // division, not a reciprocal: exact for exact ratios
  g.n = {g.u.y, -g.u.x};
  if (kappa == 0.0) {  // a straight film: the common case, exact and cheap
    g.s = g.d;
    g.ta = g.u;
    g.tb = {-g.u.x, -g.u.y};
    return g;
  }
  double x = 0.5 * kappa * g.d;  // sin(alpha)
  if (std::fabs(x) > kSemicircle) {
    if (beyond_semicircle) *beyond_semicircle = true;
    x = std::copysign(1.0, x);
  }
  const double cosa = arc_cos(x);
  g.alpha = std::asin(x);
  // S = (alpha - sin cos) / kappa^2 = (d^2 / 4) x [(alpha - x cos) / x^3]: exact 0 at kappa = 0.
  const ArcMeasure m = arc_measure(g.d, x);
  g.s = m.s;
  g.S = m.S;
  // (1 - cos alpha) / kappa = (d/2) tan(alpha/2): no cancellation, exact 0 at kappa = 0.
  g.h = 0.5 * g.d * std::tan(0.5 * g.alpha);
  const ArcTangents t = arc_tangents(g.u.x, g.u.y, x, cosa);
  g.ta = {t.ax, t.ay};
  g.tb = {t.bx, t.by};
  return g;
}

Vec2 arc_point(const ArcGeometry& g, double l) {
  // Turning by phi = kappa l from the tail tangent: l sinc(phi) along t_a and
  // l (1 - cos phi) / phi = l 2 sin^2(phi/2) / phi towards the centre (left of t_a).
  const double phi = g.kappa * l;
  double along = l, across = 0.0;
  if (phi != 0.0) {
    const double half = std::sin(0.5 * phi);
    along = l * std::sin(phi) / phi;
    across = l * 2.0 * half * half / phi;
  }
  const Vec2 left{-g.ta.y, g.ta.x};
  return along * g.ta + across * left;
}

int arc_pieces(const ArcGeometry& g, double tol) {
  if (g.kappa == 0.0 || g.d == 0.0) return 1;
  // A piece turning by 2 beta has sagitta (1 - cos beta) / |kappa| <= tol.
  const double c = 1.0 - tol * std::fabs(g.kappa);
  const double beta = c <= -1.0 ? std::numbers::pi : std::acos(std::max(-1.0, c));
  if (beta <= 0.0) return 1000;
  const double m = std::ceil(std::fabs(g.alpha) / beta);
  return static_cast<int>(std::clamp(m, 1.0, 1000.0));
}

}  // namespace froth

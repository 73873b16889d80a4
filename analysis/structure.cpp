#include "analysis/structure.hpp"

#include "geometry/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace froth {

double corner_angle(const Froth& f, int32_t h) {
  // The half-edge arriving at the corner: the one whose next is h around the same bubble.
  const int32_t v = f.he_origin[h];
  int32_t in = -1;
  for (int j = 0; j < 3; ++j) {
    const int32_t s = f.vertex_he[3 * v + j];
    if (f.he_next[s ^ 1] == h) in = s ^ 1;
  }
  if (in < 0) return std::numeric_limits<double>::quiet_NaN();
  // Both tangents point away from the corner, into their films (arc.hpp); the bubble is on
  // the left of h, so the interior angle runs counter-clockwise from h's tangent to the
  // incoming film's.
  const Vec2 out_t = f.arc(h).ta, in_t = f.arc(in).tb;
  double theta = std::atan2(cross(out_t, in_t), dot(out_t, in_t));
  if (theta < 0.0) theta += 2.0 * std::numbers::pi;
  return theta;
}

namespace {

// dS/dt of the segment of film e, signed as seen from half-edge 2e. With x = kappa d / 2 and
// S = (d^2 / 4) F(x), F(x) = x * area ratio (arc.hpp), F'(x) = 2 / cos(alpha) - 2 (area ratio)
// (from F = (alpha - x cos alpha) / x^2): dS = [(d / 2) F + (kappa d^2 / 8) F'] dd
// + (d^3 / 8) F' dkappa.
double segment_rate(const Froth& f, const RateView& r, int32_t e) {
  const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
  const Vec2 c = f.chord(2 * e);
  const double d = norm(c), k = f.kappa[e];
  const double x = std::clamp(0.5 * k * d, -1.0, 1.0);
  const double F = x * arc_ratios(x).area;
  const double Fp = 2.0 * arc_area_slope(x);
  const Vec2 u = (1.0 / d) * c;
  const double dd = u.x * (r.vx[b] - r.vx[a]) + u.y * (r.vy[b] - r.vy[a]);
  return (0.5 * d * F + 0.125 * k * d * d * Fp) * dd + 0.125 * d * d * d * Fp * r.dkappa[e];
}

}  // namespace

double area_rate(const Froth& f, const RateView& r, int32_t b) {
  // Polygon: A = 1/2 sum_k p_k x p_(k+1) over the chord walk, so dA/dt = 1/2 sum_k
  // v_k x (c_(k-1) + c_k) with c_k the chord leaving vertex k; plus the segments, +S of a
  // film's even half-edge on its left.
  double poly = 0.0, seg = 0.0;
  const int32_t h0 = f.bubble_he[b];
  int32_t prev = h0;
  do prev = f.he_next[prev];
  while (f.he_next[prev] != h0);  // the half-edge before h0
  int32_t h = h0;
  do {
    const int32_t v = f.he_origin[h];
    const Vec2 c = f.chord(h) + f.chord(prev);
    poly += r.vx[v] * c.y - r.vy[v] * c.x;
    const double s = segment_rate(f, r, h >> 1);
    seg += (h & 1) ? -s : s;
    prev = h;
    h = f.he_next[h];
  } while (h != h0);
  return 0.5 * poly + seg;
}

Structure measure_structure(const Froth& f, const RateView& r, double sigma, double D, double rc) {
  Structure out;
  const int32_t F = f.num_bubbles();
  FROTH_ASSERT(r.vx && r.vy && r.dkappa && r.dgas, "measure_structure: rates missing");
  if (F == 0) return out;
  const double mean_area = f.box.area() / F;
  out.ell2 = vanishing_area(rc, f.box.area(), F);
  // Per bubble in parallel (a row of a froth of 1e6 bubbles took 1.6 s on one thread): side
  // numbers first, then what each bubble adds (its area, neighbours, corners, rates); the
  // sums by side number are then taken in bubble order and corner order on one thread, so
  // they do not depend on the number of threads.
  std::vector<int32_t> sides(F), first(F + 1);
#pragma omp parallel for schedule(static)
  for (int32_t b = 0; b < F; ++b) sides[b] = f.sides(b);
  first[0] = 0;
  for (int32_t b = 0; b < F; ++b) first[b + 1] = first[b] + sides[b];
  std::vector<double> area(F), m(F), dadt(F), dtheta(first[F]);
#pragma omp parallel for schedule(static)
  for (int32_t b = 0; b < F; ++b) {
    area[b] = bubble_area(f, b);
    double neighbours = 0.0;
    int32_t h = f.bubble_he[b], k = first[b];
    do {
      neighbours += sides[f.he_bubble[h ^ 1]];
      dtheta[k++] = corner_angle(f, h) - 2.0 * std::numbers::pi / 3.0;
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    m[b] = neighbours / sides[b];
    dadt[b] = area_rate(f, r, b);
  }
  struct Sum {
    int64_t count = 0, corners = 0, below = 0, untouched = 0;
    double area = 0, m = 0, dtheta = 0, dadt = 0, dndt = 0, vn2 = 0, angle2 = 0, dev = 0, track = 0;
  };
  // Untouched since the last row (all at the first); the rates along the trajectory over the
  // time since it (none at the first row, or a row at the same time).
  const bool tracked = f.row_time >= 0.0 && f.time > f.row_time;
  const double since = f.time - f.row_time;
  const auto untouched = [&](int32_t b) { return f.row_time < 0.0 || f.bubble_row_area[b] > 0.0; };
  // Von Neumann's law for an n-sided bubble, and the angle-corrected one for a bubble whose
  // corners deviate from 120 degrees by `dev` in all.
  const auto von_neumann = [&](int n) { return D * sigma * (std::numbers::pi / 3.0) * (n - 6); };
  const auto angle_corrected = [&](int n, double dev) {
    return D * sigma * ((std::numbers::pi / 3.0) * (n - 6) - dev);
  };
  std::map<int, Sum> by_n;
  for (int32_t b = 0; b < F; ++b) {
    Sum& s = by_n[sides[b]];
    ++s.count;
    s.area += area[b];
    s.below += area[b] < out.ell2;
    double dev = 0.0;  // the bubble's own (the class's sum goes on in corner order)
    for (int32_t k = first[b]; k < first[b + 1]; ++k) {
      s.dtheta += dtheta[k];
      dev += dtheta[k];
    }
    s.corners += sides[b];
    s.m += m[b];
    if (!untouched(b)) continue;
    const double vn = von_neumann(sides[b]), angle = angle_corrected(sides[b], dev);
    ++s.untouched;
    s.vn2 += (r.dgas[b] - vn) * (r.dgas[b] - vn);
    s.angle2 += (r.dgas[b] - angle) * (r.dgas[b] - angle);
    s.dev += dev;
    s.dadt += dadt[b];
    s.dndt += r.dgas[b];
    if (tracked) s.track += (area[b] - f.bubble_row_area[b]) / since;
  }
  for (const auto& [n, s] : by_n) {
    SideClass c;
    c.n = n;
    c.count = s.count;
    const double k = static_cast<double>(s.count);
    c.p = k / F;
    c.area_ratio = s.area / k / mean_area;
    c.aboav_m = s.m / k;
    c.dtheta = s.dtheta / static_cast<double>(s.corners);
    c.dndt_von_neumann = von_neumann(n);
    c.untouched = s.untouched;
    const double u = static_cast<double>(s.untouched), nan = std::numeric_limits<double>::quiet_NaN();
    c.dadt = s.untouched ? s.dadt / u : nan;
    c.dndt = s.untouched ? s.dndt / u : nan;
    c.dndt_angle = s.untouched ? angle_corrected(n, s.dev / u) : nan;
    c.dndt_von_neumann_rms = s.untouched ? std::sqrt(s.vn2 / u) : nan;
    c.dndt_angle_rms = s.untouched ? std::sqrt(s.angle2 / u) : nan;
    c.dadt_track = s.untouched && tracked ? s.track / u : nan;
    c.below_ell = s.below;
    out.classes.push_back(c);
  }
  return out;
}

}  // namespace froth

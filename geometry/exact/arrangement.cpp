// CGAL arrangements of a froth (see arrangement_cgal.hpp).
#include <algorithm>
#include <cmath>
#include <map>

#include "geometry/exact/arrangement.hpp"

#include "geometry/exact/arrangement_cgal.hpp"

namespace froth {
namespace {

using Q = CGAL::Exact_rational;
using RPoint = Rational_kernel::Point_2;

// A position moved to its periodic image (kx, ky), exactly.
RPoint exact_point(const Froth& f, Vec2 p, int kx, int ky) {
  Q x, y;
  f.box.image(Q(p.x), Q(p.y), kx, ky, x, y);
  return RPoint(x, y);
}

// Shifts (sx, sy) of a film drawn from its tail whose images reach into the closed box.
template <class F>
void for_images(const Froth& f, int32_t e, F&& emit) {
  const ArcGeometry g = f.arc(2 * e);
  const Vec2 a = f.pos(f.he_origin[2 * e]), b = a + g.d * g.u;
  const double r = std::fabs(g.h);
  const double x0 = std::min(a.x, b.x) - r, x1 = std::max(a.x, b.x) + r;
  const double y0 = std::min(a.y, b.y) - r, y1 = std::max(a.y, b.y) + r;
  for (int sy = -1; sy <= 1; ++sy)
    for (int sx = -1; sx <= 1; ++sx) {
      if ((sx || sy) && !f.box.image_meets_box(x0, x1, y0, y1, sx, sy)) continue;
      emit(sx, sy);
    }
}

}  // namespace

void build_circle_segment_arrangement(const Froth& f, Circle_arrangement& arr) {
  std::vector<Circle_traits::Curve_2> curves;
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const int32_t tail = f.he_origin[2 * e], head = f.he_origin[2 * e + 1];
    int kx, ky;
    f.box.image_shift(f.pos(head) - f.pos(tail), kx, ky);
    const ArcGeometry g = f.arc(2 * e);
    const Vec2 mo = 0.5 * (g.d * g.u) + g.h * g.n;
    for_images(f, e, [&](int sx, int sy) {
      const RPoint a = exact_point(f, f.pos(tail), sx, sy);
      const RPoint b = exact_point(f, f.pos(head), sx + kx, sy + ky);
      const RPoint m(a.x() + Q(mo.x), a.y() + Q(mo.y));
      if (f.kappa[e] == 0.0 || CGAL::collinear(a, m, b))
        curves.emplace_back(Rational_kernel::Segment_2(a, b));
      else
        curves.emplace_back(a, m, b);
    });
  }
  arr.clear();
  CGAL::insert(arr, curves.begin(), curves.end());
}

void build_segment_arrangement(const Froth& f, double tolerance, Segment_arrangement& arr) {
  std::vector<Rational_kernel::Segment_2> segs;
  auto to_double = [](const Q& v) { return CGAL::to_double(v); };
  auto add_cut = [&](const RPoint& p, const RPoint& q) {
    if (p == q) return;
    // Parameters where the segment crosses a period line, then one piece per cell.
    std::vector<Q> ts{Q(0), Q(1)};
    f.box.period_crossings(p.x(), p.y(), q.x(), q.y(), to_double, ts);
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    for (size_t i = 0; i + 1 < ts.size(); ++i) {
      const RPoint s(p.x() + ts[i] * (q.x() - p.x()), p.y() + ts[i] * (q.y() - p.y()));
      const RPoint t(p.x() + ts[i + 1] * (q.x() - p.x()), p.y() + ts[i + 1] * (q.y() - p.y()));
      const Q mx = (s.x() + t.x()) / 2, my = (s.y() + t.y()) / 2;
      long cx, cy;
      f.box.cell(mx, my, to_double, cx, cy);
      const int kx = -static_cast<int>(cx), ky = -static_cast<int>(cy);
      Q sx, sy, tx, ty;
      f.box.image(s.x(), s.y(), kx, ky, sx, sy);
      f.box.image(t.x(), t.y(), kx, ky, tx, ty);
      segs.emplace_back(RPoint(sx, sy), RPoint(tx, ty));
    }
  };
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const int32_t tail = f.he_origin[2 * e], head = f.he_origin[2 * e + 1];
    int kx, ky;
    f.box.image_shift(f.pos(head) - f.pos(tail), kx, ky);
    const ArcGeometry g = f.arc(2 * e);
    const int m = arc_pieces(g, tolerance);
    const RPoint a = exact_point(f, f.pos(tail), 0, 0);
    RPoint prev = a;
    for (int k = 1; k <= m; ++k) {
      RPoint p = exact_point(f, f.pos(head), kx, ky);
      if (k < m) {
        const Vec2 o = arc_point(g, g.s * k / m);
        p = RPoint(a.x() + Q(o.x), a.y() + Q(o.y));
      }
      add_cut(prev, p);
      prev = p;
    }
  }
  // The outline of period cell (0, 0): the rectangle [0, Lx) x [0, Ly) where the pieces were
  // brought (Box::cell), at every tilt.
  const RPoint c00(Q(0), Q(0)), c10(Q(f.box.Lx), Q(0)), c11(Q(f.box.Lx), Q(f.box.Ly)),
      c01(Q(0), Q(f.box.Ly));
  segs.emplace_back(c00, c10);
  segs.emplace_back(c10, c11);
  segs.emplace_back(c11, c01);
  segs.emplace_back(c01, c00);
  arr.clear();
  CGAL::insert(arr, segs.begin(), segs.end());
}

ArrangementSummary circle_segment_arrangement_summary(const Froth& f) {
  Circle_arrangement arr;
  build_circle_segment_arrangement(f, arr);
  std::map<std::pair<Q, Q>, int> froth_vertex;
  for (int32_t v = 0; v < f.num_vertices(); ++v)
    for (int sy = -1; sy <= 1; ++sy)
      for (int sx = -1; sx <= 1; ++sx) {
        const RPoint p = exact_point(f, f.pos(v), sx, sy);
        froth_vertex[{p.x(), p.y()}] = v;
      }
  ArrangementSummary s;
  s.vertices = static_cast<int64_t>(arr.number_of_vertices());
  s.edges = static_cast<int64_t>(arr.number_of_edges());
  s.faces = static_cast<int64_t>(arr.number_of_faces());
  s.valid = arr.is_valid();
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    const auto deg = v->degree();
    if (deg == 2) continue;
    const auto& p = v->point();
    const bool at_vertex = p.x().is_rational() && p.y().is_rational() &&
                           froth_vertex.count({p.x().alpha(), p.y().alpha()}) > 0;
    if (!at_vertex || deg > 3) ++s.stray_vertices;
  }
  return s;
}

}  // namespace froth

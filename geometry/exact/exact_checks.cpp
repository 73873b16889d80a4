// Exact-predicate checks of a froth's embedding: the cyclic order of films at each vertex, and
// that no two films cross or overlap anywhere on the torus.
//
// Candidate pairs come from a periodic grid of film bounding boxes (double precision, with a
// margin); every candidate is then decided exactly:
//  - two straight films that are both drawn with their own vertex coordinates (no periodic
//    shift) use CGAL's filtered exact predicates on those doubles;
//  - otherwise the films are built in exact rationals: each vertex at its stored double
//    position plus an integer multiple of (Lx, Ly), so shared vertices coincide exactly; a
//    curved film is the circular arc through its two vertices and its midpoint (the midpoint
//    offset from the tail as computed in double, then exact), intersected with CGAL's exact
//    circular kernel.
// Two films may meet only at a vertex they share.
#include <CGAL/Exact_circular_kernel_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <sstream>
#include <type_traits>

#include "geometry/exact/exact_checks.hpp"

#include "geometry/numerics.hpp"
#include "geometry/validate.hpp"

namespace froth {
namespace {

// Validation's passes run in parallel for froths of more bubbles than this (2000 vertices,
// 3000 films): below it a whole check takes milliseconds and the threads' start-up is not
// repaid. (The step's own threshold, dynamics/parallel.hpp, is measured for the step.)
[[maybe_unused]] constexpr int32_t kParallelValidationBubbles = 1000;

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using CK = CGAL::Exact_circular_kernel_2;
using CPoint = CK::Point_2;
using FT = CK::FT;

std::string str(int64_t v) { return std::to_string(v); }

struct FilmInfo {
  int32_t tail, head;
  int kx, ky;        // head = pos(head) + (kx Lx, ky Ly) in the tail's frame
  Vec2 c;            // chord
  Vec2 mid_offset;   // arc midpoint - tail
  Vec2 ta, tb;       // tangents at tail and head (double)
  double h;          // sagitta
  double xmin, xmax, ymin, ymax;  // bounding box in the tail's frame
  bool straight;
};

// Storage for n elements, not initialised (the caller constructs each one in place), of a size
// that a check allocates once and frees at its end (one FilmInfo per film: 400 MB at 1e6
// bubbles). Large blocks are 2 MB aligned and advised as huge pages: a froth of 1e6 bubbles
// took 1.5 s to fault in 4 kB pages for what the rest of its crossing check does in 1.3 s
// (page faults cost about 12 us each on this VM), and as much again each time.
template <class T>
class RawArray {
  static_assert(std::is_trivially_destructible_v<T>);

 public:
  explicit RawArray(size_t n) {
    const size_t bytes = std::max<size_t>(1, n * sizeof(T));
    constexpr size_t kHuge = size_t{2} << 20;
    void* p = nullptr;
    if (bytes >= 4 * kHuge) {
      p = std::aligned_alloc(kHuge, (bytes + kHuge - 1) / kHuge * kHuge);
#ifdef MADV_HUGEPAGE
      if (p) madvise(p, bytes, MADV_HUGEPAGE);  // a hint: without it, 4 kB pages
#endif
    } else {
      p = std::malloc(bytes);
    }
    if (!p) throw std::bad_alloc();
    p_.reset(static_cast<T*>(p));
  }
  T& operator[](size_t i) { return p_.get()[i]; }
  const T& operator[](size_t i) const { return p_.get()[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> p_;
};

// One end of a film in a pair's frame: a vertex plus an integer lattice shift.
struct End {
  int32_t v;
  int kx, ky;
  bool operator==(const End& o) const { return v == o.v && kx == o.kx && ky == o.ky; }
};

class PairChecker {
 public:
  explicit PairChecker(const Froth& f) : f_(f) {}

  // True if films i and j (j shifted by (sx, sy) box periods) meet anywhere other than at a
  // shared end.
  bool bad(const FilmInfo& a, const FilmInfo& b, int sx, int sy) const {
    const End a0{a.tail, 0, 0}, a1{a.head, a.kx, a.ky};
    const End b0{b.tail, sx, sy}, b1{b.head, sx + b.kx, sy + b.ky};
    const bool shifted = a.kx || a.ky || sx || sy || (sx + b.kx) || (sy + b.ky);
    if (a.straight && b.straight && !shifted) return bad_segments_double(a0, a1, b0, b1);
    if (clearly_apart(a, b, a0, a1, b0, b1)) return false;
    return bad_exact(a, b, a0, a1, b0, b1);
  }

 private:
  Vec2 at(const End& e) const {
    return f_.pos(e.v) + f_.box.image_offset(e.kx, e.ky);
  }

  // A conservative double-precision filter in front of the exact test, so that curved films
  // (every film of a running froth) rarely need rational arithmetic. It answers true only when
  // the films cannot meet away from a shared vertex, with margins far above round-off:
  //  - films with no shared vertex: an arc lies within |h| (its sagitta) of its chord, so
  //    chords farther apart than |h_a| + |h_b| (plus a margin) keep the arcs apart;
  //  - films sharing one vertex p: seen from p, an arc lies in the angular sector between its
  //    chord and its tangent at p (width |alpha| < pi/2); disjoint sectors keep them apart.
  bool clearly_apart(const FilmInfo& a, const FilmInfo& b, const End& a0, const End& a1,
                     const End& b0, const End& b1) const {
    const double L = f_.box.scale();
    const bool s00 = a0 == b0, s01 = a0 == b1, s10 = a1 == b0, s11 = a1 == b1;
    const int shared = s00 + s01 + s10 + s11;
    if (shared == 0) {
      const double margin = numerics::kDecisionMargin * L;
      return segment_distance(at(a0), at(a1), at(b0), at(b1)) >
             std::fabs(a.h) + std::fabs(b.h) + margin;
    }
    if (shared != 1) return false;
    // The shared vertex p; each film's sector as (chord direction, tangent at p).
    const bool a_tail = s00 || s01, b_tail = s00 || s10;
    auto sector = [](const FilmInfo& fi, bool tail, double& lo, double& hi) {
      const Vec2 chord = tail ? fi.c : Vec2{-fi.c.x, -fi.c.y};
      const Vec2 t = tail ? fi.ta : fi.tb;
      const double c = std::atan2(chord.y, chord.x), tt = std::atan2(t.y, t.x);
      double d = tt - c;  // signed width, |d| < pi/2
      if (d > M_PI) d -= 2 * M_PI;
      if (d < -M_PI) d += 2 * M_PI;
      lo = std::min(c, c + d);
      hi = std::max(c, c + d);
    };
    double alo, ahi, blo, bhi;
    sector(a, a_tail, alo, ahi);
    sector(b, b_tail, blo, bhi);
    // Angular gap, counter-clockwise, from the end of one sector to the start of the next.
    auto gap = [](double end_of_first, double start_of_second) {
      double g = start_of_second - end_of_first;
      g -= 2 * M_PI * std::floor(g / (2 * M_PI));  // into [0, 2 pi)
      return g;
    };
    const double g1 = gap(ahi, blo), g2 = gap(bhi, alo);
    const double widths = (ahi - alo) + (bhi - blo);
    // Going round the circle: A, the gap g1, B, the gap g2 make exactly one turn when the
    // sectors are disjoint; overlapping sectors make the gaps wrap and the sum exceed a turn.
    const double margin = numerics::kSectorGap;
    return g1 > margin && g2 > margin &&
           std::fabs(g1 + g2 + widths - 2 * M_PI) < numerics::kAngleMargin;
  }

  Epick::Point_2 dpoint(const End& e) const { return {f_.x[e.v], f_.y[e.v]}; }

  bool bad_segments_double(const End& a0, const End& a1, const End& b0, const End& b1) const {
    const Epick::Point_2 p0 = dpoint(a0), p1 = dpoint(a1), q0 = dpoint(b0), q1 = dpoint(b1);
    // Shared end p with other ends u, w: they overlap iff collinear with u, w on the same side.
    auto overlap_at = [](const Epick::Point_2& p, const Epick::Point_2& u, const Epick::Point_2& w) {
      return CGAL::collinear(p, u, w) && !CGAL::collinear_are_ordered_along_line(u, p, w);
    };
    const bool s00 = a0 == b0, s01 = a0 == b1, s10 = a1 == b0, s11 = a1 == b1;
    if ((s00 && s11) || (s01 && s10)) return true;  // the same segment twice
    if (s00) return overlap_at(p0, p1, q1);
    if (s01) return overlap_at(p0, p1, q0);
    if (s10) return overlap_at(p1, p0, q1);
    if (s11) return overlap_at(p1, p0, q0);
    return CGAL::do_intersect(Epick::Segment_2(p0, p1), Epick::Segment_2(q0, q1));
  }

  CPoint epoint(const End& e) const {
    FT x, y;
    f_.box.image(FT(f_.x[e.v]), FT(f_.y[e.v]), e.kx, e.ky, x, y);
    return CPoint(x, y);
  }

  template <class A, class B>
  static bool meets_elsewhere(const A& a, const B& b, const std::vector<CPoint>& shared) {
    using Result = typename CGAL::CK2_Intersection_traits<CK, A, B>::type;
    std::vector<Result> res;
    CGAL::intersection(a, b, std::back_inserter(res));
    for (const Result& r : res) {
      const auto* pt = boost::get<std::pair<CK::Circular_arc_point_2, unsigned>>(&r);
      if (!pt) return true;  // the films overlap along an arc or a segment
      bool at_shared = false;
      for (const CPoint& s : shared) at_shared |= (pt->first == CK::Circular_arc_point_2(s));
      if (!at_shared) return true;
    }
    return false;
  }

  bool bad_exact(const FilmInfo& a, const FilmInfo& b, const End& a0, const End& a1,
                 const End& b0, const End& b1) const {
    std::vector<CPoint> shared;
    for (const End& ea : {a0, a1})
      for (const End& eb : {b0, b1})
        if (ea == eb) shared.push_back(epoint(ea));
    if (shared.size() == 2 && a.straight && b.straight) return true;
    const CPoint pa0 = epoint(a0), pa1 = epoint(a1), pb0 = epoint(b0), pb1 = epoint(b1);
    auto arc = [](const CPoint& p, const Vec2& mo, const CPoint& q) {
      const CPoint m(p.x() + FT(mo.x), p.y() + FT(mo.y));
      if (CGAL::orientation(p, m, q) == CGAL::CLOCKWISE) return CK::Circular_arc_2(q, m, p);
      return CK::Circular_arc_2(p, m, q);
    };
    const bool ca = !a.straight && CGAL::orientation(pa0, CPoint(pa0.x() + FT(a.mid_offset.x),
                                                                 pa0.y() + FT(a.mid_offset.y)),
                                                     pa1) != CGAL::COLLINEAR;
    const bool cb = !b.straight && CGAL::orientation(pb0, CPoint(pb0.x() + FT(b.mid_offset.x),
                                                                 pb0.y() + FT(b.mid_offset.y)),
                                                     pb1) != CGAL::COLLINEAR;
    if (ca && cb)
      return meets_elsewhere(arc(pa0, a.mid_offset, pa1), arc(pb0, b.mid_offset, pb1), shared);
    if (ca) return meets_elsewhere(arc(pa0, a.mid_offset, pa1), CK::Line_arc_2(pb0, pb1), shared);
    if (cb) return meets_elsewhere(CK::Line_arc_2(pa0, pa1), arc(pb0, b.mid_offset, pb1), shared);
    return meets_elsewhere(CK::Line_arc_2(pa0, pa1), CK::Line_arc_2(pb0, pb1), shared);
  }

  const Froth& f_;
};

// A film's ends, periodic shift, arc and bounding box (in its tail's frame).
FilmInfo film_info(const Froth& f, int32_t e) {
  FilmInfo fi;
  fi.tail = f.he_origin[2 * e];
  fi.head = f.he_origin[2 * e + 1];
  const Vec2 raw = f.pos(fi.head) - f.pos(fi.tail);
  f.box.image_shift(raw, fi.kx, fi.ky);
  fi.c = f.box.min_image(raw);
  const ArcGeometry g = arc_geometry(fi.c, f.kappa[e]);
  fi.straight = f.kappa[e] == 0.0;
  fi.mid_offset = 0.5 * fi.c + g.h * g.n;
  fi.ta = g.ta;
  fi.tb = g.tb;
  fi.h = g.h;
  const Vec2 a = f.pos(fi.tail), b = a + fi.c, ab = a + g.h * g.n, bb = b + g.h * g.n;
  fi.xmin = std::min({a.x, b.x, ab.x, bb.x});
  fi.xmax = std::max({a.x, b.x, ab.x, bb.x});
  fi.ymin = std::min({a.y, b.y, ab.y, bb.y});
  fi.ymax = std::max({a.y, b.y, ab.y, bb.y});
  return fi;
}

// The directions are the films' tangents at the vertex as computed in double precision
// (the chord for a straight film); their order is decided exactly on those values.
bool vertex_order_ok(const Froth& f, int32_t v, bool& distinct) {
  Epick::Direction_2 d[3];
  for (int j = 0; j < 3; ++j) {
    const ArcGeometry g = f.arc(f.vertex_he[3 * v + j]);
    d[j] = Epick::Direction_2(g.ta.x, g.ta.y);
  }
  // Slots run clockwise, so counter-clockwise the order is d0, d2, d1.
  distinct = d[0] != d[1] && d[1] != d[2] && d[0] != d[2];
  return distinct && d[2].counterclockwise_in_between(d[0], d[1]);
}

}  // namespace

void check_vertex_order_exact(const Froth& f, ValidationReport& r) {
  std::vector<int32_t> bad;
#pragma omp parallel if (f.num_bubbles() > kParallelValidationBubbles)
  {
    std::vector<int32_t> mine;
#pragma omp for schedule(static) nowait
  for (int32_t v = 0; v < f.num_vertices(); ++v) {
    bool distinct;
    if (!vertex_order_ok(f, v, distinct)) mine.push_back(v);
  }
#pragma omp critical
    bad.insert(bad.end(), mine.begin(), mine.end());
  }
  std::sort(bad.begin(), bad.end());
  for (int32_t v : bad) {
    bool distinct;
    vertex_order_ok(f, v, distinct);
    add_problem(r, "vertex_order", "the films at vertex " + str(v) +
                (distinct ? " are not in the cyclic order of the network"
                          : " leave it in the same direction"),
                {v});
  }
}

void check_crossings_exact(const Froth& f, ValidationReport& r) {
  const int32_t E = f.num_films();
  const Box& box = f.box;
  RawArray<FilmInfo> films(static_cast<size_t>(E));  // each built in place, in parallel
#pragma omp parallel for schedule(static) if (f.num_bubbles() > kParallelValidationBubbles)
  for (int32_t e = 0; e < E; ++e) new (&films[e]) FilmInfo(film_info(f, e));
  // Periodic grid, about two films per cell, cells no smaller than the typical film.
  const double target = std::sqrt(box.area() / std::max(1, E) * 2.0);
  const PeriodicGrid grid(box, target);
  const double margin = numerics::kDecisionMargin * box.scale();
  // Cells of each film's box (with a margin), in a compressed row layout.
  const size_t ncells = grid.cells();
  std::vector<int32_t> start(ncells + 1, 0), members;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int32_t> fill;
    if (pass == 1) {
      for (size_t k = 1; k <= ncells; ++k) start[k] += start[k - 1];
      members.assign(start.back(), -1);
      fill.assign(start.begin(), start.end() - 1);
    }
    for (int32_t e = 0; e < E; ++e) {
      const FilmInfo& a = films[e];
      grid.for_each_cell(a.xmin - margin, a.xmax + margin, a.ymin - margin, a.ymax + margin,
                         [&](size_t cell) {
                           if (pass == 0)
                             ++start[cell + 1];
                           else
                             members[fill[cell]++] = e;
                         });
    }
  }
  // Each overlapping pair is decided once: in the cell holding the lower-left corner of the
  // overlap of their boxes (in the frame of the lower-numbered film).
  const PairChecker checker(f);
  std::vector<std::pair<int32_t, int32_t>> crossing;
#pragma omp parallel if (f.num_bubbles() > kParallelValidationBubbles)
  {
    std::vector<std::pair<int32_t, int32_t>> mine;
#pragma omp for schedule(dynamic, 256) nowait
    for (int64_t cell = 0; cell < static_cast<int64_t>(ncells); ++cell) {
      for (int32_t p = start[cell]; p < start[cell + 1]; ++p) {
        const FilmInfo& a = films[members[p]];
        for (int32_t q = p + 1; q < start[cell + 1]; ++q) {
          const FilmInfo& b = films[members[q]];
          int sx, sy;
          box.image_shift(f.pos(b.tail) - f.pos(a.tail), sx, sy);
          const Vec2 o = box.image_offset(sx, sy);
          const double x0 = std::max(a.xmin, b.xmin + o.x), x1 = std::min(a.xmax, b.xmax + o.x);
          const double y0 = std::max(a.ymin, b.ymin + o.y), y1 = std::min(a.ymax, b.ymax + o.y);
          if (x0 > x1 + margin || y0 > y1 + margin) continue;
          if (static_cast<int64_t>(grid.cell_of(x0, y0)) != cell) continue;
          if (checker.bad(a, b, sx, sy)) mine.emplace_back(members[p], members[q]);
        }
      }
    }
#pragma omp critical
    crossing.insert(crossing.end(), mine.begin(), mine.end());
  }
  std::sort(crossing.begin(), crossing.end());
  crossing.erase(std::unique(crossing.begin(), crossing.end()), crossing.end());
  for (const auto& [i, j] : crossing)
    add_problem(r, "films_cross", "films " + str(i) + " and " + str(j) +
                " cross or overlap away from a shared vertex", {i, j});
}

bool vertex_order_exact(const Froth& f, int32_t v) {
  bool distinct;
  return vertex_order_ok(f, v, distinct);
}

bool films_meet_exact(const Froth& f, int32_t e1, int32_t e2, int sx, int sy) {
  const PairChecker checker(f);
  return checker.bad(film_info(f, e1), film_info(f, e2), sx, sy);
}

LocalCheckIndex::Rect LocalCheckIndex::rect_of(const Froth& f, int32_t e) const {
  const FilmInfo a = film_info(f, e);
  Rect r{a.xmin, a.xmax, a.ymin, a.ymax};
  if (margin_ > 0.0) {
    const Vec2 mid = f.pos(a.tail) + 0.5 * a.c;
    const double reach = 0.5 * norm(a.c) + margin_;
    r.x0 = std::min(r.x0, mid.x - reach);
    r.x1 = std::max(r.x1, mid.x + reach);
    r.y0 = std::min(r.y0, mid.y - reach);
    r.y1 = std::max(r.y1, mid.y + reach);
  }
  return r;
}

void LocalCheckIndex::build(const Froth& f, bool persistent) {
  const int32_t E = f.num_films();
  // Cells of about two mean bubble diameters: a film meets a few of them. A persistent index
  // widens every box by an eighth of a cell.
  const double cell = 2.0 * std::sqrt(f.box.area() / std::max<int32_t>(1, f.num_bubbles()));
  margin_ = persistent ? cell / 8.0 : 0.0;
  grid_ = PeriodicGrid(f.box, cell, 4096);
  const size_t ncells = grid_.cells();
  start_.assign(ncells + 1, 0);
  rects_.resize(E);
  auto each_cell = [&](const Rect& r, auto&& fn) { grid_.for_each_cell(r.x0, r.x1, r.y0, r.y1, fn); };
  for (int32_t e = 0; e < E; ++e) {
    rects_[e] = rect_of(f, e);
    each_cell(rects_[e], [&](size_t c) { ++start_[c + 1]; });
  }
  for (size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  members_.resize(start_[ncells]);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (int32_t e = 0; e < E; ++e) each_cell(rects_[e], [&](size_t c) { members_[fill_[c]++] = e; });
  seen_.assign(E, 0);
  query_ = 0;
  extra_.resize(ncells);
  for (auto& x : extra_) x.clear();
  built_ = true;
}

void LocalCheckIndex::touch(const Froth& f, int32_t e) {
  if (!built_ || e < 0 || e >= f.num_films()) return;
  const Rect r = rect_of(f, e);
  grid_.for_each_cell(r.x0, r.x1, r.y0, r.y1, [&](size_t c) { extra_[c].push_back(e); });
}

template <class F>
void LocalCheckIndex::candidates(double x0, double x1, double y0, double y1, int32_t films, F&& visit) {
  if (seen_.size() < static_cast<size_t>(films)) seen_.resize(films, 0);
  if (++query_ == 0) {  // wrapped: start the marks afresh
    std::fill(seen_.begin(), seen_.end(), 0);
    query_ = 1;
  }
  auto offer = [&](int32_t o) {
    if (o < 0 || o >= films || seen_[o] == query_) return;  // ids past the end were compacted away
    seen_[o] = query_;
    visit(o);
  };
  grid_.for_each_cell(x0, x1, y0, y1, [&](size_t c) {
    for (int32_t k = start_[c]; k < start_[c + 1]; ++k) offer(members_[k]);
    for (int32_t o : extra_[c]) offer(o);
  });
}

std::vector<int32_t> LocalCheckIndex::candidate_list(double x0, double x1, double y0, double y1,
                                                     int32_t films) {
  std::vector<int32_t> out;
  candidates(x0, x1, y0, y1, films, [&](int32_t o) { out.push_back(o); });
  return out;
}

void check_local(const Froth& f, const std::vector<int32_t>& vertices, ValidationReport& r,
                 LocalCheckIndex* index) {
  const int32_t V = f.num_vertices(), H = f.num_halfedges(), F = f.num_bubbles();
  std::vector<int32_t> films, bubbles;
  for (int32_t v : vertices) {
    if (v < 0 || v >= V) {
      add_problem(r, "index_range", "vertex " + str(v) + " does not exist", {v});
      return;
    }
    for (int j = 0; j < 3; ++j) {
      const int32_t h = f.vertex_he[3 * v + j];
      if (h < 0 || h >= H || f.he_origin[h] != v ||
          f.he_next[Froth::twin(h)] != f.vertex_he[3 * v + (j + 1) % 3]) {
        add_problem(r, "not_three_fold", "vertex " + str(v) + " is not a consistent three-fold vertex", {v});
        return;
      }
      films.push_back(h >> 1);
      bubbles.push_back(f.he_bubble[h]);
    }
  }
  for (int32_t e : films) {
    const int32_t a = f.he_bubble[2 * e], b = f.he_bubble[2 * e + 1];
    if (a < 0 || a >= F || b < 0 || b >= F) {
      add_problem(r, "index_range", "film " + str(e) + " refers to a missing bubble", {e});
      return;
    }
    if (a == b) add_problem(r, "film_same_bubble", "film " + str(e) + " has bubble " + str(a) + " on both sides", {e, a});
    if (f.chord(2 * e).x == 0.0 && f.chord(2 * e).y == 0.0)
      add_problem(r, "zero_film", "film " + str(e) + " has zero length", {e});
  }
  std::sort(bubbles.begin(), bubbles.end());
  bubbles.erase(std::unique(bubbles.begin(), bubbles.end()), bubbles.end());
  for (int32_t b : bubbles) {
    int32_t h = f.bubble_he[b], n = 0;
    do {
      if (f.he_bubble[h] != b) {
        add_problem(r, "bubble_boundary", "boundary of bubble " + str(b) + " is broken", {b});
        return;
      }
      ++n;
      h = f.he_next[h];
    } while (h != f.bubble_he[b] && n <= H);
    if (n < 3) add_problem(r, "few_sides", "bubble " + str(b) + " would have " + str(n) + " sides", {b});
    else if (!(bubble_area(f, b) > 0.0))
      add_problem(r, "area", "bubble " + str(b) + " would have a non-positive area", {b});
  }
  if (!r.valid()) return;
  for (int32_t v : vertices) {
    bool distinct;
    if (!vertex_order_ok(f, v, distinct))
      add_problem(r, "vertex_order", "the films at vertex " + str(v) + " are out of cyclic order", {v});
  }
  // Films at these vertices against every film whose box comes near: from the index when
  // there is one, else a scan.
  std::sort(films.begin(), films.end());
  films.erase(std::unique(films.begin(), films.end()), films.end());
  auto info = [&](int32_t e) { return film_info(f, e); };
  const PairChecker checker(f);
  const double margin = numerics::kDecisionMargin * f.box.scale();
  for (int32_t e : films) {
    const FilmInfo a = info(e);
    const double reach = std::hypot(a.xmax - a.xmin, a.ymax - a.ymin);  // a stays this near its tail
    auto test = [&](int32_t o) {
      if (o == e) return;
      if (std::binary_search(films.begin(), films.end(), o) && o < e) return;  // pair seen
      // Cheap test first: an arc stays within d/2 * min(1, |kappa| d / 2) of its chord.
      const Vec2 t0 = f.pos(f.he_origin[2 * o]);
      const Vec2 oc = f.chord(2 * o);
      const double d = norm(oc), bulge = 0.5 * d * std::min(1.0, 0.5 * std::fabs(f.kappa[o]) * d);
      const Vec2 rel = f.box.min_image(t0 - f.pos(a.tail));
      if (norm(rel) > reach + d + bulge + margin + std::fabs(a.h) + 1e-12) return;
      const FilmInfo b = info(o);
      int sx, sy;
      f.box.image_shift(f.pos(b.tail) - f.pos(a.tail), sx, sy);
      const Vec2 off = f.box.image_offset(sx, sy);
      if (std::max(a.xmin, b.xmin + off.x) > std::min(a.xmax, b.xmax + off.x) + margin ||
          std::max(a.ymin, b.ymin + off.y) > std::min(a.ymax, b.ymax + off.y) + margin)
        return;
      if (checker.bad(a, b, sx, sy))
        add_problem(r, "films_cross", "films " + str(std::min(e, o)) + " and " + str(std::max(e, o)) +
                    " cross or overlap away from a shared vertex", {std::min(e, o), std::max(e, o)});
    };
    if (index && index->built()) {
      // A film meeting a, in the image the test above picks, has its box overlapping a's
      // (the box test above); the index registered every film's box as built, and every
      // film changed since is touched, so the candidates include every film that can fail.
      const double pad = 2.0 * margin;
      index->candidates(a.xmin - pad, a.xmax + pad, a.ymin - pad, a.ymax + pad, f.num_films(), test);
    } else {
      for (int32_t o = 0; o < f.num_films(); ++o) test(o);
    }
  }
}

}  // namespace froth

// The periodic box (a torus): the lattice a1 = (Lx, 0), a2 = (tilt, Ly), sheared by the tilt
// (Lees-Edwards, MODEL.md §8; tilt = strain Ly, kept in [-Lx/2, Lx/2] by reduce_tilt()).
// Positions are stored in the rectangle [0, Lx) x [0, Ly), which is a fundamental domain of
// the lattice at every tilt. This is the only place that knows the periods: every other file
// asks min_image() for a displacement (the film pass its lane form, box_lanes-inl.hpp), wrap()
// or contains() for a position, image_offset() / image() for a periodic image, cell() and
// period_crossings() for the period cells of exact arrangements, PeriodicGrid for cell grids,
// and scale() for box-relative tolerances (geometry/numerics.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace froth {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
// Coordinates are O(box size): no overflow to guard against, so no (slow) hypot.
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

// Distance from point p to the segment [a, b].
inline double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return norm(p - (a + t * ab));
}

// Distance between the segments [a0, a1] and [b0, b1] (0 if they cross), in double precision:
// callers that need certainty add a margin or decide exactly.
inline double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  const double d1 = cross(a1 - a0, b0 - a0), d2 = cross(a1 - a0, b1 - a0);
  const double d3 = cross(b1 - b0, a0 - b0), d4 = cross(b1 - b0, a1 - b0);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;
  const double p = point_segment_distance(a0, b0, b1), q = point_segment_distance(a1, b0, b1);
  const double r = point_segment_distance(b0, a0, a1), s = point_segment_distance(b1, a0, a1);
  const double m1 = p < q ? p : q, m2 = r < s ? r : s;
  return m1 < m2 ? m1 : m2;
}

struct Box {
  double Lx = 1.0;
  double Ly = 1.0;
  double tilt = 0.0;  // x of a2: the image one period up is shifted by tilt along x

  double area() const { return Lx * Ly; }
  // The largest period: box-relative tolerances (numerics.hpp) are multiples of it.
  double scale() const { return std::max(Lx, Ly); }
  // Whether the tilt is reduced, |tilt| <= Lx/2, where min_image() is the nearest image.
  bool is_reduced() const { return std::fabs(tilt) <= 0.5 * Lx; }
  // Lattice reduction (a2 -> a2 -/+ a1): the same lattice, so the same froth, its positions
  // (in the rectangle) untouched and every minimum image the same to round-off.
  void reduce_tilt() {
    if (tilt > 0.5 * Lx || tilt < -0.5 * Lx) tilt -= Lx * std::nearbyint(tilt / Lx);
  }
  // The tilt of the box sheared by `strain` from its untilted state, reduced.
  void set_strain(double strain) {
    tilt = strain * Ly;
    reduce_tilt();
  }

  // Whether position p is inside [0, Lx) x [0, Ly), where stored positions must be.
  bool contains(Vec2 p) const { return p.x >= 0.0 && p.x < Lx && p.y >= 0.0 && p.y < Ly; }
  // Whether displacement d is its own minimum image without ambiguity: every other image is
  // strictly longer (a film that spans half the box has two images of the same length).
  bool is_unambiguous_image(Vec2 d) const {
    if (tilt == 0.0) return std::fabs(d.x) < 0.5 * Lx && std::fabs(d.y) < 0.5 * Ly;
    const double d2 = dot(d, d);
    for (int ky = -1; ky <= 1; ++ky)
      for (int kx = -1; kx <= 1; ++kx) {
        if (kx == 0 && ky == 0) continue;
        const Vec2 o = d + image_offset(kx, ky);
        if (!(dot(o, o) > d2)) return false;
      }
    return true;
  }

  // Displacement d reduced to its minimum image: the nearest of its images (at any reduced
  // tilt; the one with |y| <= Ly/2, then |x| <= Lx/2, unless another is nearer, which only a
  // displacement longer than half the shorter period can have).
  Vec2 min_image(Vec2 d) const {
    const double ky = std::nearbyint(d.y / Ly);
    d.y -= Ly * ky;
    d.x -= tilt * ky;
    d.x -= Lx * std::nearbyint(d.x / Lx);
    if (tilt != 0.0 && dot(d, d) > 0.25 * std::min(Lx * Lx, Ly * Ly)) d = nearest_neighbour_image(d);
    return d;
  }
  // The same for the displacement between two positions inside the box (x in (-Lx, Lx), y in
  // (-Ly, Ly)) that is shorter than half the shorter period, as every film is: comparisons
  // instead of roundings, for the hot loops. The film pass does the same lane by lane:
  // box_lanes-inl.hpp, which must stay in step.
  Vec2 min_image_in_box(Vec2 d) const {
    if (d.y > 0.5 * Ly) {
      d.y -= Ly;
      d.x -= tilt;
    } else if (d.y < -0.5 * Ly) {
      d.y += Ly;
      d.x += tilt;
    }
    // x is now in (-3 Lx / 2, 3 Lx / 2): one period brings it to [-Lx/2, Lx/2].
    if (d.x > 0.5 * Lx) d.x -= Lx;
    else if (d.x < -0.5 * Lx) d.x += Lx;
    return d;
  }

  // The integer lattice shift (kx, ky) such that d + image_offset(kx, ky) is min_image(d).
  // Used where an exact representation needs the image as integers (exact predicates).
  void image_shift(Vec2 d, int& kx, int& ky) const {
    ky = -static_cast<int>(std::nearbyint(d.y / Ly));
    kx = -static_cast<int>(std::nearbyint((d.x + tilt * ky) / Lx));
    if (tilt == 0.0) return;
    const Vec2 r = d + image_offset(kx, ky);
    if (dot(r, r) <= 0.25 * std::min(Lx * Lx, Ly * Ly)) return;
    const Vec2 m = nearest_neighbour_image(r);
    // m - r is a lattice vector: its integer coordinates, y first.
    const int dy = static_cast<int>(std::nearbyint((m.y - r.y) / Ly));
    ky += dy;
    kx += static_cast<int>(std::nearbyint((m.x - r.x - tilt * dy) / Lx));
  }
  // The translation of the periodic image (kx, ky): kx a1 + ky a2.
  Vec2 image_offset(int kx, int ky) const { return {kx * Lx + ky * tilt, ky * Ly}; }
  // Point (x, y) moved to its image (kx, ky) in a number type T (CGAL's exact types): the
  // periods and the tilt are taken exactly as the doubles they are, so shared vertices
  // coincide exactly.
  template <class T>
  void image(const T& x, const T& y, int kx, int ky, T& ix, T& iy) const {
    ix = x + T(Lx) * kx;
    if (tilt != 0.0) ix = ix + T(tilt) * ky;
    iy = y + T(Ly) * ky;
  }
  // Whether the image (kx, ky) of the rectangle [x0, x1] x [y0, y1] reaches into the closed box.
  bool image_meets_box(double x0, double x1, double y0, double y1, int kx, int ky) const {
    const Vec2 o = image_offset(kx, ky);
    return !(x1 + o.x < 0 || x0 + o.x > Lx || y1 + o.y < 0 || y0 + o.y > Ly);
  }
  // The period cell (kx, ky) holding the point (x, y), decided exactly in the number type T
  // (the point minus image_offset(kx, ky) lies in [0, Lx) x [0, Ly)); to_double(T) -> double
  // gives the first guess.
  template <class T, class ToDouble>
  void cell(const T& x, const T& y, ToDouble to_double, long& kx, long& ky) const {
    ky = cell_index(y, T(Ly), to_double(y) / Ly);
    if (tilt == 0.0) {
      kx = cell_index(x, T(Lx), to_double(x) / Lx);
      return;
    }
    const T xs = x - T(tilt) * T(ky);
    kx = cell_index(xs, T(Lx), to_double(xs) / Lx);
  }
  // Appends to ts the parameters t in (0, 1), exact in T, where the segment from (px, py) to
  // (qx, qy) crosses a boundary of the period cells (unsorted, possibly repeated). The cells'
  // sides along x are the lines y = k Ly; their sides along y, in the row of cells ky, the lines
  // x = k Lx + ky tilt.
  template <class T, class ToDouble>
  void period_crossings(const T& px, const T& py, const T& qx, const T& qy, ToDouble to_double,
                        std::vector<T>& ts) const {
    const size_t first = ts.size();
    crossings(py, qy, T(Ly), Ly, to_double, ts);
    if (tilt == 0.0) {
      crossings(px, qx, T(Lx), Lx, to_double, ts);
      return;
    }
    // Each stretch between the row crossings lies in one row ky: its own x crossings there.
    std::vector<T> cuts{T(0), T(1)};
    cuts.insert(cuts.end(), ts.begin() + static_cast<std::ptrdiff_t>(first), ts.end());
    std::sort(cuts.begin(), cuts.end());
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (!(cuts[i] < cuts[i + 1])) continue;
      const T t0 = cuts[i], t1 = cuts[i + 1], tm = (t0 + t1) / 2;
      const T ym = py + tm * (qy - py);
      const T shift = T(tilt) * T(cell_index(ym, T(Ly), to_double(ym) / Ly));
      const T u = px + t0 * (qx - px) - shift, w = px + t1 * (qx - px) - shift;
      std::vector<T> in_piece;
      crossings(u, w, T(Lx), Lx, to_double, in_piece);
      for (const T& s : in_piece) ts.push_back(t0 + s * (t1 - t0));
    }
  }

  // Position p brought into [0, Lx) x [0, Ly): y first (a period along y moves x by the tilt).
  Vec2 wrap(Vec2 p) const {
    const double ky = std::floor(p.y / Ly);
    double y = p.y - Ly * ky;
    double x = p.x - tilt * ky;
    if (y >= Ly) {  // floor() rounding can leave y == Ly
      y -= Ly;
      x -= tilt;
    }
    if (y < 0.0) y = 0.0;
    x -= Lx * std::floor(x / Lx);
    if (x >= Lx) x -= Lx;  // likewise
    if (x < 0.0) x = 0.0;
    return {x, y};
  }

 private:
  // The nearest of d and its eight neighbouring images (d already reduced row then column).
  Vec2 nearest_neighbour_image(Vec2 d) const {
    Vec2 best = d;
    double b2 = dot(d, d);
    for (int ky = -1; ky <= 1; ++ky)
      for (int kx = -1; kx <= 1; ++kx) {
        const Vec2 o = d + image_offset(kx, ky);
        if (const double o2 = dot(o, o); o2 < b2) {
          best = o;
          b2 = o2;
        }
      }
    return best;
  }
  // Index k of the period interval [k L, (k+1) L) holding v, exactly (L the period in T,
  // guess about v / L).
  template <class T>
  static long cell_index(const T& v, const T& L, double guess) {
    long k = static_cast<long>(std::floor(guess));
    while (v < L * T(k)) --k;
    while (v >= L * T(k + 1)) ++k;
    return k;
  }
  template <class T, class ToDouble>
  static void crossings(const T& u, const T& w, const T& L, double Ld, ToDouble to_double,
                        std::vector<T>& ts) {
    if (u == w) return;
    const T& lo = std::min(u, w);
    const T& hi = std::max(u, w);
    const long k0 = cell_index(lo, L, to_double(lo) / Ld), k1 = cell_index(hi, L, to_double(hi) / Ld);
    for (long k = k0; k <= k1 + 1; ++k) {
      const T t = (L * T(k) - u) / (w - u);
      if (t > 0 && t < 1) ts.push_back(t);
    }
  }
};

// A grid of nx x ny cells over the rectangle [0, Lx) x [0, Ly), for finding films near each
// other: a point of any periodic image belongs to the cell of its image in the rectangle, so
// the grid is the same in every image, sheared or not.
struct PeriodicGrid {
  Box box;
  int nx = 1, ny = 1;
  double wx = 1.0, wy = 1.0;
  PeriodicGrid() = default;
  // Cells no smaller than `cell` (and at most max_cells along a side).
  PeriodicGrid(const Box& b, double cell, int max_cells = 1 << 30) : box(b) {
    nx = std::max(1, std::min(max_cells, static_cast<int>(b.Lx / cell)));
    ny = std::max(1, std::min(max_cells, static_cast<int>(b.Ly / cell)));
    wx = b.Lx / nx;
    wy = b.Ly / ny;
  }
  size_t cells() const { return static_cast<size_t>(nx) * ny; }
  // The cell holding point (x, y) of any image.
  size_t cell_of(double x, double y) const {
    const int cy = static_cast<int>(std::floor(y / wy));
    const int cx = static_cast<int>(std::floor((x - row_shift(cy)) / wx));
    return index(cx, cy);
  }
  // Calls fn(cell) for every cell the rectangle [x0, x1] x [y0, y1] (of any image) reaches,
  // each once.
  template <class F>
  void for_each_cell(double x0, double x1, double y0, double y1, F&& fn) const {
    int cy0, cy1;
    range(y0, y1, wy, ny, cy0, cy1);
    for (int cy = cy0; cy <= cy1; ++cy) {
      const double shift = row_shift(cy);
      int cx0, cx1;
      range(x0 - shift, x1 - shift, wx, nx, cx0, cx1);
      for (int cx = cx0; cx <= cx1; ++cx) fn(index(cx, cy));
    }
  }

 private:
  static int wrap_index(int c, int n) { return ((c % n) + n) % n; }
  size_t index(int cx, int cy) const {
    return static_cast<size_t>(wrap_index(cy, ny)) * nx + wrap_index(cx, nx);
  }
  // The x shift of the image that row cy (of any image) lies in: kx a1 + ky a2 with ky the
  // number of periods along y.
  double row_shift(int cy) const {
    if (box.tilt == 0.0) return 0.0;
    const int ky = cy >= 0 ? cy / ny : -((-cy - 1) / ny) - 1;
    return box.tilt * ky;
  }
  static void range(double lo, double hi, double w, int n, int& k0, int& k1) {
    k0 = static_cast<int>(std::floor(lo / w));
    k1 = static_cast<int>(std::floor(hi / w));
    if (k1 - k0 >= n) k1 = k0 + n - 1;  // the whole period
  }
};

}  // namespace froth

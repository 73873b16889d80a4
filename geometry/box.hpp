// The periodic rectangular box (a torus) Lx x Ly with its origin at (0, 0).
// This is the only place that knows the periods: every other file asks min_image() for a
// displacement (the film pass its lane form, box_lanes-inl.hpp), wrap() or contains() for a position,
// image_offset() / image() for a periodic image, cell() and period_crossings() for the period
// cells of exact arrangements, and scale() for box-relative tolerances (geometry/numerics.hpp):
// a sheared box changes this file only.
#pragma once

#include <algorithm>
#include <cmath>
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

  double area() const { return Lx * Ly; }
  // The largest period: box-relative tolerances (numerics.hpp) are multiples of it.
  double scale() const { return std::max(Lx, Ly); }
  // The lattice vectors of the periodic images: image (kx, ky) is kx a1 + ky a2 away.
  Vec2 a1() const { return {Lx, 0.0}; }
  Vec2 a2() const { return {0.0, Ly}; }

  // Whether position p is inside [0, Lx) x [0, Ly), where stored positions must be.
  bool contains(Vec2 p) const { return p.x >= 0.0 && p.x < Lx && p.y >= 0.0 && p.y < Ly; }
  // Whether displacement d is its own minimum image without ambiguity: every component below
  // half its period (a film that spans half the box has two images of the same length).
  bool is_unambiguous_image(Vec2 d) const {
    return std::fabs(d.x) < 0.5 * Lx && std::fabs(d.y) < 0.5 * Ly;
  }

  // Displacement d reduced to its minimum image, each component in [-L/2, L/2].
  Vec2 min_image(Vec2 d) const {
    return {d.x - Lx * std::nearbyint(d.x / Lx), d.y - Ly * std::nearbyint(d.y / Ly)};
  }
  // The same for the displacement between two positions inside the box (each component in
  // (-L, L)): one comparison instead of a rounding, for the hot loops.
  // The film pass does the same lane by lane: box_lanes-inl.hpp, which must stay in step.
  Vec2 min_image_in_box(Vec2 d) const {
    if (d.x > 0.5 * Lx) d.x -= Lx;
    else if (d.x < -0.5 * Lx) d.x += Lx;
    if (d.y > 0.5 * Ly) d.y -= Ly;
    else if (d.y < -0.5 * Ly) d.y += Ly;
    return d;
  }

  // The integer lattice shift (kx, ky) such that d + (kx Lx, ky Ly) is the minimum image.
  // Used where an exact representation needs the image as integers (exact predicates).
  void image_shift(Vec2 d, int& kx, int& ky) const {
    kx = -static_cast<int>(std::nearbyint(d.x / Lx));
    ky = -static_cast<int>(std::nearbyint(d.y / Ly));
  }
  // The translation of the periodic image (kx, ky): kx periods along x, ky along y.
  Vec2 image_offset(int kx, int ky) const { return {kx * Lx, ky * Ly}; }
  // Point (x, y) moved to its image (kx, ky) in a number type T (CGAL's exact types): the
  // periods are taken exactly as the doubles they are, so shared vertices coincide exactly.
  template <class T>
  void image(const T& x, const T& y, int kx, int ky, T& ix, T& iy) const {
    ix = x + T(Lx) * kx;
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
    kx = cell_index(x, T(Lx), to_double(x) / Lx);
    ky = cell_index(y, T(Ly), to_double(y) / Ly);
  }
  // Appends to ts the parameters t in (0, 1), exact in T, where the segment from (px, py) to
  // (qx, qy) crosses a boundary of the period cells (unsorted, possibly repeated).
  template <class T, class ToDouble>
  void period_crossings(const T& px, const T& py, const T& qx, const T& qy, ToDouble to_double,
                        std::vector<T>& ts) const {
    crossings(px, qx, T(Lx), Lx, to_double, ts);
    crossings(py, qy, T(Ly), Ly, to_double, ts);
  }

  // Position p brought into [0, Lx) x [0, Ly).
  Vec2 wrap(Vec2 p) const {
    double x = p.x - Lx * std::floor(p.x / Lx);
    double y = p.y - Ly * std::floor(p.y / Ly);
    if (x >= Lx) x -= Lx;  // floor() rounding can leave x == Lx
    if (y >= Ly) y -= Ly;
    if (x < 0.0) x = 0.0;
    if (y < 0.0) y = 0.0;
    return {x, y};
  }

 private:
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

}  // namespace froth

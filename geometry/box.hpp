// The periodic rectangular box (a torus) Lx x Ly with its origin at (0, 0).
// This is the only place that wraps coordinates: every other file asks min_image() for a
// displacement and wrap() for a position.
#pragma once

#include <cmath>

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

struct Box {
  double Lx = 1.0;
  double Ly = 1.0;

  double area() const { return Lx * Ly; }

  // Displacement d reduced to its minimum image, each component in [-L/2, L/2].
  Vec2 min_image(Vec2 d) const {
    return {d.x - Lx * std::nearbyint(d.x / Lx), d.y - Ly * std::nearbyint(d.y / Ly)};
  }
  // The same for the displacement between two positions inside the box (each component in
  // (-L, L)): one comparison instead of a rounding, for the hot loops.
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
};

}  // namespace froth

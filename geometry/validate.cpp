#include "geometry/validate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geometry/exact/exact_checks.hpp"

namespace froth {

void add_problem(ValidationReport& r, const std::string& kind, const std::string& message,
                 std::vector<int64_t> ids) {
  ++r.problems_total;
  int listed = 0;
  for (const Problem& p : r.problems) listed += (p.kind == kind);
  if (listed < kMaxListed) r.problems.push_back({kind, message, std::move(ids)});
}

namespace {

std::string str(int64_t v) { return std::to_string(v); }

bool in_range(int32_t i, int32_t n) { return i >= 0 && i < n; }

}  // namespace

// Long on purpose (~115 lines): a list of independent checks of a few lines each, in the
// order the report lists its problems (each must run even after others fail).
void check_structure(const Froth& f, ValidationReport& r) {
  const int32_t V = f.num_vertices(), E = f.num_films(), H = f.num_halfedges(),
                F = f.num_bubbles();
  const int64_t before = r.problems_total;
  // Array shapes.
  if (static_cast<int64_t>(f.y.size()) != V || static_cast<int64_t>(f.vertex_he.size()) != 3LL * V ||
      H != 2 * E || static_cast<int32_t>(f.he_next.size()) != H ||
      static_cast<int32_t>(f.he_bubble.size()) != H || static_cast<int32_t>(f.bubble_he.size()) != F ||
      static_cast<int32_t>(f.bubble_id.size()) != F ||
      static_cast<int32_t>(f.bubble_sides_at_ell.size()) != F ||
      static_cast<int32_t>(f.bubble_row_area.size()) != F ||
      static_cast<int32_t>(f.film_fresh_until.size()) != E) {
    add_problem(r, "array_sizes", "array sizes disagree (vertices, films, half-edges, bubbles)", {});
    return;
  }
  if (F == 0) {
    add_problem(r, "empty", "the froth has no bubbles", {});
    return;
  }
  // Index ranges: everything later follows these ids.
  for (int32_t h = 0; h < H; ++h) {
    if (!in_range(f.he_origin[h], V) || !in_range(f.he_next[h], H) || !in_range(f.he_bubble[h], F))
      add_problem(r, "index_range", "half-edge " + str(h) + " refers to a missing element", {h});
  }
  for (int32_t k = 0; k < 3 * V; ++k)
    if (!in_range(f.vertex_he[k], H))
      add_problem(r, "index_range", "vertex " + str(k / 3) + " slot " + str(k % 3) +
                  " refers to a missing half-edge", {k / 3});
  for (int32_t b = 0; b < F; ++b)
    if (!in_range(f.bubble_he[b], H))
      add_problem(r, "index_range", "bubble " + str(b) + " refers to a missing half-edge", {b});
  if (r.problems_total != before) return;

  // Three-fold vertices: each slot leaves the vertex, and slot j+1 = next(twin(slot j)).
  std::vector<int8_t> in_slot(H, 0);
  for (int32_t v = 0; v < V; ++v) {
    for (int j = 0; j < 3; ++j) {
      const int32_t h = f.vertex_he[3 * v + j];
      if (f.he_origin[h] != v)
        add_problem(r, "vertex_slots", "vertex " + str(v) + " slot " + str(j) + " holds half-edge " +
                    str(h) + " which leaves vertex " + str(f.he_origin[h]), {v, h});
      ++in_slot[h];
      const int32_t g = f.vertex_he[3 * v + (j + 1) % 3];
      if (f.he_next[Froth::twin(h)] != g)
        add_problem(r, "not_three_fold", "vertex " + str(v) +
                    " is not three-fold: its films do not close after three", {v});
    }
  }
  for (int32_t h = 0; h < H; ++h)
    if (in_slot[h] != 1)
      add_problem(r, "vertex_slots", "half-edge " + str(h) + " is in " + str(in_slot[h]) +
                  " vertex slots (must be exactly one)", {h});
  // Next cycles: next starts where h ends and stays on the same bubble.
  for (int32_t h = 0; h < H; ++h) {
    const int32_t n = f.he_next[h];
    if (f.he_origin[n] != f.head(h))
      add_problem(r, "next_origin", "next of half-edge " + str(h) + " does not start at its head",
                  {h, n});
    if (f.he_bubble[n] != f.he_bubble[h])
      add_problem(r, "next_bubble", "half-edges " + str(h) + " and " + str(n) +
                  " are consecutive but on different bubbles", {h, n});
  }
  // Films separate two different bubbles.
  for (int32_t e = 0; e < E; ++e)
    if (f.he_bubble[2 * e] == f.he_bubble[2 * e + 1])
      add_problem(r, "film_same_bubble", "film " + str(e) + " has bubble " +
                  str(f.he_bubble[2 * e]) + " on both sides", {e, f.he_bubble[2 * e]});
  // Bubble boundaries: each a closed cycle of at least three half-edges, together covering
  // every half-edge exactly once.
  std::vector<int32_t> seen(H, -1);
  for (int32_t b = 0; b < F; ++b) {
    const int32_t start = f.bubble_he[b];
    if (f.he_bubble[start] != b) {
      add_problem(r, "bubble_boundary", "bubble " + str(b) + " starts at half-edge " + str(start) +
                  " of bubble " + str(f.he_bubble[start]), {b});
      continue;
    }
    int32_t h = start, n = 0;
    do {
      if (seen[h] >= 0) break;
      seen[h] = b;
      ++n;
      h = f.he_next[h];
    } while (h != start);
    if (h != start) {
      add_problem(r, "bubble_boundary", "boundary of bubble " + str(b) + " does not close", {b});
    } else if (n < 3) {
      add_problem(r, "few_sides", "bubble " + str(b) + " has " + str(n) +
                  " sides (at least 3 required)", {b});
    }
  }
  for (int32_t h = 0; h < H; ++h)
    if (seen[h] < 0)
      add_problem(r, "bubble_boundary", "half-edge " + str(h) + " is on no bubble's boundary "
                  "(bubble " + str(f.he_bubble[h]) + " has more than one boundary cycle)", {h});
  if (static_cast<int64_t>(V) - E + F != 0)
    add_problem(r, "euler", "V - E + F = " + str(static_cast<int64_t>(V) - E + F) +
                " (must be 0 on a torus): V = " + str(V) + ", E = " + str(E) + ", F = " + str(F), {});
  // Stable ids are unique and below next_bubble_id.
  const bool ids_in_range = std::all_of(f.bubble_id.begin(), f.bubble_id.end(), [&](int64_t id) {
    return id >= 0 && id < f.next_bubble_id;
  });
  if (!ids_in_range) {
    for (int32_t b = 0; b < F; ++b)
      if (f.bubble_id[b] < 0 || f.bubble_id[b] >= f.next_bubble_id)
        add_problem(r, "bubble_id", "bubble " + str(b) + " has id " + str(f.bubble_id[b]) +
                    " outside [0, next_bubble_id)", {b});
    return;
  }
  // By sorting, not by a table of next_bubble_id entries: ids are never reused, so
  // next_bubble_id may be large (and a damaged file may say 2^62).
  std::vector<std::pair<int64_t, int32_t>> ids(static_cast<size_t>(F));
  for (int32_t b = 0; b < F; ++b) ids[static_cast<size_t>(b)] = {f.bubble_id[b], b};
  std::sort(ids.begin(), ids.end());
  for (size_t k = 1; k < ids.size(); ++k)
    if (ids[k].first == ids[k - 1].first)
      add_problem(r, "bubble_id", "bubbles " + str(ids[k - 1].second) + " and " + str(ids[k].second) +
                  " share the id " + str(ids[k].first), {ids[k - 1].second, ids[k].second});
}

void check_geometry(const Froth& f, const ValidateOptions& opt, ValidationReport& r) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  const Box& box = f.box;
  if (!(box.Lx > 0.0 && box.Ly > 0.0 && std::isfinite(box.Lx) && std::isfinite(box.Ly))) {
    add_problem(r, "box", "the box must have positive finite sides", {});
    return;
  }
  if (!std::isfinite(box.tilt) || !box.is_reduced()) {
    add_problem(r, "box", "the box's tilt must be finite and at most Lx/2 in size (a reduced "
                "lattice)", {});
    return;
  }
  const int64_t before = r.problems_total;
  for (int32_t v = 0; v < V; ++v)
    if (!box.contains(f.pos(v)))
      add_problem(r, "vertex_outside", "vertex " + str(v) + " is not inside the box", {v});
  for (int32_t e = 0; e < E; ++e)
    if (!std::isfinite(f.kappa[e]))
      add_problem(r, "not_finite", "film " + str(e) + " has a non-finite curvature", {e});
  for (int32_t b = 0; b < F; ++b)
    if (!(f.gas[b] > 0.0) || !std::isfinite(f.gas[b]))
      add_problem(r, "gas", "bubble " + str(b) + " has a non-positive or non-finite gas content",
                  {b});
  if (r.problems_total != before) return;
  for (int32_t e = 0; e < E; ++e) {
    const Vec2 c = f.chord(2 * e);
    if (c.x == 0.0 && c.y == 0.0) {
      add_problem(r, "zero_film", "film " + str(e) + " has zero length", {e});
      continue;
    }
    if (!box.is_unambiguous_image(c))
      add_problem(r, "long_film", "film " + str(e) + " spans half the box or more: its periodic "
                  "image is ambiguous (the box is too small for this froth)", {e});
    bool beyond = false;
    arc_geometry(c, f.kappa[e], &beyond);
    if (beyond)
      add_problem(r, "beyond_semicircle", "film " + str(e) + " is curved beyond a semicircle "
                  "(|kappa| d / 2 > 1)", {e});
  }
  double total = 0.0;
  for (int32_t b = 0; b < F; ++b) {
    // The boundary must close in the plane: a bubble that wraps around the torus does not.
    int32_t h = f.bubble_he[b];
    Vec2 sum{0.0, 0.0};
    double scale = 0.0;
    do {
      const Vec2 c = f.chord(h);
      sum = sum + c;
      scale += std::fabs(c.x) + std::fabs(c.y);
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    if (std::fabs(sum.x) + std::fabs(sum.y) > 1e-9 * scale)
      add_problem(r, "bubble_wraps", "bubble " + str(b) + " wraps around the periodic box", {b});
    const double A = bubble_area(f, b);
    total += A;
    if (!(A > 0.0))
      add_problem(r, "area", "bubble " + str(b) + " has non-positive area " + std::to_string(A), {b});
  }
  const double err = std::fabs(total - box.area()) / box.area();
  if (!(err <= opt.area_tolerance)) {
    std::ostringstream m;
    m.precision(17);
    m << "bubble areas sum to " << total << ", the box area is " << box.area()
      << " (relative difference " << err << ")";
    add_problem(r, "area_sum", m.str(), {});
  }
}

ValidationReport validate(const Froth& f, const ValidateOptions& opt) {
  ValidationReport r;
  check_structure(f, r);
  if (!r.valid()) return r;  // geometry follows ids that are not sound
  check_geometry(f, opt, r);
  if (!r.valid() || !opt.exact) return r;
  check_vertex_order_exact(f, r);
  check_crossings_exact(f, r);
  return r;
}

}  // namespace froth

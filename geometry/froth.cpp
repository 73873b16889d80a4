#include "geometry/froth.hpp"

#include <atomic>
#include <string>

#include "geometry/errors.hpp"

namespace froth {

uint64_t TopologyStamp::fresh() {
  static std::atomic<uint64_t> counter{0};
  return ++counter;
}

int32_t Froth::sides(int32_t b) const {
  int32_t n = 0;
  const int32_t start = bubble_he[b];
  int32_t h = start;
  do {
    ++n;
    h = he_next[h];
  } while (h != start && n <= num_halfedges());
  return n;
}

bool sizes_in_step(const Froth& f) {
  const size_t V = f.x.size(), E = f.kappa.size(), F = f.gas.size();
  return f.y.size() == V && f.vertex_he.size() == 3 * V && f.he_origin.size() == 2 * E &&
         f.he_next.size() == 2 * E && f.he_bubble.size() == 2 * E && f.film_fresh_until.size() == E &&
         f.bubble_he.size() == F && f.bubble_id.size() == F && f.bubble_sides_at_ell.size() == F &&
         f.bubble_row_area.size() == F &&
         3 * V == 2 * E;
}

double bubble_area(const Froth& f, int32_t b) {
  // Shoelace over the unwrapped boundary, relative to the first vertex (keeps round-off small).
  const int32_t start = f.bubble_he[b];
  int32_t h = start;
  Vec2 p{0.0, 0.0};
  double twice_poly = 0.0;
  double segments = 0.0;
  do {
    const Vec2 c = f.chord(h);
    const Vec2 q = p + c;
    twice_poly += cross(p, q);
    // arc_geometry of half-edge h is signed so that +S always adds to he_bubble[h].
    const double k = f.kappa_of(h);
    if (k != 0.0) segments += arc_geometry(c, k).S;
    p = q;
    h = f.he_next[h];
  } while (h != start);
  return 0.5 * twice_poly + segments;
}

Vec2 bubble_centroid(const Froth& f, int32_t b) {
  const int32_t start = f.bubble_he[b];
  int32_t h = start;
  Vec2 p{0.0, 0.0};
  double a2 = 0.0, cx = 0.0, cy = 0.0;
  do {
    const Vec2 q = p + f.chord(h);
    const double c = cross(p, q);
    a2 += c;
    cx += (p.x + q.x) * c;
    cy += (p.y + q.y) * c;
    p = q;
    h = f.he_next[h];
  } while (h != start);
  const Vec2 origin = f.pos(f.he_origin[start]);
  if (a2 == 0.0) return origin;
  return f.box.wrap(origin + Vec2{cx / (3.0 * a2), cy / (3.0 * a2)});
}

Froth build_froth(const Box& box, std::vector<double> x, std::vector<double> y,
                  const std::vector<int32_t>& offsets, const std::vector<int32_t>& cycles) {
  const int32_t nv = static_cast<int32_t>(x.size());
  const int32_t nb = static_cast<int32_t>(offsets.size()) - 1;
  const int32_t nh = static_cast<int32_t>(cycles.size());
  if (nb < 1 || nv != static_cast<int32_t>(y.size()) || offsets.back() != nh)
    throw GeometryError("build_froth: inconsistent input arrays");

  // Provisional half-edges in bubble order: origin, bubble, next.
  std::vector<int32_t> origin(nh), bubble(nh), next(nh);
  std::vector<int32_t> out(3 * static_cast<size_t>(nv), -1);
  std::vector<int8_t> degree(nv, 0);
  for (int32_t b = 0; b < nb; ++b) {
    const int32_t lo = offsets[b], hi = offsets[b + 1];
    if (hi - lo < 3)
      throw GeometryError("bubble " + std::to_string(b) + " has " + std::to_string(hi - lo) +
                          " sides; a froth bubble needs at least 3");
    for (int32_t k = lo; k < hi; ++k) {
      const int32_t v = cycles[k];
      if (v < 0 || v >= nv) throw GeometryError("build_froth: vertex id out of range");
      origin[k] = v;
      bubble[k] = b;
      next[k] = (k + 1 < hi) ? k + 1 : lo;
      if (degree[v] == 3)
        throw GeometryError("vertex " + std::to_string(v) +
                            " has more than three films: every froth vertex must be three-fold");
      out[3 * v + degree[v]++] = k;
    }
  }
  for (int32_t v = 0; v < nv; ++v)
    if (degree[v] != 3)
      throw GeometryError("vertex " + std::to_string(v) + " has " + std::to_string(degree[v]) +
                          " films: every froth vertex must be three-fold");

  // Twins: u->v of one bubble pairs with the unique v->u among the half-edges leaving v.
  std::vector<int32_t> twin(nh, -1);
  for (int32_t k = 0; k < nh; ++k) {
    const int32_t u = origin[k], v = origin[next[k]];
    int32_t found = -1, count = 0;
    for (int j = 0; j < 3; ++j) {
      const int32_t g = out[3 * v + j];
      if (origin[next[g]] == u) {
        found = g;
        ++count;
      }
    }
    if (count != 1)
      throw GeometryError("films between vertices " + std::to_string(u) + " and " +
                          std::to_string(v) + (count == 0 ? " do not pair up" : " are ambiguous"));
    twin[k] = found;
  }

  // Films in order of their first provisional half-edge; 2e runs along it.
  std::vector<int32_t> id(nh, -1);
  int32_t ne = 0;
  for (int32_t k = 0; k < nh; ++k) {
    if (id[k] >= 0) continue;
    if (twin[twin[k]] != k) throw GeometryError("build_froth: inconsistent film pairing");
    id[k] = 2 * ne;
    id[twin[k]] = 2 * ne + 1;
    ++ne;
  }

  Froth f;
  f.box = box;
  for (int32_t v = 0; v < nv; ++v) {
    const Vec2 p = box.wrap({x[v], y[v]});
    x[v] = p.x;
    y[v] = p.y;
  }
  f.x = std::move(x);
  f.y = std::move(y);
  f.he_origin.resize(nh);
  f.he_next.resize(nh);
  f.he_bubble.resize(nh);
  for (int32_t k = 0; k < nh; ++k) {
    f.he_origin[id[k]] = origin[k];
    f.he_next[id[k]] = id[next[k]];
    f.he_bubble[id[k]] = bubble[k];
  }
  // Vertex slots in clockwise order: slot j+1 = next(twin(slot j)).
  f.vertex_he.resize(3 * static_cast<size_t>(nv));
  for (int32_t v = 0; v < nv; ++v) {
    int32_t h = id[out[3 * v]];
    for (int j = 0; j < 3; ++j) {
      f.vertex_he[3 * v + j] = h;
      h = f.he_next[Froth::twin(h)];
    }
    if (h != f.vertex_he[3 * v])
      throw GeometryError("vertex " + std::to_string(v) + ": films do not close around it");
  }
  f.kappa.assign(ne, 0.0);
  f.gas.assign(nb, 0.0);
  f.bubble_he.resize(nb);
  f.bubble_id.resize(nb);
  for (int32_t b = 0; b < nb; ++b) {
    f.bubble_he[b] = id[offsets[b]];
    f.bubble_id[b] = b;
  }
  f.next_bubble_id = nb;
  f.bubble_sides_at_ell.assign(nb, 0);
  f.bubble_row_area.assign(nb, 0.0);
  f.film_fresh_until.assign(ne, 0.0);
  return f;
}

void fill_gas(Froth& f, double P0) {
  for (int32_t b = 0; b < f.num_bubbles(); ++b) f.gas[b] = P0 * bubble_area(f, b);
}

void restart_clock(Froth& f) {
  for (double& t : f.film_fresh_until) t = t > f.time ? t - f.time : 0.0;
  f.time = 0.0;
  // The rows of the run before are not this run's: nothing is tracked from them.
  std::fill(f.bubble_row_area.begin(), f.bubble_row_area.end(), 0.0);
  f.row_time = -1.0;
}

}  // namespace froth

#include "geometry/layout.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace froth {

uint64_t hilbert_index(uint32_t x, uint32_t y, int bits) {
  // The classic rotate-and-fold walk, from the coarsest level down.
  uint64_t d = 0;
  for (uint32_t s = 1u << (bits - 1); s > 0; s >>= 1) {
    const uint32_t rx = (x & s) ? 1u : 0u, ry = (y & s) ? 1u : 0u;
    d += static_cast<uint64_t>(s) * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - (x & (s - 1));
        y = s - 1 - (y & (s - 1));
      }
      std::swap(x, y);
    }
  }
  return d;
}

namespace {

template <class T>
std::vector<T> permuted(const std::vector<T>& v, const std::vector<int32_t>& old_of_new, int per = 1) {
  std::vector<T> out(v.size());
  for (size_t n = 0; n < old_of_new.size(); ++n)
    for (int j = 0; j < per; ++j) out[per * n + j] = v[per * static_cast<size_t>(old_of_new[n]) + j];
  return out;
}

}  // namespace

void order_spatially(Froth& f) {
  const int32_t F = f.num_bubbles(), E = f.num_films(), V = f.num_vertices();
  if (F == 0) return;
  // Bubbles along the curve.
  int bits = 1;
  while (bits < 20 && (1ll << (2 * bits)) < F) ++bits;
  const double cells = static_cast<double>(1u << bits);
  std::vector<std::pair<uint64_t, int32_t>> key(static_cast<size_t>(F));
  for (int32_t b = 0; b < F; ++b) {
    const Vec2 p = f.pos(f.he_origin[f.bubble_he[b]]);
    auto cell = [&](double c, double L) {
      const double q = std::floor(c / L * cells);
      return static_cast<uint32_t>(std::clamp(std::isfinite(q) ? q : 0.0, 0.0, cells - 1.0));
    };
    key[b] = {hilbert_index(cell(p.x, f.box.Lx), cell(p.y, f.box.Ly), bits), b};
  }
  std::sort(key.begin(), key.end());
  std::vector<int32_t> bubble_old(static_cast<size_t>(F)), bubble_new(static_cast<size_t>(F));
  for (int32_t n = 0; n < F; ++n) {
    bubble_old[n] = key[n].second;
    bubble_new[key[n].second] = n;
  }
  // Films and vertices as the walks meet them; anything no walk reaches keeps its relative
  // order after them (a valid froth has none).
  std::vector<int32_t> film_new(static_cast<size_t>(E), -1), vertex_new(static_cast<size_t>(V), -1);
  std::vector<int32_t> film_old, vertex_old;
  film_old.reserve(static_cast<size_t>(E));
  vertex_old.reserve(static_cast<size_t>(V));
  const int32_t H = f.num_halfedges();
  for (int32_t n = 0; n < F; ++n) {
    const int32_t start = f.bubble_he[bubble_old[n]];
    int32_t h = start, guard = 0;
    do {
      const int32_t e = Froth::film_of(h), v = f.he_origin[h];
      if (film_new[e] < 0) {
        film_new[e] = static_cast<int32_t>(film_old.size());
        film_old.push_back(e);
      }
      if (v >= 0 && v < V && vertex_new[v] < 0) {
        vertex_new[v] = static_cast<int32_t>(vertex_old.size());
        vertex_old.push_back(v);
      }
      h = f.he_next[h];
    } while (h != start && h >= 0 && h < H && ++guard <= H);
  }
  for (int32_t e = 0; e < E; ++e)
    if (film_new[e] < 0) {
      film_new[e] = static_cast<int32_t>(film_old.size());
      film_old.push_back(e);
    }
  for (int32_t v = 0; v < V; ++v)
    if (vertex_new[v] < 0) {
      vertex_new[v] = static_cast<int32_t>(vertex_old.size());
      vertex_old.push_back(v);
    }
  auto he = [&](int32_t h) { return h < 0 ? h : 2 * film_new[Froth::film_of(h)] + (h & 1); };

  std::vector<int32_t> he_old(static_cast<size_t>(H));
  for (int32_t n = 0; n < E; ++n) {
    he_old[2 * n] = 2 * film_old[n];
    he_old[2 * n + 1] = 2 * film_old[n] + 1;
  }
  std::vector<int32_t> origin(static_cast<size_t>(H)), next(static_cast<size_t>(H)), bubble(static_cast<size_t>(H));
  for (int32_t n = 0; n < H; ++n) {
    const int32_t o = he_old[n];
    origin[n] = f.he_origin[o] < 0 ? f.he_origin[o] : vertex_new[f.he_origin[o]];
    next[n] = he(f.he_next[o]);
    bubble[n] = f.he_bubble[o] < 0 ? f.he_bubble[o] : bubble_new[f.he_bubble[o]];
  }
  f.he_origin = std::move(origin);
  f.he_next = std::move(next);
  f.he_bubble = std::move(bubble);
  std::vector<int32_t> vhe = permuted(f.vertex_he, vertex_old, 3);
  for (int32_t& h : vhe) h = he(h);
  f.vertex_he = std::move(vhe);
  f.x = permuted(f.x, vertex_old);
  f.y = permuted(f.y, vertex_old);
  f.kappa = permuted(f.kappa, film_old);
  if (f.film_fresh_until.size() == static_cast<size_t>(E)) f.film_fresh_until = permuted(f.film_fresh_until, film_old);
  std::vector<int32_t> bhe = permuted(f.bubble_he, bubble_old);
  for (int32_t& h : bhe) h = he(h);
  f.bubble_he = std::move(bhe);
  f.gas = permuted(f.gas, bubble_old);
  f.bubble_id = permuted(f.bubble_id, bubble_old);
  if (f.bubble_sides_at_ell.size() == static_cast<size_t>(F))
    f.bubble_sides_at_ell = permuted(f.bubble_sides_at_ell, bubble_old);
  f.topology.renew();
}

}  // namespace froth

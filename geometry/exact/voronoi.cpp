// Periodic Voronoi froths from CGAL's Periodic_2_Delaunay_triangulation_2. CGAL stays in
// this file: the rest of froth sees plain arrays.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_2.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_traits_2.h>
#include <CGAL/Periodic_2_triangulation_face_base_2.h>
#include <CGAL/Periodic_2_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <sstream>

#include "geometry/errors.hpp"
#include "geometry/generate.hpp"

namespace froth {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = CGAL::Periodic_2_Delaunay_triangulation_traits_2<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int32_t, Gt,
                                                       CGAL::Periodic_2_triangulation_vertex_base_2<Gt>>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int32_t, Gt,
                                                     CGAL::Periodic_2_triangulation_face_base_2<Gt>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Periodic_2_Delaunay_triangulation_2<Gt, Tds>;

}  // namespace

// Long on purpose (~105 lines): CGAL's periodic triangulation, its dual's vertices, the films
// and the bubble cycles in the one sequence that uses the triangulation's handles; only plain
// arrays leave it.
Froth voronoi_froth(double L, const std::vector<Vec2>& points) {
  const int32_t n = static_cast<int32_t>(points.size());
  if (n < 1) throw GeometryError("a Voronoi froth needs at least one point");
  std::vector<std::pair<K::Point_2, int32_t>> input;
  input.reserve(n);
  for (int32_t i = 0; i < n; ++i) {
    const Vec2& p = points[i];
    if (!(p.x >= 0.0 && p.x < L && p.y >= 0.0 && p.y < L))
      throw GeometryError("point " + std::to_string(i) + " lies outside the box");
    input.emplace_back(K::Point_2(p.x, p.y), i);
  }
  Delaunay T(Delaunay::Iso_rectangle(0.0, 0.0, L, L));
  // Points in CGAL's spatial order (a multiscale Hilbert sort whose first rounds are spread
  // over the box, so the triangulation becomes a 1-cover early), each inserted with the last
  // new vertex's face as the hint. This is several times faster than CGAL's range insertion
  // with dummy points (1 s instead of 7 s for 1e6 points here). Deterministic: spatial_sort
  // shuffles with its own fixed-seed generator.
  using Pair = std::pair<K::Point_2, int32_t>;
  CGAL::spatial_sort(input.begin(), input.end(),
                     CGAL::Spatial_sort_traits_adapter_2<K, CGAL::First_of_pair_property_map<Pair>>());
  Delaunay::Face_handle hint;
  for (const auto& [p, i] : input) {
    const Delaunay::Vertex_handle v = T.insert(p, hint);
    v->info() = i;
    hint = v->face();
  }
  // A small point set may leave CGAL in its 9-sheeted covering; it can be brought back to a
  // 1-sheeted one only when no vertex would be its own neighbour.
  if (!T.is_1_cover()) {
    if (!T.is_triangulation_in_1_sheet())
      throw GeometryError("too few points (" + std::to_string(n) +
                          ") for a valid periodic Voronoi tessellation: the periodic Delaunay "
                          "triangulation is not 1-sheeted (bubbles would border themselves); "
                          "use more bubbles");
    T.convert_to_1_sheeted_covering();
  }
  if (static_cast<int32_t>(T.number_of_vertices()) != n) {
    std::ostringstream msg;
    msg << "duplicate points: " << n - static_cast<int32_t>(T.number_of_vertices())
        << " of the " << n << " points coincide with others";
    throw GeometryError(msg.str());
  }

  // Voronoi vertices: one per Delaunay face, at its circumcentre.
  const Box box{L, L};
  std::vector<double> vx, vy;
  vx.reserve(T.number_of_faces());
  vy.reserve(T.number_of_faces());
  int32_t nf = 0;
  for (auto f = T.faces_begin(); f != T.faces_end(); ++f) {
    f->info() = nf++;
    const K::Point_2 c = T.circumcenter(f);
    const Vec2 w = box.wrap({c.x(), c.y()});
    vx.push_back(w.x);
    vy.push_back(w.y);
  }

  // Bubble boundaries: the faces around each Delaunay vertex, counter-clockwise.
  std::vector<Delaunay::Vertex_handle> by_index(n);
  for (auto v = T.vertices_begin(); v != T.vertices_end(); ++v) by_index[v->info()] = v;
  std::vector<int32_t> offsets{0}, cycles;
  offsets.reserve(n + 1);
  cycles.reserve(6 * static_cast<size_t>(n));
  // A Voronoi film shorter than this (relative to the mean spacing) is a four-fold vertex split
  // by round-off: the points around it are cocircular.
  const double degenerate = 1e-9 * L / std::sqrt(static_cast<double>(n));
  for (int32_t i = 0; i < n; ++i) {
    auto fc = T.incident_faces(by_index[i]);
    const auto done = fc;
    do {
      cycles.push_back(fc->info());
      ++fc;
    } while (fc != done);
    offsets.push_back(static_cast<int32_t>(cycles.size()));
    for (int32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const int32_t a = cycles[k];
      const int32_t b = cycles[k + 1 < offsets[i + 1] ? k + 1 : offsets[i]];
      const Vec2 c = box.min_image(Vec2{vx[b] - vx[a], vy[b] - vy[a]});
      if (norm(c) <= degenerate) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "cocircular points: four or more bubbles (around point " << i << ") meet at one "
            << "Voronoi vertex near (" << vx[a] << ", " << vy[a]
            << "); a froth needs three-fold vertices, so perturb the points";
        throw GeometryError(msg.str());
      }
    }
  }
  // Number the vertices in order of first appearance around the bubbles, so that vertices of
  // nearby bubbles are near in memory when the bubbles are (the caller orders the points).
  std::vector<int32_t> order(nf, -1);
  std::vector<double> ox(nf), oy(nf);
  int32_t next = 0;
  for (int32_t& v : cycles) {
    if (order[v] < 0) {
      order[v] = next;
      ox[next] = vx[v];
      oy[next] = vy[v];
      ++next;
    }
    v = order[v];
  }
  if (next != nf) throw GeometryError("Voronoi vertices missing from every bubble boundary");
  return build_froth(box, std::move(ox), std::move(oy), offsets, cycles);
}

}  // namespace froth

// Surface Evolver string-model datafile on a torus (TORUS_FILLED): vertices, edges with their
// wraps across the periods, one face per bubble and one body per face with its area as a
// volume constraint and its pressure as a body attribute. Straight films become one edge, so
// the total edge length is the film energy E (sigma = 1) exactly; a curved film becomes a
// chain of straight edges within the chordal tolerance of the arc.
#include <ostream>
#include <vector>

#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"

namespace froth {

void export_fe(const Froth& f, const std::string& path, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  const Box& box = f.box;
  // Evolver edges of each film, tail to head: first edge id and count.
  std::vector<int64_t> first(f.num_films()), pieces(f.num_films());
  auto wrap_code = [](int k) { return k > 0 ? " +" : (k < 0 ? " -" : " *"); };
  // Walks the films' pieces: vertex(id, wrapped position) for each point inside a film,
  // edge(id, tail id, head id, kx, ky) for each piece. Walked twice, for the vertices and
  // then for the edges, so that the file streams instead of being held in memory.
  auto walk = [&](auto vertex, auto edge) {
    int64_t nv = f.num_vertices(), ne = 0;
    for (int32_t e = 0; e < f.num_films(); ++e) {
      const ArcGeometry g = f.arc(2 * e);
      const int m = arc_pieces(g, tol);
      const Vec2 a = f.pos(f.he_origin[2 * e]);
      int64_t prev = f.he_origin[2 * e] + 1;
      Vec2 prev_pos = a;  // unwrapped
      first[e] = ne + 1;
      pieces[e] = m;
      for (int k = 1; k <= m; ++k) {
        int64_t id;
        Vec2 p;
        if (k == m) {
          id = f.he_origin[2 * e + 1] + 1;
          p = a + f.chord(2 * e);
        } else {
          p = a + arc_point(g, g.s * k / m);
          id = ++nv;
          vertex(id, box.wrap(p));
        }
        const Vec2 stored = k == m ? f.pos(f.he_origin[2 * e + 1]) : box.wrap(p);
        // Wrap of this edge: the periods its head lies beyond its stored position, as seen from
        // the stored tail (both edge ends are short minimum-image neighbours).
        int kx, ky;
        box.image_shift(stored - box.wrap(prev_pos), kx, ky);
        edge(++ne, prev, id, kx, ky);
        prev = id;
        prev_pos = p;
      }
    }
  };
  // Streamed to the file: a froth of 1e6 bubbles is gigabytes of text.
  write_stream_atomically(path, [&](std::ostream& o) {
    o.precision(17);
    o << "// Surface Evolver string model of a froth, written by froth export.\n"
      << "// " << f.num_bubbles() << " bubbles, model time " << f.time
      << "; total edge length = film energy E (sigma = 1).\n"
      << "STRING\nSPACE_DIMENSION 2\nTORUS_FILLED\n\nPERIODS\n"
      << box.Lx << " 0\n" << box.tilt << ' ' << box.Ly << "\n\n"
      << "define body attribute froth_pressure real\n"
      << "define body attribute froth_id integer\n\n"
      << "VERTICES\n";
    for (int32_t i = 0; i < f.num_vertices(); ++i) o << i + 1 << ' ' << f.x[i] << ' ' << f.y[i] << '\n';
    walk([&](int64_t id, Vec2 w) { o << id << ' ' << w.x << ' ' << w.y << '\n'; },
         [](int64_t, int64_t, int64_t, int, int) {});
    o << "\nEDGES\n";
    walk([](int64_t, Vec2) {},
         [&](int64_t id, int64_t tail, int64_t head, int kx, int ky) {
           o << id << ' ' << tail << ' ' << head << wrap_code(kx) << wrap_code(ky) << '\n';
         });
    o << "\nFACES\n";
    for (int32_t b = 0; b < f.num_bubbles(); ++b) {
      o << b + 1;
      int32_t h = f.bubble_he[b];
      do {
        const int32_t e = Froth::film_of(h);
        if ((h & 1) == 0) {
          for (int64_t k = 0; k < pieces[e]; ++k) o << ' ' << first[e] + k;
        } else {
          for (int64_t k = pieces[e] - 1; k >= 0; --k) o << " -" << first[e] + k;
        }
        h = f.he_next[h];
      } while (h != f.bubble_he[b]);
      o << '\n';
    }
    o << "\nBODIES\n";
    for (int32_t b = 0; b < f.num_bubbles(); ++b) {
      const double A = bubble_area(f, b);
      o << b + 1 << ' ' << b + 1 << " VOLUME " << A << " froth_pressure " << f.gas[b] / A
        << " froth_id " << f.bubble_id[b] << '\n';
    }
  });
}

}  // namespace froth

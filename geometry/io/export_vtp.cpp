// VTK XML PolyData (ASCII) for ParaView. Cells: first one polyline per film (arcs subdivided
// to the chordal tolerance), then one polygon per bubble. Points are unwrapped from each
// film's tail and each bubble's first vertex, so cells near the box edge reach outside it.
// Cell data: sides, area, pressure, bubble_id (bubble cells; 0, 0, 0, -1 on film cells) and
// film, curvature, length (film cells; -1, 0, 0 on bubble cells).
//
// Written as a stream, point by point: a froth of 1e6 bubbles gives about 6 GB of text, and
// holding it (or its points) in memory took 14.6 GB. Each cell's points are consecutive, so
// the connectivity is 0, 1, 2, ... and only the offsets need counting, in a first walk.
#include <ostream>
#include <vector>

#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"

namespace froth {
namespace {

// Visits the points of every cell in file order: film e's polyline (its tail, then its
// pieces to its head), then bubble b's polygon (the pieces of its half-edges from its first
// vertex round to that vertex again, unwrapped). point(p) for each point, end_cell() after each
// cell.
template <class Point, class EndCell>
void walk_cells(const Froth& f, double tol, Point point, EndCell end_cell) {
  // The points of half-edge h after p (its end included, its start not); returns its end.
  auto pieces = [&](int32_t h, Vec2 p) {
    const ArcGeometry g = f.arc(h);
    const int m = arc_pieces(g, tol);
    for (int k = 1; k <= m; ++k) point(k == m ? p + f.chord(h) : p + arc_point(g, g.s * k / m));
    return p + f.chord(h);
  };
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const Vec2 a = f.pos(f.he_origin[2 * e]);
    point(a);
    pieces(2 * e, a);
    end_cell();
  }
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    // The polygon closes on its own: its last point is its first vertex, unwrapped.
    Vec2 p = f.pos(f.he_origin[f.bubble_he[b]]);
    int32_t h = f.bubble_he[b];
    do {
      p = pieces(h, p);
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    end_cell();
  }
}

}  // namespace

void export_vtp(const Froth& f, const std::string& path, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  const int32_t E = f.num_films(), F = f.num_bubbles();
  // The first walk: where each cell ends.
  std::vector<int64_t> offsets;
  offsets.reserve(static_cast<size_t>(E) + F);
  int64_t points = 0;
  walk_cells(f, tol, [&](Vec2) { ++points; }, [&] { offsets.push_back(points); });
  const int64_t line_points = E > 0 ? offsets[E - 1] : 0;
  std::vector<double> area(F);
  for (int32_t b = 0; b < F; ++b) area[b] = bubble_area(f, b);
  write_stream_atomically(path, [&](std::ostream& o) {
    o.precision(17);
    // Values 16 (integers) or 8 (reals) to a line.
    auto array = [&](const char* type, const char* name, int64_t n, int per_line, auto value) {
      o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
      for (int64_t i = 0; i < n; ++i) o << value(i) << ((i % per_line == per_line - 1) ? '\n' : ' ');
      o << "\n</DataArray>\n";
    };
    auto ints = [&](const char* type, const char* name, int64_t n, auto value) { array(type, name, n, 16, value); };
    auto reals = [&](const char* name, auto value) { array("Float64", name, E + F, 8, value); };
    o << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << E
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << F << "\">\n";
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    walk_cells(f, tol, [&](Vec2 p) { o << p.x << ' ' << p.y << " 0\n"; }, [] {});
    o << "</DataArray>\n</Points>\n<Lines>\n";
    ints("Int64", "connectivity", line_points, [](int64_t i) { return i; });
    ints("Int64", "offsets", E, [&](int64_t i) { return offsets[i]; });
    o << "</Lines>\n<Polys>\n";
    ints("Int64", "connectivity", points - line_points, [&](int64_t i) { return line_points + i; });
    ints("Int64", "offsets", F, [&](int64_t i) { return offsets[E + i] - line_points; });
    o << "</Polys>\n<CellData Scalars=\"sides\">\n";
    ints("Int32", "sides", E + F, [&](int64_t i) { return i < E ? 0 : f.sides(static_cast<int32_t>(i - E)); });
    reals("area", [&](int64_t i) { return i < E ? 0.0 : area[i - E]; });
    reals("pressure", [&](int64_t i) { return i < E ? 0.0 : f.gas[i - E] / area[i - E]; });
    ints("Int64", "bubble_id", E + F, [&](int64_t i) { return i < E ? int64_t{-1} : int64_t{f.bubble_id[i - E]}; });
    ints("Int32", "film", E + F, [&](int64_t i) { return i < E ? i : int64_t{-1}; });
    reals("curvature", [&](int64_t i) { return i < E ? f.kappa[i] : 0.0; });
    reals("length", [&](int64_t i) { return i < E ? f.arc(2 * static_cast<int32_t>(i)).s : 0.0; });
    o << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

}  // namespace froth

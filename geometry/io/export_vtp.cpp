// VTK XML PolyData (ASCII) for ParaView. Cells: first one polyline per film (arcs subdivided
// to the chordal tolerance), then one polygon per bubble. Points are unwrapped from each
// film's tail and each bubble's first vertex, so cells near the box edge reach outside it.
// Cell data: sides, area, pressure, bubble_id (bubble cells; 0, 0, 0, -1 on film cells) and
// film, curvature, length (film cells; -1, 0, 0 on bubble cells).
//
// Written as a stream, point by point: a froth of 1e6 bubbles gives about 6 GB of text, and
// holding it (or its points) in memory took 14.6 GB. Each cell's points are consecutive, so
// the connectivity is 0, 1, 2, ... and only the offsets need counting, in a first walk.
#include <cmath>
#include <ostream>
#include <vector>

#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"

namespace froth {
namespace {

// The points of half-edge h after p (its end included, its start not), to the chordal
// tolerance; returns its end.
template <class Point>
Vec2 arc_pieces_after(const Froth& f, int32_t h, Vec2 p, double tol, Point point) {
  const ArcGeometry g = f.arc(h);
  const int m = arc_pieces(g, tol);
  for (int k = 1; k <= m; ++k) point(k == m ? p + f.chord(h) : p + arc_point(g, g.s * k / m));
  return p + f.chord(h);
}

// Film e's polyline, every film in turn: its tail, then its pieces to its head. point(p) for
// each point, end_cell() after each film.
template <class Point, class EndCell>
void walk_films(const Froth& f, double tol, Point point, EndCell end_cell) {
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const Vec2 a = f.pos(f.he_origin[2 * e]);
    point(a);
    arc_pieces_after(f, 2 * e, a, tol, point);
    end_cell();
  }
}

// Bubble b's polygon, every bubble in turn: the pieces of its half-edges from its first vertex
// round to that vertex again, unwrapped (the polygon closes on its own: its last point is its
// first vertex), each point moved by shift[b] if shift is given. point(b, p) for each point,
// end_cell() after each bubble.
template <class Point, class EndCell>
void walk_bubbles(const Froth& f, double tol, const std::vector<Vec2>* shift, Point point, EndCell end_cell) {
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    const Vec2 d = shift ? (*shift)[b] : Vec2{0.0, 0.0};
    Vec2 p = f.pos(f.he_origin[f.bubble_he[b]]);
    int32_t h = f.bubble_he[b];
    do {
      p = arc_pieces_after(f, h, p, tol, [&](Vec2 q) { point(b, q + d); });
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    end_cell();
  }
}

// The header of a PolyData file with `lines` polylines and `polys` polygons over `points`
// points, with field data TimeValue when time is finite.
void polydata_head(std::ostream& o, int64_t points, int64_t lines, int64_t polys, double time) {
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<PolyData>\n";
  if (std::isfinite(time))
    o << "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
         "format=\"ascii\">\n"
      << time << "\n</DataArray>\n</FieldData>\n";
  o << "<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << lines
    << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys << "\">\n";
}

// Values 16 (integers) or 8 (reals) to a line.
template <class Value>
void data_array(std::ostream& o, const char* type, const char* name, int64_t n, Value value) {
  const int per_line = type[0] == 'F' ? 8 : 16;
  o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (int64_t i = 0; i < n; ++i) o << value(i) << ((i % per_line == per_line - 1) ? '\n' : ' ');
  o << "\n</DataArray>\n";
}

}  // namespace

void export_vtp_bubbles(const Froth& f, const std::string& path, double time, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  const int32_t F = f.num_bubbles();
  // Each polygon from its first vertex, unwrapped, then shifted by the period that brings
  // its centroid into the box.
  std::vector<Vec2> shift(F);
  std::vector<double> area(F);
  std::vector<int32_t> crosses(F, 0);
  for (int32_t b = 0; b < F; ++b) {
    area[b] = bubble_area(f, b);
    const Vec2 first = f.pos(f.he_origin[f.bubble_he[b]]);
    const Vec2 c = bubble_centroid(f, b);
    // The centroid as seen from the first vertex (the polygon's own frame), then wrapped.
    const Vec2 local = first + f.box.min_image(c - first);
    shift[b] = f.box.wrap(local) - local;
  }
  auto walk = [&](auto point, auto end_cell) { walk_bubbles(f, tol, &shift, point, end_cell); };
  std::vector<int64_t> offsets;
  offsets.reserve(static_cast<size_t>(F));
  int64_t points = 0;
  const double Lx = f.box.Lx, Ly = f.box.Ly;
  walk(
      [&](int32_t b, Vec2 q) {
        ++points;
        // Outside the box [0, Lx) x [0, Ly) that wrap() maps into.
        if (q.y < 0.0 || q.y > Ly || q.x < 0.0 || q.x > Lx) crosses[b] = 1;
      },
      [&] { offsets.push_back(points); });
  write_stream_atomically(path, [&](std::ostream& o) {
    o.precision(17);
    polydata_head(o, points, 0, F, time);
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    walk([&](int32_t, Vec2 p) { o << p.x << ' ' << p.y << " 0\n"; }, [] {});
    o << "</DataArray>\n</Points>\n<Polys>\n";
    data_array(o, "Int64", "connectivity", points, [](int64_t i) { return i; });
    data_array(o, "Int64", "offsets", F, [&](int64_t i) { return offsets[i]; });
    o << "</Polys>\n<CellData Scalars=\"sides\">\n";
    data_array(o, "Int32", "sides", F, [&](int64_t i) { return f.sides(static_cast<int32_t>(i)); });
    data_array(o, "Float64", "area", F, [&](int64_t i) { return area[i]; });
    data_array(o, "Float64", "pressure", F, [&](int64_t i) { return f.gas[i] / area[i]; });
    data_array(o, "Int64", "bubble_id", F, [&](int64_t i) { return f.bubble_id[i]; });
    data_array(o, "Int32", "crosses_edge", F, [&](int64_t i) { return crosses[i]; });
    o << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

void export_vtp_films(const Froth& f, const std::string& path, double time, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  const int32_t E = f.num_films();
  auto walk = [&](auto point, auto end_cell) { walk_films(f, tol, point, end_cell); };
  std::vector<int64_t> offsets;
  offsets.reserve(static_cast<size_t>(E));
  int64_t points = 0;
  walk([&](Vec2) { ++points; }, [&] { offsets.push_back(points); });
  write_stream_atomically(path, [&](std::ostream& o) {
    o.precision(17);
    polydata_head(o, points, E, 0, time);
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    walk([&](Vec2 p) { o << p.x << ' ' << p.y << " 0\n"; }, [] {});
    o << "</DataArray>\n</Points>\n<Lines>\n";
    data_array(o, "Int64", "connectivity", points, [](int64_t i) { return i; });
    data_array(o, "Int64", "offsets", E, [&](int64_t i) { return offsets[i]; });
    o << "</Lines>\n<CellData Scalars=\"curvature\">\n";
    data_array(o, "Int32", "film", E, [](int64_t i) { return i; });
    data_array(o, "Float64", "curvature", E, [&](int64_t i) { return f.kappa[i]; });
    data_array(o, "Float64", "length", E, [&](int64_t i) { return f.arc(2 * static_cast<int32_t>(i)).s; });
    data_array(o, "Int64", "left_bubble_id", E, [&](int64_t i) { return f.bubble_id[f.he_bubble[2 * i]]; });
    data_array(o, "Int64", "right_bubble_id", E, [&](int64_t i) { return f.bubble_id[f.he_bubble[2 * i + 1]]; });
    o << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

void export_vtp(const Froth& f, const std::string& path, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  const int32_t E = f.num_films(), F = f.num_bubbles();
  // Every cell in file order: the films' polylines, then the bubbles' polygons.
  auto walk = [&](auto point, auto end_cell) {
    walk_films(f, tol, point, end_cell);
    walk_bubbles(f, tol, nullptr, [&](int32_t, Vec2 p) { point(p); }, end_cell);
  };
  // The first walk: where each cell ends.
  std::vector<int64_t> offsets;
  offsets.reserve(static_cast<size_t>(E) + F);
  int64_t points = 0;
  walk([&](Vec2) { ++points; }, [&] { offsets.push_back(points); });
  const int64_t line_points = E > 0 ? offsets[E - 1] : 0;
  std::vector<double> area(F);
  for (int32_t b = 0; b < F; ++b) area[b] = bubble_area(f, b);
  write_stream_atomically(path, [&](std::ostream& o) {
    o.precision(17);
    auto reals = [&](const char* name, auto value) { data_array(o, "Float64", name, E + F, value); };
    polydata_head(o, points, E, F, NAN);
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    walk([&](Vec2 p) { o << p.x << ' ' << p.y << " 0\n"; }, [] {});
    o << "</DataArray>\n</Points>\n<Lines>\n";
    data_array(o, "Int64", "connectivity", line_points, [](int64_t i) { return i; });
    data_array(o, "Int64", "offsets", E, [&](int64_t i) { return offsets[i]; });
    o << "</Lines>\n<Polys>\n";
    data_array(o, "Int64", "connectivity", points - line_points, [&](int64_t i) { return line_points + i; });
    data_array(o, "Int64", "offsets", F, [&](int64_t i) { return offsets[E + i] - line_points; });
    o << "</Polys>\n<CellData Scalars=\"sides\">\n";
    data_array(o, "Int32", "sides", E + F, [&](int64_t i) { return i < E ? 0 : f.sides(static_cast<int32_t>(i - E)); });
    reals("area", [&](int64_t i) { return i < E ? 0.0 : area[i - E]; });
    reals("pressure", [&](int64_t i) { return i < E ? 0.0 : f.gas[i - E] / area[i - E]; });
    data_array(o, "Int64", "bubble_id", E + F, [&](int64_t i) { return i < E ? int64_t{-1} : int64_t{f.bubble_id[i - E]}; });
    data_array(o, "Int32", "film", E + F, [&](int64_t i) { return i < E ? i : int64_t{-1}; });
    reals("curvature", [&](int64_t i) { return i < E ? f.kappa[i] : 0.0; });
    reals("length", [&](int64_t i) { return i < E ? f.arc(2 * static_cast<int32_t>(i)).s : 0.0; });
    o << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

}  // namespace froth

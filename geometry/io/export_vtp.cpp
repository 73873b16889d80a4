// VTK XML PolyData (ASCII) for ParaView. Cells: first one polyline per film (arcs subdivided
// to the chordal tolerance), then one polygon per bubble. Points are unwrapped from each
// film's tail and each bubble's first vertex, so cells near the box edge reach outside it.
// Cell data: sides, area, pressure, bubble_id (bubble cells; 0, 0, 0, -1 on film cells) and
// film, curvature, length (film cells; -1, 0, 0 on bubble cells).
#include <sstream>
#include <vector>

#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"

namespace froth {

void export_vtp(const Froth& f, const std::string& path, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  std::vector<Vec2> pts;
  std::vector<int64_t> line_conn, line_off, poly_conn, poly_off;
  // Appends the points of half-edge h after p (its end included, its start not).
  auto append = [&](int32_t h, Vec2 p, std::vector<int64_t>& conn) {
    const ArcGeometry g = f.arc(h);
    const int m = arc_pieces(g, tol);
    for (int k = 1; k <= m; ++k) {
      conn.push_back(static_cast<int64_t>(pts.size()));
      pts.push_back(k == m ? p + f.chord(h) : p + arc_point(g, g.s * k / m));
    }
    return p + f.chord(h);
  };
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const Vec2 a = f.pos(f.he_origin[2 * e]);
    line_conn.push_back(static_cast<int64_t>(pts.size()));
    pts.push_back(a);
    append(2 * e, a, line_conn);
    line_off.push_back(static_cast<int64_t>(line_conn.size()));
  }
  std::vector<int32_t> sides(f.num_bubbles());
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    sides[b] = f.sides(b);
    Vec2 p = f.pos(f.he_origin[f.bubble_he[b]]);
    int32_t h = f.bubble_he[b];
    do {
      p = append(h, p, poly_conn);  // the closing point repeats the first: drop it below
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    pts.pop_back();
    poly_conn.pop_back();
    poly_off.push_back(static_cast<int64_t>(poly_conn.size()));
  }
  std::ostringstream o;
  o.precision(17);
  auto ints = [&](const char* type, const char* name, const std::vector<int64_t>& v) {
    o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < v.size(); ++i) o << v[i] << ((i % 16 == 15) ? '\n' : ' ');
    o << "\n</DataArray>\n";
  };
  auto reals = [&](const char* name, const std::vector<double>& v) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < v.size(); ++i) o << v[i] << ((i % 8 == 7) ? '\n' : ' ');
    o << "\n</DataArray>\n";
  };
  const int32_t E = f.num_films(), F = f.num_bubbles();
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << pts.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << E
    << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << F << "\">\n";
  o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec2& p : pts) o << p.x << ' ' << p.y << " 0\n";
  o << "</DataArray>\n</Points>\n<Lines>\n";
  ints("Int64", "connectivity", line_conn);
  ints("Int64", "offsets", line_off);
  o << "</Lines>\n<Polys>\n";
  ints("Int64", "connectivity", poly_conn);
  ints("Int64", "offsets", poly_off);
  o << "</Polys>\n<CellData Scalars=\"sides\">\n";
  std::vector<int64_t> cell_sides(E, 0), cell_bubble(E, -1), cell_film(E + F, -1);
  std::vector<double> area(E, 0.0), pressure(E, 0.0), curvature(E + F, 0.0), length(E + F, 0.0);
  for (int32_t e = 0; e < E; ++e) {
    cell_film[e] = e;
    curvature[e] = f.kappa[e];
    length[e] = f.arc(2 * e).s;
  }
  for (int32_t b = 0; b < F; ++b) {
    const double A = bubble_area(f, b);
    cell_sides.push_back(sides[b]);
    cell_bubble.push_back(f.bubble_id[b]);
    area.push_back(A);
    pressure.push_back(f.gas[b] / A);
  }
  ints("Int32", "sides", cell_sides);
  reals("area", area);
  reals("pressure", pressure);
  ints("Int64", "bubble_id", cell_bubble);
  ints("Int32", "film", cell_film);
  reals("curvature", curvature);
  reals("length", length);
  o << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_text_atomically(path, o.str());
}

}  // namespace froth

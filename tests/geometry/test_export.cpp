// Every exporter read back by a real reader: CGAL's arrangement reader for .arr, an XML parser
// for .svg and .vtp, Surface Evolver itself for .fe.
#include <gtest/gtest.h>

#include <CGAL/IO/Arr_iostream.h>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "geometry/exact/arrangement.hpp"
#include "geometry/exact/arrangement_cgal.hpp"
#include "geometry/io/export.hpp"
#include "geometry/shear.hpp"
#include "geometry/stats.hpp"
#include "support.hpp"

using namespace froth;
using boost::property_tree::ptree;
using froth::test::ScratchDir;

namespace {

ptree parse_xml(const std::string& path) {
  ptree t;
  boost::property_tree::read_xml(path, t);
  return t;
}

// All descendants named `name`, depth first.
void collect(const ptree& t, const std::string& name, std::vector<const ptree*>& out) {
  for (const auto& [k, child] : t) {
    if (k == name) out.push_back(&child);
    collect(child, name, out);
  }
}

std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

Froth curved_froth() {
  Froth f = test::random_froth(80, 12, 4);
  test::curve_films(f, 0.3, 5);
  fill_gas(f, 1.0);
  return f;
}

// The froth sheared affinely by strain 0.6 in two steps (MODEL.md §8): the tilt passes Lx/2
// (the box is square) and is reduced to -0.4 Lx.
Froth sheared(Froth f) {
  shear_affinely(f, 0.3);
  shear_affinely(f, 0.3);
  return f;
}

}  // namespace

TEST(ExportSvg, ParsesAndDrawsEveryBubbleAndFilm) {
  ScratchDir dir("svg");
  for (const bool shear : {false, true}) {
  SCOPED_TRACE(shear ? "sheared" : "untilted");
  const Froth f = shear ? sheared(curved_froth()) : curved_froth();
  export_svg(f, dir.file("f.svg"));
  const ptree t = parse_xml(dir.file("f.svg"));
  std::vector<const ptree*> paths;
  collect(t, "path", paths);
  std::set<std::string> bubbles, films;
  std::set<std::string> arcs;
  for (const ptree* p : paths) {
    if (auto b = p->get_optional<std::string>("<xmlattr>.data-bubble")) bubbles.insert(*b);
    if (auto e = p->get_optional<std::string>("<xmlattr>.data-film")) {
      films.insert(*e);
      if (p->get<std::string>("<xmlattr>.d").find(" A") != std::string::npos) arcs.insert(*e);
    }
  }
  EXPECT_EQ(static_cast<int32_t>(bubbles.size()), f.num_bubbles());
  EXPECT_EQ(static_cast<int32_t>(films.size()), f.num_films());
  EXPECT_EQ(static_cast<int32_t>(arcs.size()), f.num_films());  // all films are curved here: drawn as true arcs
  // The periodic cell: a rectangle, or the parallelogram of a sheared box.
  std::vector<const ptree*> shapes;
  collect(t, shear ? "polygon" : "rect", shapes);
  bool box = false;
  for (const ptree* r : shapes) box |= r->get("<xmlattr>.id", std::string()) == "periodic-box";
  EXPECT_TRUE(box);
  }
}

TEST(ExportVtp, CountsAndCellDataMatch) {
  ScratchDir dir("vtp");
  for (const bool shear : {false, true}) {
  SCOPED_TRACE(shear ? "sheared" : "untilted");
  const Froth f = shear ? sheared(curved_froth()) : curved_froth();
  export_vtp(f, dir.file("f.vtp"));
  const ptree t = parse_xml(dir.file("f.vtp"));
  const ptree& piece = t.get_child("VTKFile.PolyData.Piece");
  EXPECT_EQ(piece.get<int>("<xmlattr>.NumberOfLines"), f.num_films());
  EXPECT_EQ(piece.get<int>("<xmlattr>.NumberOfPolys"), f.num_bubbles());
  const size_t npoints = piece.get<size_t>("<xmlattr>.NumberOfPoints");
  EXPECT_EQ(numbers(piece.get<std::string>("Points.DataArray")).size(), 3 * npoints);
  std::vector<const ptree*> arrays;
  collect(piece.get_child("CellData"), "DataArray", arrays);
  double area_sum = 0.0;
  for (const ptree* a : arrays) {
    const std::vector<double> v = numbers(a->data());
    EXPECT_EQ(static_cast<int32_t>(v.size()), f.num_films() + f.num_bubbles());
    if (a->get<std::string>("<xmlattr>.Name") == "area")
      for (double x : v) area_sum += x;
  }
  EXPECT_NEAR(area_sum, f.box.area(), 1e-9 * f.box.area());
  // Connectivity refers only to existing points; offsets end at its length.
  for (const char* cells : {"Lines", "Polys"}) {
    std::vector<const ptree*> da;
    collect(piece.get_child(cells), "DataArray", da);
    ASSERT_EQ(da.size(), 2u);
    const std::vector<double> conn = numbers(da[0]->data()), off = numbers(da[1]->data());
    EXPECT_EQ(off.back(), static_cast<double>(conn.size()));
    for (double c : conn) EXPECT_LT(c, static_cast<double>(npoints));
  }
  }
}

// Each bubble's polygon goes round all its corners: on a froth of straight films it has one
// point per side and the bubble's area (to round-off: about 1e-13 of an area here, 1e-9
// allowed); with curved films each piece's chord cuts off at most its length times the chordal
// tolerance, so the polygon's area is within the perimeter times the tolerance of the
// bubble's. (The polygons used to leave out each bubble's first vertex.)
TEST(ExportVtp, BubblePolygonsHaveEveryCornerAndTheBubblesArea) {
  ScratchDir dir("vtp_polygons");
  for (const bool curved : {false, true}) {
    SCOPED_TRACE(curved ? "curved" : "straight");
    const Froth f = curved ? curved_froth() : test::random_froth(120, 9);
    export_vtp(f, dir.file("f.vtp"));
    const ptree t = parse_xml(dir.file("f.vtp"));
    const ptree& piece = t.get_child("VTKFile.PolyData.Piece");
    const std::vector<double> xyz = numbers(piece.get<std::string>("Points.DataArray"));
    std::vector<const ptree*> da;
    collect(piece.get_child("Polys"), "DataArray", da);
    ASSERT_EQ(da.size(), 2u);
    const std::vector<double> conn = numbers(da[0]->data()), off = numbers(da[1]->data());
    ASSERT_EQ(static_cast<int32_t>(off.size()), f.num_bubbles());
    const double tol = chordal_tolerance(f, {});
    size_t start = 0;
    for (int32_t b = 0; b < f.num_bubbles(); ++b) {
      const auto end = static_cast<size_t>(off[b]);
      double twice = 0.0;
      for (size_t i = start; i < end; ++i) {
        const auto p = static_cast<size_t>(conn[i]), q = static_cast<size_t>(conn[i + 1 < end ? i + 1 : start]);
        twice += xyz[3 * p] * xyz[3 * q + 1] - xyz[3 * q] * xyz[3 * p + 1];
      }
      const double A = bubble_area(f, b);
      if (curved) {
        double perimeter = 0.0;
        int32_t h = f.bubble_he[b];
        do {
          perimeter += f.arc(h).s;
          h = f.he_next[h];
        } while (h != f.bubble_he[b]);
        EXPECT_GE(static_cast<int32_t>(end - start), f.sides(b)) << "bubble " << b;
        EXPECT_LE(std::abs(0.5 * twice - A), perimeter * tol) << "bubble " << b;
      } else {
        EXPECT_EQ(static_cast<int32_t>(end - start), f.sides(b)) << "bubble " << b;
        EXPECT_NEAR(0.5 * twice, A, 1e-9 * A) << "bubble " << b;
      }
      start = end;
    }
  }
}

TEST(ExportArr, CgalReadsBackAValidArrangementCoveringTheBox) {
  ScratchDir dir("arr");
  for (int k = 0; k < 3; ++k) {  // straight, curved, curved and sheared
    SCOPED_TRACE(k);
    const Froth f = k == 0 ? test::random_froth(150, 4) : k == 1 ? curved_froth() : sheared(curved_froth());
    export_arr(f, dir.file("f.arr"));
    Segment_arrangement arr;
    std::ifstream in(dir.file("f.arr"));
    in >> arr;
    // CGAL's text reader puts EOF back at the end of the file, which sets failbit; a read
    // error proper sets badbit or leaves the arrangement short (checked by the counts below).
    ASSERT_FALSE(in.bad()) << "CGAL could not read the arrangement back";
    EXPECT_TRUE(arr.is_valid());
    {
      // Written again by CGAL, the arrangement read back is the same file.
      std::ofstream again(dir.file("again.arr"));
      again << arr;
    }
    std::ifstream a(dir.file("f.arr")), b(dir.file("again.arr"));
    EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(a), std::istreambuf_iterator<char>(),
                           std::istreambuf_iterator<char>(b), std::istreambuf_iterator<char>()));
    Segment_arrangement direct;
    build_segment_arrangement(f, chordal_tolerance(f, {}), direct);
    EXPECT_EQ(arr.number_of_vertices(), direct.number_of_vertices());
    EXPECT_EQ(arr.number_of_edges(), direct.number_of_edges());
    EXPECT_EQ(arr.number_of_faces(), direct.number_of_faces());
    // Cut open along the box, the bounded faces tile the box: their exact areas sum to Lx*Ly
    // exactly (rational arithmetic, no tolerance).
    CGAL::Exact_rational total = 0;
    size_t bounded = 0;
    for (auto fh = arr.faces_begin(); fh != arr.faces_end(); ++fh) {
      if (fh->is_unbounded()) continue;
      ++bounded;
      auto c = fh->outer_ccb();
      const auto start = c;
      do {
        const auto& p = c->source()->point();
        const auto& q = c->target()->point();
        total += (p.x() * q.y() - q.x() * p.y()) / 2;
      } while (++c != start);
    }
    EXPECT_EQ(total, CGAL::Exact_rational(f.box.Lx) * CGAL::Exact_rational(f.box.Ly));
    EXPECT_GE(static_cast<int32_t>(bounded), f.num_bubbles());  // bubbles on the edge are cut
  }
}

TEST(ExportArr, CircleSegmentArrangementIsExactAndClean) {
  for (const bool shear : {false, true}) {
    const Froth f = shear ? sheared(curved_froth()) : curved_froth();
    Circle_arrangement arr;
    build_circle_segment_arrangement(f, arr);
    EXPECT_TRUE(arr.is_valid());
    EXPECT_GE(static_cast<int32_t>(arr.number_of_edges()), f.num_films());
    const ArrangementSummary s = circle_segment_arrangement_summary(f);
    EXPECT_EQ(s.stray_vertices, 0) << (shear ? "sheared" : "untilted");
  }
}

namespace {

// Runs Surface Evolver on a datafile and returns what it printed.
std::string run_evolver(const std::string& fe, const std::string& commands, const ScratchDir& dir) {
  const std::string cmd_file = dir.file("cmds.txt"), out_file = dir.file("evolver.out");
  std::ofstream(cmd_file) << commands << "\nq\nq\n";
  const std::string cmd = "evolver -x " + fe + " < " + cmd_file + " > " + out_file + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "Surface Evolver failed: " << cmd;
  std::ifstream in(out_file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The number after `tag` at the start of a line (Evolver also echoes the command itself).
double after(const std::string& text, const std::string& tag) {
  const size_t p = text.find("\n" + tag);
  EXPECT_NE(p, std::string::npos) << tag << " not in Evolver output:\n" << text;
  return p == std::string::npos ? NAN : std::stod(text.substr(p + 1 + tag.size()));
}

}  // namespace

TEST(ExportFe, SurfaceEvolverLoadsItWithTheSameEnergyAndAreas) {
  ScratchDir dir("fe");
  // Straight, curved, and sheared (Evolver's PERIODS with the tilt in the second row).
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const bool curved = k == 1;
    const Froth f = k == 1 ? curved_froth() : k == 0 ? test::random_froth(120, 6) : sheared(test::random_froth(120, 6));
    ExportOptions opt;
    opt.tolerance = 1e-6 * std::sqrt(f.box.area() / f.num_bubbles());
    export_fe(f, dir.file("f.fe"), opt);
    const FrothStats s = froth_stats(f);
    const std::string out = run_evolver(
        dir.file("f.fe"),
        "printf \"ENERGY %.15g\\n\", total_energy\n"
        "printf \"BODIES %d\\n\", body_count\n"
        "foreach body bb where id == 7 do printf \"AREA7 %.15g\\n\", bb.volume\n"
        "printf \"TOTALAREA %.15g\\n\", sum(body, volume)",
        dir);
    // Straight films: Evolver's edge lengths are the films' lengths, 15 printed digits.
    // Curved films: a chain within chordal tolerance tol of the arc is shorter by about
    // (2/3) tol per piece, far below 1e-6 relative with tol = 1e-6 sqrt(<A>).
    const double rel = curved ? 1e-6 : 1e-12;
    EXPECT_NEAR(after(out, "ENERGY "), s.energy, rel * s.energy);
    EXPECT_EQ(static_cast<int32_t>(after(out, "BODIES ")), f.num_bubbles());
    EXPECT_NEAR(after(out, "AREA7 "), bubble_area(f, 6), (curved ? 1e-6 : 1e-12) * 1e3);
    EXPECT_NEAR(after(out, "TOTALAREA "), f.box.area(), 1e-9 * f.box.area());
  }
}

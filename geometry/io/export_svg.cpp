// SVG picture of a froth: bubbles filled by side number, films drawn as true circular arcs
// (SVG elliptical-arc commands with radius 1/|kappa|), clipped to the periodic box so that
// bubbles and films crossing the box edge appear on both sides.
#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <sstream>

#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth {

double chordal_tolerance(const Froth& f, const ExportOptions& opt) {
  if (opt.tolerance > 0.0) return opt.tolerance;
  return 1e-4 * std::sqrt(f.box.area() / std::max(1, f.num_bubbles()));
}

namespace {

const char* side_colour(int n) {
  switch (n) {
    case 3: return "#7f2704";
    case 4: return "#d94801";
    case 5: return "#fdae6b";
    case 6: return "#f2f2f2";
    case 7: return "#9ecae1";
    case 8: return "#4292c6";
    case 9: return "#2171b5";
    default: return n < 3 ? "#000000" : "#08306b";
  }
}

// Appends the path of half-edge h from p (unwrapped) and returns its end.
Vec2 append_edge(std::ostringstream& d, const Froth& f, int32_t h, Vec2 p) {
  const Vec2 q = p + f.chord(h);
  const double k = f.kappa_of(h);
  // A film whose sagitta is below 1e-9 of its chord is drawn straight: no picture shows the
  // difference, and renderers mistrace arcs of radii 1e9 times their chord (a relaxed froth's
  // films have curvatures of round-off).
  if (std::fabs(k) * norm(q - p) < 8e-9) {
    d << " L" << q.x << ',' << q.y;
  } else {
    // In the froth's own (y-up) frame, sweep-flag 1 turns counter-clockwise: the film turns
    // left (centre on its left) when kappa > 0. Arcs are at most semicircles: large-arc 0.
    d << " A" << 1.0 / std::fabs(k) << ',' << 1.0 / std::fabs(k) << " 0 0 " << (k > 0.0 ? 1 : 0)
      << ' ' << q.x << ',' << q.y;
  }
  return q;
}

struct Extent {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  void add(Vec2 p, double r) {
    x0 = std::min(x0, p.x - r);
    x1 = std::max(x1, p.x + r);
    y0 = std::min(y0, p.y - r);
    y1 = std::max(y1, p.y + r);
  }
};

// What is drawn: the periodic cell, the rectangle [0, Lx) x [0, Ly) of an untilted box or
// the parallelogram spanned by a1 and a2 of a sheared one, and the rectangle around it.
struct Drawn {
  double x0, x1;  // the rectangle around the cell is [x0, x1] x [0, Ly]
  explicit Drawn(const Box& box)
      : x0(std::min(0.0, box.tilt)), x1(box.Lx + std::max(0.0, box.tilt)) {}
};

// Emits the path once for every periodic image that reaches into what is drawn.
// The periodic cell as an SVG element with attributes attrs: the rectangle of an untilted box,
// the parallelogram (0, 0), a1, a1 + a2, a2 of a sheared one.
std::string cell_shape(const Box& box, const std::string& attrs) {
  std::ostringstream o;
  o.precision(10);
  if (box.tilt == 0.0) {
    o << "<rect x=\"0\" y=\"0\" width=\"" << box.Lx
      << "\" height=\"" << box.Ly << '"';
  } else {
    o << "<polygon points=\"0,0 " << box.Lx << ",0 " << box.Lx + box.tilt << ',' << box.Ly << ' '
      << box.tilt << ',' << box.Ly << '"';
  }
  o << attrs << "/>";
  return o.str();
}

void emit_images(std::ostream& out, const Box& box, const Extent& ext, const std::string& d,
                 const std::string& attrs) {
  const Drawn drawn(box);
  for (int sy = -1; sy <= 1; ++sy)
    for (int sx = -1; sx <= 1; ++sx) {
      const Vec2 o = box.image_offset(sx, sy);
      if (ext.x1 + o.x < drawn.x0 || ext.x0 + o.x > drawn.x1 || ext.y1 + o.y < 0 ||
          ext.y0 + o.y > box.Ly)
        continue;
      out << "<path d=\"" << d << "\" " << attrs;
      if (sx || sy) out << " transform=\"translate(" << o.x << ',' << o.y << ")\"";
      out << "/>\n";
    }
}

// The closed boundary path of bubble b (unwrapped from its first vertex), its extent padded
// by `pad` added to ext.
std::string bubble_path(const Froth& f, int32_t b, double pad, Extent& ext) {
  const int32_t start = f.bubble_he[b];
  Vec2 p = f.pos(f.he_origin[start]);
  std::ostringstream d;
  d.precision(12);
  d << 'M' << p.x << ',' << p.y;
  int32_t h = start;
  do {
    ext.add(p, std::fabs(f.arc(h).h) + pad);
    p = append_edge(d, f, h, p);
    h = f.he_next[h];
  } while (h != start);
  d << " Z";
  return d.str();
}

// The path of film e from its tail; its extent padded by `pad` added to ext.
std::string film_path(const Froth& f, int32_t e, double pad, Extent& ext) {
  const Vec2 a = f.pos(f.he_origin[2 * e]);
  std::ostringstream d;
  d.precision(12);
  d << 'M' << a.x << ',' << a.y;
  const Vec2 b = append_edge(d, f, 2 * e, a);
  const double h = std::fabs(f.arc(2 * e).h) + pad;
  ext.add(a, h);
  ext.add(b, h);
  return d.str();
}

}  // namespace

namespace {

// What a problem of validate() names, by its kind (validate.cpp, exact/exact_checks.cpp).
enum class Names { Films, Vertices, Bubbles, Nothing };
Names names_of(const std::string& kind) {
  if (kind == "films_cross" || kind == "zero_film" || kind == "long_film" ||
      kind == "beyond_semicircle" || kind == "not_finite")
    return Names::Films;
  if (kind == "film_same_bubble") return Names::Films;  // (film, bubble): the film is first
  if (kind == "vertex_order" || kind == "not_three_fold" || kind == "vertex_outside") return Names::Vertices;
  if (kind == "area" || kind == "few_sides" || kind == "bubble_wraps" || kind == "gas" ||
      kind == "bubble_boundary" || kind == "bubble_id")
    return Names::Bubbles;
  return Names::Nothing;
}

std::string escape_xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

}  // namespace

void export_svg(const Froth& f, const std::string& path, const ExportOptions& opt,
                const ValidationReport* problems) {
  const Box& box = f.box;
  const Drawn drawn(box);
  const double W = opt.svg_width, scale = W / (drawn.x1 - drawn.x0), H = box.Ly * scale;
  const double margin = 20.0, legend = 190.0;
  const double mean_area = box.area() / std::max(1, f.num_bubbles());
  const double stroke = std::max(0.02 * std::sqrt(mean_area), 0.6 / scale);
  // Streamed to the file: a froth of 1e6 bubbles is about 0.8 GB of SVG.
  write_stream_atomically(path, [&](std::ostream& out) {
    out.precision(10);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W + 2 * margin + legend
        << "\" height=\"" << H + 2 * margin << "\" viewBox=\"0 0 " << W + 2 * margin + legend << ' '
        << H + 2 * margin << "\">\n"
        << "<title>froth: " << f.num_bubbles() << " bubbles, t = " << f.time << "</title>\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<defs><clipPath id=\"box\">" << cell_shape(box, "") << "</clipPath></defs>\n"
        // Froth coordinates, y up, the box's origin at (margin - x0 scale, margin + H).
        << "<g transform=\"translate(" << margin - drawn.x0 * scale << ',' << margin + H << ") scale("
        << scale << ',' << -scale << ")\">\n<g clip-path=\"url(#box)\">\n<g id=\"bubbles\" stroke=\"none\">\n";
    std::map<int, int> count;
    for (int32_t b = 0; b < f.num_bubbles(); ++b) {
      const int n = f.sides(b);
      ++count[n];
      Extent ext;
      const std::string d = bubble_path(f, b, 0.0, ext);
      emit_images(out, box, ext, d,
                  std::string("fill=\"") + side_colour(n) + "\" data-bubble=\"" +
                      std::to_string(f.bubble_id[b]) + "\" data-sides=\"" + std::to_string(n) + "\"");
    }
    out << "</g>\n<g id=\"films\" fill=\"none\" stroke=\"#202020\" stroke-width=\"" << stroke
        << "\" stroke-linecap=\"round\">\n";
    for (int32_t e = 0; e < f.num_films(); ++e) {
      Extent ext;
      const std::string d = film_path(f, e, stroke, ext);
      emit_images(out, box, ext, d, "data-film=\"" + std::to_string(e) + "\"");
    }
    if (problems && !problems->valid()) {
      // The problems, in red over the froth.
      out << "</g>\n<g id=\"problems\" fill=\"none\" stroke=\"#e00000\" stroke-width=\"" << 3 * stroke
          << "\" stroke-linecap=\"round\">\n";
      const double r = 0.15 * std::sqrt(mean_area);
      for (const Problem& pr : problems->problems) {
        const Names what = names_of(pr.kind);
        const std::string tag = "data-problem=\"" + pr.kind + "\"";
        for (size_t i = 0; i < pr.ids.size(); ++i) {
          const int64_t id = pr.ids[i];
          if (what == Names::Films && id >= 0 && id < f.num_films() && (pr.kind != "film_same_bubble" || i == 0)) {
            const auto e = static_cast<int32_t>(id);
            Extent ext;
            const std::string d = film_path(f, e, 3 * stroke, ext);
            emit_images(out, box, ext, d, tag + " data-film=\"" + std::to_string(e) + "\"");
          } else if (what == Names::Vertices && id >= 0 && id < f.num_vertices()) {
            const Vec2 v = f.pos(static_cast<int32_t>(id));
            out << "<circle cx=\"" << v.x << "\" cy=\"" << v.y << "\" r=\"" << r << "\" " << tag
                << " data-vertex=\"" << id << "\"/>\n";
          } else if (what == Names::Bubbles && id >= 0 && id < f.num_bubbles() && i == 0) {
            const auto b = static_cast<int32_t>(id);
            Extent ext;
            const std::string d = bubble_path(f, b, 3 * stroke, ext);
            emit_images(out, box, ext, d, tag + " data-bubble=\"" + std::to_string(f.bubble_id[b]) + "\"");
          }
        }
      }
    }
    std::ostringstream outline;
    outline << " id=\"periodic-box\" fill=\"none\" stroke=\"#000000\" stroke-width=\"" << 2 * stroke
            << "\" stroke-dasharray=\"" << 6 / scale << ',' << 4 / scale << '"';
    out << "</g>\n</g>\n" << cell_shape(box, outline.str()) << "\n</g>\n";
    // Legend: side number, colour, share of bubbles.
    const FrothStats s = froth_stats(f);
    const double lx = W + 2 * margin + 10;
    out << "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"13\">\n";
    double ly = margin + 24;
    if (!opt.svg_caption.empty()) {
      out << "<text x=\"" << lx << "\" y=\"" << margin + 12 << "\" font-size=\"16\" font-weight=\"bold\">"
          << escape_xml(opt.svg_caption) << "</text>\n";
      ly += 30;
    }
    out << "<text x=\"" << lx << "\" y=\"" << ly - 12 << "\" font-weight=\"bold\">sides n</text>\n";
    for (const auto& [n, c] : count) {
      out << "<rect x=\"" << lx << "\" y=\"" << ly << "\" width=\"16\" height=\"16\" fill=\""
          << side_colour(n) << "\" stroke=\"#202020\" stroke-width=\"0.5\"/>"
          << "<text x=\"" << lx + 22 << "\" y=\"" << ly + 13 << "\">" << n << ": " << c << " ("
          << std::round(1000.0 * c / f.num_bubbles()) / 10.0 << "%)</text>\n";
      ly += 20;
    }
    out.precision(4);
    out << "<text x=\"" << lx << "\" y=\"" << ly + 16 << "\">N = " << s.bubbles << "</text>\n"
        << "<text x=\"" << lx << "\" y=\"" << ly + 34 << "\">mu2 = " << s.mu2 << "</text>\n"
        << "<text x=\"" << lx << "\" y=\"" << ly + 52 << "\">E/E_hex = " << s.energy_ratio
        << "</text>\n<text x=\"" << lx << "\" y=\"" << ly + 70 << "\">t = " << f.time
        << "</text>\n</g>\n";
    if (problems && !problems->valid()) {
      out << "<g id=\"invalid-banner\" font-family=\"sans-serif\" fill=\"#e00000\">\n"
          << "<text x=\"" << lx << "\" y=\"" << ly + 100 << "\" font-size=\"15\" font-weight=\"bold\">"
          << "INVALID FROTH</text>\n<text x=\"" << lx << "\" y=\"" << ly + 118 << "\" font-size=\"12\">"
          << problems->problems_total << " problem(s), in red</text>\n";
      double y = ly + 136;
      for (size_t i = 0; i < problems->problems.size() && i < 8; ++i, y += 15) {
        std::string m = problems->problems[i].message;
        if (m.size() > 30) m = m.substr(0, 29) + "...";
        out << "<text x=\"" << lx << "\" y=\"" << y << "\" font-size=\"10\"><title>"
            << escape_xml(problems->problems[i].message) << "</title>" << escape_xml(m) << "</text>\n";
      }
      out << "</g>\n";
    }
    out << "</svg>\n";
  });
}

}  // namespace froth

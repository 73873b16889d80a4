#include <cstdio>
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/cli.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {
namespace {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

// A JSON number; JSON has no NaN or infinity, so a damaged file's non-finite value is null.
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

int cmd_validate(const std::vector<std::string>& args) {
  std::string file;
  po::options_description o("validate options");
  o.add_options()
      ("file", po::value<std::string>(&file)->required(), "froth snapshot (HDF5)")
      ("json", "print one JSON object instead of text")
      ("help,h", "this help");
  po::positional_options_description pos;
  pos.add("file", 1);
  po::variables_map vm;
  if (!parse(args, o, pos, vm,
             "usage: froth validate FILE [--json]\n"
             "Checks every invariant of the froth (structure, areas, arcs, cyclic order at\n"
             "vertices, no crossing films by exact predicates) and prints its statistics.\n"
             "Exit status: 0 valid, 1 invalid (each problem listed), 2 unusable input."))
    return kOk;
  const Froth f = read_snapshot(file);
  const ValidationReport r = validate(f);
  const bool sound = r.valid();
  FrothStats s;
  if (sound) s = froth_stats(f);
  if (vm.count("json")) {
    std::ostringstream j;
    j << "{\"file\": " << json_string(file) << ", \"valid\": " << (sound ? "true" : "false")
      << ", \"bubbles\": " << f.num_bubbles() << ", \"vertices\": " << f.num_vertices()
      << ", \"films\": " << f.num_films() << ", \"time\": " << number(f.time)
      << ", \"Lx\": " << number(f.box.Lx) << ", \"Ly\": " << number(f.box.Ly);
    if (sound) {
      j << ", \"mean_sides\": " << number(s.mean_sides) << ", \"mu2\": " << number(s.mu2)
        << ", \"mean_area\": " << number(s.mean_area) << ", \"area_cv\": " << number(s.area_cv)
        << ", \"energy\": " << number(s.energy) << ", \"energy_ratio\": " << number(s.energy_ratio)
        << ", \"p\": {";
      bool first = true;
      for (const auto& [n, pn] : s.p) {
        j << (first ? "" : ", ") << "\"" << n << "\": " << number(pn);
        first = false;
      }
      j << "}";
    } else {
      j << ", \"mu2\": null, \"mean_area\": null, \"area_cv\": null, \"energy\": null, "
           "\"energy_ratio\": null, \"p\": null";
    }
    j << ", \"problems_total\": " << r.problems_total << ", \"problems\": [";
    for (size_t i = 0; i < r.problems.size(); ++i) {
      const Problem& p = r.problems[i];
      j << (i ? ", " : "") << "{\"kind\": " << json_string(p.kind)
        << ", \"message\": " << json_string(p.message) << ", \"ids\": [";
      for (size_t k = 0; k < p.ids.size(); ++k) j << (k ? ", " : "") << p.ids[k];
      j << "]}";
    }
    j << "]}";
    std::cout << j.str() << '\n';
  } else {
    std::cout << file << ": " << (sound ? "valid" : "INVALID") << "\n"
              << "  bubbles " << f.num_bubbles() << ", vertices " << f.num_vertices() << ", films "
              << f.num_films() << ", box " << f.box.Lx << " x " << f.box.Ly << ", t " << f.time
              << '\n';
    if (sound) {
      std::cout << "  mean area " << s.mean_area << ", area CV " << s.area_cv << '\n'
                << "  <n> " << s.mean_sides << ", mu2 " << s.mu2 << '\n'
                << "  energy E " << s.energy << ", E/E_hex " << s.energy_ratio << '\n'
                << "  p(n):";
      for (const auto& [n, pn] : s.p) std::cout << ' ' << n << ':' << pn;
      std::cout << '\n';
    }
    for (const Problem& p : r.problems) std::cout << "  problem " << p.kind << ": " << p.message << '\n';
    if (r.problems_total > static_cast<int64_t>(r.problems.size()))
      std::cout << "  ... " << r.problems_total - static_cast<int64_t>(r.problems.size())
                << " more problems not listed\n";
  }
  return sound ? kOk : kInvalid;
}

}  // namespace froth::cli

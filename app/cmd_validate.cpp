#include <iostream>

#include "app/cli.hpp"
#include "app/json.hpp"
#include "app/report.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/shear.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {

Json report_json(const std::string& file, const Froth& f, const ValidationReport& r, const FrothStats& s) {
  const bool sound = r.valid();
  Json j = {{"file", file},  {"valid", sound}, {"bubbles", f.num_bubbles()}, {"vertices", f.num_vertices()},
            {"films", f.num_films()}, {"time", f.time}, {"Lx", f.box.Lx}, {"Ly", f.box.Ly},
            {"tilt", f.box.tilt}, {"strain", f.strain}};
  if (sound) {
    j["mean_sides"] = s.mean_sides;
    j["mu2"] = s.mu2;
    j["mean_area"] = s.mean_area;
    j["area_cv"] = s.area_cv;
    j["energy"] = s.energy;
    j["energy_ratio"] = s.energy_ratio;
    Json& p = j["p"] = Json::object();
    for (const auto& [n, pn] : s.p) p[std::to_string(n)] = pn;
    // The stress tensor (sigma = 1, like the energy): MODEL.md §8.
    const Stress st = froth_stress(f);
    j["stress_xy"] = st.xy();
    j["n1"] = st.n1();
    j["stress_film_trace"] = st.film_trace();
    j["pressure_part"] = st.pressure;
  } else {
    for (const char* key : {"mean_sides", "mu2", "mean_area", "area_cv", "energy", "energy_ratio", "p", "stress_xy", "n1",
                            "stress_film_trace", "pressure_part"})
      j[key] = nullptr;
  }
  j["problems_total"] = r.problems_total;
  Json problems = Json::array();
  for (const Problem& p : r.problems) problems.push_back({{"kind", p.kind}, {"message", p.message}, {"ids", p.ids}});
  j["problems"] = problems;
  return j;
}

int cmd_validate(const std::vector<std::string>& args) {
  std::string file;
  po::options_description o("validate options");
  o.add_options()
      ("file", po::value<std::string>(&file)->required(), "froth snapshot (HDF5)")
      ("json", "print one JSON object instead of text")
      ("help,h", "this help");
  po::variables_map vm;
  if (!parse(args, o, {{"file", 1}}, vm,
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
    std::cout << json_text(report_json(file, f, r, s), /*indent=*/-1) << '\n';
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

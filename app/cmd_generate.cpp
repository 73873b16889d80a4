#include <iostream>

#include "app/cli.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/generate.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {

int cmd_generate(const std::vector<std::string>& args) {
  GenerateParams p;
  std::string out, lattice = "random";
  long long bubbles = 0, seed = 1;
  po::options_description o("generate options");
  o.add_options()
      ("bubbles,n", po::value<long long>(&bubbles)->required(), "number of bubbles N0 (required)")
      ("mean-area", po::value<double>(&p.mean_area)->default_value(1e3),
       "mean bubble area A0; the box side is sqrt(N0*A0)")
      ("seed", po::value<long long>(&seed)->default_value(1), "random seed (>= 0)")
      ("pressure", po::value<double>(&p.pressure)->default_value(1.0),
       "initial pressure P0: bubble b gets gas P0*A_b")
      ("lloyd", po::value<int>(&p.lloyd)->default_value(0),
       "Lloyd (centroidal Voronoi) iterations, making the froth less disordered")
      ("lattice", po::value<std::string>(&lattice)->default_value("random"),
       "random: Voronoi froth of uniform random points in a square box; hex: regular "
       "hexagonal froth of nx*ny bubbles (ny even >= 4, nx >= 3) in a box that fits it")
      ("output,o", po::value<std::string>(&out)->required(), "output snapshot (HDF5)")
      ("force", "overwrite the output file if it exists")
      ("help,h", "this help");
  po::variables_map vm;
  if (!parse(args, o, {}, vm,
             "usage: froth generate --bubbles N0 [--mean-area A0] [--seed S] [--pressure P0]\n"
             "                      [--lloyd K] [--lattice random|hex] -o FILE\n"
             "Makes a froth with straight films, checks it with validate, writes a snapshot."))
    return kOk;
  p.lattice = parse_lattice(lattice, "--lattice");
  p.bubbles = bubbles;
  // As in a scene: -1 is refused, not read as 2^64 - 1.
  if (seed < 0) throw InputError("--seed must be >= 0 (got " + std::to_string(seed) + ")");
  p.seed = static_cast<uint64_t>(seed);
  refuse_overwrite(out, vm.count("force") > 0);
  const Froth f = generate_froth(p);
  const ValidationReport r = validate(f);
  if (!r.valid()) {
    std::cerr << "froth generate: the generated froth is not valid; nothing written\n";
    for (const Problem& pr : r.problems) std::cerr << "  " << pr.kind << ": " << pr.message << '\n';
    return kInvalid;
  }
  write_snapshot(f, out);
  const FrothStats s = froth_stats(f);
  std::cout << "wrote " << out << ": " << s.bubbles << " bubbles, box " << f.box.Lx << " x "
            << f.box.Ly << ", mu2 " << s.mu2 << ", E/E_hex " << s.energy_ratio << '\n';
  return kOk;
}

}  // namespace froth::cli

// froth shear: quasi-static simple shear of a froth (MODEL.md §8, dynamics/run/quasistatic.hpp)
// into a directory: shear.csv (one row per increment, at mechanical equilibrium), snapshots at
// chosen strains and final.h5.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/cli.hpp"
#include "app/run_dir.hpp"
#include "app/scene.hpp"
#include "dynamics/run/quasistatic.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {
namespace {

namespace fs = std::filesystem;

// Rows to shear.csv as they come (flushed: an interrupted shear keeps what it reached), the
// snapshots at the requested strains, and a line per increment on the terminal.
class ShearFiles : public ShearObserver {
 public:
  ShearFiles(const fs::path& dir, std::vector<std::pair<double, std::string>> at) : dir_(dir), at_(std::move(at)) {
    csv_.open(dir / run_file::kShear, std::ios::trunc);
    if (!csv_) throw_write_error((dir / run_file::kShear).string(), errno, "create");
    csv_ << ShearCsv::schema().header() << '\n';
  }
  void row(const ShearRow& r, const Froth& f) override {
    using C = ShearCsv;
    CsvRow row(C::schema());
    row[C::strain] = csv_number(r.strain);
    row[C::energy] = csv_number(r.energy);
    row[C::energy_ratio] = csv_number(r.energy_ratio);
    row[C::stress_xy] = csv_number(r.stress_xy);
    row[C::n1] = csv_number(r.n1);
    row[C::t1] = std::to_string(r.t1);
    row[C::relax_steps] = std::to_string(r.relax_steps);
    csv_ << row.text() << '\n' << std::flush;
    if (!csv_) throw_write_error((dir_ / run_file::kShear).string(), errno);
    // The first row at or past each requested strain (one increment's rounding allowed).
    while (next_ < at_.size() && r.strain >= at_[next_].first - 1e-12) {
      write_snapshot(f, (dir_ / ("strain_" + at_[next_].second + ".h5")).string());
      ++next_;
    }
    ++rows_;
    std::printf("strain %.6g  E/E0 %.9g  stress_xy %.6g  T1s %lld  (%lld steps)\n", r.strain, r.energy_ratio,
                r.stress_xy, static_cast<long long>(r.t1), static_cast<long long>(r.relax_steps));
    std::fflush(stdout);
  }
  int64_t rows() const { return rows_; }

 private:
  fs::path dir_;
  std::vector<std::pair<double, std::string>> at_;  // strain, as the user wrote it
  size_t next_ = 0;
  int64_t rows_ = 0;
  std::ofstream csv_;
};

// The strains of --snapshots with their text (the files' names).
std::vector<std::pair<double, std::string>> parse_strains(const std::string& text) {
  std::vector<std::pair<double, std::string>> v;
  size_t a = 0;
  while (a <= text.size() && !text.empty()) {
    const size_t b = std::min(text.find(',', a), text.size());
    std::string item = text.substr(a, b - a);
    item.erase(0, item.find_first_not_of(" \t"));
    size_t used = 0;
    double x = NAN;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
    }
    if (!std::isfinite(x) || used == 0 || item.find_first_not_of(" \t", used) != std::string::npos)
      throw InputError("--snapshots takes strains separated by commas, not '" + item + "'");
    if (!v.empty() && x <= v.back().first) throw InputError("--snapshots must be increasing");
    v.emplace_back(x, item.substr(0, used));
    a = b + 1;
  }
  return v;
}

}  // namespace

int cmd_shear(const std::vector<std::string>& args) {
  std::string file, out, scene_file, snapshots;
  std::vector<std::string> sets;
  QuasiStaticParams q;
  po::options_description o("shear options");
  o.add_options()
      ("file", po::value<std::string>(&file)->required(), "froth snapshot (HDF5) to shear")
      ("to", po::value<double>(&q.to)->required(), "the strain to reach (from the froth's own)")
      ("increment", po::value<double>(&q.increment)->required(), "affine strain of each increment")
      ("output,o", po::value<std::string>(&out)->required(), "output directory")
      ("scene", po::value<std::string>(&scene_file)->default_value(""),
       "scene file for the model and the integrator ([model], [integrator]; its [froth], [stop] "
       "and [output] are not used); gas diffusion is off whatever model.D says")
      ("set", po::value<std::vector<std::string>>(&sets)->composing(), "KEY=VALUE: a scene key")
      ("force-tolerance", po::value<double>(&q.force_tolerance)->default_value(1e-8),
       "relaxed when the largest net film force on a vertex is below this times sigma")
      ("max-steps", po::value<int64_t>(&q.max_relax_steps)->default_value(2'000'000),
       "steps one relaxation may take at most")
      ("snapshots", po::value<std::string>(&snapshots)->default_value(""),
       "strains at which to write snapshots (comma-separated, increasing): strain_S.h5")
      ("force", "write into an output directory that has a shear.csv already")
      ("help,h", "this help");
  po::variables_map vm;
  if (!parse(args, o, {{"file", 1}}, vm,
             "usage: froth shear FILE.h5 --to STRAIN --increment DSTRAIN -o DIR [--scene SCENE]\n"
             "Quasi-static simple shear (MODEL.md §8): the strain applied in affine increments, each\n"
             "relaxed to mechanical equilibrium at fixed gas with topological processes. Writes\n"
             "DIR/shear.csv (strain, energy, energy_ratio = E/E_0, stress_xy, n1, t1, relax_steps),\n"
             "DIR/strain_S.h5 at the --snapshots strains and DIR/final.h5."))
    return kOk;
  check_quasi_static_params(q);
  const std::vector<std::pair<double, std::string>> at = parse_strains(snapshots);
  const Scene scene = load_scene(scene_file, sets, /*check_input=*/false);
  const fs::path dir(out);
  refuse_overwrite((dir / run_file::kShear).string(), vm.count("force") > 0);
  Froth f = read_snapshot(file);
  const ValidationReport r = validate(f);
  if (!r.valid())
    throw InputError(file + " is not a valid froth: " + r.problems.front().message + " (froth validate " +
                     file + " lists the problems)");
  fs::create_directories(dir);
  ShearFiles files(dir, at);
  try {
    quasi_static_shear(f, scene.model, scene.run, q, files);
  } catch (const GeometryError&) {
    write_snapshot(f, (dir / run_file::kFailure).string());
    std::cerr << "froth shear: the froth where it failed: " << (dir / run_file::kFailure).string() << '\n';
    throw;
  }
  write_snapshot(f, (dir / run_file::kFinal).string());
  std::cout << "wrote " << (dir / run_file::kShear).string() << " (" << files.rows() << " rows) and "
            << (dir / run_file::kFinal).string() << '\n';
  return kOk;
}

}  // namespace froth::cli

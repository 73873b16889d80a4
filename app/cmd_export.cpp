#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/cli.hpp"
#include "app/run_dir.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {
namespace {

namespace fs = std::filesystem;


// A run directory as a ParaView time series in OUT: per snapshot (initial.h5, snapshots/,
// final.h5, in time order) one vtp of its bubbles and one of its films, and OUT/run.pvd
// listing them with their times (t~) as two parts.
int export_pvd(const fs::path& run, const fs::path& out, const ExportOptions& eo, bool force) {
  // A series' own files: run.pvd and fNNNNN_bubbles.vtp / fNNNNN_films.vtp. --force replaces
  // those and nothing else: a folder holding anything more (a run, its snapshots) is refused.
  auto ours = [](const fs::path& p) {
    const std::string n = p.filename().string();
    return n == "run.pvd" || (n.size() == 16 && n[0] == 'f' && n.substr(6) == "_films.vtp") ||
           (n.size() == 18 && n[0] == 'f' && n.substr(6) == "_bubbles.vtp");
  };
  if (fs::exists(out)) {
    if (!fs::is_directory(out)) throw InputError(out.string() + " exists and is not a directory");
    for (const auto& e : fs::directory_iterator(out))
      if (!ours(e.path()))
        throw InputError(out.string() + " holds " + e.path().filename().string() +
                         ", which is not part of a series froth wrote: -o another directory");
    if (!fs::is_empty(out) && !force)
      throw InputError(out.string() + " holds a series; use --force to replace it, or -o another directory");
  }
  bool scaled = false;
  const std::vector<RunFrame> frames = run_frames(run, scaled);  // all read and valid before any write
  if (fs::exists(out)) {
    std::vector<fs::path> old;
    for (const auto& e : fs::directory_iterator(out)) old.push_back(e.path());
    for (const fs::path& p : old) fs::remove(p);
  }
  fs::create_directories(out);
  std::ostringstream pvd;
  pvd.precision(17);
  pvd << "<?xml version=\"1.0\"?>\n<!-- " << run.string() << ": one frame per snapshot, time "
      << (scaled ? "t~ = t D sigma" : "t (model time)") << "; part 0 the bubbles, part 1 the films -->\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "f%05zu", k);
    const std::string bubbles = std::string(name) + "_bubbles.vtp", films = std::string(name) + "_films.vtp";
    const Froth f = read_snapshot(frames[k].file.string());
    export_vtp_bubbles(f, (out / bubbles).string(), frames[k].time, eo);
    export_vtp_films(f, (out / films).string(), frames[k].time, eo);
    pvd << "<DataSet timestep=\"" << frames[k].time << "\" part=\"0\" file=\"" << bubbles << "\"/>\n"
        << "<DataSet timestep=\"" << frames[k].time << "\" part=\"1\" file=\"" << films << "\"/>\n";
  }
  pvd << "</Collection>\n</VTKFile>\n";
  write_text_atomically((out / "run.pvd").string(), pvd.str());
  std::cout << "wrote " << (out / "run.pvd").string() << ": " << frames.size() << " frames ("
            << (scaled ? "t~ " : "t ") << frames.front().time << " to " << frames.back().time << ")\n";
  return kOk;
}

}  // namespace

int cmd_export(const std::vector<std::string>& args) {
  std::string file, format, out;
  ExportOptions eo;
  po::options_description o("export options");
  o.add_options()
      ("file", po::value<std::string>(&file)->required(), "froth snapshot (HDF5)")
      ("format,f", po::value<std::string>(&format)->required(),
       "svg (picture), vtp (ParaView), arr (CGAL Arrangement_2 text), fe (Surface Evolver); "
       "pvd (a run directory as a ParaView time series)")
      ("output,o", po::value<std::string>(&out), "output file (default: FILE with its extension replaced by the format's)")
      ("tolerance", po::value<double>(&eo.tolerance)->default_value(0.0),
       "chordal tolerance for arcs subdivided into segments (vtp, arr, fe); 0 means "
       "1e-4 * sqrt(mean area)")
      ("width", po::value<int>(&eo.svg_width)->default_value(900), "svg: pixels across the box")
      ("force", "overwrite the output file if it exists")
      ("help,h", "this help");
  po::variables_map vm;
  if (!parse(args, o, {{"file", 1}}, vm,
             "usage: froth export FILE --format svg|vtp|arr|fe [-o OUT]\n"
             "       froth export RUNDIR --format pvd [-o OUTDIR]\n"
             "Writes the froth for inspection in a browser, ParaView, CGAL or Surface Evolver;\n"
             "pvd: every snapshot of a run, one frame each (bubbles and films), and OUTDIR/run.pvd\n"
             "(default RUNDIR/paraview) that ParaView opens as one time series in t~."))
    return kOk;
  if (format != "svg" && format != "vtp" && format != "arr" && format != "fe" && format != "pvd")
    throw InputError("unknown --format '" + format + "' (choose svg, vtp, arr, fe, or pvd for a run directory)");
  if (!(eo.tolerance >= 0.0) || !std::isfinite(eo.tolerance))
    throw InputError("--tolerance must be a finite number >= 0 (0: the default)");
  if (eo.svg_width < 16) throw InputError("--width must be at least 16 pixels");
  if (format == "pvd" || std::filesystem::is_directory(file)) {
    if (format != "pvd") throw InputError(file + " is a directory: --format pvd exports a run directory");
    if (!(eo.tolerance >= 0.0)) throw InputError("--tolerance must be a finite number >= 0");
    return export_pvd(file, out.empty() ? fs::path(file) / "paraview" : fs::path(out), eo, vm.count("force") > 0);
  }
  if (out.empty()) out = std::filesystem::path(file).replace_extension(format).string();
  refuse_overwrite(out, vm.count("force") > 0);
  const Froth f = read_snapshot(file);
  // The full validation, exact predicates included. An invalid froth is exported only as a
  // picture with its problems marked (what one wants of a failure.h5), and only when its
  // network can be walked and drawn; the command then exits 1 and says so loudly.
  const ValidationReport r = validate(f);
  if (!r.valid()) {
    const Problem& first = r.problems.front();
    std::cerr << "froth export: " << file << " is NOT A VALID FROTH: " << r.problems_total
              << " problem(s), first: " << first.message << " (froth validate " << file
              << " lists them)\n";
    ValidationReport structure;
    check_structure(f, structure);
    bool drawable = structure.valid();
    for (const Problem& p : r.problems)
      drawable = drawable && p.kind != "not_finite" && p.kind != "vertex_outside" && p.kind != "box";
    if (format != "svg" || !drawable) {
      std::cerr << "froth export: nothing written"
                << (drawable ? " (--format svg draws it with the problems marked)"
                             : " (its network cannot be walked or drawn)")
                << '\n';
      return kInvalid;
    }
    export_svg(f, out, eo, &r);
    std::cerr << "froth export: wrote " << out << " with the problems marked in red\n";
    return kInvalid;
  }
  if (format == "svg") export_svg(f, out, eo);
  else if (format == "vtp") export_vtp(f, out, eo);
  else if (format == "arr") export_arr(f, out, eo);
  else export_fe(f, out, eo);
  std::cout << "wrote " << out << '\n';
  return kOk;
}

}  // namespace froth::cli

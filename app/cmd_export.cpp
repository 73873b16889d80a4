#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/cli.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/export.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {

int cmd_export(const std::vector<std::string>& args) {
  std::string file, format, out;
  ExportOptions eo;
  po::options_description o("export options");
  o.add_options()
      ("file", po::value<std::string>(&file)->required(), "froth snapshot (HDF5)")
      ("format,f", po::value<std::string>(&format)->required(),
       "svg (picture), vtp (ParaView), arr (CGAL Arrangement_2 text), fe (Surface Evolver)")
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
             "Writes the froth for inspection in a browser, ParaView, CGAL or Surface Evolver."))
    return kOk;
  if (format != "svg" && format != "vtp" && format != "arr" && format != "fe")
    throw InputError("unknown --format '" + format + "' (choose svg, vtp, arr or fe)");
  if (!(eo.tolerance >= 0.0) || !std::isfinite(eo.tolerance))
    throw InputError("--tolerance must be a finite number >= 0 (0: the default)");
  if (eo.svg_width < 16) throw InputError("--width must be at least 16 pixels");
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

// froth's Python module (pybind11): the froth as numpy arrays, generate/load/save/validate,
// and froth's commands, each as the program runs it. The pure-Python package around it
// (python/froth/__init__.py) adds Run and analyze on top of command().
//
// Arrays that are froth's own storage (positions, curvatures, gas, ids) are read-only numpy
// views that keep the froth alive; the rest are computed on each call. Every error froth
// reports becomes a Python exception with the same message: InputError (a ValueError) for
// unusable input, ResourceError (an OSError) for the machine's, FrothError (a RuntimeError)
// for an invalid froth or a failed computation; no memory is MemoryError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "app/cli.hpp"
#include "app/json.hpp"
#include "app/report.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/froth.hpp"
#include "geometry/generate.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"
#include "geometry/version.hpp"

namespace py = pybind11;
using froth::Froth;

namespace {

// A read-only view of v, owned by the Python object `owner` (a Froth).
template <class T>
py::array_t<T> view(const std::vector<T>& v, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <class T>
py::array_t<T> column(py::ssize_t n) {
  return py::array_t<T>({n});
}

py::array_t<double> pairs(py::ssize_t n) { return py::array_t<double>({n, py::ssize_t{2}}); }

// JSON (nlohmann) to Python objects, through Python's json module (the same text froth writes).
py::object to_python(const froth::cli::Json& j) {
  return py::module_::import("json").attr("loads")(froth::cli::json_text(j, -1));
}

py::dict report(const Froth& f) {
  const froth::ValidationReport r = froth::validate(f);
  froth::FrothStats s;
  if (r.valid()) s = froth::froth_stats(f);
  return to_python(froth::cli::report_json("", f, r, s));
}

// The bubble on each side of every film, and its ends.
py::dict films(const Froth& f) {
  const py::ssize_t n = f.num_films();
  auto tail = column<int32_t>(n), head = column<int32_t>(n), left = column<int32_t>(n), right = column<int32_t>(n);
  auto chord = column<double>(n), length = column<double>(n);
  auto t = tail.mutable_unchecked<1>(), h = head.mutable_unchecked<1>(), l = left.mutable_unchecked<1>(),
       r = right.mutable_unchecked<1>();
  auto c = chord.mutable_unchecked<1>(), s = length.mutable_unchecked<1>();
  for (int32_t e = 0; e < f.num_films(); ++e) {
    t(e) = f.he_origin[2 * e];
    h(e) = f.he_origin[2 * e + 1];
    l(e) = f.he_bubble[2 * e];
    r(e) = f.he_bubble[2 * e + 1];
    const froth::ArcGeometry g = f.arc(2 * e);
    c(e) = g.d;
    s(e) = g.s;
  }
  py::dict d;
  d["tail"] = tail;
  d["head"] = head;
  d["left"] = left;
  d["right"] = right;
  d["chord"] = chord;
  d["length"] = length;
  return d;
}

py::dict bubbles(const Froth& f, py::handle self) {
  const py::ssize_t n = f.num_bubbles();
  auto area = column<double>(n), pressure = column<double>(n);
  auto sides = column<int32_t>(n);
  auto centroid = pairs(n);
  auto a = area.mutable_unchecked<1>(), p = pressure.mutable_unchecked<1>();
  auto k = sides.mutable_unchecked<1>();
  auto c = centroid.mutable_unchecked<2>();
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    a(b) = froth::bubble_area(f, b);
    p(b) = f.gas[b] / a(b);
    k(b) = f.sides(b);
    const froth::Vec2 m = froth::bubble_centroid(f, b);
    c(b, 0) = m.x;
    c(b, 1) = m.y;
  }
  py::dict d;
  d["id"] = view(f.bubble_id, self);
  d["gas"] = view(f.gas, self);
  d["area"] = area;
  d["pressure"] = pressure;
  d["sides"] = sides;
  d["centroid"] = centroid;
  return d;
}

// The neighbours of every bubble (indices), in the order round its boundary.
py::list neighbours(const Froth& f) {
  py::list out;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    std::vector<int32_t> nb;
    int32_t h = f.bubble_he[b];
    do {
      nb.push_back(f.he_bubble[h ^ 1]);
      h = f.he_next[h];
    } while (h != f.bubble_he[b] && nb.size() <= static_cast<size_t>(f.num_halfedges()));
    out.append(py::array_t<int32_t>(static_cast<py::ssize_t>(nb.size()), nb.data()));
  }
  return out;
}

froth::Froth generate(int64_t bubbles, uint64_t seed, int lloyd, const std::string& lattice, double mean_area,
                      double pressure) {
  froth::GenerateParams p;
  p.bubbles = bubbles;
  p.seed = seed;
  p.lloyd = lloyd;
  p.lattice = froth::parse_lattice(lattice, "lattice");
  p.mean_area = mean_area;
  p.pressure = pressure;
  return froth::generate_froth(p);
}

// froth's sub-command args[0] with the rest as its arguments, as the program runs it, except
// that its errors are raised (InputError, ResourceError, FrothError) instead of printed. The
// exit status otherwise: 0, or 1 (an invalid froth, a failed run), 3 (interrupted).
// One command at a time in a process (a run or ensemble sets and restores the process's
// SIGINT/SIGTERM handlers); an ensemble runs in the froth program this module was built with
// (it starts its samples as copies of the running program, which here is Python).
int command(const std::vector<std::string>& args) {
  if (args.empty()) throw froth::InputError("command: no sub-command given");
  const std::string& cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  namespace cli = froth::cli;
  py::gil_scoped_release free;  // a run takes minutes: other Python threads go on
  static std::mutex one_at_a_time;
  const std::lock_guard<std::mutex> lock(one_at_a_time);
  if (cmd == "ensemble") {
    std::vector<std::string> argv = {FROTH_PROGRAM};
    argv.insert(argv.end(), args.begin(), args.end());
    const int status = cli::run_program(argv);
    if (status < 0) throw froth::ResourceError(std::string("command: cannot run ") + FROTH_PROGRAM);
    if (status == cli::kBadInput) throw froth::InputError("ensemble: refused its input (its message is above)");
    return status;
  }
  if (const cli::Command c = cli::find_command(cmd)) return c(rest);
  throw froth::InputError("command: unknown command '" + cmd + "'");
}

}  // namespace

PYBIND11_MODULE(_froth, m) {
  m.doc() = "froth: two-dimensional dry soap froths (the C++ engine)";
  m.attr("__version__") = froth::version();
  m.attr("version") = froth::version_text();
  // Translators are tried last registered first: the most derived error last.
  py::register_exception<froth::Error>(m, "FrothError", PyExc_RuntimeError);
  py::register_exception<froth::ResourceError>(m, "ResourceError", PyExc_OSError);
  py::register_exception<froth::InputError>(m, "InputError", PyExc_ValueError);
  // The errors dispatch.cpp maps for the program, mapped the same way: a path that is missing
  // or unreadable is the user's (InputError), a full disk or an I/O error the machine's
  // (ResourceError), as is a failed system call; no memory is Python's MemoryError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::filesystem::filesystem_error& e) {
      const char* kind = froth::machine_error(e.code().value()) ? "ResourceError" : "InputError";
      PyErr_SetString(py::module_::import("froth._froth").attr(kind).ptr(), e.what());
    } catch (const std::system_error& e) {
      PyErr_SetString(py::module_::import("froth._froth").attr("ResourceError").ptr(), e.what());
    }
  });
  // As the program does (main.cpp): a write past a file size limit fails with EFBIG, a
  // ResourceError, instead of killing the interpreter.
  std::signal(SIGXFSZ, SIG_IGN);

  py::class_<Froth>(m, "Froth", "A periodic two-dimensional froth: vertices, circular-arc films, bubbles.")
      .def_property_readonly("num_bubbles", &Froth::num_bubbles)
      .def_property_readonly("num_vertices", &Froth::num_vertices)
      .def_property_readonly("num_films", &Froth::num_films)
      .def_property_readonly("time", [](const Froth& f) { return f.time; }, "model time t")
      .def_property_readonly("strain", [](const Froth& f) { return f.strain; }, "shear strain applied so far")
      .def_property_readonly("box", [](const Froth& f) { return py::make_tuple(f.box.Lx, f.box.Ly, f.box.tilt); },
                             "(Lx, Ly, tilt): the periods (Lx, 0) and (tilt, Ly)")
      .def_property_readonly("meta", [](const Froth& f) { return f.meta; }, "how the froth was made (key -> text)")
      .def_property_readonly("x", [](py::object self) { return view(self.cast<const Froth&>().x, self); },
                             "vertex x, a read-only view of the froth's own array")
      .def_property_readonly("y", [](py::object self) { return view(self.cast<const Froth&>().y, self); },
                             "vertex y, a read-only view")
      .def_property_readonly("kappa", [](py::object self) { return view(self.cast<const Froth&>().kappa, self); },
                             "film curvature, signed (positive: bulging to the right of tail -> head), a view")
      .def(
          "vertices",
          [](const Froth& f) {
            auto a = pairs(f.num_vertices());
            auto v = a.mutable_unchecked<2>();
            for (int32_t i = 0; i < f.num_vertices(); ++i) {
              v(i, 0) = f.x[i];
              v(i, 1) = f.y[i];
            }
            return a;
          },
          "vertex positions, shape (V, 2) (a copy)")
      .def("films", &films,
           "per film: tail, head (vertex indices), left, right (bubble indices), chord and arc length")
      .def("bubbles", [](py::object self) { return bubbles(self.cast<const Froth&>(), self); },
           "per bubble: id (stable), gas, area, pressure = gas / area, sides, centroid (B, 2)")
      .def("neighbours", &neighbours, "per bubble, the indices of its neighbours round its boundary")
      .def("validate", &report,
           "the report of froth validate --json as a dict: valid, problems (kind, message, ids), statistics")
      .def(
          "stats",
          [](const Froth& f) {
            py::dict r = report(f);
            if (!r["valid"].cast<bool>())
              throw froth::GeometryError("stats: the froth is not valid: " +
                                         r["problems"].cast<py::list>()[0]["message"].cast<std::string>());
            for (const char* k : {"file", "valid", "problems", "problems_total"}) r.attr("pop")(k);
            return r;
          },
          "the statistics of froth validate --json (a valid froth only): mu2, p(n), energy, stress, ...")
      .def("save", [](const Froth& f, const std::string& path) { froth::write_snapshot(f, path); }, py::arg("path"),
           "writes the froth as an HDF5 snapshot");

  m.def("generate", &generate, py::arg("bubbles"), py::arg("seed") = 1, py::arg("lloyd") = 0,
        py::arg("lattice") = "random", py::arg("mean_area") = 1e3, py::arg("pressure") = 1.0,
        "a random periodic Voronoi froth (or lattice='hex'), as froth generate makes it");
  m.def("load", [](const std::string& path) { return froth::read_snapshot(path); }, py::arg("path"),
        "reads a snapshot (HDF5) written by froth or by Froth.save");
  m.def("command", &command, py::arg("args"),
        "runs froth's sub-command args[0] with the rest as its arguments; errors are raised");
}

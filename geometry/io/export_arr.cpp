// The .arr export: the froth cut open along the box edges as CGAL's Segment_arrangement
// (exact/arrangement_cgal.hpp), written with CGAL's own arrangement I/O so that a CGAL program
// reads it back with operator>>.
#include <CGAL/IO/Arr_iostream.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <string>

#include "geometry/errors.hpp"
#include "geometry/exact/arrangement_cgal.hpp"
#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"

namespace froth {

namespace {

// What this process could still get, in bytes: the kernel's MemAvailable, less if an
// address-space limit (ulimit -v) leaves less; -1 if neither is known.
double available_memory() {
  double have = -1.0;
  {
    std::ifstream in("/proc/meminfo");
    std::string key, unit;
    double kb = 0.0;
    while (in >> key >> kb >> unit)
      if (key == "MemAvailable:") {
        have = kb * 1024.0;
        break;
      }
  }
  rlimit lim{};
  if (getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
    double pages = 0.0;
    std::ifstream statm("/proc/self/statm");
    statm >> pages;  // the address space in use
    const double left = static_cast<double>(lim.rlim_cur) - pages * static_cast<double>(sysconf(_SC_PAGESIZE));
    have = have < 0.0 ? left : std::min(have, left);
  }
  return have;
}

}  // namespace

void export_arr(const Froth& f, const std::string& path, const ExportOptions& opt) {
  const double tol = chordal_tolerance(f, opt);
  // CGAL's exact arrangement takes about 1.5 kB per segment (measured: 790883 segments of a
  // froth of 2e4 bubbles, 1.19 GB resident). A froth of 1e6 bubbles at the default tolerance
  // has about 4e7 and would need 56 GB: the kernel's OOM killer ended that export after 11
  // minutes at 24 GB. Refuse at once what cannot fit, saying what would.
  int64_t segments = 4;
  for (int32_t e = 0; e < f.num_films(); ++e) segments += arc_pieces(f.arc(2 * e), tol);
  const double need = 1.4e3 * static_cast<double>(segments), have = available_memory();
  if (have >= 0.0 && need > have) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "the arrangement of %lld segments (films subdivided to the chordal tolerance %.3g) needs "
                  "about %.1f GB of memory, and %.1f GB are available: raise --tolerance (a curved film's "
                  "pieces go as 1/sqrt(tolerance)), or export a smaller froth",
                  static_cast<long long>(segments), tol, need / 1e9, have / 1e9);
    throw ResourceError(msg);
  }
  Segment_arrangement arr;
  build_segment_arrangement(f, tol, arr);
  write_atomically(path, [&](const std::string& tmp) {
    errno = 0;
    std::ofstream out(tmp);
    if (!out) throw_write_error(path, errno);
    out << arr;
    out.close();
    if (!out) throw_write_error(path, errno);
  });
}

}  // namespace froth

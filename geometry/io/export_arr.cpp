// The .arr export: the froth cut open along the box edges as CGAL's Segment_arrangement
// (exact/arrangement_cgal.hpp), written with CGAL's own arrangement I/O so that a CGAL program
// reads it back with operator>>.
#include <CGAL/IO/Arr_iostream.h>

#include <cerrno>
#include <fstream>

#include "geometry/errors.hpp"
#include "geometry/exact/arrangement_cgal.hpp"
#include "geometry/io/atomic_file.hpp"
#include "geometry/io/export.hpp"

namespace froth {

void export_arr(const Froth& f, const std::string& path, const ExportOptions& opt) {
  Segment_arrangement arr;
  build_segment_arrangement(f, chordal_tolerance(f, opt), arr);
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

// The froth as a CGAL arrangement, behind plain types (CGAL users who want the Arrangement_2
// object itself include geometry/exact/arrangement_cgal.hpp).
#pragma once

#include <cstdint>

#include "geometry/froth.hpp"

namespace froth {

// Facts about the exact circle-segment arrangement of a froth (see arrangement_cgal.hpp).
struct ArrangementSummary {
  int64_t vertices = 0, edges = 0, faces = 0;
  bool valid = false;          // CGAL's is_valid()
  int64_t stray_vertices = 0;  // vertices where films meet away from a froth vertex (crossings)
};

ArrangementSummary circle_segment_arrangement_summary(const Froth& f);

}  // namespace froth

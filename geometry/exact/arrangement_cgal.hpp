// Opt-in CGAL interface for CGAL users: the froth's films as an exact Arrangement_2.
// No other froth header includes this one.
//
// Circle_arrangement uses Arr_circle_segment_traits_2 over exact rationals: every straight film
// is a segment between its vertices and every curved film the circular arc through its two
// vertices and its midpoint (three rational points, the doubles of the froth taken exactly).
// Films are drawn from their tail's position in the box; a film that leaves the box is also
// inserted once more for every periodic image of it that reaches into the box, so the box is
// fully covered. Froth vertices have degree <= 3 in it; any other vertex of degree != 2 is a
// place where films cross.
//
// Segment_arrangement (used for the .arr export) holds the froth cut open along the box edges:
// arcs subdivided into rational segments, every piece translated into [0,Lx] x [0,Ly], plus the
// four box edges.
#pragma once

#include <CGAL/Arr_circle_segment_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Cartesian.h>
#include <CGAL/Exact_rational.h>

#include "geometry/froth.hpp"

namespace froth {

using Rational_kernel = CGAL::Cartesian<CGAL::Exact_rational>;
using Circle_traits = CGAL::Arr_circle_segment_traits_2<Rational_kernel>;
using Circle_arrangement = CGAL::Arrangement_2<Circle_traits>;
using Segment_traits = CGAL::Arr_segment_traits_2<Rational_kernel>;
using Segment_arrangement = CGAL::Arrangement_2<Segment_traits>;

void build_circle_segment_arrangement(const Froth& f, Circle_arrangement& arr);
void build_segment_arrangement(const Froth& f, double tolerance, Segment_arrangement& arr);

}  // namespace froth

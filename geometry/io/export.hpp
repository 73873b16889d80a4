// Exports of a froth for inspection in other tools. Every file is written atomically.
//  - SVG: films as true circular arcs, bubbles filled by side number with a legend, the box.
//  - VTK XML PolyData (.vtp) for ParaView: films as polylines, bubbles as polygons.
//  - Surface Evolver string-model datafile on a torus (.fe).
//  - CGAL Arrangement_2 text file (.arr): the froth cut open along the box edges, exact
//    rational segments (arrangement.hpp / export_arr.cpp).
#pragma once

#include <string>

#include "geometry/froth.hpp"

namespace froth {

struct ExportOptions {
  double tolerance = 0.0;  // chordal tolerance for subdividing arcs; 0 = 1e-4 sqrt(<A>)
  int svg_width = 900;     // pixels across the box
  std::string svg_caption;  // svg: a bold line above the legend (froth movie: "t~ = ...")
};

// Resolves tolerance = 0 to its default for this froth.
double chordal_tolerance(const Froth& f, const ExportOptions& opt);

struct ValidationReport;

// With `problems` (a report of validate on f, whose structure must be sound: check_structure
// found nothing and every coordinate is finite), the picture marks them in red: films named
// by a problem drawn over thick, vertices circled, bubbles outlined, and a banner saying the
// froth is invalid with the first messages.
void export_svg(const Froth& f, const std::string& path, const ExportOptions& opt = {},
                const ValidationReport* problems = nullptr);
void export_vtp(const Froth& f, const std::string& path, const ExportOptions& opt = {});
// One frame of a ParaView time series (export_pvd in app/): the bubbles alone, as polygons
// each shifted by a period so that its centroid lies in the box (cell data sides, area,
// pressure, bubble_id, crosses_edge: 1 for a polygon that reaches out of the box), or the
// films alone, as polylines from their tails in the box (film, curvature, length, and the
// stable ids of the bubbles on their left and right). Both carry `time` as field data
// TimeValue.
void export_vtp_bubbles(const Froth& f, const std::string& path, double time, const ExportOptions& opt = {});
void export_vtp_films(const Froth& f, const std::string& path, double time, const ExportOptions& opt = {});
void export_fe(const Froth& f, const std::string& path, const ExportOptions& opt = {});
void export_arr(const Froth& f, const std::string& path, const ExportOptions& opt = {});

}  // namespace froth

// What a topological process was and which repair rule made it valid, as the event log
// (events.csv) names them. The names are part of the file format: the log's kind and repair
// columns are exactly event_kind_name() and repair_text().
#pragma once

#include <cstdint>
#include <string>

namespace froth {

enum class EventKind : uint8_t {
  T1,          // a film below rc swapped (MODEL.md §4)
  T1Reverted,  // the forces favoured the old topology: the film was swapped back
  Contact,     // the T1 done on a contact of the two films flanking it (contact.hpp)
  Flatten,     // a contact of two films at one vertex, cleared by flattening them
  T2,          // a bubble below 10 rc^2 vanished
  T1Blocked,   // model.t1 = microscopic: a macroscopic T1 resolved back to the old topology
};

// "T1", "T1_reverted", "contact", "flatten", "T2", "T1_blocked".
const char* event_kind_name(EventKind k);

// The repair rules of a resolution (topology.hpp), in the order the log writes them:
// short_film, other_split, walls_xS (the films next to the T1 with their curvature scaled by
// S), triangle_first (once for every neighbouring triangle that vanished first),
// triangle_pair (a triangle that vanished with the triangle beside it). A flatten event has
// only its scale, written xS.
struct Repair {
  bool short_film = false;
  bool other_split = false;
  double scale = 1.0;  // 1: curvatures untouched
  int triangle_first = 0;
  bool triangle_pair = false;  // T2: one of two adjacent triangles that vanished together
  bool at_vertex = false;      // T2: a triangle merged at one of its vertices, not its centroid
  bool any() const {
    return short_film || other_split || scale != 1.0 || triangle_first > 0 || triangle_pair || at_vertex;
  }
};

// The log's repair column: empty for no repair.
std::string repair_text(EventKind k, const Repair& r);

}  // namespace froth

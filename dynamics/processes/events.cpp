#include "dynamics/processes/events.hpp"

#include <cstdio>

namespace froth {

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::T1: return "T1";
    case EventKind::T1Reverted: return "T1_reverted";
    case EventKind::Contact: return "contact";
    case EventKind::Flatten: return "flatten";
    case EventKind::T2: return "T2";
    case EventKind::T1Blocked: return "T1_blocked";
  }
  return "?";
}

std::string repair_text(EventKind k, const Repair& r) {
  char scale[32];
  std::snprintf(scale, sizeof scale, "x%g", r.scale);
  if (k == EventKind::Flatten) return scale;
  std::string s;
  auto add = [&s](const std::string& part) { s += (s.empty() ? "" : "+") + part; };
  if (r.short_film) add("short_film");
  if (r.other_split) add("other_split");
  if (r.scale != 1.0) add(std::string("walls_") + scale);
  for (int i = 0; i < r.triangle_first; ++i) add("triangle_first");
  if (r.triangle_pair) add("triangle_pair");
  if (r.at_vertex) add("at_vertex");
  return s;
}

}  // namespace froth

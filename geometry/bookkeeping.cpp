#include "geometry/bookkeeping.hpp"

#include <algorithm>
#include <map>

namespace froth {
namespace {

std::string changes(const EventSides& ev) {
  std::string s = ev.kind + " changed the sides by ";
  for (size_t i = 0; i < ev.bubbles.size() && i < ev.before.size() && i < ev.after.size(); ++i)
    s += (i ? ", " : "") + std::to_string(ev.bubbles[i]) + ": " + std::to_string(ev.before[i]) + " -> " +
         std::to_string(ev.after[i]);
  return s;
}

// The total change of the neighbours (each once) of a group of vanishing bubbles whose
// events are evs; the first bubble of each event vanishes.
bool t2_group(const std::vector<const EventSides*>& evs, int sides, int total_expected, std::string& why) {
  std::map<int64_t, int32_t> change;
  std::vector<int64_t> gone;
  for (const EventSides* e : evs) gone.push_back(e->bubbles[0]);
  for (const EventSides* e : evs) {
    if (e->after[0] != 0) {
      why = changes(*e) + " (the vanishing bubble stays)";
      return false;
    }
    for (size_t i = 1; i < e->bubbles.size(); ++i) {
      if (std::find(gone.begin(), gone.end(), e->bubbles[i]) != gone.end()) continue;
      const int32_t d = e->after[i] - e->before[i];
      auto [it, fresh] = change.emplace(e->bubbles[i], d);
      if (!fresh && it->second != d) {
        why = changes(*e) + " (bubble " + std::to_string(e->bubbles[i]) + " listed twice with different changes)";
        return false;
      }
    }
  }
  int64_t total = 0;
  for (const auto& [id, d] : change) total += d;
  if (total == total_expected) return true;
  why = changes(*evs[0]) + (evs.size() > 1 ? "; " + changes(*evs[1]) : std::string()) + " (the neighbours of a " +
        std::to_string(sides) + "-sided " + (evs.size() > 1 ? "pair of triangles" : "T2") + " change by " +
        std::to_string(total_expected) + " in total, here " + std::to_string(total) + ")";
  return false;
}

std::string check_one(const EventSides& ev) {
  const size_t n = ev.bubbles.size();
  if (n == 0 || ev.before.size() != n || ev.after.size() != n)
    return ev.kind + ": the side numbers are not one per bubble";
  std::vector<int32_t> d(n);
  for (size_t i = 0; i < n; ++i) d[i] = ev.after[i] - ev.before[i];
  if (ev.kind == "T1" || ev.kind == "contact") {
    if (n == 4 && d[0] == -1 && d[1] == -1 && d[2] == 1 && d[3] == 1) return "";
    return changes(ev) + " (a T1: -1, -1, +1, +1)";
  }
  if (ev.kind == "T1_reverted" || ev.kind == "T1_blocked" || ev.kind == "flatten") {
    if (std::all_of(d.begin(), d.end(), [](int32_t x) { return x == 0; })) return "";
    return changes(ev) + " (none change)";
  }
  if (ev.kind == "T2") {
    std::string why;
    return t2_group({&ev}, ev.before[0], ev.before[0] - 6, why) ? "" : why;
  }
  return ev.kind + ": not a kind of process";
}

}  // namespace

SideFlux side_flux(const EventSides& ev) {
  SideFlux f;
  std::vector<int64_t> seen;
  for (size_t i = 0; i < ev.bubbles.size() && i < ev.before.size() && i < ev.after.size(); ++i) {
    if (ev.after[i] == 0) continue;  // vanished
    if (std::find(seen.begin(), seen.end(), ev.bubbles[i]) != seen.end()) continue;
    seen.push_back(ev.bubbles[i]);
    const int32_t d = ev.after[i] - ev.before[i];
    (d > 0 ? f.gained : f.lost) += d > 0 ? d : -d;
  }
  return f;
}

std::string SideBookkeeping::add(const EventSides& ev) {
  if (!pending_.empty()) {
    if (!(ev.kind == "T2" && ev.triangle_pair)) {
      const std::string left = finish(), here = add(ev);
      return left.empty() ? here : left;
    }
    const EventSides a = pending_.front(), b = ev;
    pending_.clear();
    ++checked_;
    for (const EventSides* e : {&a, &b})
      if (e->bubbles.empty() || e->before.size() != e->bubbles.size() || e->after.size() != e->bubbles.size())
        return "T2: the side numbers are not one per bubble";
    // The union of the two triangles: their sides less the film they share, twice; only
    // their two far corners carry films away from it (geometry/edit: the lens's end films
    // join), so its neighbours lose all its sides and two more.
    int shared = 0;
    for (size_t i = 1; i < a.bubbles.size(); ++i) shared += a.bubbles[i] == b.bubbles[0];
    const int sides = a.before[0] + b.before[0] - 2 * shared;
    std::string why;
    return t2_group({&a, &b}, sides, -sides - 2, why) ? "" : why;
  }
  if (ev.kind == "T2" && ev.triangle_pair) {
    pending_.push_back(ev);
    return "";
  }
  ++checked_;
  return check_one(ev);
}

std::string SideBookkeeping::finish() {
  if (pending_.empty()) return "";
  pending_.clear();
  return "T2: a triangle_pair event without the triangle that vanished with it";
}

}  // namespace froth

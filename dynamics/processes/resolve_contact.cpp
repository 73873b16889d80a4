#include "dynamics/processes/resolve_contact.hpp"

#include <algorithm>
#include <array>

#include "dynamics/processes/triggers.hpp"
#include "geometry/validate.hpp"

namespace froth {

bool contact_has_process(const Contact& c) { return c.adjacent || c.between >= 0; }

bool flatten(Froth& f, TopologyEngine& topo, const Contact& c, std::vector<TopoEvent>& events,
             std::string& why) {
  const double k0[2] = {f.kappa[c.film_a], f.kappa[c.film_b]};
  const int32_t films[2] = {c.film_a, c.film_b};
  std::vector<int32_t> ends;
  for (int32_t e : films) {
    ends.push_back(f.he_origin[2 * e]);
    ends.push_back(f.he_origin[2 * e + 1]);
  }
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  TopoEvent ev;
  ev.kind = EventKind::Flatten;
  add_event_bubble(f, ev, c.bubble);
  for (int32_t e : films)
    add_event_bubble(f, ev, f.he_bubble[2 * e] == c.bubble ? f.he_bubble[2 * e + 1] : f.he_bubble[2 * e]);
  ev.sides_after = ev.sides_before;  // a change of curvatures only
  ev.index_after = ev.index;
  // The first rung (the curvatures as they are) is the froth before the step, clear of the
  // contact: flattening starts one rung down.
  for (size_t k = 1; k < kCurvatureLadder.size(); ++k) {
    for (int i = 0; i < 2; ++i) f.kappa[films[i]] = kCurvatureLadder[k] * k0[i];
    ValidationReport r;
    topo.check_curvatures(f, ends, r);
    if (r.valid()) {
      ev.repair.scale = kCurvatureLadder[k];
      events.push_back(ev);
      return true;
    }
    why = r.problems.front().message;
  }
  for (int i = 0; i < 2; ++i) f.kappa[films[i]] = k0[i];
  return false;
}

bool resolve_contact(Froth& f, TopologyEngine& topo, ContactScreen& screen, const Contact& c,
                     double ell2, std::vector<TopoEvent>& events, std::string& why, bool pinch,
                     std::vector<int32_t>* changed) {
  const bool flanking = !c.adjacent && c.between >= 0;
  // model.t1 = microscopic: a contact whose T1 would be macroscopic is cleared by flattening
  // its two films instead (the run stops, saying so, if that does not clear them).
  const bool blocked = flanking && topo.t1_blocked(f, c.between, ell2);
  if (pinch && f.sides(c.bubble) == 3) {
    topo.begin_processes();
    const bool done = topo.t2(f, c.bubble, ell2, events, why);
    topo.end_processes();
    if (!done) {
      why = "contact: " + c.describe() + "; the T2 of the triangle it pinches off failed: " + why;
      return false;
    }
  } else if (flanking && !blocked) {
    const std::array<int32_t, 2> walls = {c.film_a, c.film_b};
    topo.begin_processes();
    const bool done = topo.t1(f, c.between, ell2, events, why, &walls);
    topo.end_processes();
    if (!done) {
      why = "contact: " + c.describe() + "; the T1 on film " + std::to_string(c.between) +
            " failed: " + why;
      return false;
    }
  } else {
    if (!flatten(f, topo, c, events, why)) {
      why = "contact: " + c.describe() + (blocked ? "; its T1 on film " + std::to_string(c.between) +
                                                        " would be macroscopic (model.t1 = microscopic blocks it)"
                                                  : std::string()) +
            "; no flattening of the two films clears them: " + why;
      return false;
    }
    // A change of curvatures only: the screen looks again around the films' ends.
    EditLog& ch = topo.changes();
    for (int32_t e : {c.film_a, c.film_b})
      for (int k = 0; k < 2; ++k) ch.vertices.push_back(f.he_origin[2 * e + k]);
  }
  // The screen catches up around the process (and the bubbles its update had still to check
  // when it found the contact).
  Contact left;
  const bool touching = screen.after_processes(f, topo.changes(), left);
  if (changed) changed->insert(changed->end(), topo.changes().vertices.begin(), topo.changes().vertices.end());
  topo.changes().clear();
  if (touching) {
    why = "contact: " + left.describe() + ", left after the contact " + c.describe() +
          " was handled; there is no step to take back";
    return false;
  }
  return true;
}

}  // namespace froth

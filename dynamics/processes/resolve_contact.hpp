// What a contact of two films (contact.hpp) calls for, done on the froth of the step before
// the contact (the run driver takes the step back first: that froth had no contact, so no
// process ever works on crossed films). The rules, by where the two films of the bubble touch:
//  - they flank one film e: the bubble is pinched at e, which was about to vanish in a T1;
//    the T1 is done now (a "contact" T1, TopologyEngine::t1 with the walls). Across a short
//    chain of films (up to kMaxChain) the bubble is pinched at the chain: the T1 on its
//    shortest film is done (the others follow as the walls keep touching);
//  - they share a vertex and meet again elsewhere: two circular arcs leave the vertex with a
//    corner angle smaller than the turning of their arcs (a cusp, typically right after a
//    contact T1 while the vertex is still far from 120 degrees). The curvature of the two
//    films is the variable out of step (it relaxes toward the Laplace value at rate
//    Gamma sigma whatever the corner does), so both are scaled down the curvature ladder of
//    triggers.hpp ("flatten") until the films are clear of each other; gas and chords are
//    kept, areas change by the segment areas;
//  - two films of a triangle that touch again and again, each flattening bulged back by the
//    next step (kContactsBeforePinch contacts of that bubble in a row, triggers.hpp; the run
//    driver says so with `pinch`): the triangle is pinched off and goes as its T2 (T2_3), as
//    it would for a film of it shorter than rc;
//  - anything else (a bubble pinched between two films far apart on its boundary) would need
//    a pinch-off, which froth does not model.
#pragma once

#include <string>
#include <vector>

#include "dynamics/processes/contact.hpp"
#include "dynamics/processes/topology.hpp"

namespace froth {

// Whether froth has a process for contact c (a contact T1 or a flatten).
bool contact_has_process(const Contact& c);

// The process contact c calls for, on froth f (the state before the step that made it),
// appended to `events`; the screen then catches up around it (after_processes) and the
// topology engine's change log is cleared. False with `why` set (the whole message, naming the
// contact) when the process fails or a contact is left after it: the run stops.
// `pinch`: the contact's bubble has had kContactsBeforePinch contacts in a row without a step
// (a triangle is then pinched off as its T2). `changed`, if given, receives the vertices the
// process moved or made (the engine's change log, before it is cleared).
bool resolve_contact(Froth& f, TopologyEngine& topo, ContactScreen& screen, const Contact& c,
                     double ell2, std::vector<TopoEvent>& events, std::string& why, bool pinch = false,
                     std::vector<int32_t>* changed = nullptr);

// The flatten of an adjacent contact: the two films' curvatures scaled down the ladder until
// the local check around their ends passes. Appends the Flatten event; false (curvatures
// restored) if even straight films do not clear.
bool flatten(Froth& f, TopologyEngine& topo, const Contact& c, std::vector<TopoEvent>& events,
             std::string& why);

}  // namespace froth

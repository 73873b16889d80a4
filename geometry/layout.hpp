// Memory layout of a froth: the order of its bubbles, films and vertices in the arrays.
//
// The numbering carries no physics (bubble_id is the stable name of a bubble), but it decides
// how the step's passes touch memory: the film pass writes each film's results at its
// bubbles' boundary positions and its vertices' slots, and the bubble and vertex passes read
// them back. Numbered at random, every such write is a cache miss once the froth outgrows the
// cache (at 1e5 bubbles); numbered along a space-filling curve, neighbours are near in memory.
#pragma once

#include "geometry/froth.hpp"

namespace froth {

// Renumbers f in place: bubbles along a Hilbert curve through the box (by the position of
// their first boundary vertex, on a grid of about one cell per bubble; ties by old index),
// films and vertices in the order the bubbles' boundary walks first meet them. Every film
// keeps its orientation, every vertex the cyclic order of its slots and every bubble its
// first boundary half-edge, so areas, rates and a step's arithmetic are the same for each
// element as before. Renews the topology stamp.
void order_spatially(Froth& f);

// The position of bubble b's cell on the Hilbert curve order_spatially uses (for tests).
uint64_t hilbert_index(uint32_t x, uint32_t y, int bits);

}  // namespace froth

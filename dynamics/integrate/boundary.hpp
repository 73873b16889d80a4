// The walk round one bubble's boundary, for the integrators' passes over a few bubbles (the
// rate evaluation's bubble pass streams its own layout of the boundaries instead, rates.hpp).
#pragma once

#include <cstdint>

#include "geometry/froth.hpp"

namespace froth {

// visit(k) for every half-edge k of bubble b (he_bubble[k] == b: b is on its left), from
// bubble_he[b] round the boundary by he_next.
template <class Visit>
inline void for_each_side(const Froth& f, int32_t b, Visit&& visit) {
  const int32_t start = f.bubble_he[b];
  int32_t k = start;
  do {
    visit(k);
    k = f.he_next[k];
  } while (k != start);
}

}  // namespace froth

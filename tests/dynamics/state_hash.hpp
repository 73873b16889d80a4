// A hash of everything a froth and its run state hold, for tests that compare trajectories
// bit for bit (test_determinism.cpp: one thread against two; test_golden.cpp: against a
// pinned value). FNV-1a over the bytes: the same value on every machine that computes the
// same bits.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "dynamics/run/run.hpp"
#include "geometry/froth.hpp"

namespace froth::test {

struct Hash {
  uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    const uint64_t n = v.size();
    bytes(&n, sizeof n);
    bytes(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void val(const T& v) {
    bytes(&v, sizeof v);
  }
};

// Every array and scalar of the froth (positions, curvatures, gas, the whole network with
// he_next and vertex_he, the ids, the process bookkeeping, time, box and strain) and the run state's
// step, clock, step size and counters. meta (text about how the froth was made) is left out.
inline uint64_t state_hash(const Froth& f, const RunState& s) {
  Hash h;
  h.val(f.time);
  // The box's sides, then its shear only when there is one: an untilted froth hashes as it did
  // before the box had a tilt (the pinned golden hashes stand for untilted runs).
  h.val(f.box.Lx);
  h.val(f.box.Ly);
  if (f.box.tilt != 0.0 || f.strain != 0.0) {
    h.val(f.box.tilt);
    h.val(f.strain);
  }
  h.vec(f.x);
  h.vec(f.y);
  h.vec(f.vertex_he);
  h.vec(f.he_origin);
  h.vec(f.he_next);
  h.vec(f.he_bubble);
  h.vec(f.kappa);
  h.vec(f.gas);
  h.vec(f.bubble_he);
  h.vec(f.bubble_id);
  h.val(f.next_bubble_id);
  h.vec(f.bubble_sides_at_ell);
  h.vec(f.film_fresh_until);
  h.val(s.step);
  h.val(s.t);
  h.val(s.dt);
  h.val(s.events);
  h.val(s.counts.n);
  return h.h;
}

}  // namespace froth::test

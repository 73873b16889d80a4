// The film pass of a rate evaluation (rates.hpp, pass 1): per film the chord, the arc's
// shape, its length, segment area and end tangents, and the film's trigger and failure flags.
// It is most of a step's arithmetic, so it is vectorised (Google Highway, one binary for any
// x86-64: SSE4, AVX2 or AVX-512 chosen at run time) with the scalar code kept as the reference.
// Both give the same bits: every lane does the scalar code's operations in the scalar code's
// order, without fused multiply-adds (the file is built with -ffp-contract=off), and the few
// films outside the arc series (|kappa d / 2|^2 > kArcSeriesU) take the scalar asin path.
// (Except the sign of a NaN, which IEEE 754 leaves open and compilers choose freely; a film
// with a NaN fails the step anyway.) Tested on every target: tests/dynamics/test_film_pass.cpp.
#pragma once

#include <cstdint>

#include "geometry/box.hpp"

namespace froth::film_pass {

enum : uint8_t { kShort = 1, kSmall = 2, kBeyond = 4, kBadArea = 8, kNotFinite = 16, kEnvelope = 32 };

struct Input {
  const double* x;        // vertex positions
  const double* y;
  const int32_t* origin;  // half-edge origins: film e runs from origin[2e] to origin[2e+1]
  const double* kappa;    // per film
  const float* env_center;  // contact envelopes per film, or null
  double env_width;
  double rc;                // T1 trigger length
  Box box;                  // periodic box: chords are its minimum images (Box::Lanes)
  double* chord;            // 3 doubles per film: chord x, y (origin[2e] to origin[2e+1]), segment area
  double* length;           // per film: arc length
  const int32_t* slot_he;   // vertex slot of each half-edge
  double* tangent;          // 2 doubles per vertex slot: the unit tangent into the film there
  uint8_t* flag;            // per film
};

// What a range of films adds up to: the sum of arc lengths in film order, and flag counts.
struct Result {
  double length = 0.0;
  int64_t short_films = 0, beyond = 0, not_finite = 0, envelope = 0;
};

// Films [e0, e1): the vectorised pass on the best target this machine has.
Result run(const Input& in, int32_t e0, int32_t e1);
// The same with the scalar code (the reference; also what run() does on its remainders).
Result run_scalar(const Input& in, int32_t e0, int32_t e1);

// Which code run() uses: the default picks the best SIMD target; tests and benchmarks force
// the scalar reference (false) to compare.
void set_simd(bool on);
bool simd();
// The SIMD target run() dispatches to ("AVX3", "AVX2", ...).
const char* target_name();

}  // namespace froth::film_pass

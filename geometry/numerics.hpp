// The named tolerances of the project's floating-point decisions, each once, with its unit
// and why it is the size it is. (The thresholds of the model, MODEL.md §4, are in
// dynamics/processes/triggers.hpp; this file is about arithmetic, not physics, and lives in
// geometry/ because the exact checks use the same margins as the dynamics.)
//
// "Relative to the box" means: multiplied by Box::scale(), the largest period. A vertex
// coordinate lies in [0, scale), so half an ulp of it is at most 2^-53 scale = 1.1e-16 scale.
#pragma once

namespace froth::numerics {

// Rounding of one stored coordinate, relative to the box: an update x + dt v and a wrap into
// the box each round by at most half an ulp of the box size (1.1e-16 each); 1e-15 covers both
// with room. Bounds on how far a vertex has travelled add it per step.
inline constexpr double kCoordinateRounding = 1e-15;

// Rounding of a chord (the difference of two rounded coordinates), relative to the box: two
// coordinate roundings.
inline constexpr double kChordRounding = 2.0 * kCoordinateRounding;

// Clearance below which a double-precision geometric decision (two films apart, a point
// outside a cell) is not trusted and is left to exact predicates or taken conservatively,
// relative to the box. The distances and bounds feeding such decisions carry errors of a few
// hundred ulps at most (1e-13 of the box); 1e-9 leaves a wide margin and still decides nearly
// every case in double precision.
inline constexpr double kDecisionMargin = 1e-9;

// The same for angles (radians, O(2 pi) in size): sectors of directions at a vertex must be
// apart by this much, and their gaps and widths must add up to 2 pi within it, to be decided
// without exact predicates.
inline constexpr double kAngleMargin = 1e-9;

// Validation's sectors of directions at a shared vertex must be this far apart (radians) to
// be declared apart without exact predicates: validation is rare and sends the close pairs to
// CGAL, so it keeps a margin far wider than kAngleMargin.
inline constexpr double kSectorGap = 1e-6;

// Relative enlargement of a bound on a length or a speed that must hold in spite of the
// roundings of the few operations that computed it (each 1.1e-16 relative): 1e-14 covers
// about a hundred of them.
inline constexpr double kBoundRounding = 1e-14;

// Relative enlargement of a step's reach (the largest distance a vertex moved: the step times
// the largest speed, a few roundings each) when the contact screen takes it as a bound: far
// above those roundings, and too small to cost a recheck.
inline constexpr double kReachMargin = 1e-12;

}  // namespace froth::numerics

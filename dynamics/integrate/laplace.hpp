// The linear systems of the curvatures and the pressures they make (MODEL.md §3): a film's
// segment area S_e changes the areas, so the pressures P = N / A, of both its bubbles l and r,
// and so the Laplace value P_l - P_r its curvature relaxes to. With F_e = (P_l - P_r) -
// sigma kappa_e, the Jacobian in the curvatures is
//   dF/dkappa = -(sigma I + U Da U^T S),
// U the film-bubble incidence (U_eb = +1 if b is on the left of e, -1 on its right, 0 if not
// one of its bubbles), Da = diag(a_b = P_b / A_b), S = diag(s_e = dS_e/dkappa_e). A bubble's
// "breathing" (all its films bulging out together) relaxes at a rate up to Gamma (sigma +
// 2 a_b sum_{f of b} s_f), not Gamma sigma: about 4 at the reference setting's mean area of
// 1000 (a_b sum s ~ 4, growing like sqrt(A) as the froth coarsens) and 100 and more on a
// needle bubble's long walls.
//
// solve() finds y with (c I + g U Da U^T S) y = f over every bubble once one of them is stiff
// (g a_b sum_b s above a threshold), and over none while none is (then every film gets y =
// f / c_outside). A system of the stiff bubbles alone left a film between one of them and a
// bubble outside relaxing toward a Laplace value whose outside side moved with multirate's
// drift (its pressure's rate at fixed curvatures) but did not answer the film's own change:
// at multirate's slow step of 1.6 on the ensemble bench's froths of t~ = 2000, the small
// bubbles next to stiff large ones were 0.75% too large at 1-2 ell^2, 2.4% at 0.5-1 ell^2
// (with the watched films' substeps, multirate.cpp), and the share of triangles among the
// T2s 0.0015 above the model's limit (docs/methods.md). Taking in the stiff bubbles'
// neighbours as well only moved such films one bubble out. With
// q = Da U^T S y (the pressure responses) the system reduces exactly (Woodbury) to one over
// those bubbles,
//   (c / a_b) q_b + g sum_{films f of b} s_f (q_b - q_other(f)) = (U^T S f)_b,
// a graph Laplacian with weights s_f plus a positive diagonal: symmetric positive definite,
// solved matrix-free by conjugate gradients with a Jacobi preconditioner, and then
// y_e = (f_e - g (q_l - q_r)) / c. Two uses:
//   - the linearly implicit (Rosenbrock-Euler) curvature step of multirate: c = 1 + h Gamma
//     sigma, g = h Gamma, f = dkappa/dt, and y is dkappa/dt over the step; with `forcing`,
//     the films in the system have f + forcing instead (multirate.cpp: how the other
//     variables move their Laplace values over the step);
//   - the Newton step to the Laplace values of model.curvature = equilibrated: c = sigma,
//     g = 1, f = F, and y the change of kappa.
// Kept buffers: no allocation once sized for a froth.
#pragma once

#include <cstdint>
#include <vector>

#include "dynamics/rates.hpp"
#include "geometry/froth.hpp"

namespace froth {

class LaplaceSolve {
 public:
  // s_e = dS_e/dkappa_e for every film and their sums per bubble, at f's chords (or the chord
  // lengths given, per film) and curvatures.
  void slopes(const Froth& f, const std::vector<double>* chords = nullptr);
  // Solves as above with the slopes of the last slopes(f) and the areas and pressures of the
  // evaluation `eval` of f; returns the number of bubbles in the system.
  // Whether bubble b is stiff (g a_b sum_b s above the threshold), with the slopes of the last
  // slopes(f) and its area and pressure.
  bool stiff(double area, double pressure, int32_t b, double g, double threshold) const {
    return area > 0.0 && pressure > 0.0 && g * pressure / area * bubble_slope_[b] > threshold;
  }
  // The bubbles of the system solve() takes with these g and threshold: every one with a
  // positive area, pressure and slope once one is stiff, else none; then member(b).
  void select(const Froth& f, const RateEvaluator& eval, double g, double threshold);
  bool member(int32_t b) const { return member_[b] != 0; }
  int32_t solve(const Froth& f, const RateEvaluator& eval, const std::vector<double>& rhs, double c, double g,
                double threshold, double c_outside, std::vector<double>& y,
                const std::vector<double>* forcing = nullptr);
  const std::vector<double>& slope() const { return slope_; }
  const std::vector<double>& bubble_slope() const { return bubble_slope_; }  // sum over its films
  int64_t iterations() const { return iterations_; }
  // Conjugate gradients stop at this residual relative to the first.
  void set_tolerance(double t) { tolerance_ = t; }

 private:
  std::vector<double> slope_, bubble_slope_;
  std::vector<int32_t> index_, bubbles_, row_, col_;
  std::vector<uint8_t> member_;
  std::vector<double> rhs_, q_, res_, z_, p_, Ap_, diag_, inv_diag_, weight_;
  int64_t iterations_ = 0;
  double tolerance_ = 1e-4;
};

}  // namespace froth

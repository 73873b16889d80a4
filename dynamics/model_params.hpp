// Parameters of the force-based vertex model (MODEL.md §3, defaults from the reference setting
// of MODEL.md §6), read by the rate evaluation (rates.hpp), the integrators and the thresholds
// of the topological processes (processes/triggers.hpp).
#pragma once

#include <cmath>
#include <string>

namespace froth {

// How films carry curvature (MODEL.md §7's model levels).
enum class CurvatureLevel {
  Dynamic,   // the full model: dkappa/dt = Gamma ((P_left - P_right) - sigma kappa)
  Straight,  // kappa = 0: straight films, no curvature computed
  // Gamma -> infinity: kappa = (P_left - P_right) / sigma, no curvature equation. The
  // curvatures and the pressures they make are solved together: every step moves them by a
  // Newton step to their Laplace values (integrate/laplace.hpp), so at each evaluation they
  // are the Laplace values of the state one step before, to the Newton step's quadratic
  // error (euler and multirate only).
  Equilibrated,
};

// Which T1s the froth may make (MODEL.md §9): all, or only microscopic ones. With
// Microscopic, a T1 trigger whose four bubbles all have areas above ell^2 is resolved to the
// topology it came from and logged as a blocked T1 (EventKind::T1Blocked).
enum class T1Rule { All, Microscopic };

// Imposed shear (MODEL.md §8): the strain grows as rate t + amplitude sin(2 pi t / period), the
// box's tilt with it, and the vertices move with the affine flow x -> x + d_strain y on top of
// their friction-limited motion (vertex friction is relative to the affine flow).
struct ShearFlow {
  double rate = 0.0;       // simple shear rate (1/time); 0: none
  double amplitude = 0.0;  // oscillatory strain amplitude; 0: none
  double period = 0.0;     // of the oscillation (model time)
  // The flow is applied after each step of the relaxation (a splitting, first order in dt):
  // an adaptive step adds at most this much strain, so that the splitting's error, which its
  // error control does not see, stays below the method's own.
  double max_strain_step = 1e-3;
  // Shear at a fixed Peclet number Pe = rate <A> / (D sigma) (MODEL.md §8): the rate follows
  // the froth's coarsening, rate = Pe D sigma / <A> with <A> = A_box / N at each step; 0: off
  // (then `rate` is the rate).
  double pe = 0.0;
  bool active() const { return rate != 0.0 || amplitude != 0.0 || pe != 0.0; }
  // The largest |d strain / dt| of the flow.
  double max_rate() const { return std::fabs(rate) + (amplitude != 0.0 ? std::fabs(amplitude) * 2.0 * M_PI / period : 0.0); }
  // The strain the flow adds from model time t0 to t1.
  double strain_between(double t0, double t1) const;
};

struct ModelParams {
  double sigma = 1.0;   // film tension
  double gamma = 1.0;   // vertex mobility
  double Gamma = 0.5;   // curvature mobility
  double D = 0.2;       // gas diffusion constant
  double rc = 0.01;     // microscopic length: T1 below rc, T2 below 10 rc^2
  // Films made by a topological process are exempt from the T1 trigger for this long (model
  // time, > 0) unless they shrink below rc / 4 (processes/triggers.hpp).
  double fresh_time = 0.1;
  CurvatureLevel curvature = CurvatureLevel::Dynamic;
  T1Rule t1 = T1Rule::All;
  ShearFlow shear;
};

// "dynamic", "straight", "equilibrated"; parse_curvature_level throws InputError naming
// model.curvature for anything else.
const char* curvature_level_name(CurvatureLevel c);
CurvatureLevel parse_curvature_level(const std::string& text);
// "all", "microscopic"; parse_t1_rule throws InputError naming model.t1 for anything else.
const char* t1_rule_name(T1Rule r);
T1Rule parse_t1_rule(const std::string& text);

// Throws InputError naming the first parameter that is not physical (non-positive sigma or
// rc; negative gamma, Gamma or D; anything non-finite; the equilibrated level with Gamma = 0,
// which freezes the curvatures it would equilibrate). gamma = 0 holds the vertices fixed,
// Gamma = 0 freezes the curvatures, D = 0 switches gas diffusion off.
void check_model_params(const ModelParams& p);

}  // namespace froth

// Shear of a froth (MODEL.md §8): the affine map of a strain increment, and the froth's stress
// tensor with its film part exact for circular arcs.
#pragma once

#include <cmath>

#include "geometry/froth.hpp"

namespace froth {

// The stress tensor (force per length, 2D) sigma_ij = pressure delta_ij + film_ij, with
// film_ij = (sigma / A_box) sum_e int_e t_i t_j ds and pressure = -(1/A_box) sum_b P_b A_b.
struct Stress {
  double film_xx = 0.0, film_xy = 0.0, film_yy = 0.0;
  double pressure = 0.0;  // the pressure part (pressures are defined up to a constant)
  double xy() const { return film_xy; }               // the shear stress sigma_xy
  double n1() const { return film_xx - film_yy; }     // N1 = sigma_xx - sigma_yy
  double film_trace() const { return film_xx + film_yy; }  // E / A_box
};

Stress froth_stress(const Froth& f, double sigma = 1.0);

// The texture tensor M = <l l^T> of the films' chords l (the mean over films), and its
// anisotropy (lambda_1 - lambda_2) / (lambda_1 + lambda_2) from its eigenvalues: 0 for an
// isotropic froth, toward 1 as the films line up.
struct Texture {
  double xx = 0.0, xy = 0.0, yy = 0.0;
  double anisotropy() const { return anisotropy_of(xx, xy, yy); }
  static double anisotropy_of(double xx, double xy, double yy) {
    const double trace = xx + yy;
    return trace > 0.0 ? std::sqrt((xx - yy) * (xx - yy) + 4.0 * xy * xy) / trace : 0.0;
  }
};

Texture film_texture(const Froth& f);

// int t t^T ds over one film of chord c and curvature kappa, as (xx, xy, yy): in the chord's
// frame (u along it, n normal) R [[alpha + sin(alpha) cos(alpha), 0], [0, alpha - sin(alpha)
// cos(alpha)]] for an arc of radius R and half-angle alpha, d u u^T for a straight film.
void film_tangent_integral(Vec2 c, double kappa, double& xx, double& xy, double& yy);

// Simple shear by d_strain: every vertex x -> x + d_strain y (y in [0, Ly)) and the box's tilt
// with it (a2 -> a2 + d_strain Ly a1 / Lx), the lattice reduced and the positions wrapped.
// Curvatures and gas are kept.
void shear_affinely(Froth& f, double d_strain);

}  // namespace froth

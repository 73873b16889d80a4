// The linear systems of the curvatures and the pressures they make (laplace.hpp).
#include "dynamics/integrate/laplace.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/integrate/boundary.hpp"
#include "geometry/arc.hpp"

namespace froth {

void LaplaceSolve::slopes(const Froth& f, const std::vector<double>* chords) {
  const int32_t E = f.num_films(), F = f.num_bubbles();
  slope_.resize(E);
  bubble_slope_.assign(F, 0.0);
  for (int32_t e = 0; e < E; ++e) {
    double d;
    if (chords) {
      d = (*chords)[e];
    } else {
      const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
      const Vec2 c = f.box.min_image_in_box({f.x[b] - f.x[a], f.y[b] - f.y[a]});
      d = std::sqrt(dot(c, c));
    }
    // dS/dkappa = (d^3 / 4) arc_area_slope(x), x = kappa d / 2, to within 1%: plenty for a
    // Jacobian.
    const double x = std::clamp(0.5 * f.kappa[e] * d, -1.0, 1.0);
    const double s = 0.25 * d * d * d * arc_area_slope_estimate(x);
    slope_[e] = s;
    bubble_slope_[f.he_bubble[2 * e]] += s;
    bubble_slope_[f.he_bubble[2 * e + 1]] += s;
  }
}

void LaplaceSolve::select(const Froth& f, const RateEvaluator& eval, double g, double threshold) {
  const int32_t F = f.num_bubbles();
  const std::vector<double>& area = eval.area();
  const std::vector<double>& P = eval.pressure();
  member_.assign(F, 0);
  bool any = false;
  for (int32_t b = 0; b < F && !any; ++b) any = stiff(area[b], P[b], b, g, threshold);
  if (!any) return;
  for (int32_t b = 0; b < F; ++b) member_[b] = stiff(area[b], P[b], b, g, 0.0) ? 1 : 0;
}

int32_t LaplaceSolve::solve(const Froth& f, const RateEvaluator& eval, const std::vector<double>& rhs, double c,
                            double g, double threshold, double c_outside, std::vector<double>& y,
                            const std::vector<double>* forcing) {
  const int32_t E = f.num_films(), F = f.num_bubbles();
  const std::vector<double>& area = eval.area();
  const std::vector<double>& P = eval.pressure();
  y.assign(rhs.begin(), rhs.end());
  if (c_outside != 1.0)
    for (double& v : y) v /= c_outside;
  if (index_.size() != static_cast<size_t>(F)) index_.assign(F, -1);
  bubbles_.clear();
  select(f, eval, g, threshold);
  for (int32_t b = 0; b < F; ++b)
    if (member_[b]) {
      index_[b] = static_cast<int32_t>(bubbles_.size());
      bubbles_.push_back(b);
    }
  const int32_t n = static_cast<int32_t>(bubbles_.size());
  iterations_ = 0;
  if (n == 0) return 0;
  // The system as compact rows: A x = diag x - sum_{films f of b} g s_f x_other(f) (diag =
  // c / a_b + g sum_f s_f; only the other bubbles in the system have a column), and on the
  // same walk the right-hand side (U^T S f)_b and the Jacobi preconditioner.
  rhs_.resize(n);
  diag_.resize(n);
  inv_diag_.resize(n);
  row_.resize(n + 1);
  col_.clear();
  weight_.clear();
  for (int32_t i = 0; i < n; ++i) {
    const int32_t b = bubbles_[i];
    row_[i] = static_cast<int32_t>(col_.size());
    diag_[i] = c * area[b] / P[b] + g * bubble_slope_[b];
    inv_diag_[i] = 1.0 / diag_[i];
    double sum = 0.0;
    for_each_side(f, b, [&](int32_t k) {
      const int32_t e = Froth::film_of(k);
      const int32_t j = index_[f.he_bubble[k ^ 1]];
      if (j >= 0) {
        col_.push_back(j);
        weight_.push_back(g * slope_[e]);
      }
      sum += ((k & 1) ? -1.0 : 1.0) * slope_[e] * (forcing ? rhs[e] + (*forcing)[e] : rhs[e]);
    });
    rhs_[i] = sum;
  }
  row_[n] = static_cast<int32_t>(col_.size());
  // Preconditioned conjugate gradients from q = 0.
  q_.assign(n, 0.0);
  res_ = rhs_;
  z_.resize(n);
  Ap_.resize(n);
  double rr0 = 0.0, rz = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    rr0 += rhs_[i] * rhs_[i];
    z_[i] = res_[i] * inv_diag_[i];
    rz += res_[i] * z_[i];
  }
  if (rr0 > 0.0) {
    p_ = z_;
    const double goal = tolerance_ * tolerance_ * rr0;
    for (int it = 0; it < 10 * n + 100; ++it) {
      double pAp = 0.0;
      for (int32_t i = 0; i < n; ++i) {
        double sum = diag_[i] * p_[i];
        for (int32_t k = row_[i]; k < row_[i + 1]; ++k) sum -= weight_[k] * p_[col_[k]];
        Ap_[i] = sum;
        pAp += p_[i] * sum;
      }
      if (!(pAp > 0.0)) break;
      const double alpha = rz / pAp;
      double rr = 0.0, rz_new = 0.0;
      for (int32_t i = 0; i < n; ++i) {
        q_[i] += alpha * p_[i];
        const double ri = res_[i] - alpha * Ap_[i];
        res_[i] = ri;
        rr += ri * ri;
        z_[i] = ri * inv_diag_[i];
        rz_new += ri * z_[i];
      }
      ++iterations_;
      if (rr <= goal) break;
      const double beta = rz_new / rz;
      rz = rz_new;
      for (int32_t i = 0; i < n; ++i) p_[i] = z_[i] + beta * p_[i];
    }
  }
  // The films of the bubbles in the system: y_e = (f_e - g (q_l - q_r)) / c.
  const double inv_c = 1.0 / c;
  for (int32_t e = 0; e < E; ++e) {
    const int32_t jl = index_[f.he_bubble[2 * e]], jr = index_[f.he_bubble[2 * e + 1]];
    if (jl < 0 && jr < 0) continue;
    const double fe = forcing ? rhs[e] + (*forcing)[e] : rhs[e];
    y[e] = (fe - g * ((jl >= 0 ? q_[jl] : 0.0) - (jr >= 0 ? q_[jr] : 0.0))) * inv_c;
  }
  for (int32_t b : bubbles_) index_[b] = -1;
  return n;
}

}  // namespace froth

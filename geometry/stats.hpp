// Statistics of one froth (MODEL.md §5): counts, side-number distribution p(n) and its second
// moment mu2, areas, film energy E = sigma sum_e s_e and E / E_hex with
// E_hex = N sigma sqrt(2 sqrt(3) <A>), the energy of a hexagonal froth of the same N and <A>.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "geometry/froth.hpp"

namespace froth {

struct FrothStats {
  int32_t bubbles = 0, vertices = 0, films = 0;
  std::map<int, double> p;  // side number -> fraction of bubbles
  double mean_sides = 0.0;
  double mu2 = 0.0;        // <n^2> - <n>^2
  double mean_area = 0.0;  // A_box / N
  double area_cv = 0.0;    // standard deviation of A_b over its mean
  double energy = 0.0;     // sigma * total arc length
  double energy_ratio = 0.0;
};

FrothStats froth_stats(const Froth& f, double sigma = 1.0);

// ell^2 = rc L, L = sqrt(<A>) = sqrt(box area / N) (MODEL.md §4): the area below which a
// bubble counts as vanishing (its side number is recorded for the T2_n statistics; processes
// on smaller bubbles are not macroscopic). The one formula: the triggers (Thresholds::ell2)
// and the measurements by side number use it.
inline double vanishing_area(double rc, double box_area, int64_t bubbles) {
  return rc * std::sqrt(box_area / static_cast<double>(bubbles));
}

// The two formulas froth_stats uses, for callers that have the side numbers and the total
// film length at hand already (the run's time series):
// mu2 = <n^2> - <n>^2 of the side numbers (0 for none),
double side_number_mu2(const std::vector<int32_t>& sides);
// E / E_hex for the film energy `energy` of n bubbles of mean area `mean_area`.
double energy_ratio(double energy, double n, double mean_area, double sigma);

}  // namespace froth

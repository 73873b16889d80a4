// Estimators of ensemble statistics (MODEL.md §5: statistics come from ensembles of
// independent samples, with error bars): means with standard errors, least-squares lines with
// the standard error of their slope, log-spaced bins.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

namespace froth {

struct Estimate {
  double value = 0.0;
  double error = 0.0;  // standard error; NaN when it cannot be estimated (fewer than 2 values)
  int64_t samples = 0;
};

// Mean of independent values and its standard error s / sqrt(k), s the sample standard
// deviation (k - 1 in the denominator). NaN value for no values.
Estimate mean_error(const std::vector<double>& v);
// mean_error of each side number's values.
std::map<int, Estimate> mean_errors(const std::map<int, std::vector<double>>& by_n);

struct LineFit {
  double slope = 0.0, intercept = 0.0;
  double slope_error = 0.0;  // from the residuals (k - 2 degrees of freedom); NaN for k < 3
  int64_t points = 0;
};

// Ordinary least squares y = slope x + intercept. NaN slope for fewer than 2 points or no
// spread in x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// Edges of log-spaced bins from lo to hi (> lo > 0), per_decade bins a decade, aligned to
// powers of ten: 10^(k / per_decade) for every k with an edge from the one at or below lo to
// the one at or above hi.
std::vector<double> log_bin_edges(double lo, double hi, int per_decade);

}  // namespace froth

#include "analysis/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace froth {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::map<int, Estimate> mean_errors(const std::map<int, std::vector<double>>& by_n) {
  std::map<int, Estimate> out;
  for (const auto& [n, x] : by_n) out[n] = mean_error(x);
  return out;
}

Estimate mean_error(const std::vector<double>& v) {
  Estimate e;
  e.samples = static_cast<int64_t>(v.size());
  if (v.empty()) {
    e.value = e.error = kNaN;
    return e;
  }
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  e.value = m;
  if (v.size() < 2) {
    e.error = kNaN;
    return e;
  }
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  const double k = static_cast<double>(v.size());
  e.error = std::sqrt(ss / (k - 1.0) / k);
  return e;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const size_t n = std::min(x.size(), y.size());
  f.points = static_cast<int64_t>(n);
  if (n < 2) {
    f.slope = f.intercept = f.slope_error = kNaN;
    return f;
  }
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) {
    f.slope = f.intercept = f.slope_error = kNaN;
    return f;
  }
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (n < 3) {
    f.slope_error = kNaN;
    return f;
  }
  double res = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double r = y[i] - f.slope * x[i] - f.intercept;
    res += r * r;
  }
  f.slope_error = std::sqrt(res / static_cast<double>(n - 2) / sxx);
  return f;
}

std::vector<double> log_bin_edges(double lo, double hi, int per_decade) {
  std::vector<double> edges;
  if (!(lo > 0.0) || !(hi > lo) || per_decade < 1) return edges;
  const int k0 = static_cast<int>(std::floor(std::log10(lo) * per_decade + 1e-9));
  const int k1 = static_cast<int>(std::ceil(std::log10(hi) * per_decade - 1e-9));
  for (int k = k0; k <= k1; ++k) edges.push_back(std::pow(10.0, static_cast<double>(k) / per_decade));
  return edges;
}

}  // namespace froth

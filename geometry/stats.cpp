#include "geometry/stats.hpp"

#include <cmath>

namespace froth {

double side_number_mu2(const std::vector<int32_t>& sides) {
  if (sides.empty()) return 0.0;
  double n1 = 0.0, n2 = 0.0;
  for (int32_t n : sides) {
    n1 += n;
    n2 += static_cast<double>(n) * n;
  }
  const double N = static_cast<double>(sides.size()), mean = n1 / N;
  return n2 / N - mean * mean;
}

double energy_ratio(double energy, double n, double mean_area, double sigma) {
  return energy / (n * sigma * std::sqrt(2.0 * std::sqrt(3.0) * mean_area));
}

FrothStats froth_stats(const Froth& f, double sigma) {
  FrothStats s;
  s.bubbles = f.num_bubbles();
  s.vertices = f.num_vertices();
  s.films = f.num_films();
  if (s.bubbles == 0) return s;
  std::map<int, int64_t> count;
  std::vector<int32_t> sides(s.bubbles);
  double n1 = 0.0, a1 = 0.0, a2 = 0.0;
  for (int32_t b = 0; b < s.bubbles; ++b) {
    const int n = f.sides(b);
    sides[b] = n;
    ++count[n];
    n1 += n;
    const double A = bubble_area(f, b);
    a1 += A;
    a2 += A * A;
  }
  const double N = s.bubbles;
  for (const auto& [n, c] : count) s.p[n] = static_cast<double>(c) / N;
  s.mean_sides = n1 / N;
  s.mu2 = side_number_mu2(sides);
  s.mean_area = f.box.area() / N;
  const double mean = a1 / N;
  s.area_cv = std::sqrt(std::max(0.0, a2 / N - mean * mean)) / mean;
  double length = 0.0;
  for (int32_t e = 0; e < s.films; ++e) length += f.arc(2 * e).s;
  s.energy = sigma * length;
  s.energy_ratio = energy_ratio(s.energy, N, s.mean_area, sigma);
  return s;
}

}  // namespace froth

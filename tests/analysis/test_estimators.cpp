// Estimators and the scaling analysis on synthetic data with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/estimators.hpp"
#include "analysis/scaling.hpp"
#include "geometry/errors.hpp"
#include "geometry/shear.hpp"

namespace froth {
namespace {

TEST(Estimators, MeanAndStandardErrorByHand) {
  // {1, 2, 3, 4}: mean 2.5, s^2 = (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3, SE = sqrt(5/3 / 4).
  const Estimate e = mean_error({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(e.value, 2.5);
  EXPECT_NEAR(e.error, std::sqrt(5.0 / 12.0), 1e-15);
  EXPECT_EQ(e.samples, 4);
  EXPECT_TRUE(std::isnan(mean_error({7}).error));
  EXPECT_TRUE(std::isnan(mean_error({}).value));
}

TEST(Estimators, LineFitRecoversSlopeAndItsError) {
  // y = 3 x - 2 exactly: slope and intercept to round-off, zero error.
  std::vector<double> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(i);
    y.push_back(3.0 * i - 2.0);
  }
  LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 3.0, 1e-14);
  EXPECT_NEAR(f.intercept, -2.0, 1e-13);
  EXPECT_NEAR(f.slope_error, 0.0, 1e-14);
  // Residuals +d, -d alternating on x = 0..9 (they are orthogonal to 1 and nearly to x): by
  // hand the fitted slope moves by sum (x - 4.5) r / Sxx = -5 d / 82.5 and the error is
  // sqrt(RSS / 8 / Sxx) with RSS = 10 d^2 - the part the fit takes up.
  const double d = 0.1;
  for (int i = 0; i < 10; ++i) y[i] += (i % 2 ? -d : d);
  f = fit_line(x, y);
  const double sxx = 82.5, shift = -5.0 * d / sxx;
  EXPECT_NEAR(f.slope, 3.0 + shift, 1e-14);
  const double rss = 10 * d * d - shift * shift * sxx;
  EXPECT_NEAR(f.slope_error, std::sqrt(rss / 8.0 / sxx), 1e-14);
  EXPECT_TRUE(std::isnan(fit_line({1}, {2}).slope));
}

TEST(Estimators, LogBinEdgesAreAlignedToDecades) {
  const std::vector<double> e = log_bin_edges(0.5, 20.0, 2);
  // 10^(k/2) from 10^(-1/2) = 0.316 (at or below 0.5) to 10^(3/2) = 31.6 (at or above 20).
  ASSERT_EQ(e.size(), 5u);
  EXPECT_NEAR(e.front(), std::pow(10.0, -0.5), 1e-15);
  EXPECT_NEAR(e[1], 1.0, 1e-15);
  EXPECT_NEAR(e.back(), std::pow(10.0, 1.5), 1e-13);
}

// A sample whose rows and structure follow known laws: <A> = a (t~ - t0), E/E_hex = 0.95,
// mu2 = 1.4; |<Delta_theta_5>| = c t~^(-1/2), <Delta_theta_n> = (n - 6) c t~^(-1/2) / 1 for
// n != 5 scaled; Aboav-Weaire with a given a; Lewis slope l.
Sample synthetic(double a, double t0, double aboav, double lewis, double c) {
  Sample s;
  const double mu2 = 1.4;
  for (int k = 0; k <= 40; ++k) {
    const double t = 10.0 * std::pow(10.0, k / 20.0);  // 10 .. 1000
    s.rows.push_back({t, 1e6 / (a * (t - t0)), a * (t - t0), 0.95, mu2});
    for (int n = 4; n <= 8; ++n) {
      SampleClass cl;
      cl.t_tilde = t;
      cl.n = n;
      cl.p = n == 6 ? 0.4 : 0.15;
      cl.area_ratio = 1.0 + lewis * (n - 6);
      cl.aboav_m = ((6.0 - aboav) * n + 6.0 * aboav + mu2) / n;
      cl.dtheta = (n == 5 ? -1.0 : 0.5 * (n - 6)) * c / std::sqrt(t);
      s.classes.push_back(cl);
    }
  }
  return s;
}

TEST(Scaling, RecoversTheLawsItWasGiven) {
  const std::vector<Sample> samples = {synthetic(0.6, 5.0, 1.2, 0.25, 0.3),
                                       synthetic(0.7, 2.0, 1.0, 0.35, 0.4)};
  const ScalingValues v = scaling_values(samples, 100.0, 1000.0);
  // Exact laws: the fits recover them to round-off (relative 1e-12), and the errors are the
  // spread of the two samples' values: SE = |x1 - x2| / 2.
  EXPECT_NEAR(v.growth_amplitude.value, 0.65, 1e-12);
  EXPECT_NEAR(v.growth_amplitude.error, 0.05, 1e-12);
  EXPECT_NEAR(v.aboav_a.value, 1.1, 1e-12);
  EXPECT_NEAR(v.aboav_a.error, 0.1, 1e-12);
  EXPECT_NEAR(v.lewis_slope.value, 0.3, 1e-12);
  EXPECT_NEAR(v.dtheta5_exponent.value, -0.5, 1e-12);
  EXPECT_NEAR(v.energy_ratio.value, 0.95, 1e-15);
  EXPECT_NEAR(v.mu2.value, 1.4, 1e-15);
  EXPECT_NEAR(v.p.at(6).value, 0.4, 1e-15);
  // Scaled deviations: -1 at n = 5 by construction, (n - 6) / 2 elsewhere.
  EXPECT_NEAR(v.dtheta_scaled.at(5).value, -1.0, 1e-15);
  EXPECT_NEAR(v.dtheta_scaled.at(8).value, 1.0, 1e-12);
  EXPECT_NEAR(v.dtheta_scaled.at(4).value, -1.0, 1e-12);
}

TEST(Scaling, ASideNumberAbsentFromASampleIsPnZeroThere) {
  // Sample a has no triangles (p(5, 6, 7) = 0.3, 0.4, 0.3), sample b has them (p(3, 5, 6, 7) =
  // 0.1, 0.2, 0.4, 0.3), each at two structure rows in the window. p(3) is (0 + 0.1) / 2 with
  // SE 0.05 and the p(n) sum to 1 (averaged over only the samples with triangles, p(3) was 0.1
  // and the sum 1.05). The angle deviation of triangles is undefined in a: b's alone, from
  // one sample.
  Sample a, b;
  for (double t : {20.0, 40.0}) {
    for (auto [n, pn] : {std::pair{5, 0.3}, {6, 0.4}, {7, 0.3}}) a.classes.push_back({t, n, pn, 1, 6, -0.01 * (6 - n)});
    for (auto [n, pn] : {std::pair{3, 0.1}, {5, 0.2}, {6, 0.4}, {7, 0.3}})
      b.classes.push_back({t, n, pn, 1, 6, -0.01 * (6 - n)});
  }
  const ScalingValues v = scaling_values({a, b}, 10.0, 100.0);
  EXPECT_NEAR(v.p.at(3).value, 0.05, 1e-15);
  EXPECT_NEAR(v.p.at(3).error, 0.05, 1e-15);
  EXPECT_EQ(v.p.at(3).samples, 2);
  EXPECT_NEAR(v.p.at(5).value, 0.25, 1e-15);
  double sum = 0.0;
  for (const auto& [n, e] : v.p) sum += e.value;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_EQ(v.dtheta.at(3).samples, 1);
  EXPECT_NEAR(v.dtheta.at(3).value, -0.03, 1e-15);
}

TEST(Scaling, ProportionsAndRatiosFromAConstructedEventLog) {
  // Sample 1, in the window: T2s with sides at ell^2 3, 3, 4, 5; T1s: two macroscopic, one
  // not, one macroscopic contact T1; outside the window: a T2 of 3 and a macroscopic T1.
  // Fractions 1/2, 1/4, 1/4; R_T1/R_T2 = 3 / 4. Sample 2: T2s 4, 4 and one macroscopic T1:
  // fractions 0, 1, 0; ratio 1/2. Ensemble: the means and SE = |x1 - x2| / 2.
  Sample a, b;
  a.events = {{20, "T2", 3, false}, {30, "T2", 3, false}, {40, "T2", 4, false}, {50, "T2", 5, false},
              {21, "T1", 0, true},  {22, "T1", 0, true},  {23, "T1", 0, false}, {24, "contact", 0, true},
              {5, "T2", 3, false},  {500, "T1", 0, true}};
  b.events = {{60, "T2", 4, false}, {70, "T2", 4, false}, {80, "T1", 0, true}};
  const ScalingValues v = scaling_values({a, b}, 10.0, 100.0);
  EXPECT_EQ(v.t2, 6);
  EXPECT_EQ(v.t1_macro, 4);
  EXPECT_NEAR(v.t2_fraction.at(3).value, 0.25, 1e-15);
  EXPECT_NEAR(v.t2_fraction.at(3).error, 0.25, 1e-15);
  EXPECT_NEAR(v.t2_fraction.at(4).value, 0.625, 1e-15);
  EXPECT_NEAR(v.t2_fraction.at(4).error, 0.375, 1e-15);
  EXPECT_NEAR(v.t2_fraction.at(5).value, 0.125, 1e-15);
  EXPECT_NEAR(v.t1_t2_ratio.value, 0.625, 1e-15);
  EXPECT_NEAR(v.t1_t2_ratio.error, 0.125, 1e-15);
  EXPECT_FALSE(v.notes.empty());  // six T2s: too few to mean much, and it says so
}

TEST(Scaling, ShearValuesFromConstructedSamples) {
  // Two sheared samples, rows at t~ = 10, 20, ..., 100, strain 0.01 t~, 100 bubbles, in the
  // window [10, 100] (strain 0.1 to 1): sample a has stress_xy alternating 1, 3 (mean 2,
  // standard deviation sqrt(10/9) over its ten rows), N1 = 0.5, anisotropy 0.2 and nine T1s
  // (six on films, three contacts; a T2 and a reverted T1 do not count); sample b has stress
  // 4 throughout (deviation 0), N1 = 1.5, anisotropy 0.4 and 18 T1s. T1s per bubble per unit
  // strain: 9 / (100 * 0.9) = 0.1 and 0.2. Ensemble: the means, SE = |x1 - x2| / 2.
  Sample a, b;
  for (int k = 1; k <= 10; ++k) {
    const double t = 10.0 * k;
    a.rows.push_back({t, 100, 1000, 1, 1, 0.01 * t, k % 2 ? 1.0 : 3.0, 0.5, 0.2});
    b.rows.push_back({t, 100, 1000, 1, 1, 0.01 * t, 4.0, 1.5, 0.4});
  }
  for (int k = 0; k < 6; ++k) a.events.push_back({15.0 + k, "T1", 0, true});
  for (int k = 0; k < 3; ++k) a.events.push_back({30.0 + k, "contact", 0, true});
  a.events.push_back({40, "T2", 4, false});
  a.events.push_back({41, "T1_reverted", 0, false});
  for (int k = 0; k < 18; ++k) b.events.push_back({15.0 + k, "T1", 0, false});
  const ScalingValues v = scaling_values({a, b}, 10.0, 100.0);
  ASSERT_TRUE(v.sheared);
  EXPECT_NEAR(v.stress_xy.value, 3.0, 1e-14);
  EXPECT_NEAR(v.stress_xy.error, 1.0, 1e-14);
  EXPECT_NEAR(v.stress_xy_fluctuation.value, 0.5 * std::sqrt(10.0 / 9.0), 1e-14);
  EXPECT_NEAR(v.n1.value, 1.0, 1e-14);
  EXPECT_NEAR(v.n1_fluctuation.value, 0.0, 1e-14);
  EXPECT_NEAR(v.t1_per_bubble_strain.value, 0.15, 1e-14);
  EXPECT_NEAR(v.t1_per_bubble_strain.error, 0.05, 1e-14);
  EXPECT_NEAR(v.texture_anisotropy.value, 0.3, 1e-14);
  // Unsheared samples (strain 0 throughout) report no shear values.
  for (SampleRow& r : a.rows) r.strain = 0;
  EXPECT_FALSE(scaling_values({a}, 10.0, 100.0).sheared);
}

TEST(Scaling, TextureAnisotropyOfAlignedAndIsotropicFilms) {
  // Films all along x: M = diag(l^2, 0), anisotropy 1; a square lattice's films (half along
  // x, half along y): M = l^2 / 2 I, anisotropy 0; and rotation invariance for a tensor turned
  // by 45 degrees (xx = yy = 1/2, xy = 1/2: eigenvalues 1 and 0).
  EXPECT_EQ(Texture::anisotropy_of(4.0, 0.0, 0.0), 1.0);
  EXPECT_EQ(Texture::anisotropy_of(2.0, 0.0, 2.0), 0.0);
  EXPECT_NEAR(Texture::anisotropy_of(0.5, 0.5, 0.5), 1.0, 1e-15);
  EXPECT_EQ(Texture::anisotropy_of(0.0, 0.0, 0.0), 0.0);
}

}  // namespace

TEST(Scaling, AWindowByAreaOrBubblesIsTheMeanOfTheSamplesCrossingTimes) {
  // Two samples of N0 = 1000 in a box of 1e6, rows every 7 in t~. By area: N falls as
  // 1000 / (1 + t~ / c), so <A>/A0 = 1 + t~ / c is linear in t~ and linear interpolation
  // between rows is exact (to round-off): c = 10 and 20 reach <A>/A0 = 3 at t~ 20 and 40
  // (mean 30) and 5 at 40 and 80 (mean 60). By bubbles (interpolated on N itself): N falls as
  // 1000 - c t~, so N = 600 comes at t~ 40 and 20 (c = 10, 20; mean 30), N = 300 at 70 and 35.
  auto samples = [](bool linear_in_n) {
    std::vector<Sample> v(2);
    for (int k = 0; k < 2; ++k) {
      const double c = 10.0 * (k + 1);
      v[k].name = k == 0 ? "s0" : "s1";
      for (double t = 0.0; t <= 98.0 && (!linear_in_n || 1000.0 - c * t >= 1.0); t += 7.0) {
        SampleRow r;
        r.t_tilde = t;
        r.bubbles = linear_in_n ? 1000.0 - c * t : 1000.0 / (1.0 + t / c);
        r.mean_area = 1e6 / r.bubbles;
        v[k].rows.push_back(r);
      }
    }
    return v;
  };
  const std::vector<Sample> by_area = samples(false), by_count = samples(true);
  EXPECT_NEAR(time_at_area_ratio(by_area[0], 3.0), 20.0, 1e-12);
  EXPECT_TRUE(std::isnan(time_at_area_ratio(by_area[0], 12.0)));  // ends at 1 + 98 / 10 = 10.8
  const auto [a0, a1] = window_in_time(by_area, WindowBy::AreaRatio, 3.0, 5.0);
  EXPECT_NEAR(a0, 30.0, 1e-12);
  EXPECT_NEAR(a1, 60.0, 1e-12);
  const auto [b0, b1] = window_in_time(by_count, WindowBy::Bubbles, 600.0, 300.0);
  EXPECT_NEAR(b0, 0.5 * (40.0 + 20.0), 1e-12);
  EXPECT_NEAR(b1, 0.5 * (70.0 + 35.0), 1e-12);
  // A window to the count the samples end on is reached (20 bubbles, at t~ 98 and 49).
  EXPECT_NO_THROW((void)window_in_time(by_count, WindowBy::Bubbles, 600.0, 20.0));
  // Past a sample's end, or before its start: refused, naming the sample.
  auto refused = [](const std::vector<Sample>& v, WindowBy by, double lo, double hi, const std::string& says) {
    try {
      (void)window_in_time(v, by, lo, hi);
      ADD_FAILURE() << "no error for " << says;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused(by_area, WindowBy::AreaRatio, 3.0, 6.0, "s1 never reaches <A>/A0 = 6");  // s1 ends at 1 + 98 / 20
  refused(by_count, WindowBy::Bubbles, 600.0, 10.0, "s0 never comes down to 10 bubbles");
  refused(by_count, WindowBy::Bubbles, 2000.0, 300.0, "s0 starts with 1000 bubbles, fewer than the window's 2000");
}

}  // namespace froth

// The vectorised film pass against its scalar reference (film_pass.hpp): the same bits on
// every SIMD target this machine has, for every kind of film the pass tells apart.
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "dynamics/film_pass.hpp"
#include "dynamics/integrate/euler.hpp"
#include "dynamics/rates.hpp"
#include "geometry/arc.hpp"
#include "geometry/generate.hpp"
#include "support.hpp"

namespace {

using froth::film_pass::Input;
using froth::film_pass::Result;

// Random films over random vertices, with curvatures that reach every branch: straight,
// inside the arc series, outside it (asin), beyond a semicircle, infinite and NaN; chords
// that wrap the box, and zero chords (a film whose two ends coincide).
struct Films {
  std::vector<double> x, y, kappa;
  std::vector<int32_t> origin, slot_he;
  std::vector<float> env;
  explicit Films(int32_t E, uint32_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> pos(0.0, 100.0), unit(0.0, 1.0);
    const int32_t V = E / 2 + 3;
    for (int32_t v = 0; v < V; ++v) {
      x.push_back(pos(rng));
      y.push_back(pos(rng));
    }
    for (int32_t e = 0; e < E; ++e) {
      const int32_t a = static_cast<int32_t>(rng() % static_cast<uint64_t>(V));
      int32_t b = static_cast<int32_t>(rng() % static_cast<uint64_t>(V));
      if (e % 97 == 5) b = a;  // zero chord
      origin.push_back(a);
      origin.push_back(b);
      const double dx = x[b] - x[a], dy = y[b] - y[a];
      const double d = std::max(1e-3, std::hypot(dx, dy));  // a rough chord, for |kappa d / 2|
      const double r = unit(rng);
      double k;
      if (r < 0.1) k = 0.0;
      else if (r < 0.7) k = (unit(rng) - 0.5) * 2.0 * 0.7 / d;   // |x| < 0.35: series
      else if (r < 0.9) k = (unit(rng) - 0.5) * 2.0 * 2.2 / d;   // up to 1.1: asin, beyond
      else if (r < 0.95) k = (unit(rng) < 0.5 ? 1.0 : -1.0) * 2.0 / d;  // near a semicircle
      else if (r < 0.97) k = std::numeric_limits<double>::infinity();
      else if (r < 0.99) k = std::numeric_limits<double>::quiet_NaN();
      else k = -std::numeric_limits<double>::infinity();
      kappa.push_back(k);
      env.push_back(static_cast<float>((unit(rng) - 0.5) * 0.4));
    }
    slot_he.resize(2 * static_cast<size_t>(E));
    std::iota(slot_he.begin(), slot_he.end(), 0);
    std::shuffle(slot_he.begin(), slot_he.end(), rng);
  }
};

struct Out {
  std::vector<double> chord, length, tangent;
  std::vector<uint8_t> flag;
  Result res;
};

Out run(const Films& f, bool envelope, bool simd, int32_t e0, int32_t e1, double Lx, double Ly) {
  Out o;
  const size_t E = f.kappa.size();
  o.chord.assign(3 * E, -7.0);
  o.length.assign(E, -7.0);
  o.tangent.assign(4 * E, -7.0);
  o.flag.assign(E, 0xff);
  const Input in{f.x.data(), f.y.data(), f.origin.data(), f.kappa.data(),
                 envelope ? f.env.data() : nullptr, 0.05, 2.0, froth::Box{Lx, Ly}, o.chord.data(), o.length.data(),
                 f.slot_he.data(), o.tangent.data(), o.flag.data()};
  o.res = simd ? froth::film_pass::run(in, e0, e1) : froth::film_pass::run_scalar(in, e0, e1);
  return o;
}

// The same bits, except that a NaN equals any NaN: IEEE 754 leaves the sign and payload of
// an arithmetic NaN open, and compilers use that freedom (-(a b) for (-a) b), so they differ
// between the scalar and vector builds. A NaN fails the step either way (kNotFinite).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0 && !(std::isnan(a[i]) && std::isnan(b[i]))) return false;
  return true;
}

}  // namespace

TEST(FilmPass, EverySimdTargetGivesTheScalarBits) {
  const Films films(1531, 7);  // not a multiple of any vector length: remainders are exercised
  int64_t asin_films = 0, beyond = 0;
  for (size_t e = 0; e < films.kappa.size(); ++e) {
    const int32_t a = films.origin[2 * e], b = films.origin[2 * e + 1];
    const double u = 0.25 * films.kappa[e] * films.kappa[e] *
                     (std::pow(films.x[b] - films.x[a], 2) + std::pow(films.y[b] - films.y[a], 2));
    asin_films += u > froth::kArcSeriesU;
    beyond += u > 1.0;
  }
  ASSERT_GT(asin_films, 100) << "the test froth reaches the closed forms";
  ASSERT_GT(beyond, 50);
  const std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  int vector_targets = 0;
  for (const int64_t t : targets) {
    hwy::SetSupportedTargetsForTest(t);
    vector_targets += (t & HWY_SCALAR) == 0 && (t & HWY_EMU128) == 0;
    for (const bool envelope : {false, true})
      for (const auto& [Lx, Ly] : {std::pair{100.0, 100.0}, std::pair{60.0, 130.0}})
        for (const auto& [e0, e1] : {std::pair{0, 1531}, std::pair{3, 1530}, std::pair{100, 107}}) {
          const Out ref = run(films, envelope, false, e0, e1, Lx, Ly);
          const Out vec = run(films, envelope, true, e0, e1, Lx, Ly);
          SCOPED_TRACE(std::string(hwy::TargetName(t)) + (envelope ? " envelope" : "") + " box " +
                       std::to_string(Lx) + " films " + std::to_string(e0) + ".." + std::to_string(e1));
          EXPECT_TRUE(same_bits(ref.chord, vec.chord));
          EXPECT_TRUE(same_bits(ref.length, vec.length));
          EXPECT_TRUE(same_bits(ref.tangent, vec.tangent));
          EXPECT_EQ(ref.flag, vec.flag);
          EXPECT_EQ(std::memcmp(&ref.res.length, &vec.res.length, sizeof(double)), 0)
              << ref.res.length << " " << vec.res.length;
          EXPECT_EQ(ref.res.short_films, vec.res.short_films);
          EXPECT_EQ(ref.res.beyond, vec.res.beyond);
          EXPECT_EQ(ref.res.not_finite, vec.res.not_finite);
          EXPECT_EQ(ref.res.envelope, vec.res.envelope);
          if (e0 == 0 && envelope) {
            EXPECT_GT(ref.res.short_films, 0);
            EXPECT_GT(ref.res.beyond, 0);
            EXPECT_GT(ref.res.not_finite, 0);
            EXPECT_GT(ref.res.envelope, 0);
          }
        }
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GT(vector_targets, 0) << "no SIMD target was compiled";
  std::printf("film pass compared on %zu targets; run() uses %s\n", targets.size(),
              froth::film_pass::target_name());
}

// A coarsening froth stepped with the vectorised pass and with the scalar one stays the same
// to the last bit: positions, curvatures and gas after 300 steps.
TEST(FilmPass, SteppingWithAndWithoutSimdGivesTheSameFroth) {
  froth::test::ThreadCountGuard one_thread(1);
  froth::GenerateParams g;
  g.bubbles = 400;
  g.seed = 3;
  const froth::Froth start = froth::generate_froth(g);
  froth::Froth a = start, b = start;
  froth::ModelParams m;
  froth::RateEvaluator ea(m), eb(m);
  froth::Rates ra, rb;
  froth::ForwardEuler euler;
  for (int k = 0; k < 300; ++k) {
    froth::film_pass::set_simd(true);
    ea.evaluate(a, ra);
    euler.advance(a, ra, ea, 0.01);
    froth::film_pass::set_simd(false);
    eb.evaluate(b, rb);
    euler.advance(b, rb, eb, 0.01);
  }
  froth::film_pass::set_simd(true);
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.y, b.y));
  EXPECT_TRUE(same_bits(a.kappa, b.kappa));
  EXPECT_TRUE(same_bits(a.gas, b.gas));
  const double la = ea.total_length(), lb = eb.total_length();
  EXPECT_EQ(std::memcmp(&la, &lb, sizeof(double)), 0);
}

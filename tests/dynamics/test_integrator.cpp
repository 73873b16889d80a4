// The integrators' interface (dynamics/integrate/integrator.hpp): the table of methods and the
// factory, and the saved state the methods restore from, to the bit.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/integrate/multirate.hpp"
#include "dynamics/stepper.hpp"
#include "geometry/errors.hpp"
#include "support.hpp"

namespace froth {
namespace {

// The same bits, not only equal values (-0.0 == 0.0, NaN != NaN).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same_state(const Froth& a, const Froth& b) {
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.y, b.y));
  EXPECT_TRUE(same_bits(a.kappa, b.kappa));
  EXPECT_TRUE(same_bits(a.gas, b.gas));
}

// Every name of the table makes its method, whose name, order and adaptivity are the table's;
// at the equilibrated level the methods the table allows there are made and the others
// refused, naming the key.
TEST(Integrators, EveryNameInTheTableMakesItsMethod) {
  ASSERT_EQ(methods().size(), 4u);
  EXPECT_STREQ(integrator_names(), "euler, heun, adaptive, multirate");
  ModelParams equilibrated;
  equilibrated.curvature = CurvatureLevel::Equilibrated;
  for (const MethodInfo& info : methods()) {
    SCOPED_TRACE(info.name);
    const std::unique_ptr<Integrator> method = make_integrator(info.name);
    ASSERT_NE(method, nullptr);
    EXPECT_EQ(method->name(), info.name);
    EXPECT_EQ(&method->info(), &info);
    EXPECT_EQ(method->order(), info.order);
    EXPECT_EQ(method->adaptive(), info.adaptive);
    EXPECT_EQ(find_method(info.name), &info);
    EXPECT_EQ(&method_info(info.method), &info);
    EXPECT_NE(std::string(integrator_names()).find(info.name), std::string::npos);
    EXPECT_GT(std::string(info.summary).size(), 20u);
    if (info.equilibrated) {
      EXPECT_EQ(make_integrator(info.name, {}, equilibrated)->name(), info.name);
    } else {
      try {
        make_integrator(info.name, {}, equilibrated);
        ADD_FAILURE() << "made at the equilibrated level";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("model.curvature"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("euler or multirate"), std::string::npos) << e.what();
      }
    }
  }
  // The orders the convergence tests measure.
  EXPECT_EQ(method_info(Method::Euler).order, 1);
  EXPECT_EQ(method_info(Method::Heun).order, 2);
  EXPECT_EQ(method_info(Method::Multirate).order, 1);
}

// An unknown name (names are case-sensitive) is an InputError naming the key, the name and
// every name there is.
TEST(Integrators, AnUnknownNameIsAnInputErrorListingTheNames) {
  for (const char* name : {"rk4", "Euler", ""}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(find_method(name), nullptr);
    try {
      make_integrator(name);
      ADD_FAILURE() << "made an integrator";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("integrator.method"), std::string::npos) << what;
      EXPECT_NE(what.find("'" + std::string(name) + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(integrator_names()), std::string::npos) << what;
    }
  }
}

TEST(SavedState, RestoreGivesBackTheExactBits) {
  Froth f = test::random_froth(80, 8, 6);
  test::euler_steps(f, ModelParams{}, 0.01, 50);  // curved films, gas away from P = 1
  // Values a copy through arithmetic would change: a negative zero, the smallest subnormal, a
  // NaN with a payload.
  f.kappa[0] = -0.0;
  f.kappa[1] = std::numeric_limits<double>::denorm_min();
  uint64_t payload = 0x7ff8000000000123ull;
  std::memcpy(&f.gas[2], &payload, sizeof payload);
  const Froth before = f;
  SavedState saved;
  saved.save(f);
  EXPECT_TRUE(same_bits(saved.x(), before.x));
  EXPECT_TRUE(same_bits(saved.kappa(), before.kappa));
  for (std::vector<double>* a : {&f.x, &f.y, &f.kappa, &f.gas}) std::fill(a->begin(), a->end(), 1.0);
  saved.restore(f);
  expect_same_state(f, before);
  // Again after real steps (the buffers are reused), and the network is what it was.
  f.gas[2] = before.gas[3];
  const Froth moved = f;
  saved.save(f);
  test::euler_steps(f, ModelParams{}, 0.01, 20);
  saved.restore(f);
  expect_same_state(f, moved);
  EXPECT_EQ(f.he_next, moved.he_next);
  EXPECT_EQ(f.he_origin, moved.he_origin);
}

// The methods that keep the state of the step's start take a step back to it exactly (forward
// Euler steps back by subtracting its step instead, euler.hpp), also after a multirate step
// with substeps.
TEST(SavedState, HeunAdaptiveAndMultirateStepBackToTheExactBits) {
  const ModelParams m;
  for (const auto& [name, dt] : {std::pair{"heun", 0.01}, {"adaptive", 0.01}, {"multirate", 0.5}}) {
    SCOPED_TRACE(name);
    Froth f = test::random_froth(100, 12);
    RateEvaluator eval(m);
    Rates r;
    eval.evaluate(f, r);
    const std::unique_ptr<Integrator> method = make_integrator(name, AdaptiveParams{}, m, dt);
    const Froth before = f;
    const StepResult s = method->advance(f, r, eval, dt);
    ASSERT_TRUE(s.accepted);
    EXPECT_NE(f.x, before.x);
    if (auto* mr = dynamic_cast<MultirateEuler*>(method.get())) {
      EXPECT_GT(mr->stats().substeps, 1);
    }
    method->step_back(f, r, dt);
    expect_same_state(f, before);
  }
}

}  // namespace
}  // namespace froth

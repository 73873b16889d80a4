// The affine flow's vertex pass, scalar and vectorised (flow_pass.hpp). Highway compiles the
// part between HWY_BEFORE_NAMESPACE and HWY_AFTER_NAMESPACE once per x86 target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dynamics/flow_pass.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <cmath>

#include "dynamics/flow_pass.hpp"

#ifndef FROTH_FLOW_PASS_ONCE
#define FROTH_FLOW_PASS_ONCE
namespace froth::flow_pass {
namespace {

// Vertices [v0, b.end) one by one: the reference, and the vector code's tail.
void scalar_range(const Block& b, int32_t v0, int32_t p0, Result& r) {
  for (int32_t v = b.move ? v0 : b.end; v < b.end; ++v) {
    double x = b.x[v] + b.d * b.y[v];
    x = x >= b.Lx ? x - b.Lx : x;
    x = x < 0.0 ? x + b.Lx : x;
    r.edge |= !(x >= 0.0 && x < b.Lx);
    b.x[v] = x;
  }
  if (!b.path) return;
  for (int32_t v = p0; v < b.end; ++v) {
    const double p = b.path[v] + b.gain;
    b.path[v] = p;
    r.over += p > static_cast<double>(b.limit[v]);
  }
}

}  // namespace
}  // namespace froth::flow_pass
#endif

HWY_BEFORE_NAMESPACE();
namespace froth::flow_pass {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

Result RunSimd(const Block& b) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<float, decltype(d)> df;
  const int32_t N = static_cast<int32_t>(hn::Lanes(d));
  const auto vd = hn::Set(d, b.d), lx = hn::Set(d, b.Lx), zero = hn::Zero(d);
  double* HWY_RESTRICT X = b.x;
  const double* HWY_RESTRICT Y = b.y;
  Result r;
  int64_t edges = 0;
  int32_t v = b.begin;
  for (; b.move && v + N <= b.end; v += N) {
    auto x = hn::Add(hn::LoadU(d, X + v), hn::Mul(vd, hn::LoadU(d, Y + v)));
    x = hn::IfThenElse(hn::Ge(x, lx), hn::Sub(x, lx), x);
    x = hn::IfThenElse(hn::Lt(x, zero), hn::Add(x, lx), x);
    edges += static_cast<int64_t>(hn::CountTrue(d, hn::Or(hn::Lt(x, zero), hn::Ge(x, lx))));
    hn::StoreU(x, d, X + v);
  }
  int32_t w = b.begin;
  if (b.path) {
    const auto gain = hn::Set(d, b.gain);
    double* HWY_RESTRICT P = b.path;
    const float* HWY_RESTRICT L = b.limit;
    for (; w + N <= b.end; w += N) {
      const auto p = hn::Add(hn::LoadU(d, P + w), gain);
      hn::StoreU(p, d, P + w);
      r.over += static_cast<int64_t>(hn::CountTrue(d, hn::Gt(p, hn::PromoteTo(d, hn::LoadU(df, L + w)))));
    }
  }
  r.edge = edges > 0;
  scalar_range(b, v, w, r);
  return r;
}

}  // namespace HWY_NAMESPACE
}  // namespace froth::flow_pass
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace froth::flow_pass {

HWY_EXPORT(RunSimd);

Result run(const Block& b) { return HWY_DYNAMIC_DISPATCH(RunSimd)(b); }

Result run_scalar(const Block& b) {
  Result r;
  scalar_range(b, b.begin, b.begin, r);
  return r;
}

}  // namespace froth::flow_pass
#endif

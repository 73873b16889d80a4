// The film pass, scalar and vectorised (film_pass.hpp). Highway compiles the part between
// HWY_BEFORE_NAMESPACE and HWY_AFTER_NAMESPACE once per x86 target (foreach_target.h
// re-includes this file); run() picks the best one this machine supports.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dynamics/film_pass.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
// The periodic images of Box lane by lane, once per target (a Highway -inl header).
#include "geometry/box_lanes-inl.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "dynamics/film_pass.hpp"
#include "geometry/arc.hpp"

#ifndef FROTH_FILM_PASS_ONCE
#define FROTH_FILM_PASS_ONCE
namespace froth::film_pass {
namespace {

// Films [e0, e1), adding to res: the reference code, one film at a time.
void scalar_range(const Input& in, int32_t e0, int32_t e1, Result& res) {
  for (int32_t e = e0; e < e1; ++e) {
    const int32_t a = in.origin[2 * e], b = in.origin[2 * e + 1];
    const Vec2 mi = in.box.min_image_in_box({in.x[b] - in.x[a], in.y[b] - in.y[a]});
    const double cx = mi.x, cy = mi.y;
    const double d = std::sqrt(cx * cx + cy * cy);
    const double k = in.kappa[e];
    uint8_t flag = 0;
    double x = 0.5 * k * d;
    if (std::fabs(x) > 1.0) {
      flag |= kBeyond;
      x = std::copysign(1.0, x);
    }
    if (!std::isfinite(x) || !(d > 0.0)) flag |= kNotFinite;
    if (in.env_center && std::fabs(x - static_cast<double>(in.env_center[e])) > in.env_width) flag |= kEnvelope;
    if (d < in.rc) flag |= kShort;
    const double inv_d = 1.0 / d;
    const double ux = cx * inv_d, uy = cy * inv_d;  // n = (uy, -ux)
    // Straight films need no branch: the ratios are exactly 1 and 2/3 at x = 0, so s = d,
    // S = 0 and cos(alpha) = 1 exactly.
    const double cosa = arc_cos(x);
    const ArcMeasure m = arc_measure(d, x);
    const double s = m.s, S = m.S;
    double* c = in.chord + 3 * static_cast<int64_t>(e);
    c[0] = cx, c[1] = cy, c[2] = S;
    in.length[e] = s;
    double* t0 = in.tangent + 2 * static_cast<int64_t>(in.slot_he[2 * e]);
    double* t1 = in.tangent + 2 * static_cast<int64_t>(in.slot_he[2 * e + 1]);
    const ArcTangents t = arc_tangents(ux, uy, x, cosa);
    t0[0] = t.ax, t0[1] = t.ay;
    t1[0] = t.bx, t1[1] = t.by;
    in.flag[e] = flag;
    res.short_films += (flag & kShort) != 0;
    res.beyond += (flag & kBeyond) != 0;
    res.not_finite += (flag & kNotFinite) != 0;
    res.envelope += (flag & kEnvelope) != 0;
    res.length += s;
  }
}

}  // namespace
}  // namespace froth::film_pass
#endif

HWY_BEFORE_NAMESPACE();
namespace froth::film_pass {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The arc series of geometry/arc.hpp (arc_ratios_series) lane by lane: the same coefficients
// and the same Estrin tree, so each lane equals the scalar pair's result.
template <class D, class V>
HWY_INLINE void series(D d, V u, V& length, V& area) {
  const V u2 = u * u, u4 = u2 * u2, u8 = u4 * u4, u16 = u8 * u8;
  auto tree = [&](const double* c) {
    V q[9];
    for (int i = 0; i < 9; ++i) q[i] = hn::Set(d, c[2 * i]) + hn::Set(d, c[2 * i + 1]) * u;
    const V r0 = q[0] + q[1] * u2, r1 = q[2] + q[3] * u2, r2 = q[4] + q[5] * u2, r3 = q[6] + q[7] * u2;
    return ((r0 + r1 * u4) + (r2 + r3 * u4) * u8) + q[8] * u16;
  };
  length = tree(kArcLengthSeries);
  area = tree(kArcAreaSeries);
}

// Long on purpose (~110 lines): one vector loop whose every operation mirrors scalar_range's in
// the same order (test_film_pass.cpp compares the bits on every target); kept in one body so
// that the lanes' values stay in registers between the chord, the arc and the stores.
Result RunSimd(const Input& in, int32_t e0, int32_t e1) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<float, decltype(d)> df32;
  using V = hn::Vec<decltype(d)>;
  constexpr int32_t kMax = 16;
  const int32_t N = static_cast<int32_t>(hn::Lanes(d));
  Result res;
  if (N > kMax || N < 2) {
    scalar_range(in, e0, e1, res);
    return res;
  }
  const froth::HWY_NAMESPACE::BoxLanes<decltype(d)> box(d, in.box);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5), quarter = hn::Set(d, 0.25);
  const V rc = hn::Set(d, in.rc), width = hn::Set(d, in.env_width), series_u = hn::Set(d, kArcSeriesU);
  HWY_ALIGN double t0buf[2 * kMax], t1buf[2 * kMax];
  HWY_ALIGN double bx[kMax], bl[kMax], ba[kMax], bcx[kMax], bcy[kMax];
  // The arrays in locals: the stores below could alias `in` as far as the compiler knows.
  const double* HWY_RESTRICT X = in.x;
  const double* HWY_RESTRICT Y = in.y;
  const int32_t* HWY_RESTRICT origin = in.origin;
  const double* HWY_RESTRICT kappa = in.kappa;
  const float* HWY_RESTRICT env_center = in.env_center;
  double* HWY_RESTRICT chord = in.chord;
  double* HWY_RESTRICT length_out = in.length;
  const int32_t* HWY_RESTRICT slot_he = in.slot_he;
  double* HWY_RESTRICT tangent = in.tangent;
  uint8_t* HWY_RESTRICT flag = in.flag;
  double total = 0.0;  // arc lengths in film order, as the scalar code adds them
  int32_t e = e0;
  for (; e + N <= e1; e += N) {
    // The chords from scalar loads: the four gathers (AVX-512 here) they replace measured
    // 4-11% slower for the whole step, on one thread and two, 1e3 to 1e6 bubbles.
    for (int32_t i = 0; i < N; ++i) {
      const int32_t a = origin[2 * (e + i)], b = origin[2 * (e + i) + 1];
      bcx[i] = X[b] - X[a];
      bcy[i] = Y[b] - Y[a];
    }
    V cx = hn::Load(d, bcx), cy = hn::Load(d, bcy);
    box.min_image_in_box(cx, cy);
    const V dd = hn::Sqrt(cx * cx + cy * cy);
    V x = half * hn::LoadU(d, kappa + e) * dd;
    const auto beyond = hn::Abs(x) > one;
    x = hn::IfThenElse(beyond, hn::CopySign(one, x), x);
    const auto not_finite = hn::Or(hn::Not(hn::IsFinite(x)), hn::Not(dd > zero));
    auto envelope = hn::FirstN(d, 0);
    if (env_center) envelope = hn::Abs(x - hn::PromoteTo(d, hn::LoadU(df32, env_center + e))) > width;
    const auto short_film = dd < rc;
    const V inv_d = one / dd;
    const V ux = cx * inv_d, uy = cy * inv_d;
    const V u = x * x;
    V length, area;
    series(d, u, length, area);
    const auto outside = hn::Not(u <= series_u);
    if (!hn::AllFalse(d, outside)) {  // rare: the closed forms, film by film
      hn::Store(x, d, bx);
      hn::Store(length, d, bl);
      hn::Store(area, d, ba);
      for (int32_t i = 0; i < N; ++i) {
        if (bx[i] * bx[i] <= kArcSeriesU) continue;
        const ArcRatios r = arc_ratios(bx[i]);
        bl[i] = r.length;
        ba[i] = r.area;
      }
      length = hn::Load(d, bl);
      area = hn::Load(d, ba);
    }
    const V one_minus = one - u;
    const V cosa = hn::Sqrt(hn::IfThenElse(zero < one_minus, one_minus, zero));  // std::max(0, .)
    const V s = dd * length, S = quarter * dd * dd * x * area;
    const V cu = cosa * ux, cv = cosa * uy, xu = x * ux, xv = x * uy;
    // Chord, segment area and length in film order: whole vectors, no scatter.
    hn::StoreInterleaved3(cx, cy, S, d, chord + 3 * static_cast<int64_t>(e));
    hn::StoreU(s, d, length_out + e);
    // (-cos) u, not -(cos u): the same NaN sign as the scalar code when u is NaN.
    const V mcosa = hn::Neg(cosa);
    hn::StoreInterleaved2(cu + xv, cv - xu, d, t0buf);
    hn::StoreInterleaved2(mcosa * ux + xv, mcosa * uy - xu, d, t1buf);
    // The tangents to the vertex slots, so that the vertex pass streams (gathering them there
    // by half-edge measured slower).
    for (int32_t i = 0; i < N; ++i) {
      const int32_t f = e + i;
      std::memcpy(tangent + 2 * static_cast<int64_t>(slot_he[2 * f]), t0buf + 2 * i, 2 * sizeof(double));
      std::memcpy(tangent + 2 * static_cast<int64_t>(slot_he[2 * f + 1]), t1buf + 2 * i, 2 * sizeof(double));
      total += length_out[f];
    }
    const auto any = hn::Or(hn::Or(beyond, not_finite), hn::Or(envelope, short_film));
    if (hn::AllFalse(d, any)) {
      std::memset(flag + e, 0, static_cast<size_t>(N));
      continue;
    }
    uint8_t m[4][8] = {};
    hn::StoreMaskBits(d, short_film, m[0]);
    hn::StoreMaskBits(d, beyond, m[1]);
    hn::StoreMaskBits(d, not_finite, m[2]);
    hn::StoreMaskBits(d, envelope, m[3]);
    for (int32_t i = 0; i < N; ++i) {
      const int bit = (m[0][i / 8] >> (i % 8)) & 1, bb = (m[1][i / 8] >> (i % 8)) & 1,
                bn = (m[2][i / 8] >> (i % 8)) & 1, be = (m[3][i / 8] >> (i % 8)) & 1;
      flag[e + i] = static_cast<uint8_t>(bit * kShort | bb * kBeyond | bn * kNotFinite | be * kEnvelope);
    }
    res.short_films += static_cast<int64_t>(hn::CountTrue(d, short_film));
    res.beyond += static_cast<int64_t>(hn::CountTrue(d, beyond));
    res.not_finite += static_cast<int64_t>(hn::CountTrue(d, not_finite));
    res.envelope += static_cast<int64_t>(hn::CountTrue(d, envelope));
  }
  res.length = total;
  scalar_range(in, e, e1, res);
  return res;
}

}  // namespace HWY_NAMESPACE
}  // namespace froth::film_pass
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace froth::film_pass {

HWY_EXPORT(RunSimd);

namespace {
bool g_simd = true;
}

Result run(const Input& in, int32_t e0, int32_t e1) {
  if (!g_simd) return run_scalar(in, e0, e1);
  return HWY_DYNAMIC_DISPATCH(RunSimd)(in, e0, e1);
}

Result run_scalar(const Input& in, int32_t e0, int32_t e1) {
  Result res;
  scalar_range(in, e0, e1, res);
  return res;
}

void set_simd(bool on) { g_simd = on; }
bool simd() { return g_simd; }

const char* target_name() {
  const int64_t t = hwy::SupportedTargets() & HWY_TARGETS;
  return hwy::TargetName(t & -t);  // the lowest bit is the best target
}

}  // namespace froth::film_pass
#endif

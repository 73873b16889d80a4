// Box::min_image_in_box lane by lane, for the vectorised film pass (dynamics/film_pass.cpp):
// the same operations in the same order as the scalar code in box.hpp, so that both give the
// same bits (tests/dynamics/test_film_pass.cpp compares them on every SIMD target). A change
// of the box's periodic images changes both.
//
// A Highway "-inl" header: included inside HWY_BEFORE_NAMESPACE() once per SIMD target (its
// include guard toggles with HWY_TARGET_TOGGLE), so that its code is compiled for each.
#if defined(FROTH_GEOMETRY_BOX_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FROTH_GEOMETRY_BOX_LANES_INL_H_
#undef FROTH_GEOMETRY_BOX_LANES_INL_H_
#else
#define FROTH_GEOMETRY_BOX_LANES_INL_H_
#endif

#include "geometry/box.hpp"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace froth::HWY_NAMESPACE {

// The periods and the tilt broadcast once to vectors of tag D's lanes.
template <class D>
struct BoxLanes {
  using V = hwy::HWY_NAMESPACE::Vec<D>;
  bool tilted;  // an untilted box skips the tilt's two operations (the same bits either way)
  V Lx, Ly, tilt, half_Lx, half_Ly, minus_half_Lx, minus_half_Ly;
  BoxLanes(D d, const Box& box)
      : tilted(box.tilt != 0.0),
        Lx(hwy::HWY_NAMESPACE::Set(d, box.Lx)),
        Ly(hwy::HWY_NAMESPACE::Set(d, box.Ly)),
        tilt(hwy::HWY_NAMESPACE::Set(d, box.tilt)),
        half_Lx(hwy::HWY_NAMESPACE::Set(d, 0.5 * box.Lx)),
        half_Ly(hwy::HWY_NAMESPACE::Set(d, 0.5 * box.Ly)),
        minus_half_Lx(hwy::HWY_NAMESPACE::Neg(half_Lx)),
        minus_half_Ly(hwy::HWY_NAMESPACE::Neg(half_Ly)) {}
  // Box::min_image_in_box of the displacements (dx, dy) between positions inside the box:
  // y first, moving x by the tilt with it, then x.
  HWY_INLINE void min_image_in_box(V& dx, V& dy) const {
    namespace hn = hwy::HWY_NAMESPACE;
    const auto up = dy > half_Ly, down = dy < minus_half_Ly;
    dy = hn::IfThenElse(up, dy - Ly, hn::IfThenElse(down, dy + Ly, dy));
    if (tilted) dx = hn::IfThenElse(up, dx - tilt, hn::IfThenElse(down, dx + tilt, dx));
    dx = hn::IfThenElse(dx > half_Lx, dx - Lx, hn::IfThenElse(dx < minus_half_Lx, dx + Lx, dx));
  }
};

}  // namespace froth::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard

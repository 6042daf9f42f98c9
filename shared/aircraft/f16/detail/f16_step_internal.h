// Internals of the F-16 step that the flight control's tick (f16_flight_control.cc)
// shares; nobody else includes this. Same threading as f16_step.h: call from the thread
// that owns the state.
#pragma once

#include <expected>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/common/fault.h"
#include "shared/math/types.h"

namespace sortie::aircraft::detail {

// R_body_from_ned v for r = R_ned_from_body, written out (Eigen's transposed product is
// not inlined everywhere, and this runs up to three times per tick in wind).
inline math::Vec3 BodyFromNed(const math::Mat3& r, const math::Vec3& v) {
  return math::Vec3(r(0, 0) * v.x() + r(1, 0) * v.y() + r(2, 0) * v.z(),
                    r(0, 1) * v.x() + r(1, 1) * v.y() + r(2, 1) * v.z(),
                    r(0, 2) * v.x() + r(1, 2) * v.y() + r(2, 2) * v.z());
}

// StepF16 for a caller that has already validated the state (ValidateF16State) and,
// if wind_ned is not null, the wind (finite and not zero: null means calm air). Validates
// the controls, then steps as StepF16 does; the same faults, the state untouched on a
// fault. In wind, velocity_air_body_mps is the state's air-relative body velocity
// v_body - BodyFromNed(NedFromBody(state.body), wind), which the caller has at hand; the
// step starts from it instead of rotating the wind again (the step's renormalisation of
// the attitude moves that by rounding only). Ignored in calm air.
std::expected<void, Fault> StepF16WithCheckedState(const F16Model& model, const F16Controls& controls, double dt_s,
                                                   const math::Vec3* wind_ned, const math::Vec3& velocity_air_body_mps,
                                                   F16State& state);

}  // namespace sortie::aircraft::detail

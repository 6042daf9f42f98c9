// From a pilot's normalised stick to body-rate commands: dead zone, expo curve and the
// aircraft type's maximum rates. The wire carries normalised stick values; every type
// interprets them with its own StickShaping. Pure functions; any thread may call them.
#pragma once

#include <expected>

#include "shared/common/fault.h"
#include "shared/math/types.h"

namespace sortie::control {

// A pilot's inputs as a station sends them, normalised.
struct StickInput {
  double roll = 0.0;      // -1 (left) .. 1 (right)
  double pitch = 0.0;     // -1 (push, nose down) .. 1 (pull, nose up)
  double yaw = 0.0;       // -1 (left pedal) .. 1 (right pedal)
  double throttle = 0.0;  // 0 (idle) .. 1 (full)
};

struct StickShaping {
  // Deflections below this fraction of full travel command nothing; above it the
  // travel is rescaled so the command is continuous.
  double dead_zone = 0.0;
  // Blend between linear (0) and cubic (1): command = (1 - expo) x + expo x^3, for
  // fine control about the centre and full rate at the stop.
  double expo = 0.0;
  math::Vec3 max_rate_radps = math::Vec3::Zero();  // (p, q, r) at full deflection
};

// Stick values this far outside their range are taken as the range's end (a station's
// calibration may overshoot slightly); further out they are rejected.
inline constexpr double kStickClampMargin = 0.05;

// Checks and clamps the input: NaN and infinity are rejected, as are values further
// than kStickClampMargin outside -1..1 (throttle 0..1); values just outside are clamped.
// Fails naming the field ("stick.roll", ...).
std::expected<StickInput, Fault> ValidateStick(const StickInput& input);

// Body-rate command (p, q, r) in rad/s for a validated input.
math::Vec3 ShapeStick(const StickShaping& shaping, const StickInput& input);

}  // namespace sortie::control

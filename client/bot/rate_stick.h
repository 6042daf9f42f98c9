// How a scripted pilot moves the stick to get the body rates it wants: through the
// inverse of the type's stick shaping where the stick commands rates (the F-16's
// fly-by-wire, a trainer's assisted mode), and through a small PI loop on the rates it
// measures where the stick moves the surfaces (a trainer's mechanical controls). One
// per pilot (the PI loop has memory); any thread, one at a time.
#pragma once

#include <optional>

#include "shared/control/stick_shaping.h"
#include "shared/math/types.h"

namespace sortie::bot {

// The stick deflection (-1..1) that makes `shaping` command `rate_radps` about `axis`
// (0 roll, 1 pitch, 2 yaw); the rate is clamped to what full stick gives, and below
// 1e-4 rad/s (rounding noise) the stick stays centred.
double StickForRate(const control::StickShaping& shaping, int axis, double rate_radps);

class RateStick {
 public:
  // Gains of the PI loop for direct controls: stick per rad/s of error, and per rad of
  // its integral. Soft on purpose: a trainer's elevator at 0.3 stick already pitches at
  // several deg/s.
  static constexpr double kDirectGain = 1.5;
  static constexpr double kDirectIntegralGain = 1.0;
  static constexpr double kIntegralLimit = 0.5;  // stick from the integral, per axis

  // `shaping`: the type's rate shaping in the session's control mode, or nothing if
  // the stick moves surfaces.
  explicit RateStick(std::optional<control::StickShaping> shaping) : shaping_(std::move(shaping)) {}

  // Stick (roll, pitch, yaw) for the wanted rates, given the measured ones, held for
  // the next `dt_s` seconds.
  math::Vec3 Stick(const math::Vec3& wanted_radps, const math::Vec3& measured_radps, double dt_s);
  bool CommandsRates() const { return shaping_.has_value(); }

 private:
  std::optional<control::StickShaping> shaping_;
  math::Vec3 integral_ = math::Vec3::Zero();  // direct controls: stick from the integral
};

}  // namespace sortie::bot

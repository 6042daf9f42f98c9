#include "client/bot/rate_stick.h"

#include <algorithm>
#include <cmath>

namespace sortie::bot {
namespace {
constexpr double kNegligibleRateRadps = 1e-4;
}

double StickForRate(const control::StickShaping& shaping, int axis, double rate_radps) {
  const auto rate_of = [&](double stick) {
    control::StickInput input;
    (axis == 0 ? input.roll : axis == 1 ? input.pitch : input.yaw) = stick;
    return control::ShapeStick(shaping, input)[axis];
  };
  const double max_rate = rate_of(1.0);
  const double wanted = std::clamp(std::fabs(rate_radps), 0.0, max_rate);
  // Below this the wish is rounding noise; inverting it would sit on the dead zone's edge.
  if (wanted < kNegligibleRateRadps) return 0.0;
  // The shaping is odd and increasing in the deflection: bisect on 0..1.
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (low + high);
    (rate_of(mid) < wanted ? low : high) = mid;
  }
  return std::copysign(high, rate_radps);
}

math::Vec3 RateStick::Stick(const math::Vec3& wanted, const math::Vec3& measured, double dt_s) {
  math::Vec3 stick;
  if (shaping_) {
    for (int axis = 0; axis < 3; ++axis) stick[axis] = StickForRate(*shaping_, axis, wanted[axis]);
    return stick;
  }
  const math::Vec3 error = wanted - measured;
  for (int axis = 0; axis < 3; ++axis) {
    integral_[axis] = std::clamp(integral_[axis] + kDirectIntegralGain * error[axis] * dt_s, -kIntegralLimit,
                                 kIntegralLimit);
    stick[axis] = std::clamp(kDirectGain * error[axis] + integral_[axis], -1.0, 1.0);
  }
  return stick;
}

}  // namespace sortie::bot

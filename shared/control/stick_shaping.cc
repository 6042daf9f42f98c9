#include "shared/control/stick_shaping.h"

#include <algorithm>
#include <cmath>

namespace sortie::control {
namespace {

std::expected<double, Fault> Checked(std::string_view field, double value, double lo, double hi) {
  if (!std::isfinite(value)) return std::unexpected(Fault{field, "is not finite", value});
  if (value < lo - kStickClampMargin || value > hi + kStickClampMargin)
    return std::unexpected(Fault{field, "is outside its range", value});
  return std::clamp(value, lo, hi);
}

double Shape(const StickShaping& s, double x) {
  const double magnitude = std::fabs(x);
  if (magnitude <= s.dead_zone) return 0.0;
  const double travel = (magnitude - s.dead_zone) / (1.0 - s.dead_zone);
  const double curved = (1.0 - s.expo) * travel + s.expo * travel * travel * travel;
  return std::copysign(curved, x);
}

}  // namespace

std::expected<StickInput, Fault> ValidateStick(const StickInput& in) {
  StickInput out;
  auto roll = Checked("stick.roll", in.roll, -1.0, 1.0);
  if (!roll) return std::unexpected(roll.error());
  auto pitch = Checked("stick.pitch", in.pitch, -1.0, 1.0);
  if (!pitch) return std::unexpected(pitch.error());
  auto yaw = Checked("stick.yaw", in.yaw, -1.0, 1.0);
  if (!yaw) return std::unexpected(yaw.error());
  auto throttle = Checked("stick.throttle", in.throttle, 0.0, 1.0);
  if (!throttle) return std::unexpected(throttle.error());
  out.roll = *roll;
  out.pitch = *pitch;
  out.yaw = *yaw;
  out.throttle = *throttle;
  return out;
}

math::Vec3 ShapeStick(const StickShaping& s, const StickInput& in) {
  return math::Vec3(Shape(s, in.roll) * s.max_rate_radps.x(), Shape(s, in.pitch) * s.max_rate_radps.y(),
                    Shape(s, in.yaw) * s.max_rate_radps.z());
}

}  // namespace sortie::control

#include "shared/motion/platform_geometry.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <string>
#include <type_traits>

#include "shared/motion/platform_kinematics.h"

namespace sortie::motion {
namespace {

// A failed check whose message is printf-formatted (g++ 12 has no std::format).
[[gnu::format(printf, 1, 2)]] std::expected<void, Error> Fail(const char* format, ...) {
  char text[256];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return std::unexpected(Error{text});
}

std::expected<void, Error> CheckPositive(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    return Fail("%s must be finite and positive (is %g)", name, value);
  return {};
}

std::expected<void, Error> CheckLimits(std::span<const ActuatorLimits> limits) {
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const ActuatorLimits& l = limits[i];
    if (!std::isfinite(l.min) || !std::isfinite(l.max) || !(l.min < l.max))
      return Fail("actuator %zu: limits min %g and max %g must be finite with min < max", i, l.min,
                  l.max);
    if (!std::isfinite(l.max_speed) || !(l.max_speed > 0.0))
      return Fail("actuator %zu: max speed must be finite and positive (is %g)", i, l.max_speed);
    if (!std::isfinite(l.max_accel) || !(l.max_accel > 0.0))
      return Fail("actuator %zu: max acceleration must be finite and positive (is %g)", i,
                  l.max_accel);
  }
  return {};
}

std::expected<void, Error> CheckSizes(const StewartGeometry& g) {
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    if (!g.base_anchors_m[i].allFinite()) return Fail("leg %zu: base anchor is not finite", i);
    if (!g.platform_anchors_m[i].allFinite())
      return Fail("leg %zu: platform anchor is not finite", i);
  }
  if (auto r = CheckPositive("neutral height", g.neutral_height_m); !r) return r;
  if (g.rotary) {
    if (auto r = CheckPositive("servo arm length", g.rotary->arm_length_m); !r) return r;
    if (auto r = CheckPositive("rod length", g.rotary->rod_length_m); !r) return r;
    for (std::size_t i = 0; i < kStewartLegs; ++i)
      if (!std::isfinite(g.rotary->arm_beta_rad[i]))
        return Fail("servo %zu: arm direction is not finite", i);
  }
  return {};
}

std::expected<void, Error> CheckSizes(const Rps3Geometry& g) {
  if (auto r = CheckPositive("base radius", g.base_radius_m); !r) return r;
  if (auto r = CheckPositive("platform radius", g.platform_radius_m); !r) return r;
  return CheckPositive("neutral height", g.neutral_height_m);
}

std::expected<void, Error> CheckSizes(const Seat2DofGeometry& g) {
  if (auto r = CheckPositive("neutral (pivot) height", g.neutral_height_m); !r) return r;
  if (!std::isfinite(g.actuator_x_m) || g.actuator_x_m == 0.0)
    return Fail("actuator x must be finite and non-zero (is %g)", g.actuator_x_m);
  return CheckPositive("actuator y", g.actuator_y_m);
}

const char* UnitOf(const PlatformGeometry& geometry) {
  const auto* stewart = std::get_if<StewartGeometry>(&geometry);
  return stewart && stewart->rotary ? "rad" : "m";
}

}  // namespace

StewartAnchors PairedAnchors(double base_radius_m, double platform_radius_m,
                             double base_pair_separation_rad, double platform_pair_separation_rad,
                             double layout_rotation_rad) {
  constexpr double kThird = 2.0 * std::numbers::pi / 3.0;
  const auto on_circle = [&](double radius, double angle) {
    const double a = angle + layout_rotation_rad;
    return math::Vec3(radius * std::cos(a), radius * std::sin(a), 0.0);
  };
  StewartAnchors anchors;
  for (std::size_t k = 0; k < 3; ++k) {
    const double base_k = kThird * static_cast<double>(k);
    const double platform_k = base_k + std::numbers::pi / 3.0;
    anchors.base_m[2 * k] = on_circle(base_radius_m, base_k + 0.5 * base_pair_separation_rad);
    anchors.base_m[2 * k + 1] =
        on_circle(base_radius_m, base_k + kThird - 0.5 * base_pair_separation_rad);
    anchors.platform_m[2 * k] =
        on_circle(platform_radius_m, platform_k - 0.5 * platform_pair_separation_rad);
    anchors.platform_m[2 * k + 1] =
        on_circle(platform_radius_m, platform_k + 0.5 * platform_pair_separation_rad);
  }
  return anchors;
}

DofSet PlatformDofs(const PlatformGeometry& geometry) {
  return std::visit(
      [](const auto& g) -> DofSet {
        using G = std::decay_t<decltype(g)>;
        const DofSet tilt = DofSet{}.With(Dof::kRoll).With(Dof::kPitch);
        if constexpr (std::is_same_v<G, StewartGeometry>)
          return tilt.With(Dof::kSurge).With(Dof::kSway).With(Dof::kHeave).With(Dof::kYaw);
        else if constexpr (std::is_same_v<G, Rps3Geometry>)
          return tilt.With(Dof::kHeave);
        else
          return tilt;
      },
      geometry);
}

std::size_t ActuatorCount(const PlatformGeometry& geometry) { return LimitsOf(geometry).size(); }

std::span<const ActuatorLimits> LimitsOf(const PlatformGeometry& geometry) {
  return std::visit([](const auto& g) { return std::span<const ActuatorLimits>(g.limits); },
                    geometry);
}

std::expected<void, Error> Validate(const PlatformGeometry& geometry) {
  if (auto r = std::visit([](const auto& g) { return CheckSizes(g); }, geometry); !r) return r;
  const std::span<const ActuatorLimits> limits = LimitsOf(geometry);
  if (auto r = CheckLimits(limits); !r) return r;
  const ActuatorCommand neutral = ActuatorValuesUnchecked(geometry, PlatformPose{});
  const char* unit = UnitOf(geometry);
  for (std::size_t i = 0; i < neutral.count; ++i) {
    const double v = neutral.value[i];
    if (std::isnan(v))
      return Fail(
          "actuator %zu: no servo arm angle reaches the neutral pose (rod too short or too long)",
          i);
    if (!(v >= limits[i].min && v <= limits[i].max))
      return Fail(
          "actuator %zu: neutral value %.6g %s is outside its limits [%.6g, %.6g] %s, so "
          "the platform cannot reach neutral",
          i, v, unit, limits[i].min, limits[i].max, unit);
  }
  return {};
}

}  // namespace sortie::motion

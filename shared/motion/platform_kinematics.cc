#include "shared/motion/platform_kinematics.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace sortie::motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Platform centre in base axes.
math::Vec3 CentreOf(double neutral_height_m, const PlatformPose& pose) {
  return math::Vec3(0.0, 0.0, -neutral_height_m) + pose.position_m;
}

double WrapPi(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

// Notes 1b with up = -z: the arm tip is at a + arm·(cos α cos β, cos α sin β, -sin α),
// and |P - tip| = rod gives M sin α + N cos α = L with d = P - a,
// L = |d|² - (rod² - arm²), M = 2·arm·(-d_z), N = 2·arm·(cos β d_x + sin β d_y).
// Both roots α = asin(L/√(M²+N²)) - atan2(N, M) and π - asin(...) - atan2(N, M) are
// wrapped to (-π, π] and the one nearer horizontal is taken.
double ArmAngle(const math::Vec3& d, double arm_m, double rod_m, double beta_rad) {
  const double big_l = d.squaredNorm() - (rod_m * rod_m - arm_m * arm_m);
  const double big_m = 2.0 * arm_m * -d.z();
  const double big_n = 2.0 * arm_m * (std::cos(beta_rad) * d.x() + std::sin(beta_rad) * d.y());
  const double r = std::hypot(big_m, big_n);
  if (!(r > 0.0) || !(std::abs(big_l) <= r)) return kNaN;
  const double s = std::asin(big_l / r);
  const double phi = std::atan2(big_n, big_m);
  const double a1 = WrapPi(s - phi);
  const double a2 = WrapPi(std::numbers::pi - s - phi);
  return std::abs(a1) <= std::abs(a2) ? a1 : a2;
}

ActuatorCommand StewartValues(const StewartGeometry& g, const PlatformPose& pose) {
  ActuatorCommand out;
  out.count = static_cast<std::uint8_t>(kStewartLegs);
  const math::Mat3 r = RotationOf(pose);
  const math::Vec3 c = CentreOf(g.neutral_height_m, pose);
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    const math::Vec3 d = c + r * g.platform_anchors_m[i] - g.base_anchors_m[i];
    out.value[i] = g.rotary ? ArmAngle(d, g.rotary->arm_length_m, g.rotary->rod_length_m,
                                       g.rotary->arm_beta_rad[i])
                            : d.norm();
  }
  return out;
}

ActuatorCommand Rps3Values(const Rps3Geometry& g, const PlatformPose& pose) {
  ActuatorCommand out;
  out.count = static_cast<std::uint8_t>(kRps3Legs);
  const PlatformPose actual = ActualPose(g, pose);
  const math::Mat3 r = RotationOf(actual);
  const math::Vec3 c = CentreOf(g.neutral_height_m, actual);
  for (std::size_t i = 0; i < kRps3Legs; ++i) {
    const double theta = static_cast<double>(i) * 2.0 * std::numbers::pi / 3.0;
    const math::Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
    out.value[i] = (c + r * (g.platform_radius_m * radial) - g.base_radius_m * radial).norm();
  }
  return out;
}

ActuatorCommand Seat2DofValues(const Seat2DofGeometry& g, const PlatformPose& pose) {
  ActuatorCommand out;
  out.count = static_cast<std::uint8_t>(kSeat2DofActuators);
  const math::Mat3 r = RotationOf(ActualPose(g, pose));
  for (std::size_t i = 0; i < kSeat2DofActuators; ++i) {
    const double side = i == 0 ? -1.0 : 1.0;
    const math::Vec3 attachment(g.actuator_x_m, side * g.actuator_y_m, 0.0);
    out.value[i] = g.neutral_height_m - (r * attachment).z();
  }
  return out;
}

}  // namespace

Rps3Parasitic ParasiticMotion(const Rps3Geometry& geometry, double roll_rad, double pitch_rad) {
  const double sr = std::sin(roll_rad), cr = std::cos(roll_rad);
  const double sp = std::sin(pitch_rad), cp = std::cos(pitch_rad);
  const double yaw = std::atan2(sr * sp, cr + cp);
  const double sy = std::sin(yaw), cy = std::cos(yaw);
  const double h = geometry.platform_radius_m;
  return Rps3Parasitic{0.5 * h * (cy * cp - sy * sr * sp - cy * cr), -h * sy * cp, yaw};
}

PlatformPose ActualPose(const PlatformGeometry& geometry, const PlatformPose& pose) {
  return std::visit(
      [&](const auto& g) -> PlatformPose {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, StewartGeometry>) {
          return pose;
        } else if constexpr (std::is_same_v<G, Rps3Geometry>) {
          const Rps3Parasitic p = ParasiticMotion(g, pose.roll_rad, pose.pitch_rad);
          return PlatformPose{math::Vec3(p.x_m, p.y_m, pose.position_m.z()), pose.roll_rad,
                              pose.pitch_rad, p.yaw_rad};
        } else {
          return PlatformPose{math::Vec3::Zero(), pose.roll_rad, pose.pitch_rad, 0.0};
        }
      },
      geometry);
}

ActuatorCommand ActuatorValuesUnchecked(const PlatformGeometry& geometry,
                                        const PlatformPose& pose) {
  return std::visit(
      [&](const auto& g) -> ActuatorCommand {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, StewartGeometry>) {
          return StewartValues(g, pose);
        } else if constexpr (std::is_same_v<G, Rps3Geometry>) {
          return Rps3Values(g, pose);
        } else {
          return Seat2DofValues(g, pose);
        }
      },
      geometry);
}

std::optional<ActuatorCommand> Solve(const PlatformGeometry& geometry, const PlatformPose& pose) {
  if (!IsFinite(pose)) return std::nullopt;
  const ActuatorCommand values = ActuatorValuesUnchecked(geometry, pose);
  const std::span<const ActuatorLimits> limits = LimitsOf(geometry);
  for (std::size_t i = 0; i < values.count; ++i) {
    // Written so that NaN fails.
    if (!(values.value[i] >= limits[i].min && values.value[i] <= limits[i].max))
      return std::nullopt;
  }
  return values;
}

PlatformPose ReachablePose(const PlatformGeometry& geometry, const PlatformPose& wanted) {
  if (!IsFinite(wanted)) return PlatformPose{};
  if (IsReachable(geometry, wanted)) return wanted;
  assert(IsReachable(geometry, PlatformPose{}) && "Validate(geometry) first");
  // The first unreachable step along the line, then bisection within it: a rotary
  // platform's reachable part of a line can have gaps, and a bisection over the whole
  // line could land beyond one, making the pose jump as the wanted one moves.
  double lo = 0.0, hi = 1.0;  // Scaled(wanted, lo) reachable, Scaled(wanted, hi) not
  for (int k = 1; k < kReachableScanSteps; ++k) {
    const double t = static_cast<double>(k) / kReachableScanSteps;
    if (!IsReachable(geometry, Scaled(wanted, t))) {
      hi = t;
      break;
    }
    lo = t;
  }
  for (int i = 0; i < kReachableBisectionIterations; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (IsReachable(geometry, Scaled(wanted, mid)))
      lo = mid;
    else
      hi = mid;
  }
  return Scaled(wanted, lo);
}

}  // namespace sortie::motion

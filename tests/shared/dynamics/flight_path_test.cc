// The paper's wind-axis variables (V, chi, gamma, mu, alpha, beta) recovered from the
// integrated state.
#include "shared/dynamics/flight_path.h"

#include <gtest/gtest.h>

#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::dynamics {
namespace {

using math::Vec3;
using units::DegToRad;

TEST(FlightPath, WingsLevelClimbHasGammaEqualToPitchMinusAlpha) {
  RigidBodyState x;
  const double alpha = DegToRad(4.0), pitch = DegToRad(10.0), yaw = DegToRad(30.0);
  x.velocity_body_mps = 150.0 * Vec3(std::cos(alpha), 0.0, std::sin(alpha));
  x.q_ned_from_body = math::QuatFromEuler({0.0, pitch, yaw});
  const FlightPath f = FlightPathOf(x);
  EXPECT_NEAR(f.air.airspeed_mps, 150.0, 1e-12);
  EXPECT_NEAR(f.air.alpha_rad, alpha, 1e-14);
  EXPECT_NEAR(f.air.beta_rad, 0.0, 1e-14);
  EXPECT_NEAR(f.flight_path_angle_rad, pitch - alpha, 1e-12);
  EXPECT_NEAR(f.heading_rad, yaw, 1e-12);
  EXPECT_NEAR(f.velocity_roll_rad, 0.0, 1e-12);
}

TEST(FlightPath, WindAxesReproduceTheVelocityDirection) {
  // Whatever the attitude, chi and gamma describe the NED velocity direction, and the
  // wind frame rebuilt from (chi, gamma, mu) and (alpha, beta) is the body attitude.
  RigidBodyState x;
  x.velocity_body_mps = Vec3(180.0, 14.0, 25.0);
  x.q_ned_from_body = math::QuatFromEuler({DegToRad(60.0), DegToRad(-15.0), DegToRad(200.0 - 360.0)});
  const FlightPath f = FlightPathOf(x);
  const Vec3 v_ned = x.q_ned_from_body * x.velocity_body_mps;
  EXPECT_NEAR(f.heading_rad, std::atan2(v_ned.y(), v_ned.x()), 1e-12);
  EXPECT_NEAR(f.flight_path_angle_rad, -std::asin(v_ned.z() / v_ned.norm()), 1e-12);
  const math::Mat3 r_ned_from_wind =
      math::RotationFromEuler({f.velocity_roll_rad, f.flight_path_angle_rad, f.heading_rad});
  const math::Mat3 rebuilt =
      r_ned_from_wind * math::BodyFromWind(f.air.alpha_rad, f.air.beta_rad).transpose();
  EXPECT_LT((rebuilt - x.q_ned_from_body.toRotationMatrix()).norm(), 1e-12);
}

TEST(FlightPath, AirAngleRatesMatchFiniteDifferences) {
  const Vec3 v(150.0, -8.0, 20.0), v_dot(-3.0, 4.0, 9.0);
  const AirAngleRates r = AirAngleRatesOf(v, v_dot);
  const double h = 1e-6;
  const AirAngles a0 = AirAnglesOf(v - h * v_dot), a1 = AirAnglesOf(v + h * v_dot);
  // Central difference: error O(h^2) ~ 1e-12 relative; 1e-7 leaves room for rounding.
  EXPECT_NEAR(r.airspeed_mps2, (a1.airspeed_mps - a0.airspeed_mps) / (2 * h), 1e-7);
  EXPECT_NEAR(r.alpha_radps, (a1.alpha_rad - a0.alpha_rad) / (2 * h), 1e-7);
  EXPECT_NEAR(r.beta_radps, (a1.beta_rad - a0.beta_rad) / (2 * h), 1e-7);
}

TEST(FlightPath, BodyAtRestHasZeroAirAngles) {
  const AirAngles a = AirAnglesOf(Vec3::Zero());
  EXPECT_EQ(a.airspeed_mps, 0.0);
  EXPECT_EQ(a.alpha_rad, 0.0);
  EXPECT_EQ(a.beta_rad, 0.0);
}

}  // namespace
}  // namespace sortie::dynamics

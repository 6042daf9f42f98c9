// The C172's controls: the mechanical gearing and its limits, the flap lever (one
// detent per press) and the motor's traverse times, the trim rate, and the beginner's
// rate-command mode (holds attitude hands off, follows a roll command, winds up no
// integral against a stop).
#include "shared/aircraft/c172/c172_flight_control.h"

#include <gtest/gtest.h>

#include <cmath>

#include "shared/math/rotation.h"
#include "tests/shared/aircraft/c172/c172_test_support.h"

namespace sortie::aircraft {
namespace {

using testing::GroundStart;
using testing::Model;
using testing::StillAir;
using testing::StraightTrim;
using units::DegToRad;

TEST(C172Controls, StickAndPedalsMoveTheSurfacesWithinTheDataLimits) {
  C172Demand d;
  d.stick.pitch = 1.0;  // full pull
  d.stick.roll = 1.0;   // full right
  d.stick.yaw = -1.0;   // full left pedal
  C172Controls u = C172MechanicalControls(Model(), d, 0.0);
  EXPECT_DOUBLE_EQ(u.elevator_rad, DegToRad(-28.0));
  EXPECT_DOUBLE_EQ(u.aileron_rad, DegToRad(15.0));  // the left aileron goes down 15 deg
  EXPECT_DOUBLE_EQ(u.rudder_rad, DegToRad(16.0));   // trailing edge left: nose left
  EXPECT_DOUBLE_EQ(u.nose_steer_rad, DegToRad(-10.0));
  d.stick = {-1.0, -1.0, 1.0, 0.0};
  u = C172MechanicalControls(Model(), d, 0.0);
  EXPECT_DOUBLE_EQ(u.elevator_rad, DegToRad(23.0));
  EXPECT_DOUBLE_EQ(u.aileron_rad, DegToRad(-20.0));
  EXPECT_DOUBLE_EQ(u.rudder_rad, DegToRad(-16.0));
  // The trim shifts the elevator's neutral; stick plus trim stops at the travel's end.
  d.stick = {};
  const double trim = C172TrimForElevator(Model(), DegToRad(-5.0));
  EXPECT_NEAR(C172MechanicalControls(Model(), d, trim).elevator_rad, DegToRad(-5.0), 1e-15);
  d.stick.pitch = 1.0;
  EXPECT_DOUBLE_EQ(C172MechanicalControls(Model(), d, trim).elevator_rad, DegToRad(-28.0));
}

TEST(C172Controls, FlapButtonsMoveTheLeverOneDetentPerPressAndTheMotorFollows) {
  const C172Trim start = GroundStart();
  C172State state = start.state;
  C172Demand d = start.demand;
  const auto tick = [&](int n) {
    for (int k = 0; k < n; ++k) ASSERT_TRUE(TickC172(Model(), d, StillAir(), state));
  };
  // Held for half a second: one press, one detent.
  d.buttons = control::kButtonFlapsDown;
  tick(500);
  EXPECT_EQ(state.flap_detent, 1u);
  d.buttons = 0;
  // The motor runs 0 -> 10 deg in 2 s (the data's traverse time): 5 deg after 1 s of
  // running, 10 deg at 2 s.
  tick(500);
  EXPECT_NEAR(units::RadToDeg(state.flap_rad), 5.0, 1e-9);
  tick(1000);
  EXPECT_NEAR(units::RadToDeg(state.flap_rad), 10.0, 1e-12);
  // Two more presses: 10 -> 30 deg at 1 s per 10 deg.
  for (int press = 0; press < 2; ++press) {
    d.buttons = control::kButtonFlapsDown;
    tick(50);
    d.buttons = 0;
    tick(50);
  }
  EXPECT_EQ(state.flap_detent, 3u);
  tick(1801);  // 2 s after the first of the two presses, and the tick that arrives
  EXPECT_NEAR(units::RadToDeg(state.flap_rad), 30.0, 1e-12);
  // A further press does nothing; an up press starts back at the same rates.
  d.buttons = control::kButtonFlapsDown;
  tick(10);
  d.buttons = 0;
  tick(10);
  EXPECT_EQ(state.flap_detent, 3u);
  d.buttons = control::kButtonFlapsUp;
  tick(500);
  EXPECT_EQ(state.flap_detent, 2u);
  EXPECT_NEAR(units::RadToDeg(state.flap_rad), 25.0, 1e-9);
}

TEST(C172Controls, HeldTrimButtonsRunTheTrimAtItsRate) {
  const C172Trim trim = StraightTrim(90.0, 1000.0);
  C172State state = trim.state;
  C172Demand d = trim.demand;
  d.buttons = control::kButtonTrimNoseUp;
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(TickC172(Model(), d, StillAir(), state));
  // 2 s at 0.1 per second.
  EXPECT_NEAR(state.pitch_trim - trim.state.pitch_trim, 2.0 * kC172TrimRatePerS, 1e-12);
  EXPECT_LT(state.surface_rad.x(), trim.controls.elevator_rad);  // trailing edge further up
  // Both buttons cancel; the trim stops at its ends.
  d.buttons = control::kButtonTrimNoseUp | control::kButtonTrimNoseDown;
  const double held = state.pitch_trim;
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(TickC172(Model(), d, StillAir(), state));
  EXPECT_EQ(state.pitch_trim, held);
}

TEST(C172Assisted, HandsOffItHoldsTheAttitude) {
  // Trimmed, then a 0.2 rad/s roll disturbance: the rate loop brings every rate back to
  // zero and holds it there, where the mechanical aircraft would keep rolling off.
  const C172Trim trim = StraightTrim(100.0, 1000.0);
  C172State assisted = trim.state, mechanical = trim.state;
  assisted.body.omega_body_radps.x() = mechanical.body.omega_body_radps.x() = 0.2;
  assisted.rate_reference_radps.setZero();
  C172Demand d = trim.demand;
  d.stick.roll = d.stick.yaw = 0.0;
  C172Demand a = d;
  a.mode = control::ControlMode::kAssisted;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_TRUE(TickC172(Model(), a, StillAir(), assisted));
    ASSERT_TRUE(TickC172(Model(), d, StillAir(), mechanical));
  }
  EXPECT_TRUE(assisted.control_flags & kC172AssistedEngaged);
  EXPECT_LT(assisted.body.omega_body_radps.norm(), DegToRad(0.2));
  const double bank = math::EulerFromQuat(assisted.body.q_ned_from_body).roll_rad;
  EXPECT_LT(std::fabs(bank), DegToRad(10.0));
  EXPECT_GT(std::fabs(math::EulerFromQuat(mechanical.body.q_ned_from_body).roll_rad),
            std::fabs(bank));
}

TEST(C172Assisted, FollowsARollRateCommand) {
  const C172Trim trim = StraightTrim(100.0, 1000.0);
  C172State state = trim.state;
  C172Demand d = trim.demand;
  d.mode = control::ControlMode::kAssisted;
  d.stick.roll = 0.5;  // shaped (3 % dead zone, 0.3 expo, 30 deg/s at the stop): 11.2 deg/s
  const double command = control::ShapeStick(Model().assisted_shaping, d.stick).x();
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(TickC172(Model(), d, StillAir(), state));
  // After 2 s (the reference's 0.3 s lag long past) the roll rate tracks the command.
  EXPECT_NEAR(state.body.omega_body_radps.x(), command, 0.05 * command);
  EXPECT_EQ(state.control_flags & kC172AileronSaturated, 0u);
}

TEST(C172Assisted, AnElevatorAgainstItsStopFreezesThePitchIntegral) {
  // Full pull at a low airspeed asks for more pitch rate than the elevator can give near
  // the stall; the integral must stop growing while the elevator sits at its stop.
  const C172Trim trim = StraightTrim(60.0, 1000.0);
  C172State state = trim.state;
  C172Demand d = trim.demand;
  d.mode = control::ControlMode::kAssisted;
  d.stick.pitch = 1.0;
  d.stick.throttle = 0.0;
  bool saw_frozen = false;
  double integral_when_frozen = 0.0;
  for (int k = 0; k < 6000; ++k) {
    ASSERT_TRUE(TickC172(Model(), d, StillAir(), state));
    if ((state.control_flags & kC172PitchIntegratorFrozen) != 0) {
      if (!saw_frozen) integral_when_frozen = state.rate_error_integral_rad.y();
      saw_frozen = true;
      EXPECT_TRUE(state.control_flags & kC172ElevatorSaturated);
    }
  }
  ASSERT_TRUE(saw_frozen);
  // Frozen, not winding up: the integral stays within a few ticks' growth of where the
  // freeze began (it may unfreeze briefly as the stall changes the error's sign).
  EXPECT_LT(std::fabs(state.rate_error_integral_rad.y()), std::fabs(integral_when_frozen) + 0.2);
}

TEST(C172Assisted, OnTheGroundTheControlsStayMechanical) {
  const C172Trim start = GroundStart();
  C172State state = start.state;
  C172Demand d = start.demand;
  d.mode = control::ControlMode::kAssisted;
  d.stick.pitch = 0.5;
  ASSERT_TRUE(TickC172(Model(), d, StillAir(), state));
  EXPECT_EQ(state.control_flags & kC172AssistedEngaged, 0u);
  EXPECT_DOUBLE_EQ(state.surface_rad.x(), 0.5 * Model().elevator_min_rad);
  EXPECT_EQ(state.rate_error_integral_rad, math::Vec3::Zero());
}

}  // namespace
}  // namespace sortie::aircraft

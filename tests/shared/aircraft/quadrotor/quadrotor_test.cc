// The quadrotor (shared/aircraft/quadrotor, shared/vehicle/quadrotor): the data and its
// physics (hover speed, thrust to weight), hover held for a minute in both modes, rate
// steps with their rise times and overshoots, motor saturation keeping roll and pitch
// with no integrator wind-up, take-off from and landing on the skids, the state list
// and bit-for-bit determinism, and bad input never reaching the state.
//
// Numbers a test measures are printed ("[quadrotor] ...") so that the README's table can
// quote them; each bound asserted says why it is what it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "shared/aircraft/quadrotor/quadrotor_flight_control.h"
#include "shared/aircraft/quadrotor/quadrotor_model.h"
#include "shared/aircraft/quadrotor/quadrotor_step.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/vehicle/quadrotor/quadrotor_vehicle.h"
#include "shared/vehicle/state_pack.h"

namespace sortie::aircraft {
namespace {

using dynamics::FieldRole;
using units::DegToRad;
using units::RadToDeg;

const QuadrotorModel& Model() {
  static const QuadrotorModel model = *MakeEmbeddedQuadrotorModel();
  return model;
}

const environment::Terrain& Field() {
  static const environment::Terrain terrain = *environment::Terrain::Flat(
      100.0, {environment::Runway{"36", 0.0, 0.0, 100.0, 0.0, 1000.0, 30.0}});
  return terrain;
}

environment::Environment StillAir() { return {&Field(), math::Vec3::Zero()}; }

QuadrotorTrim Hover(double altitude_m = 200.0) {
  QuadrotorTrimRequest r;
  r.altitude_m = altitude_m;
  r.heading_rad = DegToRad(30.0);
  return *TrimQuadrotor(Model(), r, Field());
}

QuadrotorTrim OnGround() {
  QuadrotorTrimRequest r;
  r.on_ground = true;
  r.north_m = 50.0;
  return *TrimQuadrotor(Model(), r, Field());
}

QuadrotorDemand Demand(double throttle, control::ControlMode mode) {
  QuadrotorDemand d;
  d.stick.throttle = throttle;
  d.mode = mode;
  return d;
}

std::vector<unsigned char> IntegratedBytes(const QuadrotorState& s) {
  std::vector<unsigned char> bytes;
  VisitQuadrotorState(s, [&](std::string_view, const auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    const auto* p = reinterpret_cast<const unsigned char*>(&field);
    bytes.insert(bytes.end(), p, p + sizeof field);
  });
  return bytes;
}

void Fly(const QuadrotorDemand& d, int ticks, QuadrotorState& s,
         const environment::Environment& env = StillAir()) {
  for (int k = 0; k < ticks; ++k) {
    const auto ticked = TickQuadrotor(Model(), d, env, s);
    ASSERT_TRUE(ticked.has_value()) << Describe(ticked.error());
  }
}

// --- The data and its physics.

TEST(QuadrotorData, TheIrisRowsLoadAndReproduceTheDataSetsDerivedRows) {
  const QuadrotorData& d = Model().data;
  EXPECT_EQ(d.mass_base_link_kg, 1.5);
  EXPECT_EQ(d.thrust_coefficient, 5.84e-6);
  // The data set's own derived rows use the base link's 1.5 kg: reproduced from the rows
  // read to their printed precision (794 rad/s, 1.92), which checks kF, the speed limit
  // and the mass were read as the source gives them.
  const double g = units::kStandardGravityMps2;
  EXPECT_NEAR(std::sqrt(d.mass_base_link_kg * g / (4.0 * d.thrust_coefficient)),
              d.xcheck_hover_rotor_speed_radps, 0.5);
  EXPECT_NEAR(4.0 * d.thrust_coefficient * d.max_rotor_speed_radps * d.max_rotor_speed_radps /
                  (d.mass_base_link_kg * g),
              d.xcheck_thrust_to_weight, 0.005);
  // The model flies all of Gazebo's links: 1.545 kg, hover at 805 rad/s, T/W 1.87.
  EXPECT_NEAR(Model().mass.mass_kg, 1.545, 1e-12);
  EXPECT_NEAR(Model().hover_rotor_speed_radps, 805.4, 0.05);
  EXPECT_NEAR(Model().max_thrust_n / Model().weight_n, 1.866, 0.0005);
}

TEST(QuadrotorData, AnUnknownOrMisspeltNameFailsNamingFileLineAndName) {
  const auto files = EmbeddedQuadrotorDataFiles();
  ASSERT_EQ(files.size(), 1u);
  std::string text(files[0].text);
  const std::size_t at = text.find("iris.kF,");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "iris.kf,");
  const auto loaded = LoadQuadrotorData(
      [&](std::string_view) -> std::expected<std::string, Error> { return text; });
  ASSERT_FALSE(loaded.has_value());
  EXPECT_NE(loaded.error().message.find("parameters.csv:16: unknown name 'iris.kf'"),
            std::string::npos)
      << loaded.error().message;
  std::string unit(files[0].text);
  unit.replace(unit.find("0.0125,s,"), 9, "0.0125,ms,");
  const auto bad_unit = LoadQuadrotorData(
      [&](std::string_view) -> std::expected<std::string, Error> { return unit; });
  ASSERT_FALSE(bad_unit.has_value());
  EXPECT_NE(bad_unit.error().message.find("expected unit 's' for 'iris.motor_time_constant_up'"),
            std::string::npos);
}

TEST(QuadrotorMixer, TheWrenchOfTheFourThrustsFollowsTheReadmesXLayout) {
  const QuadrotorModel& m = Model();
  // FLU data, FRD model: a front-right rotor (x 0.13, y_FLU -0.22) rolls left and
  // pitches up; its counter-clockwise spin yaws the body clockwise from above (+r).
  const math::Vec4 one = m.wrench_from_thrust.col(kFrontRightRotor);
  EXPECT_DOUBLE_EQ(one[0], 1.0);
  EXPECT_DOUBLE_EQ(one[1], -0.22);
  EXPECT_DOUBLE_EQ(one[2], 0.13);
  EXPECT_DOUBLE_EQ(one[3], 0.06);
  EXPECT_TRUE((m.wrench_from_thrust * m.thrust_from_wrench).isIdentity(1e-12));
  // Within range the allocation is the exact inverse.
  const math::Vec4 wanted(m.weight_n, 0.3, -0.2, 0.05);
  const QuadrotorAllocation a = AllocateQuadrotor(m, wanted, true);
  EXPECT_EQ(a.flags, 0u);
  EXPECT_TRUE(a.achieved.isApprox(wanted, 1e-12));
}

// --- Hover.

TEST(QuadrotorHover, ThrustEqualsWeightAtThePredictedRotorSpeed) {
  const QuadrotorTrim trim = Hover();
  const double predicted = std::sqrt(Model().weight_n / (4.0 * Model().thrust_coefficient));
  double thrust = 0.0;
  for (double w : trim.state.rotor_speed_radps) {
    // Equal rotors: the Iris's unequal arms (0.22 front, 0.20 rear) cancel in roll
    // because each side carries one of each. Rounding only.
    EXPECT_NEAR(w, predicted, 1e-9 * predicted);
    thrust += Model().thrust_coefficient * w * w;
  }
  EXPECT_NEAR(thrust, Model().weight_n, 1e-12 * Model().weight_n);
  const QuadrotorEvaluation e = EvaluateQuadrotor(Model(), trim.state, StillAir());
  EXPECT_LT(e.rate.body.velocity_body_mps2.norm(), 1e-12);
  EXPECT_LT(e.rate.body.omega_body_radps2.norm(), 1e-12);
  EXPECT_NEAR(trim.throttle, Model().hover_throttle, 1e-15);
  std::printf("[quadrotor] hover: %.3f rad/s per rotor (%.0f rpm), throttle %.4f, T/W %.3f\n",
              predicted, predicted * 60.0 / (2.0 * 3.14159265358979), trim.throttle,
              Model().max_thrust_n / Model().weight_n);
}

// Holds 60 s hands off: the largest change of height and of attitude from the start.
struct Excursion {
  double height_m = 0.0;
  double attitude_rad = 0.0;
  double horizontal_m = 0.0;
};
Excursion HoldFor60s(control::ControlMode mode) {
  const QuadrotorTrim trim = Hover();
  QuadrotorState s = trim.state;
  const QuadrotorDemand d = Demand(trim.throttle, mode);
  Excursion x;
  for (int k = 0; k < 60000; ++k) {
    EXPECT_TRUE(TickQuadrotor(Model(), d, StillAir(), s).has_value());
    x.height_m = std::max(
        x.height_m, std::fabs(s.body.position_ned_m.z() - trim.state.body.position_ned_m.z()));
    x.attitude_rad = std::max(
        x.attitude_rad, s.body.q_ned_from_body.angularDistance(trim.state.body.q_ned_from_body));
    x.horizontal_m = std::max(
        x.horizontal_m, (s.body.position_ned_m - trim.state.body.position_ned_m).head<2>().norm());
  }
  return x;
}

TEST(QuadrotorHover, AcroWithTheStickCentredHoldsHeightAndAttitudeFor60s) {
  const Excursion x = HoldFor60s(control::ControlMode::kNormal);
  std::printf("[quadrotor] acro hover 60 s: height %.3g m, attitude %.3g deg, drift %.3g m\n",
              x.height_m, RadToDeg(x.attitude_rad), x.horizontal_m);
  // From an exact trim in calm air nothing disturbs it but rounding: a millimetre and a
  // thousandth of a degree are far above what rounding over 60,000 ticks can build.
  EXPECT_LT(x.height_m, 1e-3);
  EXPECT_LT(RadToDeg(x.attitude_rad), 1e-3);
  EXPECT_LT(x.horizontal_m, 1e-3);
}

TEST(QuadrotorHover, AngleModeAtTheHoverThrottleHoldsHeightAndAttitudeFor60s) {
  const Excursion x = HoldFor60s(control::ControlMode::kAssisted);
  std::printf("[quadrotor] angle-mode hover 60 s: height %.3g m, attitude %.3g deg, drift %.3g m\n",
              x.height_m, RadToDeg(x.attitude_rad), x.horizontal_m);
  EXPECT_LT(x.height_m, 1e-3);
  EXPECT_LT(RadToDeg(x.attitude_rad), 1e-3);
  EXPECT_LT(x.horizontal_m, 1e-3);
}

TEST(QuadrotorHover, AngleModeLevelsFromAnUpsetAndHoldsItsHeight) {
  QuadrotorTrim trim = Hover();
  QuadrotorState s = trim.state;
  const math::EulerZyx e = math::EulerFromQuat(s.body.q_ned_from_body);
  s.body.q_ned_from_body = math::QuatFromEuler({DegToRad(20.0), DegToRad(-10.0), e.yaw_rad});
  s.body.omega_body_radps = math::Vec3(1.0, -0.5, 0.3);
  const QuadrotorDemand d = Demand(trim.throttle, control::ControlMode::kAssisted);
  double settle_s = -1.0, lowest = 0.0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_TRUE(TickQuadrotor(Model(), d, StillAir(), s));
    const math::EulerZyx now = math::EulerFromQuat(s.body.q_ned_from_body);
    const double tilt = std::max(std::fabs(now.roll_rad), std::fabs(now.pitch_rad));
    if (tilt > DegToRad(1.0))
      settle_s = -1.0;
    else if (settle_s < 0.0)
      settle_s = (k + 1) * 1e-3;
    lowest = std::max(lowest, s.body.position_ned_m.z() - trim.state.body.position_ned_m.z());
  }
  const math::EulerZyx end = math::EulerFromQuat(s.body.q_ned_from_body);
  std::printf(
      "[quadrotor] angle mode from 20 deg bank, 10 deg nose down, tumbling: within 1 deg after "
      "%.3f s, "
      "lost %.3f m\n",
      settle_s, lowest);
  // The attitude loop's 6.5 /s is a 0.15 s time constant: 20 deg to 1 deg in about
  // three of them, with the rate loop's lag; a second is generous.
  EXPECT_GT(settle_s, 0.0);
  EXPECT_LT(settle_s, 1.0);
  EXPECT_LT(std::fabs(end.roll_rad), DegToRad(0.01));
  // The climb loop (4 /s, 2 /s^2) recovers the height lost while tilted.
  EXPECT_LT(lowest, 0.5);
}

// --- Rate steps (acro).

struct StepResponse {
  double command = 0.0;
  double rise_s = 0.0;       // 10 % to 90 % of the command
  double overshoot = 0.0;    // beyond the command, as a fraction of it
  double final_error = 0.0;  // at 1 s, as a fraction
};

StepResponse RateStep(int axis, double stick) {
  const QuadrotorTrim trim = Hover(500.0);
  QuadrotorState s = trim.state;
  QuadrotorDemand d = Demand(trim.throttle, control::ControlMode::kNormal);
  (axis == 0 ? d.stick.roll : axis == 1 ? d.stick.pitch : d.stick.yaw) = stick;
  StepResponse r;
  r.command = control::ShapeStick(Model().acro_shaping, d.stick)[axis];
  double t10 = -1.0, t90 = -1.0, peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    EXPECT_TRUE(TickQuadrotor(Model(), d, StillAir(), s).has_value());
    const double x = s.body.omega_body_radps[axis] / r.command;
    const double t = (k + 1) * 1e-3;
    if (t10 < 0.0 && x >= 0.1) t10 = t;
    if (t90 < 0.0 && x >= 0.9) t90 = t;
    peak = std::max(peak, x);
  }
  r.rise_s = t90 - t10;
  r.overshoot = std::max(0.0, peak - 1.0);
  r.final_error = s.body.omega_body_radps[axis] / r.command - 1.0;
  return r;
}

TEST(QuadrotorRateSteps, EachAxisRisesQuicklyWithLittleOvershoot) {
  const char* names[3] = {"roll", "pitch", "yaw"};
  for (int axis = 0; axis < 3; ++axis) {
    const StepResponse r = RateStep(axis, 0.5);
    std::printf(
        "[quadrotor] %s rate step to %.1f deg/s: rise (10-90 %%) %.3f s, overshoot %.1f %%, error "
        "at 1 s "
        "%.2g %%\n",
        names[axis], RadToDeg(r.command), r.rise_s, 100.0 * r.overshoot, 100.0 * r.final_error);
    // The reference model's time constant (50 ms roll and pitch, 100 ms yaw) sets the
    // rise: 2.2 tau plus the motors' lag. Bounds at about 1.5 times that.
    const double tau = axis < 2 ? 0.05 : 0.1;
    EXPECT_LT(r.rise_s, 1.5 * 2.2 * tau + 0.02) << names[axis];
    // Feed-forward through an inversion that ignores the motors' lag: the integral
    // catches up and overshoots a little. Within 10 %: a pilot sees no bounce.
    EXPECT_LT(r.overshoot, 0.10) << names[axis];
    EXPECT_LT(std::fabs(r.final_error), 0.01) << names[axis];
  }
}

// --- Saturation.

TEST(QuadrotorSaturation, FullRollAtFullCollectiveKeepsRollAndWindsUpNoIntegral) {
  const QuadrotorTrim trim = Hover(500.0);
  QuadrotorState s = trim.state;
  QuadrotorDemand d = Demand(1.0, control::ControlMode::kNormal);
  d.stick.roll = 1.0;
  d.stick.yaw = 1.0;  // yaw asked for too: it must give way first
  const double command = Model().acro_shaping.max_rate_radps.x();
  double max_integral = 0.0;
  bool shifted = false, yaw_gave_way = false;
  for (int k = 0; k < 400; ++k) {
    ASSERT_TRUE(TickQuadrotor(Model(), d, StillAir(), s));
    max_integral = std::max(max_integral, s.rate_error_integral_rad.cwiseAbs().maxCoeff());
    shifted |= (s.control_flags & kQuadrotorCollectiveShifted) != 0;
    yaw_gave_way |= (s.control_flags & kQuadrotorYawSaturated) != 0;
  }
  const double roll_rate = s.body.omega_body_radps.x();
  std::printf(
      "[quadrotor] full roll + full yaw at full throttle: roll rate %.1f of %.1f deg/s after 0.4 "
      "s, yaw "
      "%.1f deg/s, collective %.1f of %.1f N, largest integral %.3g rad\n",
      RadToDeg(roll_rate), RadToDeg(command), RadToDeg(s.body.omega_body_radps.z()),
      s.collective_thrust_n, Model().max_thrust_n, max_integral);
  // Roll before collective: the collective gave way, and the roll rate is held to 2 %.
  EXPECT_TRUE(shifted);
  EXPECT_TRUE(yaw_gave_way);
  EXPECT_NEAR(roll_rate, command, 0.02 * command);
  EXPECT_LT(s.collective_thrust_n, Model().max_thrust_n);
  // No wind-up: the integrals stay at what the motors' lag alone builds (a step's error
  // of 1.9 rad/s for about 30 ms, 0.06 rad) instead of growing for the whole 0.4 s.
  EXPECT_LT(max_integral, 0.1);

  // Released: stick centred, throttle to hover. The roll stops without the overshoot a
  // wound-up integral would give (a backwards roll beyond 10 % of the rate it had).
  d = Demand(trim.throttle, control::ControlMode::kNormal);
  double reverse = 0.0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(TickQuadrotor(Model(), d, StillAir(), s));
    reverse = std::min(reverse, s.body.omega_body_radps.x());
  }
  std::printf("[quadrotor] released: largest reverse roll rate %.2f deg/s\n", RadToDeg(reverse));
  EXPECT_GT(reverse, -0.1 * command);
  EXPECT_LT(s.body.omega_body_radps.norm(), DegToRad(0.5));
}

TEST(QuadrotorSaturation, RollAndPitchBeyondTheRotorsAreScaledTogether) {
  const QuadrotorModel& m = Model();
  const QuadrotorAllocation a = AllocateQuadrotor(m, math::Vec4(m.weight_n, 20.0, 10.0, 1.0), true);
  EXPECT_NE(a.flags & kQuadrotorRollPitchSaturated, 0u);
  EXPECT_NE(a.flags & kQuadrotorYawSaturated, 0u);
  // The moment's direction is kept (roll twice pitch), yaw dropped, rotors within range.
  EXPECT_NEAR(a.achieved[1] / a.achieved[2], 2.0, 1e-9);
  EXPECT_NEAR(a.achieved[3], 0.0, 1e-12);
  for (double f : a.thrust_n) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, m.max_rotor_thrust_n);
  }
}

// --- The ground.

TEST(QuadrotorGround, SitsOnItsSkidsTakesOffClimbsAndLandsInAngleMode) {
  QuadrotorTrim start = OnGround();
  QuadrotorState s = start.state;
  const double ground_z = s.body.position_ned_m.z();
  const auto no_crash = [&] {
    const auto crash = CheckQuadrotorCrash(Model(), s, Field());
    return !crash.has_value();
  };
  // At rest, rotors stopped, throttle idle in angle mode: it stays put.
  Fly(Demand(0.0, control::ControlMode::kAssisted), 2000, s);
  EXPECT_NEAR(s.body.position_ned_m.z(), ground_z, 1e-4);
  EXPECT_NEAR(s.skid_compression_m[0], 0.005, 1e-4);
  EXPECT_EQ(s.rotor_speed_radps[0], 0.0);
  EXPECT_TRUE(no_crash());
  // Full throttle: 3 m/s up (the climb loop's slow pole, 0.59 /s, settles in 8 s).
  Fly(Demand(1.0, control::ControlMode::kAssisted), 8000, s);
  const double climb = -(s.body.q_ned_from_body * s.body.velocity_body_mps).z();
  const double height = ground_z - s.body.position_ned_m.z();
  std::printf("[quadrotor] take-off: %.2f m up after 8 s, climbing at %.3f m/s\n", height, climb);
  EXPECT_NEAR(climb, Model().max_climb_rate_mps, 0.01);
  EXPECT_GT(height, 20.0);
  EXPECT_EQ(s.control_flags & kQuadrotorOnGround, 0u);
  // Idle throttle: down at 1 m/s, onto the skids, motors stopped.
  bool touched = false;
  double touchdown_rate = 0.0, contact_rate = 0.0;
  std::vector<double> sink;
  for (int k = 0; k < 40000 && !(touched && s.rotor_speed_radps[0] == 0.0); ++k) {
    ASSERT_TRUE(
        TickQuadrotor(Model(), Demand(0.0, control::ControlMode::kAssisted), StillAir(), s));
    // The flag says a skid was in the ground at the tick's start; the approach's sink
    // rate is the one 50 ms before (the skids' damper acts from the first contact).
    if (!touched && (s.control_flags & kQuadrotorOnGround)) {
      touched = true;
      touchdown_rate = sink[sink.size() - 50];
      contact_rate = sink.back();
    }
    sink.push_back((s.body.q_ned_from_body * s.body.velocity_body_mps).z());
    ASSERT_TRUE(no_crash());
  }
  std::printf("[quadrotor] landing: sink %.3f m/s 50 ms before contact, %.3f m/s at it\n",
              touchdown_rate, contact_rate);
  EXPECT_TRUE(touched);
  EXPECT_NEAR(touchdown_rate, Model().max_descent_rate_mps, 0.01);
  EXPECT_LT(contact_rate, kQuadrotorCrashSinkRateMps);
  Fly(Demand(0.0, control::ControlMode::kAssisted), 2000, s);
  EXPECT_NEAR(s.body.position_ned_m.z(), ground_z, 1e-3);
  EXPECT_EQ(s.rotor_command_radps[0], 0.0);
  EXPECT_TRUE(no_crash());
}

TEST(QuadrotorGround, TakesOffInAcroOnTheThrottle) {
  QuadrotorState s = OnGround().state;
  const double ground_z = s.body.position_ned_m.z();
  Fly(Demand(0.0, control::ControlMode::kNormal), 1000, s);
  EXPECT_NEAR(s.body.position_ned_m.z(), ground_z, 1e-4);
  // 1.2 times the hover thrust: 0.2 g up once the motors have spun up.
  Fly(Demand(1.2 * Model().hover_throttle, control::ControlMode::kNormal), 3000, s);
  const double height = ground_z - s.body.position_ned_m.z();
  EXPECT_GT(height, 5.0);
  EXPECT_LT(s.body.q_ned_from_body.angularDistance(OnGround().state.body.q_ned_from_body),
            DegToRad(0.1));
}

TEST(QuadrotorGround, ADropOntoTheSkidsOrLandingUpsideDownIsACrash) {
  QuadrotorState s = OnGround().state;
  s.body.position_ned_m.z() -= 1.5;  // dropped from 1.5 m, rotors stopped: 5.4 m/s
  bool crashed = false;
  for (int k = 0; k < 1000 && !crashed; ++k) {
    ASSERT_TRUE(TickQuadrotor(Model(), Demand(0.0, control::ControlMode::kNormal), StillAir(), s));
    if (auto crash = CheckQuadrotorCrash(Model(), s, Field())) {
      crashed = true;
      EXPECT_EQ(crash->reason, QuadrotorCrashReason::kHardLanding);
    }
  }
  EXPECT_TRUE(crashed);
  QuadrotorState flipped = OnGround().state;
  flipped.body.q_ned_from_body = math::QuatFromEuler({DegToRad(180.0), 0.0, 0.0});
  flipped.body.position_ned_m.z() = -(100.0 + 0.05);  // on its back: the top 1 cm in the ground
  const auto crash = CheckQuadrotorCrash(Model(), flipped, Field());
  ASSERT_TRUE(crash.has_value());
  EXPECT_EQ(crash->reason, QuadrotorCrashReason::kStructureStrike);
}

// --- Wind.

TEST(QuadrotorWind, RotorDragActsOnTheAirRelativeVelocity) {
  const QuadrotorTrim trim = Hover();
  environment::Environment windy = StillAir();
  windy.wind_ned_mps = math::Vec3(5.0, -2.0, 0.0);
  QuadrotorState moving = trim.state;
  moving.body.velocity_body_mps -= moving.body.q_ned_from_body.conjugate() * windy.wind_ned_mps;
  const QuadrotorEvaluation in_wind = EvaluateQuadrotor(Model(), trim.state, windy);
  const QuadrotorEvaluation flying = EvaluateQuadrotor(Model(), moving, StillAir());
  EXPECT_GT(in_wind.rotor_drag_force_body_n.norm(), 1.0);
  EXPECT_TRUE(in_wind.force_body_n.isApprox(flying.force_body_n, 1e-12));
  // Drag per rotor: |w| k_rd v_perp, v_perp the wind's 5.39 m/s (level: all in the plane).
  EXPECT_NEAR(in_wind.rotor_drag_force_body_n.norm(),
              4.0 * Model().hover_rotor_speed_radps * Model().rotor_drag_coefficient *
                  windy.wind_ned_mps.norm(),
              1e-9);
}

TEST(QuadrotorTrim, ForwardFlightIsSteadyAndTheLimitsAreNamed) {
  QuadrotorTrimRequest r;
  r.altitude_m = 300.0;
  r.airspeed_mps = 8.0;
  r.heading_rad = DegToRad(90.0);
  const QuadrotorTrim trim = *TrimQuadrotor(Model(), r, Field());
  const math::EulerZyx e = math::EulerFromQuat(trim.state.body.q_ned_from_body);
  std::printf("[quadrotor] cruise 8 m/s: pitch %.2f deg, throttle %.4f (hover %.4f)\n",
              RadToDeg(e.pitch_rad), trim.throttle, Model().hover_throttle);
  const QuadrotorEvaluation ev = EvaluateQuadrotor(Model(), trim.state, StillAir());
  EXPECT_LT(ev.rate.body.velocity_body_mps2.norm(), 1e-9);
  EXPECT_LT(ev.rate.body.omega_body_radps2.norm(), 1e-9);
  QuadrotorState s = trim.state;
  Fly(Demand(trim.throttle, control::ControlMode::kNormal), 5000, s);
  EXPECT_NEAR(s.body.position_ned_m.z(), trim.state.body.position_ned_m.z(), 1e-3);
  EXPECT_NEAR(s.body.position_ned_m.y(), 40.0, 1e-3);
  r.airspeed_mps = 30.0;
  EXPECT_NE(
      TrimQuadrotor(Model(), r, Field()).error().message.find("airspeed 30.0 m/s is outside 0..16"),
      std::string::npos);
  r.airspeed_mps = 0.0;
  r.altitude_m = 100.05;
  EXPECT_NE(TrimQuadrotor(Model(), r, Field()).error().message.find("under the terrain"),
            std::string::npos);
  r.altitude_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(TrimQuadrotor(Model(), r, Field()).has_value());
}

// --- The state list and determinism.

QuadrotorDemand VariedDemand(int tick) {
  QuadrotorDemand d;
  d.stick.roll = 0.4 * std::sin(tick * 0.003);
  d.stick.pitch = 0.3 * std::sin(tick * 0.002);
  d.stick.yaw = 0.3 * std::cos(tick * 0.005);
  d.stick.throttle = 0.55 + 0.1 * std::sin(tick * 0.001);
  d.mode = (tick / 1500) % 2 == 0 ? control::ControlMode::kNormal : control::ControlMode::kAssisted;
  return d;
}

TEST(QuadrotorState, TheListCoversEveryByteOfTheState) {
  std::size_t listed = 0;
  QuadrotorState state;
  VisitQuadrotorState(
      state, [&](std::string_view, const auto& field, FieldRole) { listed += sizeof field; });
  EXPECT_EQ(listed, sizeof(QuadrotorState));
}

TEST(QuadrotorState, RestoredFromTheListItFliesOnIdenticallyAndRunsRepeatBitForBit) {
  QuadrotorState a = OnGround().state;
  const environment::Environment gusty{&Field(), math::Vec3(2.0, -3.0, 0.5)};
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(TickQuadrotor(Model(), VariedDemand(k), gusty, a));
  // Through the generic state packing, as a snapshot carries it.
  std::vector<double> packed;
  vehicle::PackState<vehicle::QuadrotorVehicle>(a, packed);
  auto restored = vehicle::UnpackState<vehicle::QuadrotorVehicle>(packed);
  ASSERT_TRUE(restored.has_value()) << restored.error().message;
  QuadrotorState b = *restored, c = a;
  for (int k = 3000; k < 8000; ++k) {
    const QuadrotorDemand d = VariedDemand(k);
    ASSERT_TRUE(TickQuadrotor(Model(), d, gusty, a));
    ASSERT_TRUE(TickQuadrotor(Model(), d, gusty, b));
    ASSERT_TRUE(TickQuadrotor(Model(), d, gusty, c));
  }
  EXPECT_EQ(IntegratedBytes(a), IntegratedBytes(b));
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);  // derived ones too, once recomputed
  EXPECT_EQ(std::memcmp(&a, &c, sizeof a), 0);
  EXPECT_NE(IntegratedBytes(a), IntegratedBytes(OnGround().state));
}

// --- Bad input.

TEST(QuadrotorBadInput, ANanStickIsRejectedNamingTheField) {
  control::PilotControls controls;
  controls.stick.roll = std::numeric_limits<double>::quiet_NaN();
  const auto demand = QuadrotorDemandFromControls(Model(), controls, control::ControlMode::kNormal);
  ASSERT_FALSE(demand.has_value());
  EXPECT_EQ(demand.error().field, "stick.roll");
  EXPECT_EQ(demand.error().problem, "is not finite");
  // A hand-built demand is checked by the tick too, and the state is left as it was.
  const QuadrotorTrim trim = Hover();
  QuadrotorState s = trim.state;
  QuadrotorDemand d = Demand(trim.throttle, control::ControlMode::kNormal);
  d.stick.pitch = std::numeric_limits<double>::infinity();
  const auto ticked = TickQuadrotor(Model(), d, StillAir(), s);
  ASSERT_FALSE(ticked.has_value());
  EXPECT_EQ(ticked.error().field, "demand.stick.pitch");
  EXPECT_EQ(std::memcmp(&s, &trim.state, sizeof s), 0);
}

TEST(QuadrotorBadInput, NonFiniteStateAndEnvironmentAndAStateUnderTheTerrainAreFaults) {
  const QuadrotorTrim trim = Hover();
  const QuadrotorDemand d = Demand(trim.throttle, control::ControlMode::kNormal);
  QuadrotorState s = trim.state;
  s.body.velocity_body_mps.y() = std::numeric_limits<double>::quiet_NaN();
  const QuadrotorState before = s;
  auto ticked = TickQuadrotor(Model(), d, StillAir(), s);
  ASSERT_FALSE(ticked.has_value());
  EXPECT_EQ(ticked.error().field, "state.velocity_body_mps");
  EXPECT_EQ(std::memcmp(&s, &before, sizeof s), 0);

  QuadrotorState rotor = trim.state;
  rotor.rotor_speed_radps[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(TickQuadrotor(Model(), d, StillAir(), rotor).error().field,
            "state.front_left_rotor_radps");
  rotor.rotor_speed_radps[2] = -1.0;
  EXPECT_EQ(TickQuadrotor(Model(), d, StillAir(), rotor).error().problem, "is outside its range");

  QuadrotorState fine = trim.state;
  environment::Environment windy = StillAir();
  windy.wind_ned_mps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(TickQuadrotor(Model(), d, windy, fine).error().field, "environment.wind_ned_mps");
  const environment::Environment nowhere{nullptr, math::Vec3::Zero()};
  EXPECT_EQ(TickQuadrotor(Model(), d, nowhere, fine).error().field, "environment.terrain");

  QuadrotorState buried = OnGround().state;
  buried.body.position_ned_m.z() += 1.0;
  ticked = TickQuadrotor(Model(), d, StillAir(), buried);
  ASSERT_FALSE(ticked.has_value());
  EXPECT_EQ(ticked.error().problem, "is under the terrain");
}

// --- The vehicle seam.

TEST(QuadrotorVehicle, ObservesItsRotorsAndSkidsAndStartsOnTheGround) {
  using V = vehicle::QuadrotorVehicle;
  const auto model = V::LoadModel();
  ASSERT_TRUE(model.has_value());
  vehicle::TrimRequest request;
  request.kind = vehicle::TrimRequest::Kind::kOnGround;
  request.north_m = 20.0;
  auto trim = V::Trim(*model, request, Field());
  ASSERT_TRUE(trim.has_value());
  vehicle::Observation o = V::Observe(*model, trim->state, StillAir());
  EXPECT_NE(o.status & vehicle::kStatusOnGround, 0u);
  EXPECT_NEAR(o.specific_force_body_mps2.z(), -Model().gravity_mps2, 1e-9);
  EXPECT_NEAR(o.effectors[4], 0.005, 1e-12);
  EXPECT_FALSE(V::Crashed(*model, trim->state, Field()).has_value());

  request.kind = vehicle::TrimRequest::Kind::kAir;
  request.altitude_m = 400.0;
  trim = V::Trim(*model, request, Field());
  ASSERT_TRUE(trim.has_value());
  o = V::Observe(*model, trim->state, StillAir());
  EXPECT_EQ(o.status, 0u);
  EXPECT_NEAR(o.effectors[0], Model().hover_rotor_speed_radps, 1e-9);
  const auto demand = V::DemandFrom(*model, {}, control::ControlMode::kAssisted);
  ASSERT_TRUE(demand.has_value());
  EXPECT_FALSE(V::RateShaping(*model, control::ControlMode::kAssisted).has_value());
  EXPECT_TRUE(V::RateShaping(*model, control::ControlMode::kNormal).has_value());
}

}  // namespace
}  // namespace sortie::aircraft

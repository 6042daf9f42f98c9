// The F-16 step: trimmed flight stays trimmed, the world is bit-for-bit repeatable,
// the state list covers the state, and bad inputs never reach the state.
#include "shared/aircraft/f16/f16_step.h"

#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "shared/aircraft/f16/f16_trim.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

using dynamics::kStepSeconds;
using units::DegToRad;
using units::FeetToMetres;

const F16Model& ExactModel() {
  static const F16Model model = *MakeEmbeddedF16Model({0.35, F16Constants::kExact});
  return model;
}

F16Trim TrimAt(double airspeed_fps, double altitude_ft) {
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(airspeed_fps);
  request.altitude_m = FeetToMetres(altitude_ft);
  return *TrimF16(ExactModel(), request);
}

// The integrated fields of a state as raw bytes, in list order.
std::vector<unsigned char> IntegratedBytes(const F16State& s) {
  std::vector<unsigned char> bytes;
  VisitF16State(s, [&](std::string_view, const auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    const auto* p = reinterpret_cast<const unsigned char*>(&field);
    bytes.insert(bytes.end(), p, p + sizeof field);
  });
  return bytes;
}

TEST(F16Step, TrimmedAircraftStaysTrimmedForTenSeconds) {
  const F16Trim trim = TrimAt(502.0, 1000.0);
  F16State state = trim.state;
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(StepF16(ExactModel(), trim.controls, kStepSeconds, state));
  const dynamics::FlightPath f = dynamics::FlightPathOf(state.body);
  const dynamics::FlightPath f0 = dynamics::FlightPathOf(trim.state.body);
  // The trim residuals are at rounding level (about 1e-15) and the airframe is stable
  // at xcg 0.35, so nothing excites the free response but rounding. Measured over 10 s
  // (release build): airspeed, alpha, altitude and power bit-identical to the trim,
  // |omega| 1e-15 rad/s, north position within 2.3e-10 m of 10 V. The bounds allow
  // rounding to accumulate over the 10^4 steps in any build (about 1e4 * 1e-16
  // relative, times three orders of margin).
  EXPECT_NEAR(f.air.airspeed_mps, f0.air.airspeed_mps, 1e-9);
  EXPECT_NEAR(f.air.alpha_rad, f0.air.alpha_rad, 1e-11);
  EXPECT_NEAR(f.flight_path_angle_rad, 0.0, 1e-11);
  EXPECT_NEAR(state.body.position_ned_m.z(), trim.state.body.position_ned_m.z(), 1e-8);
  EXPECT_LT(state.body.omega_body_radps.norm(), 1e-12);
  EXPECT_NEAR(state.power_percent, trim.state.power_percent, 1e-12);
  // Straight north at the trimmed speed.
  EXPECT_NEAR(state.body.position_ned_m.x(), 10.0 * f0.air.airspeed_mps, 1e-7);
  EXPECT_NEAR(state.body.position_ned_m.y(), 0.0, 1e-9);
}

TEST(F16Step, SameInputsGiveBitIdenticalStates) {
  const F16Trim trim = TrimAt(600.0, 5000.0);
  F16State a = trim.state, b = trim.state;
  // A fixed, varied control history: sweeps of every surface and the throttle.
  for (int i = 0; i < 5000; ++i) {
    F16Controls u = trim.controls;
    u.elevator_rad += DegToRad(2.0) * std::sin(i * 0.004);
    u.aileron_rad = DegToRad(5.0) * std::sin(i * 0.011);
    u.rudder_rad = DegToRad(3.0) * std::cos(i * 0.007);
    u.throttle = 0.5 + 0.4 * std::sin(i * 0.002);
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, a));
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, b));
  }
  EXPECT_EQ(IntegratedBytes(a), IntegratedBytes(b));
  EXPECT_NE(IntegratedBytes(a), IntegratedBytes(trim.state));
}

TEST(F16Step, StateListCoversEveryByteOfTheState) {
  size_t listed = 0;
  F16State state;
  VisitF16State(state, [&](std::string_view, const auto& field, FieldRole) { listed += sizeof field; });
  // A field added to F16State but not to VisitF16State makes these differ.
  EXPECT_EQ(listed, sizeof(F16State));
}

TEST(F16Step, StateRestoredFromTheListFliesOnIdentically) {
  // What a snapshot or a stored session saves (the integrated fields) is enough to
  // reproduce the future bit for bit.
  const F16Trim trim = TrimAt(502.0, 1000.0);
  F16State original = trim.state;
  F16Controls u = trim.controls;
  u.aileron_rad = DegToRad(4.0);
  for (int i = 0; i < 700; ++i) ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, original));

  F16State restored;
  restored.envelope_flags = 0xdeadbeef;  // derived: must not matter
  const std::vector<unsigned char> saved = IntegratedBytes(original);
  size_t offset = 0;
  VisitF16State(restored, [&](std::string_view, auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    std::memcpy(static_cast<void*>(std::addressof(field)), saved.data() + offset, sizeof field);
    offset += sizeof field;
  });
  for (int i = 0; i < 2000; ++i) {
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, original));
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, restored));
  }
  EXPECT_EQ(IntegratedBytes(original), IntegratedBytes(restored));
}

TEST(F16Step, NonFiniteOrOutOfRangeControlsAreRejectedNamingTheField) {
  const F16Trim trim = TrimAt(502.0, 1000.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    F16Controls controls;
    std::string_view field;
    std::string_view problem;
  };
  F16Controls base = trim.controls;
  std::vector<Case> cases;
  { F16Controls u = base; u.throttle = nan; cases.push_back({u, "controls.throttle", "is not finite"}); }
  { F16Controls u = base; u.throttle = 1.2; cases.push_back({u, "controls.throttle", "is outside its limits"}); }
  { F16Controls u = base; u.elevator_rad = inf; cases.push_back({u, "controls.elevator_rad", "is not finite"}); }
  { F16Controls u = base; u.elevator_rad = DegToRad(26.0); cases.push_back({u, "controls.elevator_rad", "is outside its limits"}); }
  { F16Controls u = base; u.aileron_rad = -inf; cases.push_back({u, "controls.aileron_rad", "is not finite"}); }
  { F16Controls u = base; u.rudder_rad = DegToRad(-31.0); cases.push_back({u, "controls.rudder_rad", "is outside its limits"}); }
  for (const Case& c : cases) {
    F16State state = trim.state;
    const auto result = StepF16(ExactModel(), c.controls, kStepSeconds, state);
    ASSERT_FALSE(result.has_value()) << c.field;
    EXPECT_EQ(result.error().field, c.field);
    EXPECT_EQ(result.error().problem, c.problem);
    EXPECT_EQ(IntegratedBytes(state), IntegratedBytes(trim.state)) << "state changed for " << c.field;
  }
}

TEST(F16Step, NonFiniteStateIsRejectedAndLeftAsItWas) {
  const F16Trim trim = TrimAt(502.0, 1000.0);
  F16State state = trim.state;
  state.body.omega_body_radps.y() = std::numeric_limits<double>::quiet_NaN();
  const F16State before = state;
  const auto result = StepF16(ExactModel(), trim.controls, kStepSeconds, state);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().field, "state.omega_body_radps");
  EXPECT_EQ(std::memcmp(&state, &before, sizeof state), 0);

  F16State bad_power = trim.state;
  bad_power.power_percent = 120.0;
  EXPECT_EQ(StepF16(ExactModel(), trim.controls, kStepSeconds, bad_power).error().field, "state.power_percent");
  F16State bad_quat = trim.state;
  bad_quat.body.q_ned_from_body.coeffs() *= 2.0;
  EXPECT_EQ(StepF16(ExactModel(), trim.controls, kStepSeconds, bad_quat).error().problem, "is not unit length");
}

TEST(F16Step, OutsideTheTablesTheModelExtrapolatesAndFlagsIt) {
  const F16Trim trim = TrimAt(502.0, 10000.0);
  F16State state = trim.state;
  const double speed = state.body.velocity_body_mps.norm();
  const double alpha = DegToRad(55.0), beta = DegToRad(-35.0);
  state.body.velocity_body_mps =
      speed * math::Vec3(std::cos(alpha) * std::cos(beta), std::sin(beta), std::sin(alpha) * std::cos(beta));
  ASSERT_TRUE(StepF16(ExactModel(), trim.controls, kStepSeconds, state));
  EXPECT_TRUE(state.envelope_flags & kAlphaAboveTables);
  EXPECT_TRUE(state.envelope_flags & kBetaBeyondTables);
  EXPECT_FALSE(state.envelope_flags & kAlphaBelowTables);
  // Back inside the tables, the flags clear on the next step.
  F16State inside = trim.state;
  ASSERT_TRUE(StepF16(ExactModel(), trim.controls, kStepSeconds, inside));
  EXPECT_EQ(inside.envelope_flags, 0u);
}

TEST(F16Step, EngineFollowsThePublishedPowerLag) {
  // From idle trim power to full afterburner: the core spools up slowly (rtau 0.1..1
  // 1/s towards 60 %), then the afterburner range responds at 5 1/s.
  const F16Trim trim = TrimAt(502.0, 1000.0);
  F16State state = trim.state;
  F16Controls u = trim.controls;
  u.throttle = 1.0;
  const double p0 = state.power_percent;
  ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, state));
  // First step: command 100 >= 50 with power < 50 -> target 60 at rtau(60 - p0);
  // p0 is about 9 %, so 60 - p0 >= 50 and rtau = 0.1 1/s. Forward Euler is exact
  // enough over 1 ms for the comparison (error O(dt^2 rtau^2) ~ 1e-8).
  EXPECT_NEAR(state.power_percent - p0, 0.1 * (60.0 - p0) * kStepSeconds, 1e-6);
}

// --- Wind.

environment::Environment Wind(const math::Vec3& wind_ned_mps) {
  environment::Environment env;
  env.wind_ned_mps = wind_ned_mps;
  return env;
}

std::vector<unsigned char> AllBytes(const F16State& s) {
  std::vector<unsigned char> bytes;
  VisitF16State(s, [&](std::string_view, const auto& field, FieldRole) {
    const auto* p = reinterpret_cast<const unsigned char*>(&field);
    bytes.insert(bytes.end(), p, p + sizeof field);
  });
  return bytes;
}

TEST(F16Step, ZeroWindIsBitIdenticalToCalmAir) {
  // The wind-aware forms with a zero wind (of either sign) take the calm-air path.
  const F16Trim trim = TrimAt(600.0, 5000.0);
  F16State calm = trim.state, zero = trim.state, negative_zero = trim.state;
  for (int i = 0; i < 3000; ++i) {
    F16Controls u = trim.controls;
    u.elevator_rad += DegToRad(2.0) * std::sin(i * 0.004);
    u.aileron_rad = DegToRad(5.0) * std::sin(i * 0.011);
    u.rudder_rad = DegToRad(3.0) * std::cos(i * 0.007);
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, calm));
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, Wind(math::Vec3::Zero()), zero));
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, Wind(math::Vec3(-0.0, 0.0, -0.0)), negative_zero));
  }
  EXPECT_EQ(AllBytes(zero), AllBytes(calm));
  EXPECT_EQ(AllBytes(negative_zero), AllBytes(calm));
  const F16Evaluation a = EvaluateF16(ExactModel(), calm, trim.controls);
  const F16Evaluation b = EvaluateF16(ExactModel(), calm, trim.controls, Wind(math::Vec3::Zero()));
  EXPECT_EQ(a.rate.body.position_ned_mps, b.rate.body.position_ned_mps);
  EXPECT_EQ(a.rate.body.velocity_body_mps2, b.rate.body.velocity_body_mps2);
  EXPECT_EQ(a.rate.body.attitude_per_s, b.rate.body.attitude_per_s);
  EXPECT_EQ(a.rate.body.omega_body_radps2, b.rate.body.omega_body_radps2);
  EXPECT_EQ(a.rate.power_percent_per_s, b.rate.power_percent_per_s);
  EXPECT_EQ(a.specific_force_body_mps2, b.specific_force_body_mps2);
  EXPECT_EQ(a.air_data.dynamic_pressure_pa, b.air_data.dynamic_pressure_pa);
}

TEST(F16Step, AerodynamicsSeeTheAirRelativeVelocity) {
  // An aircraft moving exactly with the air feels no airspeed at all, whatever its
  // ground speed; and an aircraft at rest in a wind feels the wind.
  const F16Trim trim = TrimAt(502.0, 1000.0);
  const math::Vec3 v_ned = dynamics::NedFromBody(trim.state.body) * trim.state.body.velocity_body_mps;
  const F16Evaluation with_the_air = EvaluateF16(ExactModel(), trim.state, trim.controls, Wind(v_ned));
  EXPECT_LT(with_the_air.air.airspeed_mps, 1e-12);
  EXPECT_LT(with_the_air.air_data.dynamic_pressure_pa, 1e-20);
  F16State at_rest = trim.state;
  at_rest.body.velocity_body_mps.setZero();
  const F16Evaluation in_wind = EvaluateF16(ExactModel(), at_rest, trim.controls, Wind(v_ned));
  const F16Evaluation flying = EvaluateF16(ExactModel(), trim.state, trim.controls);
  EXPECT_NEAR(in_wind.air.airspeed_mps, flying.air.airspeed_mps, 1e-12);
  EXPECT_NEAR(in_wind.air_data.dynamic_pressure_pa, flying.air_data.dynamic_pressure_pa, 1e-6);
}

TEST(F16Step, TrimmedAircraftInASteadyWindKeepsItsAirspeedAndDriftsWithTheWind) {
  // The air-relative trim does not change in a uniform wind: same airspeed, alpha,
  // altitude and controls; the position moves by the air-relative velocity plus the wind.
  const math::Vec3 wind(8.0, -15.0, 0.0);  // the air moves 8 m/s north and 15 m/s west
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(502.0);
  request.altitude_m = FeetToMetres(1000.0);
  request.heading_rad = DegToRad(30.0);
  request.wind_ned_mps = wind;
  const F16Trim trim = *TrimF16(ExactModel(), request);
  F16State state = trim.state;
  const F16Evaluation e0 = EvaluateF16(ExactModel(), state, trim.controls, Wind(wind));
  const math::Vec3 v_air_ned = dynamics::NedFromBody(state.body) * e0.velocity_air_body_mps;
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(StepF16(ExactModel(), trim.controls, kStepSeconds, Wind(wind), state));
  const F16Evaluation e = EvaluateF16(ExactModel(), state, trim.controls, Wind(wind));
  // The same bounds as the calm-air trim hold (TrimmedAircraftStaysTrimmedForTenSeconds).
  EXPECT_NEAR(e.air.airspeed_mps, request.airspeed_mps, 1e-9);
  EXPECT_NEAR(e.air.alpha_rad, trim.alpha_rad, 1e-11);
  EXPECT_NEAR(e.air.beta_rad, 0.0, 1e-11);
  EXPECT_NEAR(state.body.position_ned_m.z(), trim.state.body.position_ned_m.z(), 1e-8);
  EXPECT_LT(state.body.omega_body_radps.norm(), 1e-12);
  const math::Vec3 expected = trim.state.body.position_ned_m + 10.0 * (v_air_ned + wind);
  EXPECT_LT((state.body.position_ned_m - expected).norm(), 1e-7);
}

TEST(F16Step, AHeadwindReducesTheGroundSpeedByTheWind) {
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(502.0);
  request.altitude_m = FeetToMetres(1000.0);
  const math::Vec3 headwind(-20.0, 0.0, 0.0);  // heading north, the air moves south
  request.wind_ned_mps = headwind;
  const F16Trim trim = *TrimF16(ExactModel(), request);
  F16State state = trim.state;
  for (int i = 0; i < 10000; ++i)
    ASSERT_TRUE(StepF16(ExactModel(), trim.controls, kStepSeconds, Wind(headwind), state));
  const math::Vec3 ground_velocity = dynamics::NedFromBody(state.body) * state.body.velocity_body_mps;
  EXPECT_NEAR(ground_velocity.x(), request.airspeed_mps - 20.0, 1e-9);
  EXPECT_NEAR(state.body.position_ned_m.x(), 10.0 * (request.airspeed_mps - 20.0), 1e-7);
  EXPECT_NEAR(state.body.position_ned_m.y(), 0.0, 1e-9);
}

TEST(F16Step, AUniformWindCarriesAnyManoeuvreWithTheAir) {
  // Not only a trim: the whole air-relative motion in a uniform horizontal wind is the
  // calm-air motion, displaced by wind * t. (A vertical wind would also move the
  // aircraft through the atmosphere's density gradient, so the motions would differ.)
  // Same control history in both; differences are rounding (the two paths add different
  // numbers), bounded with room.
  const F16Trim trim = TrimAt(600.0, 5000.0);
  const math::Vec3 wind(12.0, 25.0, 0.0);
  F16State calm = trim.state, windy = trim.state;
  windy.body.velocity_body_mps += dynamics::NedFromBody(windy.body).transpose() * wind;
  for (int i = 0; i < 3000; ++i) {
    F16Controls u = trim.controls;
    u.elevator_rad += DegToRad(2.0) * std::sin(i * 0.004);
    u.aileron_rad = DegToRad(5.0) * std::sin(i * 0.011);
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, calm));
    ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, Wind(wind), windy));
  }
  const double t = 3000 * kStepSeconds;
  EXPECT_LT((windy.body.position_ned_m - calm.body.position_ned_m - t * wind).norm(), 1e-7);
  const math::Vec3 air = windy.body.velocity_body_mps - dynamics::NedFromBody(windy.body).transpose() * wind;
  EXPECT_LT((air - calm.body.velocity_body_mps).norm(), 1e-9);
  EXPECT_LT((windy.body.omega_body_radps - calm.body.omega_body_radps).norm(), 1e-10);
  EXPECT_LT(windy.body.q_ned_from_body.angularDistance(calm.body.q_ned_from_body), 1e-10);
}

TEST(F16Step, TheWindStepAgreesWithRk4OfTheAirRelativeDerivative) {
  // StepF16 in wind integrates the air-relative motion (a Galilean change of frame) and
  // converts back; RK4 on the inertial state with the direct air-relative derivative
  // (v_body - R_body_from_ned wind at each stage, F16Derivative with the wind) is the
  // other way to integrate the same equations. Both are fourth order: one 1 ms step
  // differs by truncation terms of order h^5 (and rounding), here far below 1e-9.
  const F16Trim trim = TrimAt(600.0, 5000.0);
  F16State state = trim.state;
  F16Controls u = trim.controls;
  u.aileron_rad = DegToRad(6.0);
  u.elevator_rad -= DegToRad(3.0);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, state));  // rolling, pulling
  const math::Vec3 wind(14.0, -22.0, 3.0);  // with a downdraft: the stages' altitudes move too
  state.body.velocity_body_mps += dynamics::NedFromBody(state.body).transpose() * wind;

  F16State stepped = state;
  ASSERT_TRUE(StepF16(ExactModel(), u, kStepSeconds, Wind(wind), stepped));
  const F16PreparedControls prepared = PrepareF16Controls(ExactModel(), u);
  std::uint64_t flags = 0;
  F16AirframeState direct = dynamics::Rk4Step(F16AirframeState{state.body, state.power_percent}, kStepSeconds,
                                               [&](const F16AirframeState& x) {
                                                 return F16Derivative(ExactModel(), x, prepared, wind, flags);
                                               });
  dynamics::NormaliseAttitude(direct.body);
  EXPECT_LT((stepped.body.position_ned_m - direct.body.position_ned_m).norm(), 1e-9);
  EXPECT_LT((stepped.body.velocity_body_mps - direct.body.velocity_body_mps).norm(), 1e-10);
  EXPECT_LT((stepped.body.omega_body_radps - direct.body.omega_body_radps).norm(), 1e-12);
  EXPECT_LT(stepped.body.q_ned_from_body.angularDistance(direct.body.q_ned_from_body), 1e-13);
  EXPECT_NEAR(stepped.power_percent, direct.power_percent, 1e-12);
  EXPECT_EQ(stepped.envelope_flags, flags);
}

TEST(F16Step, NonFiniteWindIsRejectedAndTheStateKept) {
  const F16Trim trim = TrimAt(502.0, 1000.0);
  F16State state = trim.state;
  const auto result = StepF16(ExactModel(), trim.controls, kStepSeconds,
                              Wind(math::Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0)), state);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().field, "environment.wind_ned_mps");
  EXPECT_EQ(AllBytes(state), AllBytes(trim.state));
}

}  // namespace
}  // namespace sortie::aircraft

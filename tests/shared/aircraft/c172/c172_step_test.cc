// The C172 step and tick: the engine's calibration and lag, trimmed flight staying
// trimmed, the state list covering the state and restoring it bit for bit, the world
// repeating itself bit for bit, and bad input never reaching the state.
#include "shared/aircraft/c172/c172_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "shared/aircraft/c172/c172_engine.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/flight_path.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "tests/shared/aircraft/c172/c172_test_support.h"

namespace sortie::aircraft {
namespace {

using testing::GroundStart;
using testing::Model;
using testing::StillAir;
using testing::StraightTrim;

constexpr double kRadpsPerRpm = 2.0 * std::numbers::pi / 60.0;
constexpr double kWattsPerHp = 745.69987158227022;

// The integrated fields of a state as raw bytes, in list order.
std::vector<unsigned char> IntegratedBytes(const C172State& s) {
  std::vector<unsigned char> bytes;
  VisitC172State(s, [&](std::string_view, const auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    const auto* p = reinterpret_cast<const unsigned char*>(&field);
    bytes.insert(bytes.end(), p, p + sizeof field);
  });
  return bytes;
}

// A varied pilot: stick, pedal and throttle sweeps, trim and flap buttons, mode changes.
C172Demand VariedDemand(const C172Demand& base, int tick) {
  C172Demand d = base;
  d.stick.roll = 0.3 * std::sin(tick * 0.003);
  d.stick.pitch = 0.1 * std::sin(tick * 0.002);
  d.stick.yaw = 0.2 * std::cos(tick * 0.005);
  d.stick.throttle = 0.6 + 0.3 * std::sin(tick * 0.001);
  d.buttons = (tick / 500) % 3 == 0 ? control::kButtonFlapsDown
                                    : ((tick / 700) % 2 == 0 ? control::kButtonTrimNoseUp : 0u);
  d.mode = (tick / 1500) % 2 == 0 ? control::ControlMode::kNormal : control::ControlMode::kAssisted;
  return d;
}

TEST(C172Engine, FullThrottleAtSeaLevelGivesTheRated160HpAt2700Rpm) {
  // The calibration the data README asks for (stock JSBSim makes 205-230 hp here).
  const atmosphere::AirData sl = atmosphere::UsStandard1976(0.0, 0.0);
  const C172EngineOutput e = C172Engine(Model().engine, 1.0, 2700.0 * kRadpsPerRpm,
                                        sl.static_pressure_pa, sl.temperature_k);
  EXPECT_NEAR(e.power_w / kWattsPerHp, 160.0, 1e-9);
  EXPECT_NEAR(e.manifold_pressure_pa / kPascalsPerInchOfMercury, 28.5,
              1e-9);  // the data's maximum MAP
}

TEST(C172Engine, FullThrottlePowerFallsWithAltitudeByGaggAndFerrar) {
  // At constant rpm, P/P0 = 1.132 sigma - 0.132: exact in the model's form.
  const atmosphere::AirData sl = atmosphere::UsStandard1976(0.0, 0.0);
  for (double altitude_ft : {4000.0, 8000.0, 12000.0}) {
    const atmosphere::AirData air =
        atmosphere::UsStandard1976(units::FeetToMetres(altitude_ft), 0.0);
    const double sigma = air.density_kg_m3 / sl.density_kg_m3;
    const C172EngineOutput e = C172Engine(Model().engine, 1.0, 2700.0 * kRadpsPerRpm,
                                          air.static_pressure_pa, air.temperature_k);
    EXPECT_NEAR(e.power_w / Model().engine.rated_power_w, 1.132 * sigma - 0.132, 1e-12)
        << altitude_ft;
  }
}

TEST(C172Engine, IdlesAtTheDataIdleRpmOnTheGroundAndLagsTheThrottle) {
  C172Trim start = GroundStart();
  EXPECT_NEAR(start.state.propeller_speed_radps / kRadpsPerRpm, 550.0, 1e-6);
  // Full throttle against the brakes: the engine and propeller inertia take about a
  // second to spool up; after 5 s it sits at the static rpm where the propeller
  // absorbs all the engine gives.
  C172State state = start.state;
  C172Demand demand = start.demand;
  demand.stick.throttle = 1.0;
  double rpm_at_100ms = 0.0, rpm_at_1s = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    ASSERT_TRUE(TickC172(Model(), demand, StillAir(), state));
    if (k == 100) rpm_at_100ms = state.propeller_speed_radps / kRadpsPerRpm;
    if (k == 1000) rpm_at_1s = state.propeller_speed_radps / kRadpsPerRpm;
  }
  const double static_rpm = state.propeller_speed_radps / kRadpsPerRpm;
  // The static rpm is the blade angle's calibration target (c172_model.h): within the
  // 1979 172N handbook's 2,280-2,400 rpm run-up range, measured 2,292 rpm.
  EXPECT_LT(rpm_at_100ms, 800.0);
  EXPECT_GT(rpm_at_1s, 1700.0);
  EXPECT_LT(rpm_at_1s, static_rpm - 100.0);
  EXPECT_GT(static_rpm, 2280.0);
  EXPECT_LT(static_rpm, 2400.0);
  EXPECT_NEAR(static_rpm, 2292.0, 3.0);
  // Still converging on the balance at 5 s, by less than 0.1 rad/s^2.
  const C172Evaluation e = EvaluateC172(Model(), state, StillAir());
  EXPECT_NEAR(e.engine.torque_nm, e.propeller.torque_nm, 0.25);
}

TEST(C172Step, TrimmedFlightStaysTrimmed) {
  const C172Trim trim = StraightTrim(100.0, 1000.0);
  C172State state = trim.state;
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(TickC172(Model(), trim.demand, StillAir(), state));
  // The trim's residuals are at rounding level and the stick holds exactly the trimmed
  // surfaces; the airframe is stable, so 10 s later little has moved. Bounds: rounding
  // growing through the lightly damped phugoid over 10^4 ticks, with margin.
  const dynamics::FlightPath f = dynamics::FlightPathOf(state.body);
  EXPECT_NEAR(f.air.airspeed_mps, trim.airspeed_mps, 1e-6);
  EXPECT_NEAR(-state.body.position_ned_m.z(), 1000.0, 1e-5);
  EXPECT_LT(state.body.omega_body_radps.norm(), 1e-8);
  EXPECT_NEAR(state.propeller_speed_radps, trim.state.propeller_speed_radps, 1e-6);
  // The trim's few hundredths of a degree of bank (the rudder's side force) tilt the
  // velocity off north by as much: its track, not north, is what it holds.
  const math::Vec3 v_ned =
      dynamics::NedFromBody(trim.state.body) * trim.state.body.velocity_body_mps;
  EXPECT_NEAR(state.body.position_ned_m.y(), 10.0 * v_ned.y(), 1e-4);
  EXPECT_NEAR(state.body.position_ned_m.x(), 10.0 * v_ned.x(), 1e-3);
}

TEST(C172Step, StateListCoversEveryByteOfTheState) {
  size_t listed = 0;
  C172State state;
  VisitC172State(state,
                 [&](std::string_view, const auto& field, FieldRole) { listed += sizeof field; });
  // A field added to C172State but not to VisitC172State makes these differ.
  EXPECT_EQ(listed, sizeof(C172State));
}

TEST(C172Step, StateRestoredFromTheListFliesOnIdentically) {
  // From the ground: the gear, the engine, the buttons and both control modes all act.
  const C172Trim start = GroundStart();
  C172State original = start.state;
  C172Demand base = start.demand;
  base.brake_left = base.brake_right = 0.0;
  for (int k = 0; k < 3000; ++k)
    ASSERT_TRUE(TickC172(Model(), VariedDemand(base, k), StillAir(), original));

  C172State restored;
  restored.envelope_flags = 0xdeadbeef;  // derived: must not matter
  restored.surface_rad = math::Vec3(0.1, 0.2, 0.3);
  restored.gear_compression_m = math::Vec3(1.0, 1.0, 1.0);
  const std::vector<unsigned char> saved = IntegratedBytes(original);
  size_t offset = 0;
  VisitC172State(restored, [&](std::string_view, auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    std::memcpy(static_cast<void*>(std::addressof(field)), saved.data() + offset, sizeof field);
    offset += sizeof field;
  });
  for (int k = 3000; k < 6000; ++k) {
    const C172Demand d = VariedDemand(base, k);
    ASSERT_TRUE(TickC172(Model(), d, StillAir(), original));
    ASSERT_TRUE(TickC172(Model(), d, StillAir(), restored));
  }
  EXPECT_EQ(IntegratedBytes(original), IntegratedBytes(restored));
  EXPECT_EQ(std::memcmp(&original, &restored, sizeof original),
            0);  // derived ones too, once recomputed
}

TEST(C172Step, SameInputsGiveBitIdenticalStates) {
  const C172Trim trim = StraightTrim(90.0, 500.0);
  C172State a = trim.state, b = trim.state;
  const environment::Environment gusty{&testing::Airfield(), math::Vec3(2.0, -3.0, 0.5)};
  for (int k = 0; k < 5000; ++k) {
    const C172Demand d = VariedDemand(trim.demand, k);
    ASSERT_TRUE(TickC172(Model(), d, gusty, a));
    ASSERT_TRUE(TickC172(Model(), d, gusty, b));
  }
  EXPECT_EQ(IntegratedBytes(a), IntegratedBytes(b));
  EXPECT_NE(IntegratedBytes(a), IntegratedBytes(trim.state));
}

TEST(C172Step, BadStickAndBrakesAreRejectedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  control::PilotControls controls;
  controls.stick.pitch = nan;
  auto demand = C172DemandFromControls(Model(), controls, control::ControlMode::kNormal);
  ASSERT_FALSE(demand.has_value());
  EXPECT_EQ(demand.error().field, "stick.pitch");
  EXPECT_EQ(demand.error().problem, "is not finite");

  controls = {};
  controls.brake_left = 2.0;
  demand = C172DemandFromControls(Model(), controls, control::ControlMode::kNormal);
  ASSERT_FALSE(demand.has_value());
  EXPECT_EQ(demand.error().field, "controls.brake_left");
  EXPECT_EQ(demand.error().problem, "is outside its range");

  // Just outside is a calibration overshoot, clamped like the stick's.
  controls.brake_left = 1.03;
  controls.brake_right = -0.02;
  demand = C172DemandFromControls(Model(), controls, control::ControlMode::kAssisted);
  ASSERT_TRUE(demand.has_value());
  EXPECT_EQ(demand->brake_left, 1.0);
  EXPECT_EQ(demand->brake_right, 0.0);
  EXPECT_EQ(demand->mode, control::ControlMode::kAssisted);
}

TEST(C172Step, ADemandBuiltByHandIsCheckedByTheTickToo) {
  const C172Trim trim = StraightTrim(90.0, 500.0);
  struct Case {
    C172Demand demand;
    std::string_view field;
  };
  std::vector<Case> cases;
  {
    C172Demand d = trim.demand;
    d.stick.roll = std::numeric_limits<double>::infinity();
    cases.push_back({d, "demand.stick.roll"});
  }
  {
    C172Demand d = trim.demand;
    d.stick.throttle = 1.5;
    cases.push_back({d, "demand.stick.throttle"});
  }
  {
    C172Demand d = trim.demand;
    d.brake_right = 2.0;
    cases.push_back({d, "demand.brake_right"});
  }
  for (const Case& c : cases) {
    C172State state = trim.state;
    const auto ticked = TickC172(Model(), c.demand, StillAir(), state);
    ASSERT_FALSE(ticked.has_value()) << c.field;
    EXPECT_EQ(ticked.error().field, c.field);
    EXPECT_EQ(IntegratedBytes(state), IntegratedBytes(trim.state));
  }
}

TEST(C172Step, AStateUnderTheTerrainIsAFaultAndLeftAsItWas) {
  C172Trim start = GroundStart();
  C172State state = start.state;
  state.body.position_ned_m.z() = 2.0;  // the c.g. 2 m below the runway
  const C172State before = state;
  const auto ticked = TickC172(Model(), start.demand, StillAir(), state);
  ASSERT_FALSE(ticked.has_value());
  EXPECT_EQ(ticked.error().field, "state.position_ned_m");
  EXPECT_EQ(ticked.error().problem, "is under the terrain");
  EXPECT_EQ(std::memcmp(&state, &before, sizeof state), 0);
}

TEST(C172Step, NonFiniteStateAndEnvironmentAreRejected) {
  const C172Trim trim = StraightTrim(90.0, 500.0);
  C172State state = trim.state;
  state.body.velocity_body_mps.y() = std::numeric_limits<double>::quiet_NaN();
  const C172State before = state;
  auto ticked = TickC172(Model(), trim.demand, StillAir(), state);
  ASSERT_FALSE(ticked.has_value());
  EXPECT_EQ(ticked.error().field, "state.velocity_body_mps");
  EXPECT_EQ(std::memcmp(&state, &before, sizeof state), 0);

  C172State fine = trim.state;
  environment::Environment windy = StillAir();
  windy.wind_ned_mps.x() = std::numeric_limits<double>::quiet_NaN();
  ticked = TickC172(Model(), trim.demand, windy, fine);
  ASSERT_FALSE(ticked.has_value());
  EXPECT_EQ(ticked.error().field, "environment.wind_ned_mps");
  const environment::Environment nowhere{nullptr, math::Vec3::Zero()};
  EXPECT_EQ(TickC172(Model(), trim.demand, nowhere, fine).error().field, "environment.terrain");

  C172State bad_prop = trim.state;
  bad_prop.propeller_speed_radps = -1.0;
  EXPECT_EQ(TickC172(Model(), trim.demand, StillAir(), bad_prop).error().field,
            "state.propeller_speed_radps");
  C172State bad_flaps = trim.state;
  bad_flaps.flap_detent = 7;
  EXPECT_EQ(TickC172(Model(), trim.demand, StillAir(), bad_flaps).error().field,
            "state.flap_detent");
}

TEST(C172Step, WindIsFlownInTheAirRelativeVelocity) {
  // A steady headwind is invisible to the aircraft but for its ground speed: the trim
  // flown in 10 m/s of headwind keeps its airspeed and alpha and covers 10 m/s less.
  const C172Trim trim = StraightTrim(100.0, 1000.0);
  C172State still = trim.state, windy = trim.state;
  windy.body.velocity_body_mps -=
      dynamics::NedFromBody(windy.body).transpose() * math::Vec3(10.0, 0.0, 0.0);
  const environment::Environment headwind{&testing::Airfield(), math::Vec3(-10.0, 0.0, 0.0)};
  for (int k = 0; k < 2000; ++k) {
    ASSERT_TRUE(TickC172(Model(), trim.demand, StillAir(), still));
    ASSERT_TRUE(TickC172(Model(), trim.demand, headwind, windy));
  }
  const C172Evaluation a = EvaluateC172(Model(), still, StillAir());
  const C172Evaluation b = EvaluateC172(Model(), windy, headwind);
  EXPECT_NEAR(a.air.airspeed_mps, b.air.airspeed_mps, 1e-6);
  EXPECT_NEAR(a.air.alpha_rad, b.air.alpha_rad, 1e-9);
  EXPECT_NEAR(still.body.position_ned_m.x() - windy.body.position_ned_m.x(), 20.0, 1e-4);
}

TEST(C172Step, EvaluationAndEffectorsDescribeTheState) {
  const C172Trim trim = StraightTrim(100.0, 1000.0);
  const C172Evaluation e = EvaluateC172(Model(), trim.state, StillAir());
  // Level and unaccelerated: the specific force is g straight up, which in body axes
  // (pitched up by theta) reads nz = cos(theta).
  EXPECT_NEAR(e.load_factor_g.z(), std::cos(trim.pitch_rad) * std::cos(trim.roll_rad), 1e-9);
  EXPECT_NEAR(e.specific_force_body_mps2.norm(), Model().gravity_mps2, 1e-8);
  EXPECT_LT(e.angular_acceleration_radps2.norm(), 1e-9);
  EXPECT_NEAR(e.air.airspeed_mps, trim.airspeed_mps, 1e-12);
  EXPECT_NEAR(e.calibrated_airspeed_mps, trim.calibrated_airspeed_mps, 1e-12);
  EXPECT_LT(e.calibrated_airspeed_mps, e.air.airspeed_mps);  // 1,000 m up
  EXPECT_NEAR(e.air_data.mach, e.air.airspeed_mps / e.air_data.speed_of_sound_mps, 1e-15);

  const C172Trim ground = GroundStart();
  std::array<double, kC172EffectorCount> out{};
  EXPECT_EQ(WriteC172Effectors(ground.state, out), 8);
  EXPECT_EQ(out[kC172EffectorPropeller], ground.state.propeller_speed_radps);
  EXPECT_GT(out[kC172EffectorNoseGear], 0.05);
  EXPECT_GT(out[kC172EffectorLeftGear], 0.03);
  EXPECT_EQ(out[kC172EffectorFlaps], 0.0);
}

}  // namespace
}  // namespace sortie::aircraft

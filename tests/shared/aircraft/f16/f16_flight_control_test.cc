// The closed-loop F-16 tick: trim hold, bad demands, anti-windup, determinism and the
// state list with the flight-control fields.
#include "shared/aircraft/f16/f16_flight_control.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "shared/aircraft/f16/f16_step.h"
#include "shared/aircraft/f16/f16_trim.h"
#include "shared/dynamics/flight_path.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

using units::DegToRad;
using units::FeetToMetres;
using units::RadToDeg;

const F16Model& Model() {
  static const F16Model model = *MakeEmbeddedF16Model({});
  return model;
}

// A trimmed state with its flight control initialised, ready for TickF16.
struct Start {
  F16State state;
  F16Controls trim;
};

Start TrimmedAt(double airspeed_fps, double altitude_ft) {
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(airspeed_fps);
  request.altitude_m = FeetToMetres(altitude_ft);
  const F16Trim trim = *TrimF16(Model(), request);
  Start start{trim.state, trim.controls};
  InitialiseF16FlightControl(Model(), trim.controls, start.state);
  return start;
}

std::vector<unsigned char> IntegratedBytes(const F16State& s) {
  std::vector<unsigned char> bytes;
  VisitF16State(s, [&](std::string_view, const auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    const auto* p = reinterpret_cast<const unsigned char*>(&field);
    bytes.insert(bytes.end(), p, p + sizeof field);
  });
  return bytes;
}

TEST(F16FlightControl, HandsOffTrimmedFlightStaysTrimmed) {
  Start start = TrimmedAt(502.0, 10000.0);
  F16State state = start.state;
  const F16Demand demand{math::Vec3::Zero(), start.trim.throttle};
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(TickF16(Model(), demand, state));
  const dynamics::FlightPath f = dynamics::FlightPathOf(state.body);
  const dynamics::FlightPath f0 = dynamics::FlightPathOf(start.state.body);
  // With a zero rate command the loop asks for zero moment, which the allocation meets
  // with the trim surfaces; the loop then only fights rounding. Measured over 10 s:
  // airspeed within 1e-9 m/s, rates below 1e-12 rad/s. Bounds three orders above.
  EXPECT_NEAR(f.air.airspeed_mps, f0.air.airspeed_mps, 1e-6);
  EXPECT_NEAR(f.flight_path_angle_rad, 0.0, 1e-8);
  EXPECT_LT(state.body.omega_body_radps.norm(), 1e-9);
  EXPECT_NEAR(state.surface_rad.x(), start.trim.elevator_rad, 1e-9);
  EXPECT_EQ(state.control_flags, 0u);
}

TEST(F16FlightControl, BadDemandsAreRejectedAndTheStateKept) {
  Start start = TrimmedAt(502.0, 10000.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const F16Demand& demand : {F16Demand{math::Vec3(nan, 0, 0), 0.5}, F16Demand{math::Vec3(0, 0, 11.0), 0.5},
                                  F16Demand{math::Vec3::Zero(), nan}, F16Demand{math::Vec3::Zero(), 1.5}}) {
    F16State state = start.state;
    const auto result = TickF16(Model(), demand, state);
    ASSERT_FALSE(result.has_value());
    EXPECT_EQ(IntegratedBytes(state), IntegratedBytes(start.state)) << result.error().field;
  }
  F16State state = start.state;
  EXPECT_EQ(TickF16(Model(), {math::Vec3(nan, 0, 0), 0.5}, state).error().field, "demand.rate_command_radps");
  EXPECT_EQ(TickF16(Model(), {math::Vec3::Zero(), 1.5}, state).error().field, "controls.throttle");
}

TEST(F16FlightControl, StickInputsAreValidatedShapedAndNamed) {
  const auto full = F16DemandFromStick(Model(), {1.0, -1.0, 0.5, 0.8});
  ASSERT_TRUE(full.has_value());
  EXPECT_DOUBLE_EQ(full->rate_command_radps.x(), DegToRad(180.0));  // full stick: the maximum rate
  EXPECT_DOUBLE_EQ(full->rate_command_radps.y(), -DegToRad(30.0));
  EXPECT_GT(full->rate_command_radps.z(), 0.0);
  EXPECT_LT(full->rate_command_radps.z(), DegToRad(3.0) * 0.5);  // expo: half stick is less than half rate
  EXPECT_EQ(full->throttle, 0.8);
  // Slightly beyond the stop (a station's calibration): clamped.
  EXPECT_DOUBLE_EQ(F16DemandFromStick(Model(), {1.04, 0, 0, 0})->rate_command_radps.x(), DegToRad(180.0));
  // NaN or far out: rejected, naming the axis.
  EXPECT_EQ(F16DemandFromStick(Model(), {0, std::numeric_limits<double>::quiet_NaN(), 0, 0}).error().field, "stick.pitch");
  EXPECT_EQ(F16DemandFromStick(Model(), {0, 0, 0, 1.5}).error().field, "stick.throttle");
  EXPECT_EQ(F16DemandFromStick(Model(), {-3.0, 0, 0, 0}).error().problem, "is outside its range");
}

TEST(F16FlightControl, TurnCoordinationKeepsBankedTurnsFreeOfSideslip) {
  // Roll to 60 deg of bank and pull as a pilot would for a level turn, once with the
  // stick's turn coordination and once commanding zero body yaw rate as such.
  const auto worst_sideslip_deg = [](bool coordinate) {
    Start start = TrimmedAt(600.0, 10000.0);
    F16State state = start.state;
    double worst = 0.0;
    for (int i = 0; i < 10000; ++i) {
      F16Demand d{math::Vec3::Zero(), start.trim.throttle, coordinate};
      if (i < 2000) d.rate_command_radps.x() = DegToRad(30.0);  // 2 s at 30 deg/s: 60 deg of bank
      else d.rate_command_radps.y() = DegToRad(4.5);           // about a level turn at that bank
      EXPECT_TRUE(TickF16(Model(), d, state));
      worst = std::max(worst, std::fabs(RadToDeg(dynamics::AirAnglesOf(state.body.velocity_body_mps).beta_rad)));
    }
    return worst;
  };
  // Coordinated: only the roll's transients, below 1 deg (measured 0.56 deg).
  // Uncoordinated: holding r = 0 in a 60-degree-bank turn leaves the nose behind the
  // turn: several degrees of sideslip (measured 9.7 deg).
  const double coordinated = worst_sideslip_deg(true);
  const double uncoordinated = worst_sideslip_deg(false);
  RecordProperty("coordinated_beta_deg", std::to_string(coordinated));
  RecordProperty("uncoordinated_beta_deg", std::to_string(uncoordinated));
  EXPECT_LT(coordinated, 1.0);
  EXPECT_GT(uncoordinated, 3.0);
}

TEST(F16FlightControl, SaturatedAxisHoldsItsIntegralAndRecoversWithoutWindup) {
  // 400 deg/s of roll at 300 ft/s is far beyond the ailerons: they saturate, the roll
  // integral must stop growing, and when the pilot centres the stick the roll stops
  // promptly instead of unwinding a large integral.
  Start start = TrimmedAt(300.0, 10000.0);
  F16State state = start.state;
  const F16Demand hard{math::Vec3(DegToRad(400.0), 0, 0), start.trim.throttle};
  int frozen_ticks = 0, saturated_ticks = 0;
  for (int i = 0; i < 2000; ++i) {
    const math::Vec3 integral_before = state.rate_error_integral_rad;
    ASSERT_TRUE(TickF16(Model(), hard, state));
    if (state.control_flags & kAileronSaturated) ++saturated_ticks;
    if (state.control_flags & kRollIntegratorFrozen) {
      ++frozen_ticks;
      EXPECT_EQ(state.rate_error_integral_rad.x(), integral_before.x());
    }
  }
  EXPECT_GT(saturated_ticks, 1000);
  EXPECT_GE(frozen_ticks, saturated_ticks);
  // Centre the stick: within 1.5 s the roll rate is back below 5 deg/s and stays there
  // (without anti-windup the integral of 2 s of ~250 deg/s error would drive a
  // reversal of tens of deg/s).
  const F16Demand centred{math::Vec3::Zero(), start.trim.throttle};
  double worst_after = 0.0;
  for (int i = 0; i < 3000; ++i) {
    ASSERT_TRUE(TickF16(Model(), centred, state));
    if (i >= 1500) worst_after = std::max(worst_after, std::fabs(RadToDeg(state.body.omega_body_radps.x())));
  }
  EXPECT_LT(worst_after, 5.0);
}

TEST(F16FlightControl, SameDemandsGiveBitIdenticalClosedLoopStates) {
  Start start = TrimmedAt(600.0, 5000.0);
  F16State a = start.state, b = start.state;
  for (int i = 0; i < 3000; ++i) {
    const F16Demand d{math::Vec3(DegToRad(90.0) * std::sin(i * 0.003), DegToRad(10.0) * std::sin(i * 0.002), 0.0),
                      0.6};
    ASSERT_TRUE(TickF16(Model(), d, a));
    ASSERT_TRUE(TickF16(Model(), d, b));
  }
  EXPECT_EQ(IntegratedBytes(a), IntegratedBytes(b));
}

TEST(F16FlightControl, ClosedLoopStateRestoredFromTheListFliesOnIdentically) {
  // The flight-control fields (surfaces, reference, integral) are in the state list:
  // restoring only the listed integrated fields reproduces the closed-loop future.
  Start start = TrimmedAt(600.0, 5000.0);
  F16State original = start.state;
  const F16Demand d{math::Vec3(DegToRad(60.0), DegToRad(5.0), 0.0), 0.7};
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(TickF16(Model(), d, original));
  F16State restored;
  const std::vector<unsigned char> saved = IntegratedBytes(original);
  size_t offset = 0;
  VisitF16State(restored, [&](std::string_view, auto& field, FieldRole role) {
    if (role != FieldRole::kIntegrated) return;
    std::memcpy(static_cast<void*>(std::addressof(field)), saved.data() + offset, sizeof field);
    offset += sizeof field;
  });
  for (int i = 0; i < 1500; ++i) {
    ASSERT_TRUE(TickF16(Model(), d, original));
    ASSERT_TRUE(TickF16(Model(), d, restored));
  }
  EXPECT_EQ(IntegratedBytes(original), IntegratedBytes(restored));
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

TEST(F16FlightControl, ZeroWindTickIsBitIdenticalToTheCalmAirTick) {
  // Every field, derived ones included, over 3 s of stick rolls and pulls.
  const Start start = TrimmedAt(600.0, 5000.0);
  F16State calm = start.state, windy = start.state;
  for (int i = 0; i < 3000; ++i) {
    const control::StickInput stick{0.6 * std::sin(i * 0.003), 0.3 * std::cos(i * 0.002), 0.0, start.trim.throttle};
    const F16Demand demand = *F16DemandFromStick(Model(), stick);
    ASSERT_TRUE(TickF16(Model(), demand, calm));
    ASSERT_TRUE(TickF16(Model(), demand, Wind(math::Vec3::Zero()), windy));
  }
  EXPECT_EQ(AllBytes(windy), AllBytes(calm));
}

TEST(F16FlightControl, HandsOffInASteadyWindTheTrimHoldsAndDrifts) {
  // The closed loop sees the air-relative flight condition: hands off, the trim holds in
  // a crosswind as in calm air (same bounds as HandsOffTrimmedFlightStaysTrimmed) and the
  // aircraft drifts with the air.
  const math::Vec3 wind(0.0, 30.0, 0.0);  // a 30 m/s crosswind from the west
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(502.0);
  request.altitude_m = FeetToMetres(10000.0);
  request.wind_ned_mps = wind;
  const F16Trim trim = *TrimF16(Model(), request);
  F16State state = trim.state;
  InitialiseF16FlightControl(Model(), trim.controls, state);
  const F16Demand demand{math::Vec3::Zero(), trim.controls.throttle};
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(TickF16(Model(), demand, Wind(wind), state));
  const F16Evaluation e = EvaluateF16(Model(), state, trim.controls, Wind(wind));
  EXPECT_NEAR(e.air.airspeed_mps, request.airspeed_mps, 1e-6);
  EXPECT_NEAR(e.air.beta_rad, 0.0, 1e-9);
  EXPECT_LT(state.body.omega_body_radps.norm(), 1e-9);
  EXPECT_NEAR(state.surface_rad.x(), trim.controls.elevator_rad, 1e-9);
  EXPECT_EQ(state.control_flags, 0u);
  // Heading north at the airspeed, drifting east at the wind speed.
  EXPECT_NEAR(state.body.position_ned_m.x(), 10.0 * request.airspeed_mps, 1e-5);
  EXPECT_NEAR(state.body.position_ned_m.y(), 10.0 * wind.y(), 1e-5);
}

TEST(F16FlightControl, NonFiniteWindIsRejectedAndTheStateKept) {
  const Start start = TrimmedAt(502.0, 10000.0);
  F16State state = start.state;
  const F16Demand demand{math::Vec3::Zero(), start.trim.throttle};
  const auto result = TickF16(Model(), demand, Wind(math::Vec3(std::nan(""), 0.0, 0.0)), state);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().field, "environment.wind_ned_mps");
  EXPECT_EQ(AllBytes(state), AllBytes(start.state));
}

}  // namespace
}  // namespace sortie::aircraft

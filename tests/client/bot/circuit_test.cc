// The circuit pilot flying a Cessna 172 in the range's World, as sortie-bot flies it:
// spawned on the runway's threshold at rest, brakes on; 100 Hz inputs from the World's
// own samples; take-off, a left-hand circuit at 1,000 ft, the approach, the landing and
// a stop on the runway. In still air, and in a 10 kt headwind with light turbulence.
// The checks are the ones an instructor makes of a student's circuit, each bound with
// its reason.
#include "client/bot/circuit.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "server/range/spawn.h"
#include "server/range/world.h"
#include "shared/environment/terrain.h"
#include "shared/environment/wind.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/vehicle/registry.h"
#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"

namespace sortie::bot {
namespace {

constexpr double kFieldElevationM = 120.0;
constexpr double kRunwayLengthM = 1500.0;
constexpr double kRunwayWidthM = 30.0;
constexpr double kRunwayHeadingRad = 0.5;  // about 029 deg: not along an axis, so the frames are tested

const environment::Terrain& Field() {
  static const environment::Terrain terrain = [] {
    environment::Runway runway;
    runway.name = "03";
    runway.threshold_north_m = 400.0;
    runway.threshold_east_m = -250.0;
    runway.elevation_m = kFieldElevationM;
    runway.heading_rad = kRunwayHeadingRad;
    runway.length_m = kRunwayLengthM;
    runway.width_m = kRunwayWidthM;
    auto t = environment::Terrain::Flat(kFieldElevationM, {runway}, "circuit-field");
    if (!t) std::abort();
    return std::move(*t);
  }();
  return terrain;
}

struct CircuitFlight {
  std::map<CircuitLeg, double> leg_entered_s;  // first entry, flight time
  double max_height_m = 0.0;                   // above the runway
  double max_abs_right_on_roll_m = 0.0;        // take-off and landing rolls, off the centreline
  double max_bank_deg = 0.0;
  double touchdown_sink_mps = 0.0;
  double touchdown_along_m = 0.0;
  double stopped_along_m = 0.0, stopped_right_m = 0.0;
  double circuit_height_error_m = 0.0;  // the worst on the downwind leg after 20 s
  double lift_off_airspeed_mps = 0.0;
  std::uint32_t crashes = 0, faults = 0;
  CircuitLeg last_leg = CircuitLeg::kTakeoffRoll;
  double seconds = 0.0;
};

CircuitFlight FlyCircuit(const environment::WindModel& wind, const math::Vec3& reported_wind_ned_mps) {
  const vehicle::VehicleTypeIndex c172 = *vehicle::FindVehicleByName("c172");
  const vehicle::VehicleInfo& info = vehicle::InfoOf(c172);
  range::WorldConfig config = testing::TestWorldConfig(Field());
  config.weather.wind = wind;
  config.weather.seed = 7;
  range::World world(testing::TestAssets(), config,
                     range::PlanSpawn(testing::TestAssets().Vehicles(), {}, Field(), wind));
  const auto id = world.AddAircraft("STUDENT", c172);
  EXPECT_TRUE(id.has_value()) << id.error().message;
  if (!id) return {};

  const environment::Runway& rw = Field().Runways().front();
  CircuitRunway runway;
  runway.threshold_ned_m = math::Vec3(rw.threshold_north_m, rw.threshold_east_m, -rw.elevation_m);
  runway.heading_rad = rw.heading_rad;
  runway.length_m = rw.length_m;
  CircuitOptions options;
  options.wind_ned_mps = reported_wind_ned_mps;
  CircuitPilot pilot(runway, info.circuit, RateStick(std::nullopt), options);

  const auto frame = [&](const math::Vec3& p) {
    const math::Vec3 rel = p - runway.threshold_ned_m;
    const double c = std::cos(rw.heading_rad), s = std::sin(rw.heading_rad);
    return math::Vec3(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), -rel.z());
  };
  CircuitFlight flight;
  const double gear_height = frame(world.Sample(*world.Find(*id)).position_ned_m).z();
  std::uint32_t sequence = 0;
  bool was_on_ground = true;
  double vertical_speed = 0.0;
  // Twelve minutes: a circuit at these speeds is five to seven.
  for (int tick = 0; tick < 12 * 60'000; ++tick) {
    const range::Aircraft& a = *world.Find(*id);
    if (tick % 10 == 0) {
      const wire::EntitySample own = world.Sample(a);
      const double t = tick * range::kTickSeconds;
      range::PilotInput in;
      in.sequence = ++sequence;
      in.controls = pilot.Next(own, 0.01);
      EXPECT_TRUE(world.SubmitInput(*id, in));
      flight.leg_entered_s.try_emplace(pilot.Leg(), t);
      const math::Vec3 at = frame(own.position_ned_m);
      const bool on_ground = (own.flags & wire::kFlagOnGround) != 0;
      flight.max_height_m = std::max(flight.max_height_m, at.z() - gear_height);
      if (pilot.Leg() == CircuitLeg::kTakeoffRoll || pilot.Leg() == CircuitLeg::kLandingRoll)
        flight.max_abs_right_on_roll_m = std::max(flight.max_abs_right_on_roll_m, std::fabs(at.y()));
      flight.max_bank_deg =
          std::max(flight.max_bank_deg, std::fabs(units::RadToDeg(math::EulerFromQuat(own.q_ned_from_body).roll_rad)));
      if (was_on_ground && !on_ground && pilot.Leg() == CircuitLeg::kTakeoffRoll)
        flight.lift_off_airspeed_mps = (own.velocity_ned_mps - reported_wind_ned_mps).norm();
      if (!was_on_ground && on_ground && pilot.Leg() >= CircuitLeg::kFinal && flight.touchdown_along_m == 0.0) {
        flight.touchdown_sink_mps = -vertical_speed;
        flight.touchdown_along_m = at.x();
      }
      if (pilot.Leg() == CircuitLeg::kDownwind && pilot.LegSeconds() > 20.0)
        flight.circuit_height_error_m =
            std::max(flight.circuit_height_error_m, std::fabs(at.z() - gear_height - options.circuit_height_m));
      vertical_speed = -own.velocity_ned_mps.z();
      was_on_ground = on_ground;
      flight.seconds = t;
      if (pilot.Leg() == CircuitLeg::kStopped && pilot.LegSeconds() > 2.0) {
        flight.stopped_along_m = at.x();
        flight.stopped_right_m = at.y();
        break;
      }
    }
    world.Step();
  }
  const range::Aircraft& a = *world.Find(*id);
  flight.crashes = a.crashes;
  flight.faults = a.faults;
  flight.last_leg = pilot.Leg();
  return flight;
}

// One line per flight for the test's log (and the figures quoted in docs/VALIDATION.md).
std::string Describe(const CircuitFlight& f) {
  std::string legs;
  for (const auto& [leg, t] : f.leg_entered_s) legs += std::string(ToString(leg)) + " " + std::to_string(t) + " s; ";
  return legs + "lift-off " + std::to_string(f.lift_off_airspeed_mps) + " m/s, top " + std::to_string(f.max_height_m) +
         " m, downwind height error " + std::to_string(f.circuit_height_error_m) + " m, bank " +
         std::to_string(f.max_bank_deg) + " deg, roll off centreline " + std::to_string(f.max_abs_right_on_roll_m) +
         " m, touchdown " + std::to_string(f.touchdown_along_m) + " m past the threshold at " +
         std::to_string(f.touchdown_sink_mps) + " m/s sink, stopped at " + std::to_string(f.stopped_along_m) + " m (" +
         std::to_string(f.stopped_right_m) + " m right)";
}

void ExpectAGoodCircuit(const CircuitFlight& f) {
  std::cout << Describe(f) << "\n";
  EXPECT_EQ(f.crashes, 0u);
  EXPECT_EQ(f.faults, 0u);
  ASSERT_EQ(f.last_leg, CircuitLeg::kStopped) << "ended in " << ToString(f.last_leg) << " after " << f.seconds << " s";
  // Every leg flown, in order.
  double previous = -1.0;
  for (CircuitLeg leg : {CircuitLeg::kTakeoffRoll, CircuitLeg::kClimbOut, CircuitLeg::kCrosswind,
                         CircuitLeg::kDownwind, CircuitLeg::kBase, CircuitLeg::kFinal, CircuitLeg::kFlare,
                         CircuitLeg::kLandingRoll, CircuitLeg::kStopped}) {
    ASSERT_TRUE(f.leg_entered_s.contains(leg)) << ToString(leg);
    EXPECT_GT(f.leg_entered_s.at(leg), previous) << ToString(leg);
    previous = f.leg_entered_s.at(leg);
  }
  // Circuit height: 1,000 ft, held within 100 ft on the downwind leg (a check ride's
  // tolerance), never 200 ft above it.
  EXPECT_LT(f.circuit_height_error_m, 30.0);
  EXPECT_LT(f.max_height_m, 300.0 + 60.0);
  // The rolls stay on the runway: within a third of its half-width of the centreline.
  EXPECT_LT(f.max_abs_right_on_roll_m, kRunwayWidthM / 6.0);
  // Turns at a student's bank (25 deg commanded; a few degrees of overshoot).
  EXPECT_LT(f.max_bank_deg, 32.0);
  // Lift-off near the rotation speed (55 KIAS; the attitude takes a few knots).
  EXPECT_GT(f.lift_off_airspeed_mps, 27.0);
  EXPECT_LT(f.lift_off_airspeed_mps, 36.0);
  // A landing, not an arrival: on the runway past the threshold, in the first half, at
  // under 2 m/s of sink (the gear's hard-landing limit is well above).
  EXPECT_GT(f.touchdown_along_m, 0.0);
  EXPECT_LT(f.touchdown_along_m, kRunwayLengthM / 2.0);
  EXPECT_LT(f.touchdown_sink_mps, 2.0);
  // Stopped on the runway.
  EXPECT_GT(f.stopped_along_m, f.touchdown_along_m);
  EXPECT_LT(f.stopped_along_m, kRunwayLengthM);
  EXPECT_LT(std::fabs(f.stopped_right_m), kRunwayWidthM / 2.0);
}

TEST(CircuitPilot, FliesAC172CircuitFromTheRunwayInStillAir) {
  const CircuitFlight f = FlyCircuit(environment::WindModel::Calm(), math::Vec3::Zero());
  ExpectAGoodCircuit(f);
  // Five to eight minutes from brake release to the stop, as a circuit at these speeds takes.
  EXPECT_GT(f.seconds, 240.0);
  EXPECT_LT(f.seconds, 480.0);
}

TEST(CircuitPilot, FliesItIntoA10KtHeadwindWithLightTurbulence) {
  environment::WeatherConfig weather;
  weather.wind_speed_mps = 10.0 * units::kMetresPerSecondPerKnot;
  weather.wind_from_rad = kRunwayHeadingRad;  // straight down the runway
  weather.turbulence = environment::TurbulenceSeverity::kLight;
  auto wind = environment::WindModel::Make(weather);
  ASSERT_TRUE(wind.has_value()) << wind.error().message;
  // The wind as reported: from the runway's heading, blowing the other way.
  const math::Vec3 reported = -weather.wind_speed_mps * math::Vec3(std::cos(kRunwayHeadingRad),
                                                                  std::sin(kRunwayHeadingRad), 0.0);
  ExpectAGoodCircuit(FlyCircuit(*wind, reported));
}

TEST(CircuitPilot, LegNamesAreDistinct) {
  std::vector<std::string> names;
  for (int leg = 0; leg <= static_cast<int>(CircuitLeg::kStopped); ++leg)
    names.emplace_back(ToString(static_cast<CircuitLeg>(leg)));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
  EXPECT_EQ(std::count(names.begin(), names.end(), "unknown"), 0);
}

}  // namespace
}  // namespace sortie::bot

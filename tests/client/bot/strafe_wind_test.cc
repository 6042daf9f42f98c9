// The strafing pilot in wind: an F-16 at 600 m runs in on a truck 5 km ahead and 750 m
// to the right, across a steady wind from the east (from its right: the crosswind that
// drifts both the aircraft and its rounds), and must destroy it (30 hits) within a
// minute, as in still air; with light turbulence on top too. In the World, with the
// server's own rounds; the pilot sees what a station's snapshots would carry.
#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

#include "client/bot/strafe.h"
#include "server/range/spawn.h"
#include "server/range/world.h"
#include "shared/environment/wind.h"
#include "shared/math/units.h"
#include "shared/vehicle/f16/f16_vehicle.h"
#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"

namespace sortie::bot {
namespace {

struct StrafeRun {
  std::size_t fired = 0, hits = 0, destroyed = 0, crashes = 0;
};

StrafeRun StrafeInWind(double wind_kt, environment::TurbulenceSeverity turbulence) {
  environment::WeatherConfig weather;
  weather.wind_speed_mps = wind_kt * units::kMetresPerSecondPerKnot;
  weather.wind_from_rad = units::DegToRad(90.0);
  weather.turbulence = turbulence;
  const environment::WindModel wind = *environment::WindModel::Make(weather);
  range::WorldConfig config = testing::TestWorldConfig();
  config.weather.wind = wind;
  range::SpawnRequest request;
  request.altitude_m = 600.0;
  request.airspeed_mps = 180.0;
  range::World world(testing::TestAssets(), config,
                     range::PlanSpawn(testing::TestAssets().Vehicles(), request, testing::FlatTerrain(), wind));
  const range::EntityId shooter = *world.AddAircraft("VIPER1");
  range::TargetPlacement p;
  p.mesh = "truck";
  p.position_ned_m = math::Vec3(5000, 750, 0);
  EXPECT_TRUE(world.PlaceTargets(p, 1).has_value());
  const auto& f16 = testing::TestAssets().Vehicles().Get<vehicle::F16Vehicle>();
  StrafePilot pilot(testing::TestAssets().RoundGun(), testing::TestAssets().RoundBallistics(),
                    RateStick(vehicle::F16Vehicle::RateShaping(f16, control::ControlMode::kNormal)));
  StrafeRun run;
  std::uint32_t sequence = 0;
  for (int tick = 0; tick < 60'000 && run.destroyed == 0; ++tick) {
    if (tick % 10 == 0) {  // a station's 100 Hz input
      std::vector<StrafeTarget> seen;
      for (const range::Target& t : world.Targets())
        seen.push_back({t.id, t.pose.position_ned_m, range::TargetVelocity(t, range::kTickSeconds)});
      const StrafeCommand c = pilot.Next(world.Sample(*world.Find(shooter)), seen, 0.01);
      range::PilotInput in;
      in.sequence = ++sequence;
      in.controls.stick = c.stick;
      in.trigger = c.trigger;
      EXPECT_TRUE(world.SubmitInput(shooter, in));
    }
    world.Step();
    for (const range::Event& e : world.TakeEvents()) {
      if (e.type == range::EventType::kRoundFired) ++run.fired;
      if (e.type == range::EventType::kHit) ++run.hits;
      if (e.type == range::EventType::kDestroyed) ++run.destroyed;
      if (e.type == range::EventType::kCrashed) ++run.crashes;
    }
  }
  return run;
}

void ExpectAKill(const StrafeRun& r, const std::string& label) {
  EXPECT_EQ(r.destroyed, 1u) << label << ": fired " << r.fired << ", hits " << r.hits;
  EXPECT_EQ(r.hits, 30u) << label;
  EXPECT_EQ(r.crashes, 0u) << label;
  // Bursts only while the sight says the rounds pass within a few metres: most of the
  // rounds fired are on the truck, and none are sprayed (a 60 s spray is 6,000).
  EXPECT_LT(r.fired, 300u) << label;
}

TEST(StrafeInWind, DestroysATruckInStillAirAndAcrossAWindUpTo12Kt) {
  for (double kt : {0.0, 5.0, 10.0, 12.0})
    ExpectAKill(StrafeInWind(kt, environment::TurbulenceSeverity::kNone), std::to_string(kt) + " kt");
}

TEST(StrafeInWind, DestroysItInLightTurbulence) {
  ExpectAKill(StrafeInWind(8.0, environment::TurbulenceSeverity::kLight), "8 kt, light turbulence");
}

}  // namespace
}  // namespace sortie::bot

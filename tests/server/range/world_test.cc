// The World: aircraft, mailboxes, crashes, faults, freezes and determinism, driven
// tick by tick without sockets or clocks.
#include "server/range/world.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"

#include "shared/math/units.h"
#include "shared/vehicle/f16/f16_vehicle.h"

namespace sortie::range {
namespace {

using ::testing::HasSubstr;

using vehicle::F16Vehicle;

const aircraft::F16Model& Model() { return testing::TestAssets().Vehicles().Get<F16Vehicle>(); }

double SpawnThrottle() { return vehicle::Get<F16Vehicle>(testing::TestSpawn()).trim->throttle; }

World MakeWorld(const WorldConfig& config = testing::TestWorldConfig()) {
  return World(testing::TestAssets(), config, testing::TestSpawn());
}

// The F-16 state of an aircraft (the only type these tests fly).
const aircraft::F16State& StateOf(const World& world, EntityId id) { return *world.StateOf<F16Vehicle>(id); }

PilotInput Input(std::uint32_t sequence, double roll, double pitch = 0.0, double throttle = -1.0) {
  PilotInput in;
  in.sequence = sequence;
  in.controls.stick = {roll, pitch, 0.0, throttle < 0 ? SpawnThrottle() : throttle};
  return in;
}

std::vector<EventType> Types(const std::vector<Event>& events) {
  std::vector<EventType> out;
  for (const Event& e : events) out.push_back(e.type);
  return out;
}

TEST(World, AircraftSpawnAtSpacedPointsAndCallsignsAreUnique) {
  World world = MakeWorld();
  const auto a = world.AddAircraft("VIPER1");
  const auto b = world.AddAircraft("VIPER2");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, 1u);
  EXPECT_EQ(*b, 2u);
  EXPECT_NEAR(world.Find(*b)->pose.position_ned_m.y() - world.Find(*a)->pose.position_ned_m.y(), 500.0, 1e-9);
  EXPECT_NEAR(-world.Find(*a)->pose.position_ned_m.z(), 3000.0, 1e-9);
  EXPECT_THAT(world.AddAircraft("VIPER1").error().message, HasSubstr("taken"));
  EXPECT_THAT(world.AddAircraft("").error().message, HasSubstr("callsign must be"));
  EXPECT_THAT(world.AddAircraft("A,B").error().message, HasSubstr("callsign must be"));
  EXPECT_THAT(world.AddAircraft(std::string(17, 'X')).error().message, HasSubstr("callsign must be"));
  EXPECT_THAT(Types(world.TakeEvents()), ::testing::ElementsAre(EventType::kJoined, EventType::kJoined));
}

TEST(World, HandsOffAircraftHoldItsSpawnTrim) {
  World world = MakeWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  for (int i = 0; i < 5000; ++i) world.Step();
  // No input: stick neutral, throttle held at the trim (input stale from the start),
  // the flight control holding wings level: altitude within 0.01 m after 5 s (the trim
  // is exact to rounding; what drifts is rounding).
  const Aircraft& a = *world.Find(id);
  EXPECT_NEAR(-a.pose.position_ned_m.z(), 3000.0, 0.01);
  EXPECT_NEAR(a.pose.position_ned_m.x(), 5.0 * 160.0, 0.01);
  EXPECT_EQ(world.CurrentTick(), 5000u);
  EXPECT_TRUE(world.Sample(a).flags & wire::kFlagInputStale);
}

TEST(World, LatestInputWinsAndStaleSequencesAreIgnored) {
  World world = MakeWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  EXPECT_TRUE(world.SubmitInput(id, Input(5, 0.5)));
  EXPECT_TRUE(world.SubmitInput(id, Input(6, 1.0)));   // newer: replaces 5 before it was applied
  EXPECT_FALSE(world.SubmitInput(id, Input(6, -1.0)));  // duplicate
  EXPECT_FALSE(world.SubmitInput(id, Input(4, -1.0)));  // older
  EXPECT_FALSE(world.SubmitInput(99, Input(7, 0.0)));   // unknown aircraft
  world.Step();
  const Aircraft& a = *world.Find(id);
  EXPECT_EQ(a.input.sequence, 6u);
  EXPECT_EQ(world.Sample(a).last_input_sequence, 6u);
  EXPECT_FALSE(world.Sample(a).flags & wire::kFlagInputStale);
  for (int i = 0; i < 300; ++i) world.Step();
  // Full right stick for 0.3 s: rolling right.
  EXPECT_GT(a.pose.omega_body_radps.x(), units::DegToRad(90.0));
}

TEST(World, SilentPilotGetsNeutralStickWithTheThrottleHeld) {
  World world = MakeWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  world.SubmitInput(id, Input(1, 1.0, 0.0, 0.9));
  for (int i = 0; i < 400; ++i) world.Step();
  const Aircraft& a = *world.Find(id);
  EXPECT_GT(a.pose.omega_body_radps.x(), 1.0);  // rolling at full stick
  for (int i = 0; i < 1600; ++i) world.Step();     // the input is 2 s old: stale after 0.5 s
  EXPECT_TRUE(world.Sample(a).flags & wire::kFlagInputStale);
  // Neutral stick: the roll stopped (the rate loop holds zero body rates).
  EXPECT_LT(std::fabs(a.pose.omega_body_radps.x()), units::DegToRad(1.0));
  EXPECT_EQ(a.held_throttle, 0.9);
}

TEST(World, CrashRespawnsOrRemovesAsTheSessionSays) {
  for (CrashPolicy policy : {CrashPolicy::kRespawn, CrashPolicy::kRemove}) {
    WorldConfig config = testing::TestWorldConfig(testing::FlatTerrain(2990.0));  // just below the spawn
    config.crash_policy = policy;
    World world = MakeWorld(config);
    const EntityId id = *world.AddAircraft("VIPER1");
    world.TakeEvents();
    world.SubmitInput(id, Input(1, 0.0, -1.0));  // full push: down into the ground
    bool crashed = false;
    for (int i = 0; i < 10000 && !crashed; ++i) {
      world.Step();
      for (const Event& e : world.TakeEvents())
        if (e.type == EventType::kCrashed) {
          crashed = true;
          EXPECT_EQ(e.entity, id);
          if (policy == CrashPolicy::kRespawn) {
            ASSERT_NE(world.Find(id), nullptr);
            EXPECT_NEAR(-world.Find(id)->pose.position_ned_m.z(), 3000.0, 1e-9);
            EXPECT_EQ(world.Find(id)->crashes, 1u);
          }
        }
    }
    ASSERT_TRUE(crashed);
    EXPECT_EQ(world.Find(id) == nullptr, policy == CrashPolicy::kRemove);
  }
}

TEST(World, ANumericalFaultResetsThatAircraftAndNoOther) {
  // Two worlds fly the same two aircraft; in one, aircraft 1's state is poisoned with a
  // NaN. Aircraft 2 must fly on bit for bit as in the clean world.
  World clean = MakeWorld(), faulty = MakeWorld();
  for (World* w : {&clean, &faulty}) {
    w->AddAircraft("ONE");
    w->AddAircraft("TWO");
    w->SubmitInput(2, Input(1, 0.3, 0.2));
  }
  for (int i = 0; i < 100; ++i) {
    clean.Step();
    faulty.Step();
  }
  faulty.MutableStateForTest<F16Vehicle>(1)->body.omega_body_radps.x() = std::numeric_limits<double>::quiet_NaN();
  faulty.TakeEvents();
  for (int i = 0; i < 500; ++i) {
    clean.Step();
    faulty.Step();
  }
  const auto events = faulty.TakeEvents();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().type, EventType::kFault);
  EXPECT_EQ(events.front().entity, 1u);
  EXPECT_THAT(events.front().text, HasSubstr("state.omega_body_radps is not finite"));
  EXPECT_EQ(faulty.Find(1)->faults, 1u);
  EXPECT_TRUE(std::isfinite(StateOf(faulty, 1).body.omega_body_radps.x()));
  EXPECT_EQ(std::memcmp(&StateOf(clean, 2).body, &StateOf(faulty, 2).body, sizeof(dynamics::RigidBodyState)), 0);
}

TEST(World, FrozenAircraftHoldsItsPlace) {
  World world = MakeWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  for (int i = 0; i < 100; ++i) world.Step();
  ASSERT_TRUE(world.SetFrozen(id, true));
  const math::Vec3 held = world.Find(id)->pose.position_ned_m;
  for (int i = 0; i < 1000; ++i) world.Step();
  EXPECT_EQ(world.Find(id)->pose.position_ned_m, held);
  EXPECT_TRUE(world.Sample(*world.Find(id)).flags & wire::kFlagFrozen);
  ASSERT_TRUE(world.SetFrozen(id, false));
  for (int i = 0; i < 1000; ++i) world.Step();
  EXPECT_NEAR(world.Find(id)->pose.position_ned_m.x() - held.x(), 160.0, 1.0);
  EXPECT_FALSE(world.SetFrozen(42, true));
}

TEST(World, RepositionPutsTheAircraftTrimmedWhereAsked) {
  World world = MakeWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  vehicle::TrimRequest request;
  request.airspeed_mps = 200.0;
  request.altitude_m = 5000.0;
  request.north_m = 1000.0;
  request.east_m = -2000.0;
  request.heading_rad = units::DegToRad(90.0);
  auto trim = vehicle::TrimAny(testing::TestAssets().Vehicles(), vehicle::kVehicleIndex<F16Vehicle>, request,
                               testing::FlatTerrain());
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  ASSERT_TRUE(world.Reposition(id, *trim).has_value());
  EXPECT_FALSE(world.Reposition(42, *trim).has_value());
  for (int i = 0; i < 2000; ++i) world.Step();
  const Aircraft& a = *world.Find(id);
  // Flying east at 200 m/s, level at 5000 m (trimmed; within 0.05 m after 2 s).
  EXPECT_NEAR(a.pose.position_ned_m.y(), -2000.0 + 400.0, 0.05);
  EXPECT_NEAR(a.pose.position_ned_m.x(), 1000.0, 0.05);
  EXPECT_NEAR(-a.pose.position_ned_m.z(), 5000.0, 0.05);
}

TEST(World, SameInputsGiveABitIdenticalWorld) {
  const auto fly = [] {
    World world = MakeWorld();
    for (int k = 0; k < 8; ++k) world.AddAircraft("A" + std::to_string(k));
    for (std::uint32_t t = 0; t < 3000; ++t) {
      if (t % 10 == 0)
        for (EntityId id = 1; id <= 8; ++id)
          world.SubmitInput(id, Input(t + 1, 0.5 * std::sin(0.01 * t + id), 0.3 * std::cos(0.013 * t * id)));
      world.Step();
    }
    return world;
  };
  const World a = fly(), b = fly();
  ASSERT_EQ(a.AircraftList().size(), b.AircraftList().size());
  for (std::size_t i = 0; i < a.AircraftList().size(); ++i) {
    const aircraft::F16State& x = StateOf(a, a.AircraftList()[i].id);
    const aircraft::F16State& y = StateOf(b, b.AircraftList()[i].id);
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << i;
  }
}

TEST(World, SampleCarriesWhatAMotionPlatformNeeds) {
  World world = MakeWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  world.Step();
  const wire::EntitySample s = world.Sample(*world.Find(id));
  // Level, unaccelerated flight: the accelerometer reads 1 g up (body -z), within the
  // trim's thrust and drag tilt (alpha of a few degrees: a few percent of g in x).
  EXPECT_NEAR(s.specific_force_body_mps2.norm(), Model().gravity_mps2, 0.01 * Model().gravity_mps2);
  EXPECT_LT(s.specific_force_body_mps2.z(), -0.95 * Model().gravity_mps2);
  EXPECT_LT(s.angular_accel_body_radps2.norm(), 1e-6);
  EXPECT_NEAR(s.velocity_ned_mps.x(), 160.0, 1e-6);
  EXPECT_EQ(s.health, kDefaultAircraftHealth);
}

}  // namespace
}  // namespace sortie::range

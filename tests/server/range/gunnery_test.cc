// Gunnery on the server: the gun's firing schedule, the weapons phase (flight, hit
// tests, ground, expiry, shooter exclusion, moving targets, tunnelling), target
// placement and its errors, the mesh library, and the World's strafing scenario.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/bot/strafe.h"
#include "server/range/gun_mount.h"
#include "server/range/range_assets.h"
#include "server/range/target_placement.h"
#include "server/range/weapons.h"
#include "server/range/world.h"
#include "tests/shared/geometry/test_shapes.h"
#include "tests/support/server_process.h"
#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"
#include "shared/vehicle/f16/f16_vehicle.h"

namespace sortie::range {
namespace {

using ::testing::HasSubstr;
using math::Vec3;

const weapons::GunType& Gun() { return testing::TestAssets().RoundGun(); }

// ---------------------------------------------------------------------------------
// The firing schedule.

TEST(GunMount, HeldTriggerFiresEveryTenMillisecondsAtExactOffsets) {
  GunState gun = LoadedGun(Gun());
  EXPECT_EQ(gun.rounds_left, 510u);
  TriggerResult r;
  // A 3 ms tick does not divide the 10 ms cycle: rounds fall inside ticks.
  std::vector<std::int64_t> fire_times_us;
  for (int tick = 0; tick < 100; ++tick) {
    PullTrigger(Gun(), true, 3000, gun, r);
    for (const std::int64_t offset : r.fire_offsets_us) {
      EXPECT_GE(offset, 0);
      EXPECT_LT(offset, 3000);
      fire_times_us.push_back(tick * 3000 + offset);
    }
  }
  ASSERT_EQ(fire_times_us.size(), 30u);  // 300 ms at 100 rounds/s
  for (std::size_t k = 0; k < fire_times_us.size(); ++k) EXPECT_EQ(fire_times_us[k], static_cast<std::int64_t>(k) * 10000);
  EXPECT_EQ(gun.rounds_left, 480u);
}

TEST(GunMount, ReleasingMidCycleDoesNotShortenTheCycle) {
  GunState gun = LoadedGun(Gun());
  TriggerResult r;
  PullTrigger(Gun(), true, 1000, gun, r);
  ASSERT_EQ(r.fire_offsets_us.size(), 1u);
  for (int i = 0; i < 3; ++i) {
    PullTrigger(Gun(), false, 1000, gun, r);
    EXPECT_TRUE(r.fire_offsets_us.empty());
  }
  // Pulled again at 4 ms: the next round still waits for the 10 ms cycle.
  int tick_of_second = -1;
  for (int tick = 4; tick < 20 && tick_of_second < 0; ++tick) {
    PullTrigger(Gun(), true, 1000, gun, r);
    if (!r.fire_offsets_us.empty()) tick_of_second = tick;
  }
  EXPECT_EQ(tick_of_second, 10);
  // Long released: the next pull fires at once.
  for (int i = 0; i < 20; ++i) PullTrigger(Gun(), false, 1000, gun, r);
  PullTrigger(Gun(), true, 1000, gun, r);
  EXPECT_EQ(r.fire_offsets_us, std::vector<std::int64_t>{0});
}

TEST(GunMount, AmmunitionRunsOutAndEachPullOnEmptyIsToldOnce) {
  GunState gun = LoadedGun(Gun());
  TriggerResult r;
  std::size_t fired = 0, told = 0;
  for (int tick = 0; tick < 6000; ++tick) {
    PullTrigger(Gun(), true, 1000, gun, r);
    fired += r.fire_offsets_us.size();
    told += r.out_of_ammunition;
  }
  EXPECT_EQ(fired, 510u);
  EXPECT_EQ(told, 1u);
  EXPECT_EQ(gun.rounds_left, 0u);
  PullTrigger(Gun(), false, 1000, gun, r);
  PullTrigger(Gun(), true, 1000, gun, r);
  EXPECT_TRUE(r.out_of_ammunition);  // a new pull is told again
  EXPECT_TRUE(r.fire_offsets_us.empty());
}

TEST(GunMount, MuzzleAddsTheAirframesVelocityAtTheMuzzle) {
  AirframeState s;
  s.velocity_ned_mps = Vec3(200.0, 0.0, 0.0);
  s.omega_body_radps = Vec3(0.0, 0.0, 1.0);  // yawing right at 1 rad/s
  const MuzzleState m = Muzzle(Gun(), s);
  EXPECT_TRUE(m.position_ned_m.isApprox(Gun().muzzle_body_m));
  // omega x r = (0,0,1) x (3.1,-1.2,0) = (1.2, 3.1, 0)
  EXPECT_NEAR((m.velocity_ned_mps - Vec3(200.0 + 1040.0 + 1.2, 3.1, 0.0)).norm(), 0.0, 1e-9);
}

// ---------------------------------------------------------------------------------
// The weapons phase against test meshes.

struct OwnedModel {
  explicit OwnedModel(geometry::TriangleMesh m) : mesh(std::move(m)), bvh(mesh), model(MakeTargetModel(mesh, bvh)) {}
  geometry::TriangleMesh mesh;
  geometry::MeshBvh bvh;
  TargetModel model;
};

const OwnedModel& Box() {  // 4 x 2 x 2 m about its origin
  static const OwnedModel box(geometry::testing::BoxMesh(Vec3(-2, -1, -1), Vec3(2, 1, 1), {4, 2, 2}));
  return box;
}

const OwnedModel& Plate() {  // 0.1 m thick, 6 x 6 m, normal along x
  static const OwnedModel plate(geometry::testing::BoxMesh(Vec3(-0.05, -3, -3), Vec3(0.05, 3, 3), {1, 6, 6}));
  return plate;
}

Hittable Static(std::uint32_t entity, const OwnedModel& m, const Vec3& at) {
  Hittable h;
  h.entity = entity;
  h.model = m.model;
  h.position0 = h.position1 = at;
  return h;
}

weapons::Ballistics Vacuum() { return weapons::Ballistics(Gun(), 0.0, false); }

TEST(WeaponsPhase, ARoundHitsTheNearFaceOnceAndIsRetired) {
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  ASSERT_TRUE(phase.AddRound(7, 1, Vec3(0, 0.3, -1000), Vec3(1000, 0, 0), 1.0));
  const std::vector<Hittable> targets{Static(42, Box(), Vec3(50, 0, -1000))};
  WeaponsStepResult r;
  int steps = 0, hits = 0;
  RoundHit hit;
  for (; steps < 200 && phase.RoundsInFlight() > 0; ++steps) {
    phase.Step(targets, testing::FlatTerrain(-500.0), r);
    hits += static_cast<int>(r.hits.size());
    if (!r.hits.empty()) hit = r.hits[0];
  }
  ASSERT_EQ(hits, 1);
  EXPECT_EQ(steps, 48);  // the face at x = 48 m, reached at the end of step 48
  EXPECT_EQ(hit.round, 7u);
  EXPECT_EQ(hit.shooter, 1u);
  EXPECT_EQ(hit.target, 42u);
  EXPECT_NEAR((hit.point_local - Vec3(-2, 0.3, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((hit.point_ned - Vec3(48, 0.3, -1000)).norm(), 0.0, 1e-9);
  EXPECT_EQ(phase.RoundsInFlight(), 0u);
}

TEST(WeaponsPhase, TheEarliestHitAlongTheSegmentWins) {
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  // Two boxes 0.5 m apart inside one step (2 m of travel): the nearer wins whatever
  // the order they are listed in.
  ASSERT_TRUE(phase.AddRound(1, 1, Vec3(-2.5, 0, -500), Vec3(2000, 0, 0), 1.0));
  const std::vector<Hittable> targets{Static(2, Box(), Vec3(4.5, 0, -500)), Static(3, Box(), Vec3(0, 0, -500))};
  WeaponsStepResult r;
  phase.Step(targets, testing::FlatTerrain(-500.0), r);
  ASSERT_EQ(r.hits.size(), 1u);
  EXPECT_EQ(r.hits[0].target, 3u);
}

TEST(WeaponsPhase, TheGroundStopsARoundBeforeATargetBehindIt) {
  const weapons::Ballistics gravity(Gun(), 9.80665, false);
  WeaponsPhase phase(gravity, Gun(), 1e-3);
  // Fired 30 degrees down from 100 m: reaches the ground (altitude 10 m) at
  // 90 / tan(30 deg) = 155.9 m; a box standing 1 km beyond is never reached.
  const double dive = std::numbers::pi / 6.0;
  ASSERT_TRUE(phase.AddRound(5, 1, Vec3(0, 0, -100), 1000.0 * Vec3(std::cos(dive), 0, std::sin(dive)), 1.0));
  const std::vector<Hittable> targets{Static(2, Box(), Vec3(1200, 0, -11))};
  WeaponsStepResult r;
  std::vector<RoundImpact> impacts;
  for (int i = 0; i < 1000 && phase.RoundsInFlight() > 0; ++i) {
    phase.Step(targets, testing::FlatTerrain(10.0), r);
    EXPECT_TRUE(r.hits.empty());
    impacts.insert(impacts.end(), r.impacts.begin(), r.impacts.end());
  }
  ASSERT_EQ(impacts.size(), 1u);
  EXPECT_EQ(impacts[0].round, 5u);
  EXPECT_NEAR(impacts[0].point_ned.z(), -10.0, 1e-9);
  // Gravity bends the path a little over 0.18 s: 0.16 m of drop, 0.3 m further.
  EXPECT_NEAR(impacts[0].point_ned.x(), 90.0 / std::tan(dive), 0.5);
  EXPECT_GT(impacts[0].velocity_ned_mps.z(), 0.0);
}

TEST(WeaponsPhase, ARoundThatHitsNothingExpiresAtItsMaximumTimeOfFlight) {
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  ASSERT_TRUE(phase.AddRound(9, 4, Vec3(0, 0, -1000), Vec3(0, 0, -1000), 1.0));  // straight up
  WeaponsStepResult r;
  int steps = 0;
  std::vector<RoundExpiry> expired;
  while (phase.RoundsInFlight() > 0 && steps < 20000) {
    phase.Step({}, testing::FlatTerrain(0.0), r);
    ++steps;
    expired.insert(expired.end(), r.expired.begin(), r.expired.end());
  }
  EXPECT_EQ(steps, static_cast<int>(std::lround(Gun().max_time_of_flight_s * 1000.0)));
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].round, 9u);
  EXPECT_EQ(expired[0].shooter, 4u);
}

TEST(WeaponsPhase, ARoundNeverHitsItsShooterWhileLeavingTheMuzzle) {
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  // Fired from inside the shooter's own box, outward: it crosses its own skin in the
  // first millisecond, which must not count. The same box as someone else's is hit.
  ASSERT_TRUE(phase.AddRound(1, 1, Vec3(1.5, 0, -500), Vec3(1040, 0, 0), 1.0));
  ASSERT_TRUE(phase.AddRound(2, 2, Vec3(1.5, 0, -500), Vec3(1040, 0, 0), 1.0));
  const std::vector<Hittable> shooter{Static(1, Box(), Vec3(0, 0, -500))};
  WeaponsStepResult r;
  phase.Step(shooter, testing::FlatTerrain(-500.0), r);
  ASSERT_EQ(r.hits.size(), 1u);
  EXPECT_EQ(r.hits[0].round, 2u);
  EXPECT_EQ(r.hits[0].target, 1u);
  EXPECT_EQ(phase.RoundsInFlight(), 1u);
}

TEST(WeaponsPhase, ANewRoundFliesOnlyThePartOfTheStepAfterItLeft) {
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  ASSERT_TRUE(phase.AddRound(1, 1, Vec3(0, 0, -500), Vec3(1000, 0, 0), 0.25));
  WeaponsStepResult r;
  phase.Step({}, testing::FlatTerrain(-500.0), r);
  EXPECT_NEAR(phase.Position(0).x(), 0.25, 1e-12);
  phase.Step({}, testing::FlatTerrain(-500.0), r);
  EXPECT_NEAR(phase.Position(0).x(), 1.25, 1e-12);
}

TEST(WeaponsPhase, RefusesRoundsItCannotFlySafely) {
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(phase.AddRound(1, 1, Vec3(nan, 0, 0), Vec3(1000, 0, 0), 1.0));
  EXPECT_FALSE(phase.AddRound(1, 1, Vec3(0, 0, 0), Vec3(0, std::numeric_limits<double>::infinity(), 0), 1.0));
  EXPECT_FALSE(phase.AddRound(1, 1, Vec3(0, 0, 0), Vec3(kMaxRoundSpeedMps + 1.0, 0, 0), 1.0));
  EXPECT_FALSE(phase.AddRound(1, 1, Vec3(0, 0, 0), Vec3(1000, 0, 0), 0.0));
  EXPECT_FALSE(phase.AddRound(1, 1, Vec3(0, 0, 0), Vec3(1000, 0, 0), 1.5));
  EXPECT_EQ(phase.RoundsInFlight(), 0u);
}

// The round closes on the plate at 1100 m/s (1.1 m per 1 ms step, 11 times the
// plate's thickness): the plate moves at 300 m/s toward it and the round's velocity
// relative to the plate is 1100 m/s at up to 60 degrees off the plate's normal. From
// any start phase on the step grid, any angle and any point of the plate, the round is
// stopped by the plate's near face, never passes it.
TEST(WeaponsPhase, NoTunnellingThroughAThinPlateAtClosingSpeed) {
  const weapons::Ballistics vacuum = Vacuum();
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kClosingMps = 1100.0, kPlateMps = 300.0;
  int hits = 0;
  constexpr int kCases = 2000;
  for (int c = 0; c < kCases; ++c) {
    WeaponsPhase phase(vacuum, Gun(), 1e-3);
    const double angle = (unit(rng) - 0.5) * 2.0 * std::numbers::pi / 3.0;
    const Vec3 relative = kClosingMps * Vec3(std::cos(angle), std::sin(angle), 0.0);
    const Vec3 plate_velocity(-kPlateMps, 0.0, 0.0);
    const double start_x = -20.0 - 1.1 * unit(rng);  // a random phase of the step grid
    // Aimed (in the plate's frame) at a random point within 2 m of its centre.
    const Vec3 start(start_x, start_x * std::tan(angle) + 4.0 * (unit(rng) - 0.5), -500.0 + 4.0 * (unit(rng) - 0.5));
    ASSERT_TRUE(phase.AddRound(1, 99, start, relative + plate_velocity, 1.0));
    Hittable plate = Static(5, Plate(), Vec3(0, 0, -500));
    WeaponsStepResult r;
    bool hit = false;
    for (int step = 0; step < 100 && !hit && phase.RoundsInFlight() > 0; ++step) {
      plate.position0 = Vec3(0, 0, -500) + plate_velocity * (step * 1e-3);
      plate.position1 = Vec3(0, 0, -500) + plate_velocity * ((step + 1) * 1e-3);
      phase.Step({plate}, testing::FlatTerrain(-500.0), r);
      if (r.hits.empty()) continue;
      hit = true;
      EXPECT_NEAR(r.hits[0].point_local.x(), -0.05, 1e-6) << "case " << c;  // the near face
    }
    hits += hit;
  }
  EXPECT_EQ(hits, kCases);
}

TEST(WeaponsPhase, AMovingRotatingTargetIsHitWhereTheGeometrySays) {
  // A box turning at 1 rad/s about its vertical axis while translating east at
  // 250 m/s; the round comes from the south, aimed so that it meets the box's origin
  // line at a known time. In the target's frame at the hit the point must lie on the
  // mesh surface, and mapping it back with the target's pose at the hit's instant
  // must give the round's position (tolerance 1 mm: the pose is interpolated linearly
  // in position and its rotation over a step of 1 mrad is applied per end).
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  const double v_target = 250.0, omega = 1.0, v_round = 1000.0;
  // The round flies north along y = 0 from x = -100 m; the box starts 25 m west.
  ASSERT_TRUE(phase.AddRound(1, 1, Vec3(-100, 0, -300), Vec3(v_round, 0, 0), 1.0));
  const auto pose = [&](double t) {
    Hittable h;
    h.position1 = Vec3(0, -25.0 + v_target * t, -300);
    h.rotation1 = TargetRotation({Vec3::Zero(), omega * t});
    return h;
  };
  WeaponsStepResult r;
  std::optional<RoundHit> hit;
  int step = 0;
  for (; step < 200 && !hit; ++step) {
    const Hittable a = pose(step * 1e-3), b = pose((step + 1) * 1e-3);
    Hittable h = Static(3, Box(), Vec3::Zero());
    h.position0 = a.position1;
    h.rotation0 = a.rotation1;
    h.position1 = b.position1;
    h.rotation1 = b.rotation1;
    phase.Step({h}, testing::FlatTerrain(-500.0), r);
    if (!r.hits.empty()) hit = r.hits[0];
  }
  ASSERT_TRUE(hit.has_value());
  const Vec3 p = hit->point_local;
  const double on_face = std::min({std::fabs(std::fabs(p.x()) - 2.0), std::fabs(std::fabs(p.y()) - 1.0),
                                   std::fabs(std::fabs(p.z()) - 1.0)});
  EXPECT_LT(on_face, 1e-9);
  // When the round hit: its x is where it is along the path.
  const double t_hit = (hit->point_ned.x() + 100.0) / v_round;
  const Hittable at = pose(t_hit);
  EXPECT_LT((at.position1 + at.rotation1 * p - hit->point_ned).norm(), 1e-3);
}

TEST(WeaponsPhase, ARoundPassingJustBehindAMovingTargetMisses) {
  // The box heads east at 300 m/s (its 4 m length along east, its 2 m width along
  // north), its centre at east = -25 + 300 t, so its tail (2 m behind) crosses east = 0
  // at t = 0.09 s. The round flies north along east = 0 at 1000 m/s and enters the
  // box's 2 m wide lane (north -1..1) at t = 0.0903 s: the tail is 9 cm past by then.
  // Static tests at the ends of each step would overlap the box's swept volume; the
  // test in the moving frame must say miss.
  const weapons::Ballistics vacuum = Vacuum();
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  const double v_target = 300.0;
  const double heading = std::numbers::pi / 2.0;  // east
  ASSERT_TRUE(phase.AddRound(1, 1, Vec3(-91.3, 0, -300), Vec3(1000, 0, 0), 1.0));
  WeaponsStepResult r;
  for (int step = 0; step < 200; ++step) {
    Hittable h = Static(3, Box(), Vec3::Zero());
    h.position0 = Vec3(0, -25.0 + v_target * step * 1e-3, -300);
    h.position1 = Vec3(0, -25.0 + v_target * (step + 1) * 1e-3, -300);
    h.rotation0 = h.rotation1 = TargetRotation({Vec3::Zero(), heading});
    phase.Step({h}, testing::FlatTerrain(-500.0), r);
    EXPECT_TRUE(r.hits.empty()) << "step " << step;
  }
}

// ---------------------------------------------------------------------------------
// The mesh library and placements.

TEST(RangeAssets, ShipsTheTargetsAndTheF16sCollisionMesh) {
  const RangeAssets& assets = testing::TestAssets();
  for (const char* name : {"truck", "tank", "container", "banner", "drone", "f16"})
    EXPECT_TRUE(assets.FindMesh(name).has_value()) << name;
  EXPECT_TRUE((*assets.FindMesh("truck"))->on_ground);
  EXPECT_FALSE((*assets.FindMesh("banner"))->on_ground);
  EXPECT_GT(assets.CollisionMesh(vehicle::kVehicleIndex<vehicle::F16Vehicle>).radius_m, 7.0);  // half an F-16's 15 m length, at least
  EXPECT_THAT(assets.FindMesh("bunker").error().message, HasSubstr("truck"));
}

TEST(RangeAssets, ARangesOwnMeshesLoadAndAMalformedOneIsNamed) {
  const auto dir = sortie::testing::UniqueTestDirectory(std::filesystem::temp_directory_path() / "sortie-gunnery-test", "meshes");
  {
    std::ofstream(dir / "ground-bunker.obj") << "v 0 0 0\nv 4 0 0\nv 0 4 0\nv 0 0 -3\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";
    std::ofstream(dir / "readme.txt") << "not a mesh";
  }
  const auto loaded = RangeAssets::Load(dir);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const auto bunker = (*loaded)->FindMesh("ground-bunker");
  ASSERT_TRUE(bunker.has_value());
  EXPECT_TRUE((*bunker)->on_ground);

  std::ofstream(dir / "wreck.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  const auto broken = RangeAssets::Load(dir);
  ASSERT_FALSE(broken.has_value());
  EXPECT_THAT(broken.error().message, HasSubstr("wreck.obj"));
  std::filesystem::remove(dir / "wreck.obj");
  std::ofstream(dir / "truck.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto taken = RangeAssets::Load(dir);
  ASSERT_FALSE(taken.has_value());
  EXPECT_THAT(taken.error().message, HasSubstr("already loaded"));
  EXPECT_FALSE(RangeAssets::Load(dir / "missing").has_value());
}

// F-16s at 180 m/s and 500 m.
const SpawnPlan& LowSpawn() { return testing::TestSpawn(180.0, 500.0); }
double LowThrottle() { return vehicle::Get<vehicle::F16Vehicle>(LowSpawn()).trim->throttle; }

World LowWorld(WorldConfig config = testing::TestWorldConfig()) { return World(testing::TestAssets(), config, LowSpawn()); }
WorldConfig WithTimeout(Tick ticks) {
  WorldConfig c = testing::TestWorldConfig();
  c.input_timeout_ticks = ticks;
  return c;
}

TEST(TargetPlacement, BadRequestsAreRefusedNamingTheField) {
  World world = LowWorld();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TargetPlacement p;
  p.mesh = "banner";
  p.position_ned_m = Vec3(nan, 0, -500);
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("not a finite position"));
  p.position_ned_m = Vec3(250'000, 0, -500);
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("beyond"));
  p.position_ned_m = Vec3(1000, 0, 100);  // below the ground
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("below the ground"));
  p.position_ned_m = Vec3(1000, 0, -500);
  p.count = 5;
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("needs a radius"));
  p.radius_m = 5.0;  // five banners in a 5 m circle cannot stand clear of one another
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("m apart within 5 m"));
  p.count = 1;
  p.radius_m = 0.0;
  p.health = kMaxTargetHealth + 1;
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("health"));
  p.health = 0;
  p.path_offsets_ned_m = {Vec3(100, 0, 0)};
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("needs a speed"));
  p.mesh = "bunker";
  EXPECT_THAT(world.PlaceTargets(p, 1).error().message, HasSubstr("unknown"));
  EXPECT_TRUE(world.Targets().empty());
  EXPECT_TRUE(world.TakeEvents().empty());
}

TEST(TargetPlacement, RandomPlacementIsInsideTheRadiusClearAndRepeatable) {
  const auto place = [](std::uint64_t seed) {
    World world = LowWorld(testing::TestWorldConfig(testing::FlatTerrain(12.0)));
    TargetPlacement p;
    p.mesh = "tank";
    p.position_ned_m = Vec3(5000, 1000, -3000);  // down is ignored for a ground vehicle
    p.count = 20;
    p.radius_m = 400.0;
    EXPECT_TRUE(world.PlaceTargets(p, seed).has_value());
    return world.Targets();
  };
  const auto a = place(7), b = place(7), c = place(8);
  ASSERT_EQ(a.size(), 20u);
  const double clearance = 2.0 * a[0].model.radius_m;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.position_ned_m, b[i].pose.position_ned_m);
    EXPECT_NE(a[i].pose.position_ned_m, c[i].pose.position_ned_m);
    EXPECT_LE(std::hypot(a[i].pose.position_ned_m.x() - 5000, a[i].pose.position_ned_m.y() - 1000), 400.0);
    EXPECT_DOUBLE_EQ(a[i].pose.position_ned_m.z(), -12.0);
    EXPECT_EQ(a[i].health, kDefaultTargetHealth);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((a[i].pose.position_ned_m - a[j].pose.position_ned_m).norm(), clearance);
  }
}

TEST(TargetPlacement, AMovingTargetFollowsItsPath) {
  World world = LowWorld();
  TargetPlacement p;
  p.mesh = "truck";
  p.position_ned_m = Vec3(1000, 0, 0);
  p.path_offsets_ned_m = {Vec3(100, 0, 0), Vec3(100, 100, 0)};
  p.speed_mps = 20.0;
  const auto ids = world.PlaceTargets(p, 1);
  ASSERT_TRUE(ids.has_value());
  for (int i = 0; i < 5000; ++i) world.Step();  // 5 s at 20 m/s: 100 m, at the first waypoint
  EXPECT_NEAR((world.FindTarget(ids->front())->pose.position_ned_m - Vec3(1100, 0, 0)).norm(), 0.0, 0.03);
  for (int i = 0; i < 2500; ++i) world.Step();  // half-way along the second leg, heading east
  const Target* t = world.FindTarget(ids->front());
  EXPECT_NEAR((t->pose.position_ned_m - Vec3(1100, 50, 0)).norm(), 0.0, 0.03);
  EXPECT_NEAR(t->pose.heading_rad, std::numbers::pi / 2.0, 1e-9);
  EXPECT_NEAR((TargetVelocity(*t, kTickSeconds) - Vec3(0, 20, 0)).norm(), 0.0, 1e-6);
}

// ---------------------------------------------------------------------------------
// The trigger through the World.

std::size_t Count(const std::vector<Event>& events, EventType type) {
  return static_cast<std::size_t>(std::count_if(events.begin(), events.end(), [&](const Event& e) { return e.type == type; }));
}

// Level flight at the low trim's throttle with the trigger held.
PilotInput TriggerHeld() {
  PilotInput in;
  in.sequence = 1;
  in.controls.stick.throttle = LowThrottle();
  in.trigger = true;
  return in;
}

TEST(WorldGunnery, AFrozenAircraftsTriggerFiresNothing) {
  World world = LowWorld();
  const EntityId id = *world.AddAircraft("VIPER1");
  ASSERT_TRUE(world.SetFrozen(id, true));
  ASSERT_TRUE(world.SubmitInput(id, TriggerHeld()));
  for (int i = 0; i < 200; ++i) world.Step();
  EXPECT_EQ(Count(world.TakeEvents(), EventType::kRoundFired), 0u);
  EXPECT_EQ(world.Find(id)->gun.rounds_left, 510u);
  ASSERT_TRUE(world.SetFrozen(id, false));
  for (int i = 0; i < 200; ++i) world.Step();  // unfrozen, the held trigger fires: 20 rounds in 0.2 s
  EXPECT_EQ(Count(world.TakeEvents(), EventType::kRoundFired), 20u);
}

TEST(WorldGunnery, EmptyingTheGunIsToldOnceAndItsRoundsExpire) {
  World world = LowWorld(WithTimeout(100000));
  const EntityId id = *world.AddAircraft("VIPER1");
  ASSERT_TRUE(world.SubmitInput(id, TriggerHeld()));
  std::vector<Event> events;
  for (int i = 0; i < 15000; ++i) {
    world.Step();
    for (Event& e : world.TakeEvents()) events.push_back(std::move(e));
  }
  EXPECT_EQ(Count(events, EventType::kRoundFired), 510u);
  EXPECT_EQ(Count(events, EventType::kOutOfAmmunition), 1u);
  // Fired level at 500 m: a round falls for longer than its 8 s time of flight, so
  // every one expires in the air (no event: a station flies the same ballistics and
  // knows the time of flight); 15 s after the first, none is left.
  EXPECT_EQ(Count(events, EventType::kRoundImpact) + Count(events, EventType::kHit), 0u);
  EXPECT_EQ(world.Rounds().RoundsInFlight(), 0u);
  EXPECT_EQ(world.Scores().Find(id)->rounds_fired, 510u);
  EXPECT_EQ(world.Sample(*world.Find(id)).rounds_left, 0u);
}

TEST(WorldGunnery, AStaleInputReleasesTheTrigger) {
  World world = LowWorld(WithTimeout(100));
  const EntityId id = *world.AddAircraft("VIPER1");
  ASSERT_TRUE(world.SubmitInput(id, TriggerHeld()));
  for (int i = 0; i < 1000; ++i) world.Step();
  // Rounds for the first 100 ms (plus the tick the timeout is reached in), then none.
  const std::size_t fired = Count(world.TakeEvents(), EventType::kRoundFired);
  EXPECT_GE(fired, 10u);
  EXPECT_LE(fired, 11u);
}

// ---------------------------------------------------------------------------------
// The strafing scenario: an F-16 dives at a truck, the strafing pilot aims with the
// sight and fires bursts; the thirtieth hit destroys the truck.

TEST(WorldGunnery, AShallowDiveStrafingRunDestroysATruckOnTheThirtiethHit) {
  World world = LowWorld();
  const EntityId shooter = *world.AddAircraft("VIPER1");
  TargetPlacement p;
  p.mesh = "truck";
  p.position_ned_m = Vec3(4500, 0, 0);
  p.heading_rad = 0.3;
  const EntityId truck = world.PlaceTargets(p, 1)->front();
  const Target placed = *world.FindTarget(truck);
  const math::Mat3 truck_rotation = TargetRotation(placed.pose);

  const auto& f16 = testing::TestAssets().Vehicles().Get<vehicle::F16Vehicle>();
  bot::StrafePilot pilot(testing::TestAssets().RoundGun(), testing::TestAssets().RoundBallistics(),
                         bot::RateStick(vehicle::F16Vehicle::RateShaping(f16, control::ControlMode::kNormal)));
  std::vector<Event> events;
  std::uint32_t sequence = 0;
  Tick destroyed_at = 0;
  for (int tick = 0; tick < 120'000 && (destroyed_at == 0 || world.CurrentTick() < destroyed_at + 3000); ++tick) {
    if (tick % 10 == 0) {  // a station's 100 Hz input
      std::vector<bot::StrafeTarget> seen;
      for (const Target& t : world.Targets())
        seen.push_back({t.id, t.pose.position_ned_m, TargetVelocity(t, kTickSeconds)});
      const bot::StrafeCommand c = pilot.Next(world.Sample(*world.Find(shooter)), seen, 0.01);
      PilotInput in;
      in.sequence = ++sequence;
      in.controls.stick = c.stick;
      in.trigger = c.trigger;
      ASSERT_TRUE(world.SubmitInput(shooter, in));
    }
    world.Step();
    for (Event& e : world.TakeEvents()) {
      if (e.type == EventType::kDestroyed) destroyed_at = e.tick;
      events.push_back(std::move(e));
    }
  }
  ASSERT_NE(destroyed_at, 0u) << "no kill; rounds fired " << Count(events, EventType::kRoundFired);
  EXPECT_EQ(Count(events, EventType::kCrashed), 0u);

  // Hits on the truck: thirty, all before it was destroyed, each on its surface.
  std::vector<const Event*> truck_hits;
  for (const Event& e : events)
    if (e.type == EventType::kHit && e.entity == truck) truck_hits.push_back(&e);
  ASSERT_EQ(truck_hits.size(), 30u);
  const geometry::Aabb& box = placed.model.mesh->Bounds();
  for (const Event* e : truck_hits) {
    EXPECT_LE(e->tick, destroyed_at);
    EXPECT_EQ(e->other, shooter);
    ASSERT_TRUE(e->point_local_m && e->position_ned_m);
    const Vec3& local = *e->point_local_m;
    EXPECT_TRUE((local.array() >= box.min.array() - 1e-6).all() && (local.array() <= box.max.array() + 1e-6).all());
    // The truck stands still: its frame maps the local point onto the hit's position.
    EXPECT_LT((placed.pose.position_ned_m + truck_rotation * local - *e->position_ned_m).norm(), 1e-6);
    // Rounds come from the aircraft's side: down and forward.
    EXPECT_GT(e->velocity_ned_mps->z(), 0.0);
  }
  // The thirtieth is the killing hit; the target is gone and nothing hits it after.
  EXPECT_EQ(truck_hits.back()->tick, destroyed_at);
  EXPECT_EQ(world.FindTarget(truck), nullptr);
  EXPECT_EQ(Count(events, EventType::kExplosion), 1u);

  // Bursts: the trigger was pulled more than once (rounds 10 ms apart within a burst).
  std::vector<Tick> fired_ticks;
  for (const Event& e : events)
    if (e.type == EventType::kRoundFired) fired_ticks.push_back(e.tick);
  ASSERT_FALSE(fired_ticks.empty());
  int bursts = 1;
  for (std::size_t i = 1; i < fired_ticks.size(); ++i) {
    EXPECT_GE(fired_ticks[i] - fired_ticks[i - 1], 10u);
    bursts += fired_ticks[i] - fired_ticks[i - 1] > 10;
  }
  EXPECT_GE(bursts, 2);

  // The score adds up.
  const ShooterScore* score = world.Scores().Find(shooter);
  ASSERT_NE(score, nullptr);
  EXPECT_EQ(score->rounds_fired, fired_ticks.size());
  EXPECT_EQ(score->rounds_fired, 510u - world.Find(shooter)->gun.rounds_left);
  EXPECT_EQ(score->hits, Count(events, EventType::kHit));
  EXPECT_EQ(score->targets_destroyed, 1u);
  ASSERT_EQ(score->kills.size(), 1u);
  EXPECT_EQ(score->kills[0].target, truck);
  EXPECT_EQ(score->kills[0].tick, destroyed_at);
  EXPECT_EQ(score->first_round_tick, fired_ticks.front());
  EXPECT_EQ(score->rounds_fired, Count(events, EventType::kHit) + Count(events, EventType::kRoundImpact) +
                                     world.Rounds().RoundsInFlight() +
                                     0u /* none expire: every round fired downward meets the ground */);
  std::cout << "strafing run: " << score->rounds_fired << " rounds, " << score->hits << " hits ("
            << 100.0 * score->Accuracy() << " %), " << bursts << " bursts, "
            << pilot.Passes() << " passes, kill after " << (destroyed_at - score->first_round_tick) / 1000.0
            << " s from the first round\n";
}

}  // namespace
}  // namespace sortie::range

// The World over terrain: the synthetic DEM of tests/data/terrain/README.md, loaded
// through sortie_dem as the server loads a range's DEM. A round fired into the hill
// impacts on the face towards the shooter (through the weapons phase, and through a
// World with an F-16 firing at it); ground targets stand on the slopes tilted with them
// and drive over them; an F-16 flown into the hill crashes there; a session in wind and
// moderate turbulence with aircraft of every registered type replays bit for bit (and
// another weather seed gives other gusts); the weather event, and the gusts restarting
// from SetWeather's seed.
//
// Expected values come from the DEM's closed form reached through GeographicLib's UTM
// (independent of GDAL and PROJ, as in tests/shared/environment/dem_loader_test.cc);
// each tolerance says where it comes from.
#include <GeographicLib/UTMUPS.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/range/spawn.h"
#include "server/range/weapons.h"
#include "server/range/world.h"
#include "shared/environment/dem/dem_loader.h"
#include "shared/environment/wind.h"
#include "shared/vehicle/f16/f16_vehicle.h"
#include "shared/vehicle/registry.h"
#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"

namespace sortie::range {
namespace {

using ::testing::HasSubstr;
using math::Vec3;
using vehicle::F16Vehicle;
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------
// The synthetic DEM: UTM 11N, centred on (640000, 4000000), the range origin there at
// 200 m (the valley floor), resampled at 25 m over a 6 km radius, with a runway on the
// valley floor.

constexpr int kZone = 11;
constexpr double kE0 = 640000.0, kN0 = 4000000.0;
const std::filesystem::path kSyntheticDem = std::filesystem::path(SORTIE_TERRAIN_DATA_DIR) / "synthetic-utm11.tif";

// Height errors of the resampled terrain against the closed form, from the bounds
// derived in dem_loader_test.cc: bilinear twice (the DEM's 50 m pixels, then the 25 m
// grid) on the hill's smooth curvature, and planes reproduced to their 1 mm print and
// float rounding.
constexpr double kSmoothTolerance_m = 0.6;
constexpr double kPlaneTolerance_m = 0.01;

// The hill: 600 m cos^2(pi r / 4000 m) on the 200 m floor within r = 2000 m of UTM
// (-3000, 3000) from the centre.
constexpr double kHillX = -3000.0, kHillY = 3000.0;
double HillHeight(double r) {
  return r < 2000.0 ? 200.0 + 600.0 * std::pow(std::cos(kPi * r / 4000.0), 2) : 200.0;
}
// The distance from the hill's centre at which its face is at `height_m` (200..800 m).
double HillRadiusAt(double height_m) { return 4000.0 / kPi * std::acos(std::sqrt((height_m - 200.0) / 600.0)); }
// The face's slope there: |dh/dr| = 600 (pi / 4000) sin(2 pi r / 4000).
double HillSlope(double r) { return 600.0 * kPi / 4000.0 * std::sin(2.0 * kPi * r / 4000.0); }

// deploy/make-synthetic-dem.sh's height at easting/northing X, Y from the centre.
double Synthetic(double x, double y) {
  const double coast = 200.0 * std::clamp((5000.0 - x) / 2000.0, 0.0, 1.0);
  const double south = 0.2 * std::max(0.0, -2000.0 - y);
  const double r = std::hypot(x - kHillX, y - kHillY);
  return coast + south + (r < 2000.0 ? 600.0 * std::pow(std::cos(kPi * r / 4000.0), 2) : 0.0);
}

const geodesy::RangeOrigin& Origin() {
  static const geodesy::RangeOrigin origin = [] {
    double lat = 0.0, lon = 0.0;
    GeographicLib::UTMUPS::Reverse(kZone, true, kE0, kN0, lat, lon);
    return *geodesy::RangeOrigin::Make({lat, lon, 200.0});
  }();
  return origin;
}

// UTM offsets (X east, Y north of the DEM's centre) to range coordinates at an altitude.
Vec3 RangeOfUtm(double x, double y, double altitude_m = 0.0) {
  double lat = 0.0, lon = 0.0;
  GeographicLib::UTMUPS::Reverse(kZone, true, kE0 + x, kN0 + y, lat, lon);
  Vec3 p = Origin().RangeFromGeodetic({lat, lon, 0.0});
  p.z() = -altitude_m;
  return p;
}

// A range point to UTM offsets from the centre.
std::pair<double, double> UtmOf(const Vec3& p) {
  const geodesy::Geodetic g = Origin().GeodeticFromRange({p.x(), p.y(), 0.0});
  int zone = 0;
  bool northp = true;
  double x = 0.0, y = 0.0, gamma = 0.0, k = 0.0;
  GeographicLib::UTMUPS::Forward(g.latitude_deg, g.longitude_deg, zone, northp, x, y, gamma, k, kZone);
  return {x - kE0, y - kN0};
}

double ClosedFormAt(const Vec3& p) {
  const auto [x, y] = UtmOf(p);
  return Synthetic(x, y);
}

const environment::Terrain& Dem() {
  static const std::unique_ptr<const environment::Terrain> terrain = [] {
    environment::DemOptions options;
    options.grid_spacing_m = 25.0;
    options.radius_m = 6000.0;
    // 09 on the valley floor south of the origin, its elevation the DEM's (200 m).
    environment::RunwaySpec runway{"09", environment::RangePoint{-1000.0, -1500.0}, 0.5 * kPi, 2500.0, 45.0,
                                   std::nullopt};
    auto t = environment::LoadDemTerrain(kSyntheticDem, Origin(), options, {runway}, "synthetic");
    if (!t) {
      ADD_FAILURE() << t.error().message;
      std::abort();
    }
    return std::make_unique<const environment::Terrain>(std::move(*t));
  }();
  return *terrain;
}

// Height above the terrain, m.
double Clearance(const Vec3& p) { return -p.z() - Dem().HeightAt(p.x(), p.y()); }

Vec3 Horizontal(Vec3 v) {
  v.z() = 0.0;
  return v;
}

std::size_t Count(const std::vector<Event>& events, EventType type) {
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [&](const Event& e) { return e.type == type; }));
}

const weapons::GunType& Gun() { return testing::TestAssets().RoundGun(); }

// ---------------------------------------------------------------------------------
// Rounds into the hill.

TEST(TerrainWeapons, ARoundFiredIntoTheHillImpactsOnTheFaceTowardsTheShooter) {
  // In vacuum the round flies straight at 1000 m/s: 1 m per step. Level at 500 m from
  // 1800 m east of the hill's centre, straight at it: the face is at 500 m where
  // 600 cos^2(pi r / 4000) = 300, r = 1000 m, so 800 m from the muzzle.
  const weapons::Ballistics vacuum(Gun(), 0.0, false);
  WeaponsPhase phase(vacuum, Gun(), 1e-3);
  const Vec3 centre = RangeOfUtm(kHillX, kHillY, 500.0);
  const Vec3 muzzle = RangeOfUtm(kHillX + 1800.0, kHillY, 500.0);
  const Vec3 expected = RangeOfUtm(kHillX + 1000.0, kHillY, 500.0);
  const Vec3 along = (centre - muzzle).normalized();
  ASSERT_TRUE(phase.AddRound(3, 1, muzzle, 1000.0 * along, 1.0));
  // A banner in the line of fire 1 km beyond the hill's centre, broadside on: the hill
  // shields it (over flat ground the same round strikes it, below).
  const LibraryMesh& banner = **testing::TestAssets().FindMesh("banner");
  Hittable behind;
  behind.entity = 50;
  behind.model = banner.model;
  behind.position0 = behind.position1 = centre + 1000.0 * along;
  behind.rotation0 = behind.rotation1 =
      TargetRotation(TargetPose{behind.position1, std::atan2(along.y(), along.x()) + 0.5 * kPi});
  const std::vector<Hittable> targets{behind};
  {
    WeaponsPhase over_flat(vacuum, Gun(), 1e-3);
    ASSERT_TRUE(over_flat.AddRound(3, 1, muzzle, 1000.0 * along, 1.0));
    WeaponsStepResult flat;
    std::size_t hits = 0;
    for (int k = 0; k < 9000 && over_flat.RoundsInFlight() > 0; ++k) {
      over_flat.Step(targets, testing::FlatTerrain(200.0), flat);
      hits += flat.hits.size();
    }
    ASSERT_EQ(hits, 1u) << "the banner stands in the line of fire";
  }

  WeaponsStepResult r;
  std::vector<RoundImpact> impacts;
  int steps = 0, retired_at = 0;
  for (; steps < 9000 && phase.RoundsInFlight() > 0; ++steps) {
    phase.Step(targets, Dem(), r);
    EXPECT_TRUE(r.hits.empty());
    EXPECT_TRUE(r.expired.empty());
    if (!r.impacts.empty()) retired_at = steps + 1;
    impacts.insert(impacts.end(), r.impacts.begin(), r.impacts.end());
  }
  ASSERT_EQ(impacts.size(), 1u);
  const RoundImpact& impact = impacts[0];
  EXPECT_EQ(impact.round, 3u);
  EXPECT_EQ(impact.shooter, 1u);
  const Vec3& p = impact.point_ned;

  // On the terrain's surface: SegmentHit's root of the clearance's quadratic, to
  // rounding over a 1 m step at 500 m.
  EXPECT_NEAR(Clearance(p), 0.0, 1e-6);
  // On the line of fire, level.
  EXPECT_NEAR(p.z(), -500.0, 1e-9);
  EXPECT_NEAR((Horizontal(p - muzzle) - Horizontal(p - muzzle).dot(along) * along).norm(), 0.0, 1e-6);
  // Where the closed form puts the face: the terrain's height error (0.6 m) over the
  // face's slope there (0.471) is 1.3 m along the line; the UTM line's image in range
  // coordinates bends by well under a centimetre over these 2 km.
  const double along_error_m = kSmoothTolerance_m / HillSlope(1000.0);
  EXPECT_LT((p - expected).norm(), along_error_m + 0.01) << "impact " << (p - expected).transpose();
  EXPECT_NEAR(ClosedFormAt(p), 500.0, kSmoothTolerance_m);
  // The face towards the shooter: between the centre and the muzzle, and its normal
  // points back at the shooter (25.2 deg from the vertical there; the bilinear patch's
  // gradient is within curvature x spacing of the true one: 4.7e-4 /m x 75 m).
  EXPECT_GT((p - centre).dot(muzzle - centre), 0.0);
  EXPECT_NEAR(Horizontal(p - centre).norm(), 1000.0, along_error_m + 0.01);
  const Vec3 normal = Dem().At(p.x(), p.y()).normal_ned;
  EXPECT_GT(normal.dot(-along), 0.0);
  EXPECT_NEAR(Horizontal(normal).norm() / -normal.z(), HillSlope(1000.0), 0.04);
  // Its direction: the tangential gradient is zero on the radial line, the patch's
  // within the same 0.04 of it: atan(0.04 / 0.471) = 4.9 deg.
  EXPECT_GT(Horizontal(normal).normalized().dot(-along), std::cos(5.0 * kPi / 180.0));
  // At the right time: retired in the step whose metre holds the impact.
  const double travelled_m = (p - muzzle).norm();
  EXPECT_EQ(retired_at, static_cast<int>(std::ceil(travelled_m)));
  EXPECT_NEAR(travelled_m, 800.0, along_error_m + 0.01);
  EXPECT_NEAR((impact.velocity_ned_mps - 1000.0 * along).norm(), 0.0, 1e-9);
  RecordProperty("impact_error_m", std::to_string((p - expected).norm()));
}

// An F-16 for these tests, trimmed level at `altitude_m`, `airspeed_mps`, at `at`,
// headed towards `towards` (range coordinates).
vehicle::AnyTrimmed TrimF16(const Vec3& at, const Vec3& towards, double altitude_m, double airspeed_mps) {
  vehicle::TrimRequest request;
  request.airspeed_mps = airspeed_mps;
  request.altitude_m = altitude_m;
  request.north_m = at.x();
  request.east_m = at.y();
  request.heading_rad = std::atan2(towards.y() - at.y(), towards.x() - at.x());
  auto trim = vehicle::TrimAny(testing::TestAssets().Vehicles(), vehicle::kVehicleIndex<F16Vehicle>, request, Dem());
  if (!trim) {
    ADD_FAILURE() << "F-16 trim: " << trim.error().message;
    std::abort();
  }
  return *trim;
}

double TrimThrottle(const vehicle::AnyTrimmed& trim) {
  return std::visit([](const auto& t) { return t.throttle; }, trim);
}

PilotInput Hold(std::uint32_t sequence, double throttle, bool trigger) {
  PilotInput in;
  in.sequence = sequence;
  in.controls.stick.throttle = throttle;
  in.trigger = trigger;
  return in;
}

World DemWorld(WorldConfig config = testing::TestWorldConfig(Dem())) {
  return World(testing::TestAssets(), config, testing::TestSpawn(180.0, 500.0));
}

TEST(TerrainWorld, AnF16FiringAtTheHillPutsEveryRoundOnTheFaceAtTheRightTick) {
  World world = DemWorld();
  const EntityId shooter = *world.AddAircraft("VIPER1", vehicle::kVehicleIndex<F16Vehicle>);
  // 2600 m east of the hill's centre, level at 520 m, 200 m/s, headed at the centre.
  const Vec3 centre = RangeOfUtm(kHillX, kHillY);
  const Vec3 start = RangeOfUtm(kHillX + 2600.0, kHillY);
  const vehicle::AnyTrimmed trim = TrimF16(start, centre, 520.0, 200.0);
  ASSERT_TRUE(world.Reposition(shooter, trim).has_value());
  world.TakeEvents();
  // A 0.2 s burst (20 rounds; the gun's 10 ms cycle starts on a tick, so every round
  // leaves at the start of its tick and flies the whole of it), then hands off.
  ASSERT_TRUE(world.SubmitInput(shooter, Hold(1, TrimThrottle(trim), true)));
  std::vector<Event> events;
  for (int tick = 0; tick < 6000; ++tick) {
    if (tick == 200) {
      ASSERT_TRUE(world.SubmitInput(shooter, Hold(2, TrimThrottle(trim), false)));
    }
    world.Step();
    for (Event& e : world.TakeEvents()) events.push_back(std::move(e));
    if (tick > 200 && world.Rounds().RoundsInFlight() == 0) break;
  }
  ASSERT_EQ(Count(events, EventType::kRoundFired), 20u);
  ASSERT_EQ(Count(events, EventType::kRoundImpact), 20u) << "every round meets the hill";
  EXPECT_EQ(Count(events, EventType::kHit) + Count(events, EventType::kCrashed), 0u);
  EXPECT_EQ(world.Rounds().RoundsInFlight(), 0u);

  // Each impact against its round flown again from the ROUND_FIRED event with the
  // stations' one-round Ballistics::Step (bit-identical to the phase's StepMany).
  std::map<std::uint32_t, const Event*> fired;
  for (const Event& e : events)
    if (e.type == EventType::kRoundFired) fired[e.round] = &e;
  const weapons::Ballistics& ballistics = testing::TestAssets().RoundBallistics();
  double lowest_m = 1e9, highest_m = 0.0;
  for (const Event& e : events) {
    if (e.type != EventType::kRoundImpact) continue;
    ASSERT_TRUE(fired.contains(e.round));
    const Event& f = *fired[e.round];
    ASSERT_TRUE(e.position_ned_m && f.position_ned_m && f.velocity_ned_mps);
    const Vec3 p = *e.position_ned_m;
    EXPECT_EQ(e.entity, shooter);
    // On the terrain's surface (SegmentHit's root, to rounding).
    EXPECT_NEAR(Clearance(p), 0.0, 1e-6);
    // On the hill, on the face towards the shooter, which faces the round.
    const Vec3 out = Horizontal(p - centre);
    EXPECT_LT(out.norm(), 2000.0);
    EXPECT_GT(out.dot(Horizontal(start - centre)), 0.0);
    EXPECT_GT(-p.z(), 300.0) << "on the hill, not the valley floor";
    EXPECT_NEAR(-p.z(), ClosedFormAt(p), kSmoothTolerance_m);
    EXPECT_LT(Dem().At(p.x(), p.y()).normal_ned.dot(*e.velocity_ned_mps), 0.0);
    lowest_m = std::min(lowest_m, -p.z());
    highest_m = std::max(highest_m, -p.z());
    // At the right tick: every step before the impact's ends above the ground, the
    // impact's step ends under it, and the impact point lies on that step.
    Vec3 x = *f.position_ned_m, v = *f.velocity_ned_mps;
    ASSERT_GT(e.tick, f.tick);
    for (Tick t = f.tick; t < e.tick; ++t) {
      ballistics.Step(x, v, kTickSeconds);
      ASSERT_GT(Clearance(x), 0.0) << "round " << e.round << " under the ground at tick " << t;
    }
    const Vec3 a = x;
    ballistics.Step(x, v, kTickSeconds);
    EXPECT_LE(Clearance(x), 0.0) << "round " << e.round;
    const double s = std::clamp((p - a).dot(x - a) / (x - a).squaredNorm(), 0.0, 1.0);
    EXPECT_LT((a + s * (x - a) - p).norm(), 1e-9) << "round " << e.round;
  }
  RecordProperty("impact_heights_m", std::to_string(lowest_m) + ".." + std::to_string(highest_m));
}

// ---------------------------------------------------------------------------------
// Ground targets on the slopes.

// The closed form's normal at a range point, by central differences through the exact
// projections (exact on a plane, within 1e-6 of the gradient on the hill).
Vec3 ClosedFormNormal(const Vec3& p) {
  const double d = 2.0;
  const auto h = [&](double dn, double de) { return ClosedFormAt(p + Vec3(dn, de, 0.0)); };
  return Vec3(-(h(d, 0) - h(-d, 0)) / (2 * d), -(h(0, d) - h(0, -d)) / (2 * d), -1.0).normalized();
}

// The checks of a ground target standing on the DEM: its base at the terrain's height,
// its up axis the terrain's normal, its mesh's rotation a proper rotation with z down
// that normal and x along the heading, the same rotation the snapshots carry, and the
// mesh's base on the ground. `footprint_tolerance_m`: how far the ground under the
// footprint departs from the plane through the reference point.
void ExpectStandsOnTheTerrain(const World& world, const Target& t, double footprint_tolerance_m) {
  const Vec3& at = t.pose.position_ned_m;
  const environment::TerrainPoint ground = Dem().At(at.x(), at.y());
  EXPECT_EQ(-at.z(), ground.height_m) << t.label;
  EXPECT_EQ(t.pose.up_ned, ground.normal_ned) << t.label;
  const math::Mat3 r = TargetRotation(t.pose);
  EXPECT_LT((r.transpose() * r - math::Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r.col(2) + ground.normal_ned).norm(), 1e-12) << "the mesh's z axis down the normal";
  EXPECT_NEAR(r.col(0).dot(ground.normal_ned), 0.0, 1e-12);
  EXPECT_NEAR(std::remainder(std::atan2(r.col(0).y(), r.col(0).x()) - t.pose.heading_rad, 2 * kPi), 0.0, 1e-12)
      << "the mesh's x axis in the heading's vertical plane";
  EXPECT_LT((world.Sample(t).q_ned_from_body.toRotationMatrix() - r).norm(), 1e-12) << "the snapshot's rotation";
  // The mesh's base (its lowest vertices: local z at its maximum, 0 for an origin on the
  // ground) on the ground, and no vertex under it.
  const geometry::TriangleMesh& mesh = *t.model.mesh;
  const double base_z = mesh.Bounds().max.z();
  EXPECT_NEAR(base_z, 0.0, 1e-6) << t.mesh_name << "'s origin is on its base";
  double worst_base = 0.0, lowest = 1e9;
  for (const Vec3& v : mesh.Vertices()) {
    const double clearance = Clearance(at + r * v);
    lowest = std::min(lowest, clearance);
    if (v.z() > base_z - 1e-6) worst_base = std::max(worst_base, std::abs(clearance));
  }
  EXPECT_LT(worst_base, footprint_tolerance_m) << t.label;
  EXPECT_GT(lowest, -footprint_tolerance_m) << t.label;
}

TEST(TerrainWorld, GroundTargetsOnTheSlopesStandOnThemTiltedWithThem) {
  World world = DemWorld();
  // A truck on the south slope (a plane rising south at 0.2: 700 m here) and a tank on
  // the hill's east face where it is steepest (r = 1000 m, 25.2 deg).
  TargetPlacement truck;
  truck.mesh = "truck";
  truck.position_ned_m = RangeOfUtm(1000.0, -4500.0, 3000.0);  // down is ignored on the ground
  truck.heading_rad = 0.7;
  TargetPlacement tank;
  tank.mesh = "tank";
  tank.position_ned_m = RangeOfUtm(kHillX + 1000.0, kHillY);
  tank.heading_rad = -2.0;
  const EntityId truck_id = world.PlaceTargets(truck, 1)->front();
  const EntityId tank_id = world.PlaceTargets(tank, 1)->front();
  const Target& on_slope = *world.FindTarget(truck_id);
  const Target& on_hill = *world.FindTarget(tank_id);

  // The slope is a plane: the closed form's height and normal hold to the plane's
  // tolerance, and the whole footprint lies on it (float heights: 1e-4 m).
  EXPECT_NEAR(-on_slope.pose.position_ned_m.z(), 700.0, kPlaneTolerance_m);
  EXPECT_NEAR(-on_slope.pose.position_ned_m.z(), ClosedFormAt(on_slope.pose.position_ned_m), kPlaneTolerance_m);
  EXPECT_LT((on_slope.pose.up_ned - ClosedFormNormal(on_slope.pose.position_ned_m)).norm(), 1e-5);
  EXPECT_NEAR(std::acos(-on_slope.pose.up_ned.z()), std::atan(0.2), 1e-3) << "11.3 deg (0.2 times UTM's scale)";
  ExpectStandsOnTheTerrain(world, on_slope, kPlaneTolerance_m);

  // The hill is curved: its height to the smooth tolerance, its normal to the bilinear
  // patch's (curvature x spacing, 4.7e-4 /m x 75 m on the gradient). Under the tank's
  // 9.5 x 3.6 m footprint the ground leaves the patch's tangent plane by the patch's
  // twist and the hill's curvature, a few centimetres.
  EXPECT_NEAR(-on_hill.pose.position_ned_m.z(), 500.0, kSmoothTolerance_m);
  EXPECT_NEAR(std::tan(std::acos(-on_hill.pose.up_ned.z())), HillSlope(1000.0), 0.04);
  EXPECT_GT(Horizontal(on_hill.pose.up_ned).dot(Horizontal(on_hill.pose.position_ned_m - RangeOfUtm(kHillX, kHillY))),
            0.0)
      << "tilted away from the hill's centre";
  ExpectStandsOnTheTerrain(world, on_hill, 0.05);
}

TEST(TerrainWorld, AMovingGroundTargetFollowsTheTerrain) {
  World world = DemWorld();
  // From the valley floor south up the slope at 40 m/s: 600 m in 15 s, across the
  // crease at UTM Y = -2000 m.
  TargetPlacement p;
  p.mesh = "truck";
  p.position_ned_m = RangeOfUtm(1000.0, -1800.0);
  p.path_offsets_ned_m = {Vec3(-600.0, 0.0, 0.0)};
  p.speed_mps = 40.0;
  const EntityId id = world.PlaceTargets(p, 1)->front();
  const Vec3 start = world.FindTarget(id)->pose.position_ned_m;
  EXPECT_NEAR(-start.z(), 200.0, kPlaneTolerance_m);
  double worst_closed_form = 0.0;
  for (int tick = 1; tick <= 15000; ++tick) {
    world.Step();
    const Target& t = *world.FindTarget(id);
    const Vec3& at = t.pose.position_ned_m;
    // Every tick: on the terrain where it is, tilted with it, along its leg.
    ASSERT_EQ(-at.z(), Dem().HeightAt(at.x(), at.y())) << "tick " << tick;
    ASSERT_EQ(t.pose.up_ned, Dem().At(at.x(), at.y()).normal_ned) << "tick " << tick;
    ASSERT_NEAR(Horizontal(at - start).norm(), 40.0 * tick * kTickSeconds, 1e-6) << "tick " << tick;
    if (tick % 500 == 0) {
      // Against the closed form: planes to 1 cm; within 125 m of the crease, where a
      // change of slope of 0.2 is smoothed over a grid spacing at each stage, 3.8 m.
      const auto [x, y] = UtmOf(at);
      const double tolerance = std::abs(y + 2000.0) < 125.0 ? 3.8 : kPlaneTolerance_m;
      const double error = std::abs(-at.z() - Synthetic(x, y));
      worst_closed_form = std::max(worst_closed_form, error);
      EXPECT_LT(error, tolerance) << "at UTM " << x << ", " << y;
    }
  }
  const Target& t = *world.FindTarget(id);
  EXPECT_NEAR(Horizontal(t.pose.position_ned_m - start).norm(), 600.0, 1e-6);
  EXPECT_NEAR(-t.pose.position_ned_m.z(), ClosedFormAt(t.pose.position_ned_m), kPlaneTolerance_m);
  EXPECT_GT(-t.pose.position_ned_m.z(), 200.0 + 0.2 * 300.0) << "up the slope";
  EXPECT_NEAR(std::remainder(t.pose.heading_rad - kPi, 2 * kPi), 0.0, 1e-9) << "heading south along its leg";
  // Climbing at the slope's rate: 40 m/s x 0.2 (less UTM's scale, and the 0.9 deg
  // between range north and grid north: 7.998 m/s).
  EXPECT_NEAR(TargetVelocity(t, kTickSeconds).z(), -8.0, 0.01);
  ExpectStandsOnTheTerrain(world, t, kPlaneTolerance_m);
  RecordProperty("worst_closed_form_error_m", std::to_string(worst_closed_form));
}

// ---------------------------------------------------------------------------------
// Crashing into the hill.

TEST(TerrainWorld, AnF16FlownIntoTheHillCrashesOnItsFaceNotAtSeaLevel) {
  // Level at 450 m, 3000 m east of the hill's centre, hands off, headed at it: the face
  // is at 450 m 1106 m from the centre. The same flight over flat ground at sea level
  // flies on.
  const Vec3 centre = RangeOfUtm(kHillX, kHillY);
  const Vec3 start = RangeOfUtm(kHillX + 3000.0, kHillY);
  const vehicle::AnyTrimmed trim = TrimF16(start, centre, 450.0, 200.0);
  WorldConfig over_hill = testing::TestWorldConfig(Dem());
  over_hill.crash_policy = CrashPolicy::kRemove;
  WorldConfig over_sea = testing::TestWorldConfig(testing::FlatTerrain(0.0));
  World hill = DemWorld(over_hill), sea = DemWorld(over_sea);
  EntityId id = 0;
  for (World* w : {&hill, &sea}) {
    id = *w->AddAircraft("VIPER1", vehicle::kVehicleIndex<F16Vehicle>);
    ASSERT_TRUE(w->Reposition(id, trim).has_value());
    ASSERT_TRUE(w->SubmitInput(id, Hold(1, TrimThrottle(trim), false)));
    w->TakeEvents();
  }
  std::optional<Event> crash;
  vehicle::Pose before;  // at the start of the crashing tick
  for (int tick = 0; tick < 15000 && !crash; ++tick) {
    before = hill.Find(id)->pose;
    hill.Step();
    sea.Step();
    for (const Event& e : hill.TakeEvents())
      if (e.type == EventType::kCrashed) crash = e;
  }
  ASSERT_TRUE(crash.has_value()) << "no crash";
  EXPECT_EQ(crash->entity, id);
  EXPECT_THAT(crash->text, HasSubstr("crashed: nose")) << "level into a rising face, the nose meets it first";
  EXPECT_EQ(hill.Find(id), nullptr) << "removed, as the session's crash policy says";
  for (const Event& e : sea.TakeEvents()) EXPECT_NE(e.type, EventType::kCrashed);
  EXPECT_EQ(sea.Find(id)->crashes, 0u);

  // Where: the nose (6 m ahead of the c.g.) was above the face at the tick's start and
  // went under it in that tick's 0.2 m, so at the start its clearance was at most the
  // face's rise over 0.2 m of travel (0.471 x 0.2 m, plus the climb of a millisecond).
  const Vec3 nose = before.position_ned_m + before.q_ned_from_body * Vec3(6.0, 0.0, 0.0);
  EXPECT_GT(Clearance(nose), 0.0);
  EXPECT_LT(Clearance(nose), 0.2);
  // On the hill's face at the aircraft's height, not at sea level nor the valley floor:
  // the trimmed F-16 held 450 m within a few metres over 9 s hands off, and the face's
  // position for a height is the closed form's to 0.6 m over the slope (1.4 m).
  EXPECT_NEAR(-nose.z(), 450.0, 5.0);
  const double r = Horizontal(nose - centre).norm();
  EXPECT_NEAR(r, HillRadiusAt(-nose.z()), kSmoothTolerance_m / HillSlope(r) + 0.05);
  EXPECT_GT(Horizontal(nose - centre).dot(Horizontal(start - centre)), 0.0) << "on the east face";
  EXPECT_NEAR(Dem().HeightAt(nose.x(), nose.y()), ClosedFormAt(nose), kSmoothTolerance_m);
  RecordProperty("crash_radius_m", std::to_string(r));
  RecordProperty("crash_altitude_m", std::to_string(-nose.z()));
}

// ---------------------------------------------------------------------------------
// Weather: determinism with every registered type, the seed, the weather command.

SessionWeather Weather(double wind_kt, double from_deg, environment::TurbulenceSeverity turbulence,
                       std::uint64_t seed) {
  environment::WeatherConfig c;
  c.wind_speed_mps = wind_kt * 1852.0 / 3600.0;
  c.wind_from_rad = from_deg * kPi / 180.0;
  c.turbulence = turbulence;
  auto wind = environment::WindModel::Make(c);
  EXPECT_TRUE(wind.has_value()) << wind.error().message;
  return SessionWeather{std::move(*wind), seed};
}

// Every registered type's spawn over the DEM in 15 kt of wind: types with gear on
// runway 09, the others in the air at 1200 m (1000 m above the valley floor).
const SpawnPlan& DemSpawn() {
  static const std::unique_ptr<const SpawnPlan> plan = [] {
    SpawnRequest request;
    request.airspeed_mps = 160.0;
    request.altitude_m = 1200.0;
    return std::make_unique<const SpawnPlan>(PlanSpawn(testing::TestAssets().Vehicles(), request, Dem(),
                                                       Weather(15.0, 250.0, environment::TurbulenceSeverity::kModerate, 1).wind));
  }();
  return *plan;
}

// Two aircraft of every registered type over the DEM in 15 kt from 250 deg with moderate
// turbulence, flown for `ticks` with stick inputs that differ per aircraft.
// The events go to `events` if given.
World FlyMixedSession(std::uint64_t seed, int ticks, std::vector<Event>* events = nullptr) {
  WorldConfig config = testing::TestWorldConfig(Dem());
  config.weather = Weather(15.0, 250.0, environment::TurbulenceSeverity::kModerate, seed);
  World world(testing::TestAssets(), config, DemSpawn());
  vehicle::ForEachVehicle([&]<class V>() {
    for (int k = 1; k <= 2; ++k) {
      const auto id = world.AddAircraft(std::string(V::kInfo.name) + "-" + std::to_string(k), vehicle::kVehicleIndex<V>);
      EXPECT_TRUE(id.has_value()) << V::kInfo.name << ": " << id.error().message;
    }
  });
  for (int t = 0; t < ticks; ++t) {
    if (t % 10 == 0)
      for (const Aircraft& a : world.AircraftList()) {
        PilotInput in;
        in.sequence = static_cast<std::uint32_t>(t + 1);
        in.controls.stick = {0.3 * std::sin(0.01 * t + a.id), 0.2 * std::cos(0.013 * t * a.id), 0.0, 0.8};
        world.SubmitInput(a.id, in);
      }
    world.Step();
    if (events)
      for (Event& e : world.TakeEvents()) events->push_back(std::move(e));
  }
  return world;
}

// Every field of an aircraft's type state as bytes, by the type's own state list (the
// list names every field: the seam test checks it covers the state).
std::vector<std::pair<std::string, std::string>> StateBytes(const World& world, const Aircraft& a) {
  std::vector<std::pair<std::string, std::string>> fields;
  vehicle::WithVehicle(a.type, [&]<class V>() {
    const typename V::State* state = world.StateOf<V>(a.id);
    EXPECT_NE(state, nullptr);
    if (state == nullptr) return;
    V::VisitState(*state, [&](std::string_view name, const auto& field, auto) {
      fields.emplace_back(std::string(name), std::string(reinterpret_cast<const char*>(&field), sizeof field));
    });
  });
  return fields;
}

template <class T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

TEST(TerrainWorld, ASessionInWindAndTurbulenceWithEveryTypeReplaysBitForBit) {
  constexpr int kTicks = 2000;
  std::vector<Event> ea, eb;
  const World a = FlyMixedSession(20261217, kTicks, &ea), b = FlyMixedSession(20261217, kTicks, &eb);
  ASSERT_EQ(a.AircraftList().size(), 2 * vehicle::kVehicleTypeCount);
  ASSERT_EQ(b.AircraftList().size(), a.AircraftList().size());
  std::size_t gusting = 0;
  for (std::size_t i = 0; i < a.AircraftList().size(); ++i) {
    const Aircraft& x = a.AircraftList()[i];
    const Aircraft& y = b.AircraftList()[i];
    const std::string name = x.callsign;
    ASSERT_EQ(x.id, y.id);
    ASSERT_EQ(x.type, y.type);
    EXPECT_EQ(x.faults, 0u) << name;
    EXPECT_EQ(x.crashes, y.crashes) << name;
    EXPECT_TRUE(SameBits(x.turbulence, y.turbulence)) << name << ": turbulence state";
    EXPECT_TRUE(SameBits(x.wind_ned_mps, y.wind_ned_mps)) << name << ": wind";
    EXPECT_TRUE(SameBits(x.pose.position_ned_m, y.pose.position_ned_m)) << name << ": position";
    const auto fx = StateBytes(a, x), fy = StateBytes(b, y);
    ASSERT_EQ(fx.size(), fy.size());
    ASSERT_FALSE(fx.empty());
    for (std::size_t k = 0; k < fx.size(); ++k) EXPECT_EQ(fx[k], fy[k]) << name << ": " << fx[k].first;
    // The air at it is more than the steady wind: the gusts are on.
    const double height = environment::HeightAboveTerrain(Dem(), x.pose.position_ned_m);
    if ((x.wind_ned_mps - a.Weather().wind.SteadyWindNed(height)).norm() > 1e-3) ++gusting;
  }
  EXPECT_EQ(gusting, a.AircraftList().size());
  // What happened in the two sessions, event for event (joins, any crash).
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t k = 0; k < ea.size(); ++k) {
    EXPECT_EQ(ea[k].type, eb[k].type);
    EXPECT_EQ(ea[k].tick, eb[k].tick);
    EXPECT_EQ(ea[k].text, eb[k].text);
  }
}

TEST(TerrainWorld, AnotherWeatherSeedGivesOtherGusts) {
  constexpr int kTicks = 500;
  const World a = FlyMixedSession(20261217, kTicks), b = FlyMixedSession(20261218, kTicks);
  ASSERT_EQ(a.AircraftList().size(), b.AircraftList().size());
  for (std::size_t i = 0; i < a.AircraftList().size(); ++i) {
    const Aircraft& x = a.AircraftList()[i];
    const Aircraft& y = b.AircraftList()[i];
    EXPECT_FALSE(SameBits(x.turbulence, y.turbulence)) << x.callsign;
    // The gusts differ by more than rounding: moderate turbulence's intensities are
    // metres per second at these heights.
    EXPECT_GT((x.wind_ned_mps - y.wind_ned_mps).norm(), 1e-3) << x.callsign;
    EXPECT_FALSE(SameBits(x.pose.position_ned_m, y.pose.position_ned_m)) << x.callsign;
  }
}

TEST(TerrainWorld, SetWeatherIsAnnouncedAndRestartsEveryAircraftsGustsFromItsSeed) {
  World world(testing::TestAssets(), testing::TestWorldConfig(Dem()), DemSpawn());
  std::vector<EntityId> ids;
  vehicle::ForEachVehicle([&]<class V>() {
    ids.push_back(*world.AddAircraft(std::string(V::kInfo.name) + "-1", vehicle::kVehicleIndex<V>));
  });
  for (int t = 0; t < 200; ++t) world.Step();
  for (const Aircraft& a : world.AircraftList()) EXPECT_EQ(a.wind_ned_mps, Vec3::Zero()) << "calm until set";
  world.TakeEvents();

  world.SetWeather(Weather(20.0, 90.0, environment::TurbulenceSeverity::kSevere, 777));
  const std::vector<Event> events = world.TakeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].type, EventType::kWeather);
  EXPECT_EQ(events[0].entity, 0u);
  EXPECT_EQ(events[0].tick, 200u);
  EXPECT_EQ(events[0].text, "weather: wind from 090 deg at 10.3 m/s, turbulence severe, seed 777");
  EXPECT_EQ(world.Weather().seed, 777u);

  // Each aircraft's gusts start again from (777, its id), and the next ticks' air is
  // StepWind's from there: the same bits, tick after tick.
  std::map<EntityId, environment::TurbulenceState> expected;
  for (const Aircraft& a : world.AircraftList()) {
    expected[a.id] = environment::MakeTurbulenceState(777, a.id);
    EXPECT_TRUE(SameBits(a.turbulence, expected[a.id])) << a.callsign;
  }
  for (int t = 0; t < 300; ++t) {
    std::map<EntityId, Vec3> air;
    for (const Aircraft& a : world.AircraftList()) {
      const environment::WindInput in{environment::HeightAboveTerrain(Dem(), a.pose.position_ned_m),
                                      (a.pose.velocity_ned_mps - a.wind_ned_mps).norm(), a.pose.q_ned_from_body};
      const auto stepped = environment::StepWind(world.Weather().wind, in, expected[a.id]);
      ASSERT_TRUE(stepped.has_value());
      air[a.id] = *stepped;
    }
    world.Step();
    for (const Aircraft& a : world.AircraftList()) {
      ASSERT_TRUE(SameBits(a.wind_ned_mps, air[a.id])) << a.callsign << " at tick " << t;
      ASSERT_TRUE(SameBits(a.turbulence, expected[a.id])) << a.callsign << " at tick " << t;
    }
  }
  // Setting the same weather again restarts the gusts, it does not carry them on.
  world.SetWeather(Weather(20.0, 90.0, environment::TurbulenceSeverity::kSevere, 777));
  for (const Aircraft& a : world.AircraftList())
    EXPECT_TRUE(SameBits(a.turbulence, environment::MakeTurbulenceState(777, a.id))) << a.callsign;
  // An aircraft that joins later takes its gusts from the session's seed too.
  const EntityId late = *world.AddAircraft("LATE", 0);
  EXPECT_TRUE(SameBits(world.Find(late)->turbulence, environment::MakeTurbulenceState(777, late)));
  EXPECT_EQ(ids.size(), vehicle::kVehicleTypeCount);
}

// ---------------------------------------------------------------------------------
// A C172 put under the terrain.

TEST(TerrainWorld, AC172SpawnedOrRepositionedUnderTheTerrainIsANamedErrorAndOthersFlyOn) {
  const vehicle::VehicleTypeIndex c172 = *vehicle::FindVehicleByName("c172");
  // A session spawning in the air at 150 m, under the 200 m valley floor: the join of a
  // C172 fails naming why, and nothing was added.
  SpawnRequest low;
  low.altitude_m = 150.0;
  low.in_air = true;
  World sunk(testing::TestAssets(), testing::TestWorldConfig(Dem()), PlanSpawn(testing::TestAssets().Vehicles(), low, Dem()));
  const auto refused = sunk.AddAircraft("CUB", c172);
  ASSERT_FALSE(refused.has_value());
  EXPECT_THAT(refused.error().message, HasSubstr("cannot spawn a c172"));
  EXPECT_THAT(refused.error().message, HasSubstr("under the terrain"));
  EXPECT_TRUE(sunk.AircraftList().empty());

  // A C172 repositioned inside the hill (trimmed at 500 m where the hill stands 800 m
  // high) is refused naming the terrain, stays where it was, and an F-16 flies on.
  World world = DemWorld();
  const EntityId viper = *world.AddAircraft("VIPER1", vehicle::kVehicleIndex<F16Vehicle>);
  const auto cub = world.AddAircraft("CUB", c172);
  ASSERT_TRUE(cub.has_value()) << cub.error().message;
  const vehicle::Pose before = world.Find(*cub)->pose;
  vehicle::TrimRequest inside;
  const Vec3 hill = RangeOfUtm(kHillX, kHillY);
  inside.north_m = hill.x();
  inside.east_m = hill.y();
  inside.altitude_m = 500.0;
  ASSERT_GT(HillHeight(0.0), inside.altitude_m + 250.0) << "the hill's top stands well above the trim";
  inside.airspeed_mps = 50.0;
  auto trim = vehicle::TrimAny(testing::TestAssets().Vehicles(), c172, inside, testing::FlatTerrain(0.0));
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  const auto moved = world.Reposition(*cub, *trim);
  ASSERT_FALSE(moved.has_value());
  EXPECT_THAT(moved.error().message, HasSubstr("not clear of the terrain"));
  EXPECT_EQ(world.Find(*cub)->pose.position_ned_m, before.position_ned_m);
  world.TakeEvents();
  for (int tick = 0; tick < 2000; ++tick) world.Step();
  EXPECT_EQ(world.Find(viper)->crashes, 0u);
  EXPECT_EQ(world.Find(*cub)->crashes, 0u);
  EXPECT_EQ(Count(world.TakeEvents(), EventType::kRepositioned), 0u);
}

}  // namespace
}  // namespace sortie::range

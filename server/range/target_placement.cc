#include "server/range/target_placement.h"

#include <cmath>
#include <numbers>
#include <random>

#include "shared/geometry/bvh.h"

namespace sortie::range {
namespace {

std::unexpected<Error> Invalid(std::string message) { return std::unexpected(Error{std::move(message)}); }

std::string Str(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A double in [0, 1) from 53 random bits: the same on every standard library (the
// distributions of <random> are not specified bit for bit).
double Uniform(std::mt19937_64& random) { return static_cast<double>(random() >> 11) * 0x1.0p-53; }

std::expected<void, Error> CheckPoint(const math::Vec3& p, const char* what) {
  if (!p.allFinite()) return Invalid(std::string(what) + " is not a finite position");
  if (std::hypot(p.x(), p.y()) > kRangeRadiusM)
    return Invalid(std::string(what) + " is " + Str(std::hypot(p.x(), p.y())) + " m from the range origin, beyond " +
                   Str(kRangeRadiusM) + " m");
  if (-p.z() > kMaxTargetAltitudeM)
    return Invalid(std::string(what) + " altitude " + Str(-p.z()) + " m is above " + Str(kMaxTargetAltitudeM) + " m");
  return {};
}

}  // namespace

std::expected<std::vector<Target>, Error> ResolvePlacement(const TargetPlacement& p, const LibraryMesh& mesh,
                                                           const environment::Terrain& terrain, std::uint64_t seed) {
  const std::uint32_t count = p.count == 0 ? 1 : p.count;
  if (count > kMaxTargetsPerPlacement)
    return Invalid("count " + std::to_string(count) + " is above " + std::to_string(kMaxTargetsPerPlacement));
  if (!std::isfinite(p.radius_m) || p.radius_m < 0.0 || p.radius_m > kMaxPlacementRadiusM)
    return Invalid("radius " + Str(p.radius_m) + " m is outside 0.." + Str(kMaxPlacementRadiusM) + " m");
  if (count > 1 && p.radius_m <= 0.0) return Invalid("placing " + std::to_string(count) + " targets needs a radius");
  if (!std::isfinite(p.heading_rad)) return Invalid("heading is not finite");
  if (p.health > kMaxTargetHealth)
    return Invalid("health " + std::to_string(p.health) + " is above " + std::to_string(kMaxTargetHealth) + " hits");
  if (!std::isfinite(p.speed_mps) || p.speed_mps < 0.0 || p.speed_mps > kMaxTargetSpeedMps)
    return Invalid("speed " + Str(p.speed_mps) + " m/s is outside 0.." + Str(kMaxTargetSpeedMps) + " m/s");
  if (p.path_offsets_ned_m.size() > kMaxPathWaypoints)
    return Invalid("path has " + std::to_string(p.path_offsets_ned_m.size()) + " waypoints, more than " +
                   std::to_string(kMaxPathWaypoints));
  if (!p.path_offsets_ned_m.empty() && p.speed_mps <= 0.0) return Invalid("a path needs a speed above 0");
  for (const math::Vec3& w : p.path_offsets_ned_m)
    if (!w.allFinite() || w.norm() > 2.0 * kMaxPlacementRadiusM)
      return Invalid("path waypoint offsets must be finite and within " + Str(2.0 * kMaxPlacementRadiusM) + " m");
  math::Vec3 centre = p.position_ned_m;
  if (mesh.on_ground && centre.allFinite()) centre.z() = -terrain.HeightAt(centre.x(), centre.y());
  if (auto ok = CheckPoint(centre, "position"); !ok) return std::unexpected(ok.error());
  // In the air: above the ground under the point.
  const auto below_ground = [&](const math::Vec3& at) { return -at.z() < terrain.HeightAt(at.x(), at.y()); };
  if (!mesh.on_ground && below_ground(centre))
    return Invalid("altitude " + Str(-centre.z()) + " m is below the ground (" +
                   Str(terrain.HeightAt(centre.x(), centre.y())) + " m)");

  std::mt19937_64 random(seed);
  // Targets placed at random stand at least two bounding radii apart (never inside one
  // another); a crowded request fails rather than stacking them.
  const double clearance = 2.0 * mesh.model.radius_m;
  constexpr int kAttemptsPerTarget = 200;
  std::vector<Target> out;
  out.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    Target t;
    t.mesh_name = mesh.name;
    t.model = mesh.model;
    t.health = t.max_health = p.health == 0 ? kDefaultTargetHealth : p.health;
    t.on_ground = mesh.on_ground;
    if (count == 1 && p.radius_m <= 0.0) {
      t.pose.position_ned_m = centre;
      t.pose.heading_rad = p.heading_rad;
    } else {
      bool placed = false;
      for (int attempt = 0; attempt < kAttemptsPerTarget && !placed; ++attempt) {
        const double r = p.radius_m * std::sqrt(Uniform(random));
        const double bearing = 2.0 * std::numbers::pi * Uniform(random);
        const math::Vec3 at = centre + math::Vec3(r * std::cos(bearing), r * std::sin(bearing), 0.0);
        placed = true;
        for (const Target& other : out)
          if ((other.pose.position_ned_m - at).norm() < clearance) placed = false;
        if (placed) {
          t.pose.position_ned_m = at;
          t.pose.heading_rad = 2.0 * std::numbers::pi * Uniform(random) - std::numbers::pi;
        }
      }
      if (!placed)
        return Invalid("cannot place " + std::to_string(count) + " " + mesh.name + " targets " + Str(clearance) +
                       " m apart within " + Str(p.radius_m) + " m");
      if (auto ok = CheckPoint(t.pose.position_ned_m, "a random position"); !ok) return std::unexpected(ok.error());
      if (!mesh.on_ground && below_ground(t.pose.position_ned_m))
        return Invalid("a random position at " + Str(-t.pose.position_ned_m.z()) + " m is below the ground");
    }
    // A ground target stands on the terrain at its point, tilted with the slope.
    if (mesh.on_ground) SettleOnTerrain(t.pose, terrain);
    t.previous_pose = t.pose;
    if (!p.path_offsets_ned_m.empty()) {
      t.path.speed_mps = p.speed_mps;
      t.path.loop = p.loop;
      for (const math::Vec3& offset : p.path_offsets_ned_m) {
        math::Vec3 w = t.pose.position_ned_m + offset;
        if (mesh.on_ground) w.z() = t.pose.position_ned_m.z();
        if (auto ok = CheckPoint(w, "a path waypoint"); !ok) return std::unexpected(ok.error());
        if (!mesh.on_ground && below_ground(w)) return Invalid("a path waypoint is below the ground");
        t.path.waypoints_ned_m.push_back(w);
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace sortie::range

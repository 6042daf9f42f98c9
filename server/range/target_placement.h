// Turning an instructor's placement request into targets: one at a point, or N at
// random within a radius of it (the F-16 paper's random placement), with an optional
// path. Checks every field against the range's limits and says which one is wrong.
// Pure: the same request and seed give the same targets.
#pragma once

#include <cstdint>
#include <expected>
#include <string>
#include <vector>

#include "server/range/range_assets.h"
#include "server/range/target.h"
#include "shared/common/error.h"
#include "shared/environment/terrain.h"
#include "shared/math/types.h"

namespace sortie::range {

inline constexpr std::uint32_t kMaxTargetsPerPlacement = 200;
inline constexpr double kRangeRadiusM = 200'000.0;     // from the range origin (flat-earth accuracy)
inline constexpr double kMaxPlacementRadiusM = 50'000.0;
inline constexpr double kMaxTargetAltitudeM = 20'000.0;  // above mean sea level
inline constexpr std::size_t kMaxPathWaypoints = 64;
inline constexpr double kMaxTargetSpeedMps = 400.0;
inline constexpr std::uint32_t kMaxTargetHealth = 10'000;

struct TargetPlacement {
  std::string mesh;
  math::Vec3 position_ned_m = math::Vec3::Zero();  // the point (down ignored for ground meshes)
  std::uint32_t count = 1;                          // 0 is taken as 1
  double radius_m = 0.0;                            // random placement within this of the point
  double heading_rad = 0.0;                         // one target; random placement draws headings
  std::uint32_t health = kDefaultTargetHealth;      // 0 is taken as the default
  std::vector<math::Vec3> path_offsets_ned_m;       // relative to each target's placed position
  double speed_mps = 0.0;
  bool loop = false;
  std::string label;                                // default "<mesh>-<id>"
};

// The targets for `placement` of `mesh` over `terrain` (ground meshes stand on it,
// tilted with its slope; airborne ones must be above it), drawn with `seed` when
// random. Ids and labels are left for the World to assign. Errors name
// the field: non-finite or out-of-range values, count, radius, health, path, speed, or a
// random placement too crowded for its targets to stand clear of one another.
std::expected<std::vector<Target>, Error> ResolvePlacement(const TargetPlacement& placement, const LibraryMesh& mesh,
                                                           const environment::Terrain& terrain, std::uint64_t seed);

}  // namespace sortie::range

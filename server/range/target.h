// Targets on the range: a mesh (shared, immutable), a pose that may move along a path
// (a ground vehicle along waypoints, a banner on a tow track), and health. Owned by the
// World on the simulation thread; the meshes and their BVHs belong to the server's mesh
// library and outlive every World.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shared/environment/terrain.h"
#include "shared/geometry/bvh.h"
#include "shared/geometry/mesh.h"
#include "shared/math/types.h"

namespace sortie::range {

inline constexpr std::uint32_t kDefaultTargetHealth = 30;  // hits, as in the F-16 paper

// A mesh ready for hit tests.
struct TargetModel {
  const geometry::TriangleMesh* mesh = nullptr;
  const geometry::MeshBvh* bvh = nullptr;
  // The largest distance of a vertex from the mesh's origin (the target's reference
  // point, where its pose puts it), m: the broad phase's sphere about that point.
  double radius_m = 0.0;
};

// The model of a mesh and its BVH, with its radius about the origin.
TargetModel MakeTargetModel(const geometry::TriangleMesh& mesh, const geometry::MeshBvh& bvh);

// Straight legs between waypoints at a constant speed; the last leg returns to the
// first if `loop`, else the target stops at the last waypoint.
struct TargetPath {
  std::vector<math::Vec3> waypoints_ned_m;
  double speed_mps = 0.0;
  bool loop = false;
};

// A pose: position (range coordinates), yaw, and the up direction its base stands on:
// a ground target sits on the terrain's slope (up = the terrain's normal), anything in
// the air stays level.
struct TargetPose {
  math::Vec3 position_ned_m = math::Vec3::Zero();
  double heading_rad = 0.0;
  math::Vec3 up_ned = math::Vec3(0.0, 0.0, -1.0);  // unit
};

struct Target {
  std::uint32_t id = 0;
  std::string mesh_name;
  std::string label;         // shown to the stations, e.g. "truck-7"
  bool on_ground = false;
  TargetModel model;
  TargetPose pose;           // now
  TargetPose previous_pose;  // one tick ago: the other end of every swept test
  std::uint32_t health = kDefaultTargetHealth;
  std::uint32_t max_health = kDefaultTargetHealth;
  TargetPath path;
  std::size_t next_waypoint = 0;
  std::uint32_t hits_taken = 0;
};

// Moves a target one step of dt seconds along its path (keeping its previous pose);
// heading follows the leg it is on, and a ground target follows the terrain's height
// and slope.
void AdvanceTarget(Target& target, double dt_s, const environment::Terrain& terrain);

// Puts a ground target's base on the terrain at its north and east: height and slope.
void SettleOnTerrain(TargetPose& pose, const environment::Terrain& terrain);

// R_ned_from_target: yawed to the heading, then tilted so the target's own z axis
// points down along -up (its x axis stays in the vertical plane of the heading).
math::Mat3 TargetRotation(const TargetPose& pose);

// The target's velocity over its last step of dt seconds (NED, m/s).
math::Vec3 TargetVelocity(const Target& target, double dt_s);

}  // namespace sortie::range

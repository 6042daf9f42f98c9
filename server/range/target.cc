#include "server/range/target.h"

#include <algorithm>
#include <cmath>

namespace sortie::range {
namespace {

// Along the path's legs at its speed. A ground target's legs are horizontal: its
// height is the terrain's, not the waypoints'.
void AdvanceAlongPath(Target& t, double dt) {
  const auto& points = t.path.waypoints_ned_m;
  double travel = t.path.speed_mps * dt;
  // Usually the step ends on the current leg; at a waypoint it carries on along the next.
  for (int legs = 0; legs < 4 && travel > 0.0 && t.next_waypoint < points.size(); ++legs) {
    math::Vec3 to_go = points[t.next_waypoint] - t.pose.position_ned_m;
    if (t.on_ground) to_go.z() = 0.0;
    const double distance = to_go.norm();
    if (distance > 1e-9) t.pose.heading_rad = std::atan2(to_go.y(), to_go.x());
    if (distance > travel) {
      t.pose.position_ned_m += to_go * (travel / distance);
      return;
    }
    t.pose.position_ned_m += to_go;
    travel -= distance;
    ++t.next_waypoint;
    if (t.next_waypoint == points.size() && t.path.loop) t.next_waypoint = 0;
  }
}

}  // namespace

TargetModel MakeTargetModel(const geometry::TriangleMesh& mesh, const geometry::MeshBvh& bvh) {
  double radius = 0.0;
  for (const geometry::Triangle& t : mesh.Triangles())
    for (const std::uint32_t v : {t.a, t.b, t.c}) radius = std::max(radius, mesh.Vertices()[v].norm());
  return TargetModel{&mesh, &bvh, radius};
}

math::Mat3 TargetRotation(const TargetPose& pose) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const math::Vec3 down = -pose.up_ned;
  // Level: the plain yaw (and the exact same matrix as before there was terrain).
  if (down.x() == 0.0 && down.y() == 0.0) {
    math::Mat3 r;
    r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    return r;
  }
  // On a slope: x in the ground plane and in the heading's vertical plane (the nose
  // keeps its azimuth, as a vehicle's heading is read), z down the normal. The terrain's
  // normal is never steeper than vertical, so down.z() > 0.
  const math::Vec3 x = math::Vec3(c, s, -(c * down.x() + s * down.y()) / down.z()).normalized();
  const math::Vec3 y = down.cross(x);
  math::Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = down;
  return r;
}

void SettleOnTerrain(TargetPose& pose, const environment::Terrain& terrain) {
  const environment::TerrainPoint ground = terrain.At(pose.position_ned_m.x(), pose.position_ned_m.y());
  pose.position_ned_m.z() = -ground.height_m;
  pose.up_ned = ground.normal_ned;
  if (terrain.IsFlat()) pose.up_ned = math::Vec3(0.0, 0.0, -1.0);
}

math::Vec3 TargetVelocity(const Target& t, double dt) {
  return (t.pose.position_ned_m - t.previous_pose.position_ned_m) / dt;
}

void AdvanceTarget(Target& t, double dt, const environment::Terrain& terrain) {
  t.previous_pose = t.pose;
  const bool moves = !t.path.waypoints_ned_m.empty() && t.path.speed_mps > 0.0 && t.next_waypoint < t.path.waypoints_ned_m.size();
  if (moves) {
    // Drive along the path, then (on the ground) settle on the terrain where it got to.
    AdvanceAlongPath(t, dt);
    if (t.on_ground) SettleOnTerrain(t.pose, terrain);
  }
}

}  // namespace sortie::range

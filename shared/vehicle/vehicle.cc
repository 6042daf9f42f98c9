#include "shared/vehicle/vehicle.h"

namespace sortie::vehicle {

std::optional<std::size_t> FirstPointBelowGround(std::span<const math::Vec3> points_body_m, const Pose& pose,
                                                 const environment::Terrain& terrain) {
  const math::Mat3 r = pose.q_ned_from_body.toRotationMatrix();
  for (std::size_t i = 0; i < points_body_m.size(); ++i) {
    const math::Vec3 p = pose.position_ned_m + r * points_body_m[i];
    if (-p.z() <= terrain.HeightAt(p.x(), p.y())) return i;
  }
  return std::nullopt;
}

}  // namespace sortie::vehicle

// Short names for the fixed-size Eigen types the simulation core uses. Only fixed-size
// types appear in the step: no dynamic matrices, no allocation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sortie::math {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
// Unaligned so that state structs holding one have no padding (their field lists are
// checked against sizeof); unaligned SSE loads cost nothing measurable here.
using Quat = Eigen::Quaternion<double, Eigen::DontAlign>;

}  // namespace sortie::math

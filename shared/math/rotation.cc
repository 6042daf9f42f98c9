#include "shared/math/rotation.h"

#include <cmath>

namespace sortie::math {

Quat QuatFromEuler(const EulerZyx& euler) {
  const Quat yaw(Eigen::AngleAxisd(euler.yaw_rad, Vec3::UnitZ()));
  const Quat pitch(Eigen::AngleAxisd(euler.pitch_rad, Vec3::UnitY()));
  const Quat roll(Eigen::AngleAxisd(euler.roll_rad, Vec3::UnitX()));
  return yaw * pitch * roll;
}

Mat3 RotationFromEuler(const EulerZyx& euler) {
  const double cr = std::cos(euler.roll_rad), sr = std::sin(euler.roll_rad);
  const double cp = std::cos(euler.pitch_rad), sp = std::sin(euler.pitch_rad);
  const double cy = std::cos(euler.yaw_rad), sy = std::sin(euler.yaw_rad);
  Mat3 r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

EulerZyx EulerFromRotation(const Mat3& r) {
  EulerZyx e;
  // Pitch from atan2, not asin(-r(2,0)): asin loses half the digits near +-pi/2.
  const double cos_pitch = std::hypot(r(2, 1), r(2, 2));
  e.pitch_rad = std::atan2(-r(2, 0), cos_pitch);
  // cos(pitch) vanishes at gimbal lock; there roll and yaw are not separable.
  constexpr double kGimbalLockCos = 1e-12;
  e.roll_rad = cos_pitch > kGimbalLockCos ? std::atan2(r(2, 1), r(2, 2)) : 0.0;
  // Yaw from the top two rows with that roll taken out, so the angles reproduce r even
  // near gimbal lock, where roll (from two tiny elements) carries large rounding error.
  const double sr = std::sin(e.roll_rad), cr = std::cos(e.roll_rad);
  e.yaw_rad = std::atan2(sr * r(0, 2) - cr * r(0, 1), cr * r(1, 1) - sr * r(1, 2));
  return e;
}

EulerZyx EulerFromQuat(const Quat& q) { return EulerFromRotation(q.toRotationMatrix()); }

Vec4 QuatRate(const Quat& q, const Vec3& w) {
  // 1/2 q (x) (0, w), written out so no temporary quaternion is normalised.
  Vec4 rate;
  rate.x() = 0.5 * (q.w() * w.x() + q.y() * w.z() - q.z() * w.y());
  rate.y() = 0.5 * (q.w() * w.y() + q.z() * w.x() - q.x() * w.z());
  rate.z() = 0.5 * (q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
  rate.w() = -0.5 * (q.x() * w.x() + q.y() * w.y() + q.z() * w.z());
  return rate;
}

Vec3 EulerRatesFromBodyRates(const EulerZyx& e, const Vec3& w) {
  const double sr = std::sin(e.roll_rad), cr = std::cos(e.roll_rad);
  const double tp = std::tan(e.pitch_rad), cp = std::cos(e.pitch_rad);
  const double q_sr_r_cr = w.y() * sr + w.z() * cr;
  return Vec3(w.x() + tp * q_sr_r_cr, w.y() * cr - w.z() * sr, q_sr_r_cr / cp);
}

Mat3 BodyFromWind(double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  Mat3 r;
  r << ca * cb, -ca * sb, -sa,  //
      sb, cb, 0.0,              //
      sa * cb, -sa * sb, ca;
  return r;
}

}  // namespace sortie::math

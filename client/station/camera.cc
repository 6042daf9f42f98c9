#include "client/station/camera.h"

#include <cmath>
#include <string_view>

#include <Eigen/Geometry>

namespace sortie::station {
namespace {

// Camera axes (x forward, y right, z down) to OpenGL eye axes (x right, y up, z back).
Eigen::Matrix3d GlFromCamera() {
  Eigen::Matrix3d g;
  g << 0, 1, 0,  //
      0, 0, -1,  //
      -1, 0, 0;
  return g;
}

// The orientation whose x axis points along `forward`, with no bank (y horizontal).
math::Quat LookAlong(const math::Vec3& forward) {
  const math::Vec3 x = forward.normalized();
  math::Vec3 y = math::Vec3(0.0, 0.0, 1.0).cross(x);  // down x forward: right
  if (y.squaredNorm() < 1e-12) y = math::Vec3(0.0, 1.0, 0.0);
  y.normalize();
  const math::Vec3 z = x.cross(y);
  math::Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return math::Quat(r).normalized();
}

}  // namespace

const char* ToString(View view) {
  switch (view) {
    case View::kCockpit:
      return "cockpit";
    case View::kChase:
      return "chase";
    case View::kTower:
      return "tower";
  }
  return "cockpit";
}

std::optional<View> ViewFromString(std::string_view name) {
  for (const View v : {View::kCockpit, View::kChase, View::kTower})
    if (name == ToString(v)) return v;
  return std::nullopt;
}

Camera MakeCamera(View view, const ViewTarget& t, const ViewOptions& o, double vertical_fov_rad) {
  Camera c;
  c.vertical_fov_rad = vertical_fov_rad;
  switch (view) {
    case View::kCockpit: {
      c.position_ned_m = t.position_ned_m + t.q_ned_from_body * o.eye_body_m;
      const math::Quat look = math::Quat(Eigen::AngleAxisd(o.look_yaw_rad, math::Vec3::UnitZ())) *
                              math::Quat(Eigen::AngleAxisd(o.look_pitch_rad, math::Vec3::UnitY()));
      c.q_ned_from_camera = (t.q_ned_from_body * look).normalized();
      c.near_m = 0.3;
      break;
    }
    case View::kChase: {
      // Behind along the heading (not the attitude: a roll does not swing the camera).
      const math::Vec3 nose = t.q_ned_from_body * math::Vec3::UnitX();
      math::Vec3 heading(nose.x(), nose.y(), 0.0);
      if (heading.squaredNorm() < 1e-6) heading = math::Vec3::UnitX();
      heading.normalize();
      c.position_ned_m = t.position_ned_m - o.chase_distance_m * heading + math::Vec3(0.0, 0.0, -o.chase_height_m);
      c.q_ned_from_camera = LookAlong(t.position_ned_m - c.position_ned_m);
      break;
    }
    case View::kTower:
      c.position_ned_m = o.tower_ned_m;
      c.q_ned_from_camera = LookAlong(t.position_ned_m - c.position_ned_m);
      break;
  }
  return c;
}

Eigen::Matrix4f ProjectionMatrix(const Camera& c, double aspect) {
  const double f = 1.0 / std::tan(0.5 * c.vertical_fov_rad);
  const double n = c.near_m, far = c.far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far + n) / (n - far);
  p(2, 3) = 2.0 * far * n / (n - far);
  p(3, 2) = -1.0;
  return p.cast<float>();
}

Eigen::Matrix4f RotationMatrix(const Camera& c) {
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.topLeftCorner<3, 3>() = GlFromCamera() * c.q_ned_from_camera.toRotationMatrix().transpose();
  return v.cast<float>();
}

std::optional<Eigen::Vector2d> ProjectDirection(const Camera& c, const math::Vec3& d, int width, int height) {
  const math::Vec3 in_camera = c.q_ned_from_camera.conjugate() * d;
  if (in_camera.x() <= 1e-9) return std::nullopt;
  const double f = 0.5 * height / std::tan(0.5 * c.vertical_fov_rad);  // pixels
  return Eigen::Vector2d(0.5 * width + f * in_camera.y() / in_camera.x(),
                         0.5 * height + f * in_camera.z() / in_camera.x());
}

}  // namespace sortie::station

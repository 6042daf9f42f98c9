// Where the station looks from: a position in range coordinates and an orientation
// whose axes are those of a body (x forward, y right, z down), with a vertical field
// of view; and the three views a trainee switches between. Pure functions.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "shared/math/types.h"

namespace sortie::station {

struct Camera {
  math::Vec3 position_ned_m = math::Vec3::Zero();
  math::Quat q_ned_from_camera = math::Quat::Identity();  // camera axes: x forward, y right, z down
  double vertical_fov_rad = 1.0;                          // about 57 degrees
  double near_m = 0.5;
  double far_m = 60000.0;
};

enum class View {
  kCockpit,  // from the pilot's eye, looking along the body's x axis (plus free look)
  kChase,    // behind and above the aircraft, looking at it
  kTower,    // from a fixed point beside the runway (or the range origin), tracking it
};
const char* ToString(View view);
std::optional<View> ViewFromString(std::string_view name);

// The pose of the aircraft the view is about.
struct ViewTarget {
  math::Vec3 position_ned_m = math::Vec3::Zero();
  math::Quat q_ned_from_body = math::Quat::Identity();
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();
};

struct ViewOptions {
  math::Vec3 eye_body_m = math::Vec3(4.5, 0.0, -0.9);  // the pilot's eye from the c.g. (the frame builder sets the type's)
  double look_yaw_rad = 0.0;    // free look (hat or mouse), cockpit view
  double look_pitch_rad = 0.0;
  double chase_distance_m = 30.0;
  double chase_height_m = 6.0;
  math::Vec3 tower_ned_m = math::Vec3(0.0, -300.0, -15.0);  // beside the runway, 15 m up
};

Camera MakeCamera(View view, const ViewTarget& target, const ViewOptions& options, double vertical_fov_rad);

// Projection and rotation for OpenGL: eye coordinates x right, y up, z back. The view
// matrix is a rotation only: the scene is drawn relative to the camera's position (in
// double, then float), so a range 50 km across keeps millimetres at the camera.
Eigen::Matrix4f ProjectionMatrix(const Camera& camera, double aspect);
Eigen::Matrix4f RotationMatrix(const Camera& camera);

// Where a direction (NED) appears on a screen of `width` x `height` pixels (x right,
// y down, origin top left), if it is in front of the camera.
std::optional<Eigen::Vector2d> ProjectDirection(const Camera& camera, const math::Vec3& direction_ned, int width,
                                                int height);

}  // namespace sortie::station

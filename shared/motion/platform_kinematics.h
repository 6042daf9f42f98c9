// Inverse kinematics of the motion platforms in platform_geometry.h: the actuator values
// that put a platform in a pose, whether a pose can be reached, and the nearest pose on
// the way to one that cannot. Pure functions of their arguments; any thread; nothing
// allocates, and every result is a value the caller owns.
#pragma once

#include <cstddef>
#include <optional>

#include "shared/motion/platform_geometry.h"
#include "shared/motion/platform_pose.h"

namespace sortie::motion {

// The x, y and yaw a 3-RPS platform's joints impose at a given roll and pitch (notes 1a,
// for R = Rz(yaw) Ry(pitch) Rx(roll) with leg 1 on +x):
//   yaw = atan2(sin roll sin pitch, cos roll + cos pitch)
//   x   = (h/2)(cos yaw cos pitch - sin yaw sin roll sin pitch - cos yaw cos roll)
//   y   = -h sin yaw cos pitch
// The constraints do not involve z, so these read the same in our z-down axes.
// Pre: |roll|, |pitch| < pi/2 (cos roll + cos pitch > 0).
struct Rps3Parasitic {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};
Rps3Parasitic ParasiticMotion(const Rps3Geometry& geometry, double roll_rad, double pitch_rad);

// The pose the platform actually takes when asked for `pose`: the pose itself for a
// Stewart platform; for the 3-RPS its roll, pitch and heave with the parasitic x, y and
// yaw; for the 2-DOF seat its roll and pitch, the rest zero.
PlatformPose ActualPose(const PlatformGeometry& geometry, const PlatformPose& pose);

// Each actuator's value for `pose` (ActualPose() of it), before any limit is checked:
// count = ActuatorCount(geometry), NaN where a rotary servo has no solution (and
// wherever a non-finite value of a DOF the platform has leads).
ActuatorCommand ActuatorValuesUnchecked(const PlatformGeometry& geometry, const PlatformPose& pose);

// The actuator values that put the platform in `pose`, or nothing when the pose cannot
// be reached: a value outside its actuator's [min, max], no rotary solution, or a
// non-finite pose (any of its six values). Otherwise the DOFs the platform lacks are
// ignored (PlatformDofs()): a 3-RPS takes the x, y and yaw its joints impose.
// Linear legs: |c + R·b_i - a_i| with c = (0, 0, -neutral_height) + position. Rotary:
// of the two arm angles that put the arm's tip at rod length from the platform joint
// (notes 1b, with up = -z), the one nearer horizontal.
std::optional<ActuatorCommand> Solve(const PlatformGeometry& geometry, const PlatformPose& pose);

inline bool IsReachable(const PlatformGeometry& geometry, const PlatformPose& pose) {
  return Solve(geometry, pose).has_value();
}

// ReachablePose's search: the line from neutral is first walked in kReachableScanSteps
// steps to the first unreachable one, then that step is bisected: 16 * 2^28 = 2^32, so
// the answer is within 2^-32 (about 2.3e-10) of the first boundary met on the line (a
// gap in the reachable part narrower than a step may be stepped over).
inline constexpr int kReachableScanSteps = 16;
inline constexpr int kReachableBisectionIterations = 28;
// `wanted` itself if reachable; otherwise Scaled(wanted, t) for the t in [0, 1) found by
// the search above: reachable, the first boundary from neutral met on the line, so the
// pose moves continuously as `wanted` does. A non-finite `wanted` gives neutral. The
// DOFs the platform lacks are scaled along with the others and ignored by Solve().
// Pre: Validate(geometry) succeeded (so neutral is reachable).
PlatformPose ReachablePose(const PlatformGeometry& geometry, const PlatformPose& wanted);

}  // namespace sortie::motion

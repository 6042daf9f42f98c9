// What the motion loop hands a platform's output each update: the time, the pose the
// cueing asked for, the pose actually sent after the workspace and actuator limits, and
// the actuator values with each actuator's travel. Plain values; any thread. The output
// formats (command_format.h) and sinks (command_sink.h) read it and never keep it.
#pragma once

#include <array>
#include <cstddef>

#include "shared/motion/platform_pose.h"

namespace sortie::motion {

// One actuator's travel in its SI unit (metres of leg length, radians of arm angle):
// a value of `min` is sent as 0, `max` as 1. Pre (for a range that is used): max > min.
struct ActuatorRange {
  double min = 0.0;
  double max = 1.0;
};

struct SinkFrame {
  double time_s = 0.0;        // the loop's time of this update (seconds since it started)
  PlatformPose commanded;     // what the cueing asked for, before any limit
  PlatformPose sent;          // the pose the actuators are commanded to, after the limits
  ActuatorCommand actuators;  // actuator values (SI) for `sent`; `count` of them are used
  std::array<ActuatorRange, kMaxActuators>
      range{};  // travel of each actuator, index as `actuators`
};

}  // namespace sortie::motion

#include "shared/motion/motion_supervisor.h"

#include <algorithm>
#include <cmath>

namespace sortie::motion {

const char* ToString(MotionMode mode) {
  switch (mode) {
    case MotionMode::kHoming:
      return "homing";
    case MotionMode::kEngaging:
      return "engaging";
    case MotionMode::kCueing:
      return "cueing";
    case MotionMode::kEasing:
      return "easing to neutral";
    case MotionMode::kParked:
      return "parked";
  }
  return "?";
}

const char* ToString(ParkReason reason) {
  switch (reason) {
    case ParkReason::kNone:
      return "none";
    case ParkReason::kShutdown:
      return "shutting down";
    case ParkReason::kEmergencyStop:
      return "emergency stop";
    case ParkReason::kDeviceError:
      return "output device error";
    case ParkReason::kConnectionLost:
      return "no connection to the server";
    case ParkReason::kNotFollowing:
      return "aircraft not in the session";
    case ParkReason::kSnapshotsMissing:
      return "snapshots missing";
    case ParkReason::kSessionNotRunning:
      return "session not running";
    case ParkReason::kCrashed:
      return "aircraft crashed";
    case ParkReason::kFrozen:
      return "aircraft frozen";
  }
  return "?";
}

ParkReason MotionSupervisor::ReasonOf(const SupervisorInput& in, double missing_snapshot_s,
                                      bool estop_latched) {
  if (in.shutdown) return ParkReason::kShutdown;
  if (in.emergency_stop || estop_latched) return ParkReason::kEmergencyStop;
  if (!in.device_ok) return ParkReason::kDeviceError;
  if (!in.connected) return ParkReason::kConnectionLost;
  if (!in.following) return ParkReason::kNotFollowing;
  // NaN ages count as missing: the comparison is written so.
  if (!(in.snapshot_age_s <= missing_snapshot_s)) return ParkReason::kSnapshotsMissing;
  if (!in.session_running) return ParkReason::kSessionNotRunning;
  if (in.crashed) return ParkReason::kCrashed;
  if (in.frozen) return ParkReason::kFrozen;
  return ParkReason::kNone;
}

double MotionSupervisor::Update(const SupervisorInput& input, double dt_s) {
  const double dt = std::isfinite(dt_s) ? std::clamp(dt_s, 0.0, 0.1) : 0.0;
  if (input.emergency_stop) estop_latched_ = true;
  reason_ = ReasonOf(input, params_.missing_snapshot_s, estop_latched_);

  double target = reason_ == ParkReason::kNone ? 1.0 : 0.0;
  if (mode_ == MotionMode::kHoming) {
    homed_s_ += dt;
    if (homed_s_ < params_.home_time_s) target = 0.0;
  }
  // A rate limit toward the target, and an acceleration limit on that rate with room to
  // stop: the largest rate v toward it with v^2 + 2 a dt v <= 2 a d (d the distance), so
  // the engagement never passes 0, 1 or the target and never changes its rate in a step.
  const double max_rate =
      target > engagement_ ? 1.0 / params_.engage_time_s : 1.0 / params_.ease_time_s;
  const double a = params_.max_accel_per_s2, distance = std::abs(target - engagement_);
  const double dv = a * dt;
  const double stoppable = dt > 0.0 ? -dv + std::sqrt(dv * dv + 2.0 * a * distance) : 0.0;
  const double wanted_rate = std::copysign(std::min(max_rate, stoppable), target - engagement_);
  rate_ = std::clamp(wanted_rate, rate_ - dv, rate_ + dv);
  engagement_ = std::clamp(engagement_ + rate_ * dt, 0.0, 1.0);
  if (std::abs(target - engagement_) < 1e-12 && std::abs(rate_) <= dv) {
    engagement_ = target;
    rate_ = 0.0;
  }

  if (mode_ == MotionMode::kHoming && homed_s_ < params_.home_time_s &&
      reason_ != ParkReason::kShutdown)
    return engagement_;
  if (reason_ != ParkReason::kNone)
    mode_ = engagement_ == 0.0 && rate_ == 0.0 ? MotionMode::kParked : MotionMode::kEasing;
  else
    mode_ = engagement_ == 1.0 ? MotionMode::kCueing : MotionMode::kEngaging;
  return engagement_;
}

}  // namespace sortie::motion

// What keeps a motion platform safe: whether the cue may drive it now, and how much of
// it. The supervisor turns the loop's conditions (a live snapshot stream, a running
// session, the aircraft neither crashed nor frozen, no emergency stop, the device
// working) into an engagement from 0 (neutral) to 1 (the full cue) that moves at a
// limited rate and acceleration: at start the platform holds neutral while it homes and
// then eases the cue in; when anything is wrong it eases to neutral and stays there
// until all is well again. The pose sent is the cue scaled by the engagement toward
// neutral (platform_pose.h Scaled), so the platform never jumps. Plain value, no
// clocks (the caller passes the step); one thread at a time.
#pragma once

#include <cstdint>

namespace sortie::motion {

enum class MotionMode : std::uint8_t {
  kHoming,    // at start: neutral held while the controller homes
  kEngaging,  // the cue easing in
  kCueing,    // the full cue
  kEasing,    // something is wrong: easing to neutral
  kParked,    // at neutral, waiting for all to be well (or for ever, after an e-stop)
};
const char* ToString(MotionMode mode);

// Why the platform is (going) to neutral; the first that holds, in this order.
enum class ParkReason : std::uint8_t {
  kNone,
  kShutdown,           // the program is stopping
  kEmergencyStop,      // latched until released
  kDeviceError,        // the output is broken
  kConnectionLost,     // no connection to the server
  kNotFollowing,       // the aircraft to follow is not (yet) in the session
  kSnapshotsMissing,   // none for longer than the limit
  kSessionNotRunning,  // created, paused or ended
  kCrashed,            // the aircraft crashed (until it respawns)
  kFrozen,             // the instructor froze it
};
const char* ToString(ParkReason reason);

struct SupervisorParams {
  double home_time_s = 2.0;         // neutral held at start
  double engage_time_s = 3.0;       // 0 to 1 at the engage rate
  double ease_time_s = 1.5;         // 1 to 0 at the ease rate
  double max_accel_per_s2 = 4.0;    // of the engagement: no step in its rate
  double missing_snapshot_s = 0.2;  // a stream silent this long counts as lost
};

struct SupervisorInput {
  bool shutdown = false;
  bool emergency_stop = false;
  bool device_ok = true;
  bool connected = false;
  bool following = false;
  double snapshot_age_s = 1e9;  // since the newest snapshot of the followed aircraft arrived
  bool session_running = false;
  bool crashed = false;
  bool frozen = false;
};

class MotionSupervisor {
 public:
  explicit MotionSupervisor(const SupervisorParams& params) : params_(params) {}

  // Advances by dt_s (clamped to 0..0.1 s) and returns the engagement, 0..1.
  double Update(const SupervisorInput& input, double dt_s);

  double Engagement() const { return engagement_; }
  MotionMode Mode() const { return mode_; }
  ParkReason Reason() const { return reason_; }
  // True once the platform is at neutral and will stay there (parked), e.g. to know
  // when a shutdown may close the output.
  bool AtNeutral() const { return engagement_ == 0.0 && rate_ == 0.0; }
  // A latched emergency stop ends only here.
  void ReleaseEmergencyStop() { estop_latched_ = false; }

 private:
  static ParkReason ReasonOf(const SupervisorInput& input, double missing_snapshot_s,
                             bool estop_latched);

  SupervisorParams params_;
  MotionMode mode_ = MotionMode::kHoming;
  ParkReason reason_ = ParkReason::kNone;
  double engagement_ = 0.0;
  double rate_ = 0.0;  // of the engagement, per second
  double homed_s_ = 0.0;
  bool estop_latched_ = false;
};

}  // namespace sortie::motion

// The motion platform's update loop, on its own thread: at its rate (and at once when a
// new snapshot of the followed aircraft arrives, up to max_rate_hz) it takes the feed's
// newest sample, flies it on with its rates and angular acceleration for the time since
// it arrived (at most max_extrapolation), runs the washout and effects at their fixed
// 1 ms step up to now, lets the supervisor decide how much of the cue may go out, scales
// an unreachable pose back toward neutral, limits each actuator's travel, speed and
// acceleration, and writes the command to the sink. It never waits on the network: the
// feed hands samples over under a mutex held for a copy.
//
// Owns the sink; the feed outlives the loop. Start, EmergencyStop, Shutdown and the
// accessors may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <expected>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "client/link/histogram.h"
#include "client/motion/command_sink.h"
#include "client/motion/motion_feed.h"
#include "client/motion/platform_config.h"
#include "shared/common/error.h"
#include "shared/motion/actuator_limiter.h"
#include "shared/motion/motion_effects.h"
#include "shared/motion/motion_supervisor.h"
#include "shared/motion/washout.h"

namespace sortie::motion {

// One update as written (for tests, benchmarks and logs).
struct WrittenFrame {
  SinkFrame frame;
  bool written = false;     // the sink took it
  bool new_sample = false;  // the first frame from this sample
  std::uint64_t sample_serial = 0;
  std::uint32_t last_input_sequence = 0;  // of the sample's aircraft (latency figures)
  double sample_arrival_s = 0.0;          // steady clock
  double written_s = 0.0;                 // steady clock, after the sink returned
  MotionMode mode = MotionMode::kHoming;
  ParkReason reason = ParkReason::kNone;
  double engagement = 0.0;
};

struct MotionLoopStats {
  std::uint64_t updates = 0;
  std::uint64_t frames_written = 0;
  std::uint64_t write_failures = 0;  // dropped or broken writes
  std::uint64_t reopen_attempts = 0;
  std::uint64_t scaled_back = 0;          // poses that were out of reach and scaled back
  link::Histogram arrival_to_written_us;  // a sample's arrival to its first command written
  link::Histogram update_interval_us;
};

class MotionLoop {
 public:
  // `on_written` (may be empty) is called on the loop's thread after every update.
  MotionLoop(const MotionConfig& config, MotionFeed& feed, std::unique_ptr<CommandSink> sink,
             std::function<void(const WrittenFrame&)> on_written = {});
  ~MotionLoop();  // Shutdown() and join
  MotionLoop(const MotionLoop&) = delete;
  MotionLoop& operator=(const MotionLoop&) = delete;

  // Opens the sink (an error names the device) and starts the thread. A sink that
  // cannot be opened is an error here, before the loop starts. Pre: not started.
  std::expected<void, Error> Start();
  // Latched until released; the platform eases to neutral and stays there.
  void EmergencyStop(bool on);
  // Eases the platform to neutral, closes the sink (its stop string) and ends the thread;
  // returns once it has, or after the ease time plus a second.
  void Shutdown();
  bool Running() const { return running_; }

  MotionMode Mode() const { return mode_; }
  ParkReason Reason() const { return reason_; }
  MotionLoopStats Stats() const;
  const std::string& SinkName() const { return sink_->Name(); }

 private:
  void Run();
  // One update at steady time now_s.
  void Update(double now_s);
  // The actuators at rest at neutral (the limiter settles there exactly).
  bool ActuatorsAtNeutral() const;

  const MotionConfig config_;
  MotionFeed& feed_;
  std::unique_ptr<CommandSink> sink_;
  std::function<void(const WrittenFrame&)> on_written_;
  std::thread thread_;
  std::atomic<bool> running_ = false;
  std::atomic<bool> shutdown_ = false;
  std::atomic<bool> estop_ = false;
  std::atomic<bool> estop_release_ = false;
  std::atomic<MotionMode> mode_ = MotionMode::kHoming;
  std::atomic<ParkReason> reason_ = ParkReason::kNone;
  mutable std::mutex stats_mutex_;
  MotionLoopStats stats_;  // guarded by stats_mutex_

  // The loop thread's own.
  Washout washout_;
  MotionEffects effects_;
  MotionSupervisor supervisor_;
  std::optional<ActuatorLimiter> limiter_;
  ActuatorCommand neutral_;
  double start_s_ = 0.0;
  double filter_s_ = 0.0;  // the washout's time: a whole number of steps
  double last_update_s_ = 0.0;
  double last_reopen_s_ = -1e9;
  std::uint64_t last_serial_written_ = 0;
  PlatformPose cue_;
};

}  // namespace sortie::motion

#include "client/motion/motion_loop.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "shared/motion/platform_kinematics.h"
#include "shared/vehicle/registry.h"

namespace sortie::motion {
namespace {

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::chrono::steady_clock::time_point AtS(double s) {
  return std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(s)));
}

// The washout runs at most this far behind: after a longer gap (a stalled thread) it
// skips ahead rather than replaying it.
constexpr int kMaxCatchUpSteps = 200;
// A broken output is tried again this often.
constexpr double kReopenIntervalS = 1.0;
// The range of angle of attack over which the buffet grows, from the type's stall
// warning to full: the C172's warning at 0.22 rad and its lift's maximum at 0.28 rad.
constexpr double kBuffetRiseRad = 0.06;

std::uint64_t SeedOf(const MotionConfig& config) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the file name: a fixed, per-platform seed
  for (char c : config.file) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

}  // namespace

MotionLoop::MotionLoop(const MotionConfig& config, MotionFeed& feed,
                       std::unique_ptr<CommandSink> sink,
                       std::function<void(const WrittenFrame&)> on_written)
    : config_(config),
      feed_(feed),
      sink_(std::move(sink)),
      on_written_(std::move(on_written)),
      washout_(config.washout),
      effects_(config.effects, SeedOf(config)),
      supervisor_(config.safety) {
  // Validate() has passed (the configuration reader calls it), so neutral solves.
  neutral_ = Solve(config_.geometry, PlatformPose{}).value_or(ActuatorCommand{});
  limiter_.emplace(LimitsOf(config_.geometry), neutral_);
}

MotionLoop::~MotionLoop() { Shutdown(); }

std::expected<void, Error> MotionLoop::Start() {
  if (auto opened = sink_->Open(); !opened) return std::unexpected(opened.error());
  running_ = true;
  thread_ = std::thread([this] {
    // One catch-all: whatever fails, the sink is closed with the platform's stop string.
    try {
      Run();
    } catch (const std::exception& e) {
      spdlog::error("motion loop failed: {}; closing {}", e.what(), sink_->Name());
    }
    if (auto closed = sink_->Close(); !closed) spdlog::warn("motion: {}", closed.error().message);
    running_ = false;
  });
  return {};
}

void MotionLoop::EmergencyStop(bool on) {
  if (on) {
    estop_ = true;
  } else {
    estop_ = false;
    estop_release_ = true;
  }
}

void MotionLoop::Shutdown() {
  shutdown_ = true;
  feed_.Wake();
  if (thread_.joinable()) thread_.join();
}

bool MotionLoop::ActuatorsAtNeutral() const {
  for (std::size_t i = 0; i < neutral_.count; ++i)
    if (limiter_->command().value[i] != neutral_.value[i] || limiter_->velocity()[i] != 0.0)
      return false;
  return true;
}

MotionLoopStats MotionLoop::Stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void MotionLoop::Run() {
  const double period_s = 1.0 / config_.loop.rate_hz;
  const double min_interval_s = 1.0 / config_.loop.max_rate_hz;
  start_s_ = NowS();
  filter_s_ = start_s_;
  last_update_s_ = start_s_;
  // The time shutdown may take: the ease to neutral, then a second.
  double shutdown_deadline_s = 0.0;
  std::uint64_t seen_serial = 0;
  double next_s = start_s_;
  while (true) {
    feed_.WaitForNewer(seen_serial, AtS(next_s));
    double now = NowS();
    // Snapshots faster than max_rate_hz: wait out the minimum interval.
    if (now - last_update_s_ < min_interval_s && now < next_s) {
      std::this_thread::sleep_until(AtS(last_update_s_ + min_interval_s));
      now = NowS();
    }
    seen_serial = feed_.Latest().serial;
    Update(now);
    // The period restarts at every update: phase-locked to the snapshots when they come
    // faster than the loop's own rate.
    next_s = now + period_s;
    if (shutdown_) {
      if (shutdown_deadline_s == 0.0) shutdown_deadline_s = now + config_.safety.ease_time_s + 1.0;
      if ((supervisor_.AtNeutral() && ActuatorsAtNeutral()) || now > shutdown_deadline_s) break;
    }
  }
  spdlog::info("motion: at neutral, stopping ({})", ToString(supervisor_.Reason()));
}

void MotionLoop::Update(double now) {
  const MotionSample sample = feed_.Latest();
  const FeedStatus status = feed_.Status();
  const double dt = now - last_update_s_;
  const bool have_sample = sample.serial != 0;
  const double age = have_sample ? now - sample.arrival_s : 1e9;
  const bool stale =
      !status.connected || !status.following || age > config_.safety.missing_snapshot_s;

  // What the aircraft tells the cueing: the eye's specific force and the body rates,
  // flown on from the sample; at rest (1 g, no rates) when the sample is stale.
  const wire::EntitySample& e = sample.entity;
  math::Vec3 eye = math::Vec3::Zero();
  double stall_warning_rad = 0.0;
  if (const auto type = vehicle::FindVehicleByWireType(sample.aircraft_type)) {
    const auto& info = vehicle::InfoOf(*type);
    eye = math::Vec3(info.eye_body_m[0], info.eye_body_m[1], info.eye_body_m[2]);
    stall_warning_rad = info.stall_warning_alpha_rad;
  }
  EffectsInput effects_in;
  if (!stale) {
    const math::Vec3 air_body =
        e.q_ned_from_body.conjugate() * (e.velocity_ned_mps - sample.wind_ned_mps);
    const double alpha = std::atan2(air_body.z(), air_body.x());
    if (e.flags & wire::kFlagStalled)
      effects_in.buffet_intensity = 1.0;
    else if (stall_warning_rad > 0.0 && air_body.x() > 1.0)
      effects_in.buffet_intensity =
          std::clamp((alpha - stall_warning_rad) / kBuffetRiseRad, 0.0, 1.0);
    effects_in.firing = now - sample.last_fired_s < 0.15;  // rounds fired within a few snapshots
    effects_in.on_ground = (e.flags & wire::kFlagOnGround) != 0;
    effects_in.ground_speed_mps = std::hypot(e.velocity_ned_mps.x(), e.velocity_ned_mps.y());
    effects_in.sink_rate_mps = sample.touchdown_sink_mps;
    effects_in.turbulence_sigma_mps = sample.turbulence_sigma_mps;
  }

  // The washout and effects at their own step, up to now.
  int steps = static_cast<int>(std::floor((now - filter_s_) / kWashoutStepS));
  if (steps > kMaxCatchUpSteps) {
    filter_s_ += (steps - kMaxCatchUpSteps) * kWashoutStepS;
    steps = kMaxCatchUpSteps;
  }
  for (int k = 0; k < steps; ++k) {
    filter_s_ += kWashoutStepS;
    WashoutInput in;
    if (!stale) {
      const double ahead =
          std::clamp(filter_s_ - sample.arrival_s, 0.0, config_.loop.max_extrapolation_s);
      const math::Vec3 omega = e.omega_body_radps + e.angular_accel_body_radps2 * ahead;
      in.specific_force_body_mps2 =
          SpecificForceAtPoint(e.specific_force_body_mps2, omega, e.angular_accel_body_radps2, eye);
      in.omega_body_radps = omega;
    }
    const PlatformPose& pose = washout_.Step(in).pose;
    const PlatformPose offset = effects_.Step(effects_in);
    cue_.position_m = pose.position_m + offset.position_m;
    cue_.roll_rad = pose.roll_rad + offset.roll_rad;
    cue_.pitch_rad = pose.pitch_rad + offset.pitch_rad;
    cue_.yaw_rad = pose.yaw_rad + offset.yaw_rad;
  }

  // How much of the cue may go out.
  if (estop_release_.exchange(false)) supervisor_.ReleaseEmergencyStop();
  SupervisorInput safety;
  safety.shutdown = shutdown_;
  safety.emergency_stop = estop_;
  safety.device_ok = !sink_->Broken();
  safety.connected = status.connected;
  safety.following = status.following;
  safety.snapshot_age_s = age;
  safety.session_running = status.session_running;
  safety.crashed = status.crashed;
  safety.frozen = (e.flags & wire::kFlagFrozen) != 0;
  const ParkReason reason_before = supervisor_.Reason();
  const double engagement = supervisor_.Update(safety, dt);
  if (supervisor_.Reason() != reason_before) {
    if (supervisor_.Reason() == ParkReason::kNone)
      spdlog::info("motion: cueing");
    else
      spdlog::warn("motion: to neutral: {}", ToString(supervisor_.Reason()));
  }
  mode_ = supervisor_.Mode();
  reason_ = supervisor_.Reason();

  // The pose within reach, the actuators within their limits.
  WrittenFrame out;
  out.frame.time_s = now - start_s_;
  out.frame.commanded = cue_;
  const PlatformPose wanted = Scaled(cue_, engagement);
  const PlatformPose reachable = ReachablePose(config_.geometry, wanted);
  const bool scaled_back =
      reachable.position_m != wanted.position_m || reachable.roll_rad != wanted.roll_rad ||
      reachable.pitch_rad != wanted.pitch_rad || reachable.yaw_rad != wanted.yaw_rad;
  const ActuatorCommand target = Solve(config_.geometry, reachable).value_or(neutral_);
  out.frame.sent = ActualPose(config_.geometry, reachable);
  out.frame.actuators = limiter_->Step(target, dt);
  const auto limits = LimitsOf(config_.geometry);
  for (std::size_t i = 0; i < limits.size(); ++i)
    out.frame.range[i] = ActuatorRange{limits[i].min, limits[i].max};

  // Out to the platform; a broken output is retried now and then.
  if (sink_->Broken() && now - last_reopen_s_ > kReopenIntervalS) {
    last_reopen_s_ = now;
    std::lock_guard lock(stats_mutex_);
    ++stats_.reopen_attempts;
    if (auto reopened = sink_->Reopen(); reopened)
      spdlog::info("motion: {} is back", sink_->Name());
  }
  if (sink_->IsOpen() && !sink_->Broken()) {
    auto written = sink_->Write(out.frame);
    out.written = written.has_value();
    if (!written && sink_->Broken()) spdlog::error("motion: {}", written.error().message);
  }
  out.written_s = NowS();
  out.new_sample = have_sample && sample.serial != last_serial_written_ && out.written;
  out.sample_serial = sample.serial;
  out.last_input_sequence = e.last_input_sequence;
  out.sample_arrival_s = sample.arrival_s;
  out.mode = supervisor_.Mode();
  out.reason = supervisor_.Reason();
  out.engagement = engagement;
  {
    std::lock_guard lock(stats_mutex_);
    ++stats_.updates;
    if (out.written)
      ++stats_.frames_written;
    else
      ++stats_.write_failures;
    if (scaled_back) ++stats_.scaled_back;
    if (out.new_sample)
      stats_.arrival_to_written_us.Add(std::llround((out.written_s - sample.arrival_s) * 1e6));
    if (stats_.updates > 1) stats_.update_interval_us.Add(std::llround(dt * 1e6));
  }
  if (out.new_sample) last_serial_written_ = sample.serial;
  last_update_s_ = now;
  if (on_written_) on_written_(out);
}

}  // namespace sortie::motion

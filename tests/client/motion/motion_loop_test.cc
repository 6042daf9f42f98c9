// The motion loop against a feed driven by the test (no network): it homes at neutral,
// eases the cue in, and never moves an actuator faster than its limits; it goes to
// neutral when snapshots stop for 200 ms, when the session pauses, on an emergency stop,
// when the aircraft crashes, and comes back when all is well; absurd and malformed
// samples never take a command outside the limits. The real CSV sink records the run.
// Waits are bounded (the loop runs on its own clock; a bound only ends a broken test).
#include "client/motion/motion_loop.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "client/motion/csv_sink.h"
#include "shared/motion/platform_kinematics.h"
#include "shared/wire/entity_codec.h"
#include "tests/support/motion_platforms.h"

namespace sortie::motion {
namespace {

using namespace std::chrono_literals;

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const std::string kPlatform = std::string(testing::k3RpsPlatformTable) + R"([safety]
home_time_s = 0.3
engage_time_s = 0.5
ease_time_s = 0.5
[loop]
rate_hz = 500
[output]
kind = "csv"
path = "@CSV@"
)";

// A C172 in a steady, rolling, climbing turn: something for every channel.
wire::EntitySample Turning(std::uint32_t rounds_fired = 0) {
  wire::EntitySample s;
  s.entity_id = 7;
  s.position_ned_m = math::Vec3(0.0, 0.0, -600.0);
  s.velocity_ned_mps = math::Vec3(50.0, 0.0, -2.0);
  s.omega_body_radps = math::Vec3(0.2, 0.05, 0.1);
  s.specific_force_body_mps2 = math::Vec3(1.5, 0.5, -14.0);
  s.angular_accel_body_radps2 = math::Vec3(0.1, 0.0, 0.0);
  s.throttle = 0.8;
  s.rounds_fired = rounds_fired;
  return s;
}

class MotionLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("motion-loop-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    std::string text = kPlatform;
    text.replace(text.find("@CSV@"), 5, (dir_ / "run.csv").string());
    auto config = ParseMotionConfig(text, "test-platform.toml");
    ASSERT_TRUE(config) << config.error().message;
    config_ = *config;
    neutral_ = *Solve(config_.geometry, PlatformPose{});
    v1::Joined joined;
    joined.set_entity_id(7);
    joined.mutable_session()->set_session_id(1);
    joined.mutable_session()->set_state(v1::SESSION_STATE_RUNNING);
    auto* info = joined.mutable_session()->add_entities();
    info->set_entity_id(7);
    info->set_kind(v1::ENTITY_KIND_AIRCRAFT);
    info->set_aircraft_type(v1::AIRCRAFT_TYPE_C172);
    info->set_callsign("CUB");
    feed_.OnJoined(joined, NowS());
    loop_.emplace(config_, feed_, MakeSink(config_.output), [this](const WrittenFrame& f) {
      std::lock_guard lock(mutex_);
      frames_.push_back(f);
    });
    ASSERT_TRUE(loop_->Start());
  }
  void TearDown() override {
    StopFeeding();
    if (loop_) loop_->Shutdown();
  }

  // Snapshots at 100 Hz from a thread of their own, of whatever Sample() says.
  void StartFeeding() {
    feeding_ = true;
    feeder_ = std::thread([this] {
      std::uint64_t tick = 0;
      while (feeding_) {
        v1::Snapshot snapshot;
        snapshot.set_tick(tick += 10);
        snapshot.set_state(paused_ ? v1::SESSION_STATE_PAUSED : v1::SESSION_STATE_RUNNING);
        if (corrupt_) {
          auto* e = snapshot.add_entities();
          e->set_entity_id(7);
          e->add_attitude(1);  // one component of four: malformed
        } else {
          wire::EncodeEntity(sample_(), *snapshot.add_entities());
        }
        feed_.OnSnapshot(snapshot, NowS());
        std::this_thread::sleep_for(10ms);
      }
    });
  }
  void StopFeeding() {
    feeding_ = false;
    if (feeder_.joinable()) feeder_.join();
  }

  // Waits (bounded) until the loop's newest frame satisfies `done`.
  template <class Done>
  bool WaitFor(Done done, std::chrono::milliseconds bound = 20s) {
    const auto until = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard lock(mutex_);
        if (!frames_.empty() && done(frames_.back())) return true;
      }
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  bool AtNeutral(const WrittenFrame& f) const {
    for (std::size_t i = 0; i < neutral_.count; ++i)
      if (std::abs(f.frame.actuators.value[i] - neutral_.value[i]) > 1e-9) return false;
    return true;
  }
  std::vector<WrittenFrame> Frames() {
    std::lock_guard lock(mutex_);
    return frames_;
  }

  // Every pair of frames: within range, speed and acceleration (rounding aside).
  void ExpectWithinLimits(const std::vector<WrittenFrame>& frames) {
    const auto limits = LimitsOf(config_.geometry);
    for (std::size_t k = 2; k < frames.size(); ++k) {
      const double dt1 = frames[k].frame.time_s - frames[k - 1].frame.time_s;
      const double dt0 = frames[k - 1].frame.time_s - frames[k - 2].frame.time_s;
      if (dt1 <= 0.0 || dt0 <= 0.0) continue;
      for (std::size_t i = 0; i < limits.size(); ++i) {
        const double x2 = frames[k].frame.actuators.value[i],
                     x1 = frames[k - 1].frame.actuators.value[i],
                     x0 = frames[k - 2].frame.actuators.value[i];
        ASSERT_TRUE(std::isfinite(x2));
        ASSERT_GE(x2, limits[i].min - 1e-12);
        ASSERT_LE(x2, limits[i].max + 1e-12);
        const double v1 = (x2 - x1) / dt1, v0 = (x1 - x0) / dt0;
        ASSERT_LE(std::abs(v1), limits[i].max_speed * (1 + 1e-6) + 1e-9) << "frame " << k;
        // The limiter bounds the change of velocity per step by accel * dt of that step.
        ASSERT_LE(std::abs(v1 - v0), limits[i].max_accel * dt1 * (1 + 1e-6) + 1e-9)
            << "frame " << k;
      }
    }
  }

  std::filesystem::path dir_;
  MotionConfig config_;
  ActuatorCommand neutral_;
  MotionFeed feed_{FollowTarget{.own = true, .callsign = ""}};
  std::optional<MotionLoop> loop_;
  std::mutex mutex_;
  std::vector<WrittenFrame> frames_;
  std::function<wire::EntitySample()> sample_ = [] { return Turning(); };
  std::atomic<bool> feeding_ = false, paused_ = false, corrupt_ = false;
  std::thread feeder_;
};

TEST_F(MotionLoopTest, HomesAtNeutralThenEasesTheCueInWithinTheActuatorLimits) {
  StartFeeding();
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  ASSERT_TRUE(WaitFor([&](const WrittenFrame& f) { return f.frame.time_s > 2.0; }));
  const auto frames = Frames();
  // Homing: neutral for the home time.
  for (const WrittenFrame& f : frames)
    if (f.frame.time_s < config_.safety.home_time_s * 0.9) {
      ASSERT_TRUE(AtNeutral(f)) << f.frame.time_s;
    }
  EXPECT_FALSE(AtNeutral(frames.back()));  // a turning aircraft moves the platform
  ExpectWithinLimits(frames);
  // Each new snapshot went out at once (the loop wakes for it), not at the next period.
  const auto stats = loop_->Stats();
  EXPECT_GT(stats.arrival_to_written_us.Count(), 50u);
}

TEST_F(MotionLoopTest, MissingSnapshotsPauseCrashAndEmergencyStopEachGoToNeutralAndBack) {
  StartFeeding();
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  // Snapshots stop: after 200 ms the platform eases to neutral and parks.
  StopFeeding();
  ASSERT_TRUE(WaitFor(
      [&](const WrittenFrame& f) { return f.mode == MotionMode::kParked && AtNeutral(f); }));
  EXPECT_EQ(loop_->Reason(), ParkReason::kSnapshotsMissing);
  StartFeeding();
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  // The session pauses.
  paused_ = true;
  ASSERT_TRUE(WaitFor(
      [&](const WrittenFrame& f) { return f.mode == MotionMode::kParked && AtNeutral(f); }));
  EXPECT_EQ(loop_->Reason(), ParkReason::kSessionNotRunning);
  paused_ = false;
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  // Emergency stop: latched until released.
  loop_->EmergencyStop(true);
  ASSERT_TRUE(WaitFor(
      [&](const WrittenFrame& f) { return f.mode == MotionMode::kParked && AtNeutral(f); }));
  EXPECT_EQ(loop_->Reason(), ParkReason::kEmergencyStop);
  loop_->EmergencyStop(false);
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  // The aircraft crashes, then respawns.
  v1::EventBatch crash;
  auto* e = crash.add_events();
  e->set_type(v1::EVENT_TYPE_CRASHED);
  e->set_entity_id(7);
  feed_.OnEvents(crash);
  ASSERT_TRUE(WaitFor(
      [&](const WrittenFrame& f) { return f.mode == MotionMode::kParked && AtNeutral(f); }));
  EXPECT_EQ(loop_->Reason(), ParkReason::kCrashed);
  e->set_type(v1::EVENT_TYPE_RESPAWNED);
  feed_.OnEvents(crash);
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  // The connection is lost.
  feed_.OnConnectionLost("test: server gone");
  ASSERT_TRUE(WaitFor(
      [&](const WrittenFrame& f) { return f.mode == MotionMode::kParked && AtNeutral(f); }));
  EXPECT_EQ(loop_->Reason(), ParkReason::kConnectionLost);
  StopFeeding();
  ExpectWithinLimits(Frames());
}

TEST_F(MotionLoopTest, AbsurdAndMalformedSamplesNeverTakeACommandOutsideTheLimits) {
  // The largest values the wire can carry, changing sign every snapshot, then malformed
  // entities: the loop stays within every limit and the malformed ones are counted.
  std::atomic<int> n = 0;
  sample_ = [&n] {
    wire::EntitySample s = Turning();
    const double sign = (n++ % 2) ? 1.0 : -1.0;
    s.specific_force_body_mps2 = math::Vec3::Constant(sign * 2e6);
    s.omega_body_radps = math::Vec3::Constant(-sign * 2e6);
    s.angular_accel_body_radps2 = math::Vec3::Constant(sign * 2e6);
    s.flags = wire::kFlagStalled | wire::kFlagOnGround;
    s.rounds_fired = static_cast<std::uint32_t>(n.load());
    return s;
  };
  StartFeeding();
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.frame.time_s > 1.5; }));
  corrupt_ = true;
  ASSERT_TRUE(WaitFor(
      [&](const WrittenFrame& f) { return f.mode == MotionMode::kParked && AtNeutral(f); }));
  EXPECT_GT(feed_.MalformedSamples(), 0u);
  StopFeeding();
  const auto frames = Frames();
  ExpectWithinLimits(frames);
  for (const WrittenFrame& f : frames) ASSERT_TRUE(IsFinite(f.frame.sent));
}

// A serial controller that vanishes mid-run (its pseudo-terminal's master closed): the
// output reports broken, the loop parks for a device error, keeps updating and tries to
// reopen it every second, and never stops.
TEST(MotionLoopDeviceTest, AVanishedSerialDeviceParksTheLoopWhichKeepsTryingIt) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  auto config =
      ParseMotionConfig(std::string(testing::k3RpsPlatformTable) +
                            "[safety]\nhome_time_s = 0.1\n[output]\nkind = \"serial\"\nformat = "
                            "\"smc3\"\ndevice = \"" +
                            std::string(name) + "\"\n",
                        "serial-platform.toml");
  ASSERT_TRUE(config) << config.error().message;
  MotionFeed feed(FollowTarget{.own = true, .callsign = ""});
  MotionLoop loop(*config, feed, MakeSink(config->output));
  ASSERT_TRUE(loop.Start());
  // Frames arrive on the master.
  char buffer[256];
  bool read_some = false;
  for (int i = 0; i < 2000 && !read_some; ++i) {
    read_some = ::read(master, buffer, sizeof buffer) > 0;
    if (!read_some) std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(read_some);
  ::close(master);
  ::close(slave);
  bool parked = false;
  for (int i = 0; i < 2000 && !parked; ++i) {
    parked = loop.Reason() == ParkReason::kDeviceError && loop.Stats().reopen_attempts > 0;
    if (!parked) std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(parked) << ToString(loop.Reason());
  EXPECT_TRUE(loop.Running());
  const auto before = loop.Stats().updates;
  std::this_thread::sleep_for(100ms);
  EXPECT_GT(loop.Stats().updates, before);  // still updating
  loop.Shutdown();
  EXPECT_FALSE(loop.Running());
}

TEST_F(MotionLoopTest, ShutdownEasesToNeutralAndTheCsvHoldsTheRun) {
  StartFeeding();
  ASSERT_TRUE(WaitFor([](const WrittenFrame& f) { return f.mode == MotionMode::kCueing; }));
  StopFeeding();
  loop_->Shutdown();
  const auto frames = Frames();
  ASSERT_FALSE(frames.empty());
  EXPECT_TRUE(AtNeutral(frames.back()));
  EXPECT_EQ(frames.back().reason, ParkReason::kShutdown);
  // One CSV row per frame written, plus the header.
  std::ifstream csv(dir_ / "run.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  std::size_t written = 0;
  for (const WrittenFrame& f : frames) written += f.written;
  EXPECT_EQ(rows, written + 1);
}

}  // namespace
}  // namespace sortie::motion

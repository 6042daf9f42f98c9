// sortie-motion end to end against the real sortie-server with a bot flying: it follows
// the bot's aircraft and writes SMC3 frames into a pseudo-terminal at its rate (read back
// and decoded here); a stopped server (SIGSTOP) takes the platform to neutral within the
// missing-snapshot limit and the ease time, and it cues again when the server continues;
// a killed server leaves it at neutral, still running; SIGTERM stops it at neutral with
// exit code 0. A missing serial device and a bad platform file are clear errors with
// their exit codes. Every wait is bounded.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "tests/support/motion_platforms.h"
#include "tests/support/running_session.h"
#include "tests/support/server_process.h"

namespace sortie::motion {
namespace {

using namespace std::chrono_literals;
using sortie::testing::ChildProcess;
using sortie::testing::ServerProcess;

// The SMC3 frames of a pseudo-terminal's master side: "[A hi lo]" "[B hi lo]" "[C hi lo]",
// 10 bits big-endian, decoded independently of the sink that wrote them.
class Smc3Reader {
 public:
  explicit Smc3Reader(int master) : master_(master) {
    thread_ = std::thread([this] {
      std::vector<unsigned char> buffer;
      while (!stop_) {
        unsigned char chunk[512];
        const ssize_t n = ::read(master_, chunk, sizeof chunk);
        if (n <= 0) {
          std::this_thread::sleep_for(2ms);
          continue;
        }
        buffer.insert(buffer.end(), chunk, chunk + n);
        std::size_t i = 0;
        while (i + 5 <= buffer.size()) {
          if (buffer[i] != '[' || buffer[i + 4] != ']' || buffer[i + 1] < 'A' ||
              buffer[i + 1] > 'C') {
            ++i;  // resynchronise
            continue;
          }
          const int axis = buffer[i + 1] - 'A';
          const int value = (buffer[i + 2] << 8) | buffer[i + 3];
          std::lock_guard lock(mutex_);
          current_[axis] = value;
          if (axis == 2) {
            frames_.push_back(current_);
            times_.push_back(std::chrono::steady_clock::now());
          }
          i += 5;
        }
        buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(i));
      }
    });
  }
  ~Smc3Reader() {
    stop_ = true;
    thread_.join();
  }
  std::size_t Count() {
    std::lock_guard lock(mutex_);
    return frames_.size();
  }
  std::array<int, 3> Last() {
    std::lock_guard lock(mutex_);
    return frames_.empty() ? std::array<int, 3>{-1, -1, -1} : frames_.back();
  }
  std::array<int, 3> First() {
    std::lock_guard lock(mutex_);
    return frames_.empty() ? std::array<int, 3>{-1, -1, -1} : frames_.front();
  }
  // Frames received within the last `window`.
  std::size_t CountSince(std::chrono::steady_clock::time_point since) {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (auto t : times_) n += t >= since;
    return n;
  }

 private:
  int master_;
  std::atomic<bool> stop_ = false;
  std::mutex mutex_;
  std::array<int, 3> current_{};
  std::vector<std::array<int, 3>> frames_;
  std::vector<std::chrono::steady_clock::time_point> times_;
  std::thread thread_;
};

const std::string kPlatform = std::string(testing::k3RpsPlatformTable) + R"([washout]
rotation_gain = [1.0, 1.0, 1.0]
[safety]
home_time_s = 0.5
engage_time_s = 1.0
ease_time_s = 0.8
[output]
kind = "serial"
format = "smc3"
device = "@DEVICE@"
)";

class SortieMotionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "motion-test");
    auto server = ServerProcess::Start({SORTIE_SERVER_PATH, dir_, "", {}});
    ASSERT_TRUE(server) << server.error();
    server_.emplace(std::move(*server));
    v1::CreateSession create;
    create.set_name("motion");
    create.set_join_code("2468");
    create.set_spawn_altitude_m(800.0);
    create.set_snapshot_rate_hz(100);
    auto session = sortie::testing::StartRunningSession(*server_, create);
    ASSERT_TRUE(session) << session.error();
    session_ = *session;
    // A bot flying random manoeuvres: something to cue.
    auto bot = ChildProcess::Start(
        {SORTIE_BOT_PATH, "--server", server_->Address(), "--session", std::to_string(session_),
         "--join-code", "2468", "--token", server_->Token(), "--count", "1", "--seconds", "60",
         "--pattern", "random"},
        dir_);
    ASSERT_TRUE(bot) << bot.error();
    bot_.emplace(std::move(*bot));
    // The pseudo-terminal the "controller" listens on.
    char name[128];
    ASSERT_EQ(::openpty(&master_, &slave_, name, nullptr, nullptr), 0);
    slave_name_ = name;
    termios raw{};
    ::tcgetattr(master_, &raw);
    ::cfmakeraw(&raw);
    ::tcsetattr(master_, TCSANOW, &raw);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  void TearDown() override {
    if (server_ && server_->Running()) {
      ::kill(server_->Pid(), SIGCONT);
      (void)server_->Stop();
    }
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
  }

  std::string PlatformFile(const std::string& device) const {
    std::string text = kPlatform;
    text.replace(text.find("@DEVICE@"), 8, device);
    const auto path = dir_ / "platform.toml";
    std::ofstream(path) << text;
    return path.string();
  }
  std::vector<std::string> Motion(const std::string& platform) const {
    return {SORTIE_MOTION_PATH,
            "--server",
            server_->Address(),
            "--session",
            std::to_string(session_),
            "--join-code",
            "2468",
            "--follow",
            "BOT-1",
            "--platform",
            platform,
            "--seconds",
            "90",
            "--status-every",
            "1"};
  }

  template <class Done>
  static bool WaitFor(Done done, std::chrono::milliseconds bound) {
    const auto until = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < until) {
      if (done()) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  std::filesystem::path dir_;
  std::optional<ServerProcess> server_;
  std::optional<ChildProcess> bot_;
  std::uint32_t session_ = 0;
  int master_ = -1, slave_ = -1;
  std::string slave_name_;
};

TEST_F(SortieMotionTest, FollowsABotParksWhenTheServerStopsOrDiesAndStopsAtNeutral) {
  Smc3Reader reader(master_);
  auto motion = ChildProcess::Start(Motion(PlatformFile(slave_name_)), dir_);
  ASSERT_TRUE(motion) << motion.error();
  // Homing writes neutral first; then the rolling aircraft moves the legs.
  ASSERT_TRUE(WaitFor([&] { return reader.Count() > 20; }, 60s));
  const auto neutral = reader.First();
  ASSERT_TRUE(WaitFor([&] { return reader.Last() != neutral; }, 60s))
      << "the cue never moved the platform";
  // At its rate: 200 Hz by default; a second's frames are far more than a slow machine's
  // worst (an unloaded run writes 200 or more).
  std::this_thread::sleep_for(1s);
  EXPECT_GT(reader.CountSince(std::chrono::steady_clock::now() - 1s), 20u);

  // The server stops: snapshots missing, the platform eases to neutral and holds it,
  // frames still going out.
  ASSERT_EQ(::kill(server_->Pid(), SIGSTOP), 0);
  ASSERT_TRUE(WaitFor([&] { return reader.Last() == neutral; }, 20s))
      << "not at neutral while the server stopped";
  const std::size_t parked = reader.Count();
  std::this_thread::sleep_for(500ms);
  EXPECT_GT(reader.Count(), parked) << "frames keep going out while parked";
  EXPECT_EQ(reader.Last(), neutral);
  // It continues: the cue comes back.
  ASSERT_EQ(::kill(server_->Pid(), SIGCONT), 0);
  ASSERT_TRUE(WaitFor([&] { return reader.Last() != neutral; }, 30s))
      << "no cue after the server continued";

  // The server dies: connection lost, neutral, sortie-motion goes on (retrying).
  ASSERT_EQ(::kill(server_->Pid(), SIGKILL), 0);
  ASSERT_TRUE(WaitFor([&] { return reader.Last() == neutral; }, 20s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(reader.Last(), neutral);

  // SIGTERM: at neutral, exit 0.
  ASSERT_EQ(::kill(motion->Pid(), SIGTERM), 0);
  const auto run = motion->Wait(30s);
  const std::string log = run.out + run.err;
  ASSERT_FALSE(run.timed_out) << log;
  EXPECT_EQ(run.exit_code, 0) << log;
  EXPECT_EQ(reader.Last(), neutral);
  EXPECT_NE(log.find("following BOT-1"), std::string::npos) << log;
  EXPECT_NE(log.find("to neutral: snapshots missing"), std::string::npos) << log;
  EXPECT_NE(log.find("to neutral: no connection to the server"), std::string::npos) << log;
  EXPECT_NE(log.find("stopped at neutral"), std::string::npos) << log;
}

TEST_F(SortieMotionTest, AMissingDeviceAndABadPlatformFileAreClearErrors) {
  const auto missing = sortie::testing::RunProcess(
      Motion(PlatformFile("/dev/no-such-motion-controller")), dir_, 30s);
  EXPECT_EQ(missing.exit_code, 1) << missing.out + missing.err;
  EXPECT_NE((missing.out + missing.err).find("/dev/no-such-motion-controller"), std::string::npos)
      << missing.out + missing.err;
  std::ofstream(dir_ / "bad.toml") << "[platform]\nkind = \"hexapod\"\n";
  const auto bad = sortie::testing::RunProcess(Motion((dir_ / "bad.toml").string()), dir_, 30s);
  EXPECT_EQ(bad.exit_code, 2) << bad.out + bad.err;
  EXPECT_NE((bad.out + bad.err).find("bad.toml:"), std::string::npos) << bad.out + bad.err;
}

}  // namespace
}  // namespace sortie::motion

// The motion platform's latency end to end on loopback, measured as a station sees it:
// a trainee's inputs (250 a second, as a station sends them) -> the real sortie-server's
// tick -> its snapshot (250 Hz) -> an observer's motion feed and loop (as sortie-motion
// runs them) -> the SMC3 command written into a pseudo-terminal. Every input carries a
// sequence number; the server puts the newest applied one in each entity's state, so the
// first command written from a snapshot whose last_input_sequence reaches an input's
// sequence is that input's effect on the platform. Both ends are in this process and
// read the same steady clock. Also: a snapshot's arrival to its command written. Prints
// percentiles; run on demand for docs/PERFORMANCE.md, never by CTest.
//
//   sortie_motion_latency [seconds=30] [snapshot_rate_hz=250]
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

#include "client/link/histogram.h"
#include "client/link/link.h"
#include "client/link/session_link.h"
#include "client/motion/motion_feed.h"
#include "client/motion/motion_loop.h"
#include "client/motion/platform_config.h"
#include "tests/support/motion_platforms.h"
#include "tests/support/running_session.h"
#include "tests/support/server_process.h"

namespace {

using namespace sortie;
using namespace std::chrono_literals;

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Print(const char* what, const link::Histogram& h) {
  std::printf("%-44s n=%6llu  p50 %7.2f ms  p95 %7.2f ms  p99 %7.2f ms  max %7.2f ms\n", what,
              static_cast<unsigned long long>(h.Count()), h.Percentile(0.5) / 1000.0,
              h.Percentile(0.95) / 1000.0, h.Percentile(0.99) / 1000.0,
              static_cast<double>(h.Max()) / 1000.0);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  const int snapshot_rate = argc > 2 ? std::atoi(argv[2]) : 250;
  const auto dir =
      testing::UniqueTestDirectory(std::filesystem::temp_directory_path(), "motion-latency");
  auto server = testing::ServerProcess::Start({SORTIE_SERVER_PATH, dir, "", {}});
  if (!server) {
    std::fprintf(stderr, "sortie_motion_latency: %s\n", server.error().c_str());
    return 1;
  }

  // A running session at the snapshot rate, a trainee flying in it.
  v1::CreateSession create;
  create.set_name("latency");
  create.set_join_code("1357");
  create.set_spawn_altitude_m(1500.0);
  create.set_snapshot_rate_hz(snapshot_rate);
  auto session = testing::StartRunningSession(*server, create);
  if (!session) {
    std::fprintf(stderr, "sortie_motion_latency: %s\n", session.error().c_str());
    return 1;
  }
  boost::asio::io_context io;
  link::Link trainee(io);
  if (!trainee.Connect(server->Host(), server->Port()) ||
      !trainee.Hello({v1::ROLE_TRAINEE, "", "latency", ""}))
    return 1;
  v1::JoinSession join;
  join.set_session_id(*session);
  join.set_join_code("1357");
  join.set_callsign("LAT");
  if (!trainee.JoinSession(join)) return 1;

  // The platform: the example 3-RPS writing SMC3 into a pseudo-terminal, drained here.
  int master = -1, slave = -1;
  char name[128];
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) return 1;
  termios raw{};
  ::tcgetattr(master, &raw);
  ::cfmakeraw(&raw);
  ::tcsetattr(master, TCSANOW, &raw);
  std::string text = std::string(testing::k3RpsPlatformTable) + R"([output]
kind = "serial"
format = "smc3"
device = ")" + std::string(name) +
                     "\"\n";
  auto config = motion::ParseMotionConfig(text, "latency-platform.toml");
  if (!config) {
    std::fprintf(stderr, "sortie_motion_latency: %s\n", config.error().message.c_str());
    return 1;
  }
  std::atomic<bool> draining = true;
  std::thread drain([&] {
    char buffer[4096];
    while (draining)
      if (::read(master, buffer, sizeof buffer) <= 0) std::this_thread::sleep_for(1ms);
  });
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);

  // Inputs sent, by sequence, with their send times; the loop's frames matched to them.
  std::mutex mutex;
  std::deque<std::pair<std::uint32_t, double>> pending;
  link::Histogram input_to_command_us;
  motion::MotionFeed feed(motion::FollowTarget{.own = false, .callsign = "LAT"});
  motion::MotionLoop loop(
      *config, feed, motion::MakeSink(config->output), [&](const motion::WrittenFrame& f) {
        if (!f.written || !f.new_sample) return;
        std::lock_guard lock(mutex);
        while (!pending.empty() && pending.front().first <= f.last_input_sequence) {
          input_to_command_us.Add(std::llround((f.written_s - pending.front().second) * 1e6));
          pending.pop_front();
        }
      });
  if (auto started = loop.Start(); !started) return 1;
  link::SessionLinkOptions observer;
  observer.server = link::Endpoint{server->Host(), server->Port()};
  observer.session_id = *session;
  observer.join_code = "1357";
  observer.observer = true;
  observer.client_name = "latency-motion";
  link::SessionLink motion_link(observer, feed);

  // 250 inputs a second from a steady timer, the stick moving all the time.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  auto next = std::chrono::steady_clock::now();
  double t = 0.0;
  while (std::chrono::steady_clock::now() < end) {
    link::Input input;
    input.stick_roll = 0.3 * std::sin(t);
    input.stick_pitch = 0.1 * std::sin(0.7 * t);
    input.throttle = 0.8;
    const double sent = NowS();
    if (auto seq = trainee.SendInput(input)) {
      std::lock_guard lock(mutex);
      pending.emplace_back(*seq, sent);
      while (pending.size() > 10000) pending.pop_front();
    }
    t += 0.004;
    next += 4ms;
    // The trainee's link runs on this thread: serve it until the next input is due.
    io.run_until(next);
    io.restart();
  }
  loop.Shutdown();
  draining = false;
  drain.join();

  const auto stats = loop.Stats();
  std::printf(
      "motion latency, %.0f s, snapshots at %d Hz, loop at %.0f Hz, SMC3 into a pseudo-terminal\n",
      seconds, snapshot_rate, config->loop.rate_hz);
  Print("input sent -> command written", input_to_command_us);
  Print("snapshot arrival -> command written", stats.arrival_to_written_us);
  Print("trainee's input -> acknowledging snapshot", trainee.Stats().input_ack_us);
  Print("between the loop's updates", stats.update_interval_us);
  std::printf("frames written %llu, failed %llu\n",
              static_cast<unsigned long long>(stats.frames_written),
              static_cast<unsigned long long>(stats.write_failures));
  (void)server->Stop();
  return 0;
}

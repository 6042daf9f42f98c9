// sortie-station end to end, headless, against the real sortie-server with bots flying:
// it joins, renders its frames, writes its screenshot and exits cleanly; a server that
// stops (SIGSTOP) shows as a lost link while frames keep coming, and when it continues
// (SIGCONT) the link is live again; an unreachable server is stated and the exit code
// says the station never joined. Every wait is bounded.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "client/link/link.h"
#include "tests/support/running_session.h"
#include "tests/support/server_process.h"

namespace sortie::station {
namespace {

using namespace std::chrono_literals;
using sortie::testing::ChildProcess;
using sortie::testing::ServerProcess;

class StationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "station-test");
    auto server = ServerProcess::Start({SORTIE_SERVER_PATH, dir_, "", {}});
    ASSERT_TRUE(server) << server.error();
    server_.emplace(std::move(*server));
    // A running session, joined by the bots and the station.
    v1::CreateSession create;
    create.set_name("station");
    create.set_join_code("4321");
    create.set_spawn_altitude_m(600.0);
    auto session = sortie::testing::StartRunningSession(*server_, create);
    ASSERT_TRUE(session) << session.error();
    session_ = *session;
  }
  void TearDown() override {
    if (!server_ || !server_->Running()) return;
    ::kill(server_->Pid(), SIGCONT);
    auto code = server_->Stop();
    ASSERT_TRUE(code) << code.error();
  }

  std::vector<std::string> Station(int frames, const std::string& screenshot) const {
    return {SORTIE_STATION_PATH, "--server", server_->Address(), "--session", std::to_string(session_),
            "--join-code", "4321", "--callsign", "TRAINEE", "--headless", "--width", "640", "--height", "360",
            "--frames", std::to_string(frames), "--frame-rate", "60", "--screenshot", screenshot};
  }

  std::filesystem::path dir_;
  boost::asio::io_context io_;
  std::optional<ServerProcess> server_;
  std::uint32_t session_ = 0;
};

TEST_F(StationTest, JoinsAServerWithBotsRendersAndExitsCleanly) {
  auto bots = ChildProcess::Start({SORTIE_BOT_PATH, "--server", server_->Address(), "--session", std::to_string(session_),
                                   "--join-code", "4321", "--token", server_->Token(), "--count", "2", "--seconds", "20",
                                   "--pattern", "level"},
                                  dir_);
  ASSERT_TRUE(bots) << bots.error();
  const std::string shot = (dir_ / "cockpit.png").string();
  const auto run = sortie::testing::RunProcess(Station(90, shot), dir_, 120s);
  const std::string log = run.out + run.err;
  ASSERT_FALSE(run.timed_out) << log;
  EXPECT_EQ(run.exit_code, 0) << log;
  EXPECT_NE(log.find("joined session"), std::string::npos) << log;
  EXPECT_NE(log.find("90 frames"), std::string::npos) << log;
  ASSERT_TRUE(std::filesystem::exists(shot));
  EXPECT_GT(std::filesystem::file_size(shot), 10000u) << "a picture, not an empty frame";
}

TEST_F(StationTest, AStoppedServerShowsAsLostWhileFramesGoOnAndComesBack) {
  const std::string shot = (dir_ / "lost.png").string();
  // About 8 s of frames: the server stops for 2.5 s in the middle.
  auto station = ChildProcess::Start(Station(480, shot), dir_);
  ASSERT_TRUE(station) << station.error();
  // Wait until the station has joined (its aircraft shows in the server's session).
  link::Link watcher(io_);
  ASSERT_TRUE(watcher.Connect(server_->Host(), server_->Port()));
  ASSERT_TRUE(watcher.Hello({v1::ROLE_INSTRUCTOR, server_->Token(), "watcher", ""}));
  bool joined = false;
  for (int i = 0; i < 200 && !joined; ++i) {
    auto list = watcher.ListSessions();
    ASSERT_TRUE(list);
    for (const auto& s : list->sessions()) joined = joined || (s.session_id() == session_ && s.aircraft() > 0);
    if (!joined) std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(joined);
  std::this_thread::sleep_for(1s);
  ASSERT_EQ(::kill(server_->Pid(), SIGSTOP), 0);
  std::this_thread::sleep_for(2500ms);
  ASSERT_EQ(::kill(server_->Pid(), SIGCONT), 0);
  const auto run = station->Wait(120s);
  const std::string log = run.out + run.err;
  ASSERT_FALSE(run.timed_out) << log;
  EXPECT_EQ(run.exit_code, 0) << log;
  EXPECT_NE(log.find("link lost at frame"), std::string::npos) << log;
  EXPECT_NE(log.find("no snapshot for"), std::string::npos) << log;
  const auto again = log.find("link live again at frame");
  ASSERT_NE(again, std::string::npos) << log;
  // Frames kept coming while the server was stopped: 2.5 s, less the second of
  // silence before the link counts as lost, is about 90 frames at 60 Hz; a loop that
  // waited on the network would have drawn none. (More than a handful, not a rate: a
  // sanitizer build on a loaded machine draws far fewer than 60 a second.)
  const auto drawn = std::stoul(log.substr(log.find(", ", again) + 2));
  EXPECT_GT(drawn, 5u) << log;
}

// With --motion, the station drives a platform from its own aircraft: the example 3-RPS
// file with its output turned to a CSV in the test's directory, one row per command.
TEST_F(StationTest, DrivesAMotionPlatformFromItsOwnAircraft) {
  std::ifstream example(SORTIE_SOURCE_DIR "/deploy/motion/3rps-trainer.toml");
  std::stringstream text;
  text << example.rdbuf();
  std::string platform = text.str();
  const std::string csv = (dir_ / "motion.csv").string();
  platform.replace(platform.find("path = \"motion-3rps.csv\""), 26, "path = \"" + csv + "\"");
  std::ofstream(dir_ / "platform.toml") << platform;
  auto args = Station(180, (dir_ / "motion.png").string());
  args.insert(args.end(), {"--motion", (dir_ / "platform.toml").string()});
  const auto run = sortie::testing::RunProcess(args, dir_, 120s);
  const std::string log = run.out + run.err;
  ASSERT_FALSE(run.timed_out) << log;
  EXPECT_EQ(run.exit_code, 0) << log;
  EXPECT_NE(log.find("motion platform " + (dir_ / "platform.toml").string()), std::string::npos) << log;
  EXPECT_NE(log.find("motion: at neutral, stopping"), std::string::npos) << log;
  std::ifstream rows(csv);
  std::size_t lines = 0;
  for (std::string line; std::getline(rows, line);) ++lines;
  // Three seconds of frames at 60 Hz, the platform at 200 Hz: hundreds of rows; a handful
  // is enough to show it ran (a sanitizer build on a loaded machine is slow).
  EXPECT_GT(lines, 20u) << log;
}

// On the local range's DEM (deploy/local-range.toml): the station given the same file
// loads the same terrain (its checksum is the session's) and flies a C172 over it.
TEST(StationOnARange, LoadsTheSessionsTerrainFromTheRangeFile) {
  const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "station-range");
  const std::string range = SORTIE_SOURCE_DIR "/deploy/local-range.toml";
  auto server = ServerProcess::Start({SORTIE_SERVER_PATH, dir, "", {"--config", range}});
  ASSERT_TRUE(server) << server.error();
  boost::asio::io_context io;
  link::Link instructor(io);
  ASSERT_TRUE(instructor.Connect(server->Host(), server->Port()));
  ASSERT_TRUE(instructor.Hello({v1::ROLE_INSTRUCTOR, server->Token(), "station-test", ""}));
  v1::CreateSession create;
  create.set_name("valley");
  create.set_join_code("5555");
  auto info = instructor.CreateSession(create);
  ASSERT_TRUE(info) << info.error().message;
  v1::InstructorCommand start;
  start.set_session_id(info->session_id());
  start.mutable_start();
  ASSERT_TRUE(instructor.Command(start));
  const auto run = sortie::testing::RunProcess(
      {SORTIE_STATION_PATH, "--server", server->Address(), "--session", std::to_string(info->session_id()),
       "--join-code", "5555", "--callsign", "CUB", "--aircraft", "c172", "--range", range, "--headless", "--width",
       "320", "--height", "180", "--frames", "120", "--view", "chase", "--screenshot", (dir / "valley.png").string()},
      dir, std::chrono::seconds(120));
  const std::string log = run.out + run.err;
  EXPECT_EQ(run.exit_code, 0) << log;
  EXPECT_NE(log.find("terrain 'synthetic valley' loaded, the session's"), std::string::npos) << log;
  ASSERT_TRUE(server->Stop());
}

TEST_F(StationTest, AnUnreachableServerIsStatedAndTheExitCodeSaysSo) {
  // A port nothing listens on: the server's own port after it has gone.
  const std::string address = server_->Address();
  ASSERT_TRUE(server_->Stop());
  auto args = Station(30, (dir_ / "none.png").string());
  args[2] = address;
  const auto run = sortie::testing::RunProcess(args, dir_, 60s);
  const std::string log = run.out + run.err;
  ASSERT_FALSE(run.timed_out);
  EXPECT_EQ(run.exit_code, 3) << log;
  EXPECT_NE(log.find("cannot reach " + address), std::string::npos) << log;
  EXPECT_NE(log.find("never joined"), std::string::npos) << log;
}

}  // namespace
}  // namespace sortie::station

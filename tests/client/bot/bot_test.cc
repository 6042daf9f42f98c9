// sortie-bot end to end: the real binary against the real server, a few pilots for a
// few seconds. Checks exit codes and the summary's lines, not timings.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "client/link/link.h"
#include "tests/support/server_process.h"

namespace sortie::bot {
namespace {

using namespace std::chrono_literals;
using sortie::testing::ChildProcess;
using sortie::testing::ProcessResult;
using sortie::testing::RunProcess;
using sortie::testing::ServerProcess;

// The first number after `label` in `text` (e.g. "snapshots: received "), or -1.
long long NumberAfter(const std::string& text, const std::string& label) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(label + "([0-9]+)"))) return -1;
  return std::stoll(m[1]);
}

class BotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "bot-test");
    auto server = ServerProcess::Start({SORTIE_SERVER_PATH, dir_, "", {}});
    ASSERT_TRUE(server) << server.error();
    server_.emplace(std::move(*server));
  }
  void TearDown() override {
    if (!server_ || !server_->Running()) return;
    auto code = server_->Stop();
    ASSERT_TRUE(code) << code.error();
    EXPECT_EQ(*code, 0) << server_->Log();
  }

  ProcessResult Bot(std::vector<std::string> args) {
    std::vector<std::string> argv = {SORTIE_BOT_PATH, "--server", server_->Address()};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunProcess(argv, dir_, 120s);
  }

  // A session made (and started) over a link of our own: its id and join code.
  std::pair<std::uint32_t, std::string> Session(const std::string& name) {
    link::Link l(io_);
    EXPECT_TRUE(l.Connect(server_->Host(), server_->Port()));
    EXPECT_TRUE(l.Hello({v1::ROLE_INSTRUCTOR, server_->Token(), "bot-test", ""}));
    v1::CreateSession create;
    create.set_name(name);
    auto info = l.CreateSession(create);
    EXPECT_TRUE(info) << info.error().message;
    if (!info) return {0, ""};
    v1::InstructorCommand start;
    start.set_session_id(info->session_id());
    start.mutable_start();
    EXPECT_TRUE(l.Command(start));
    return {info->session_id(), info->join_code()};
  }

  boost::asio::io_context io_;
  std::filesystem::path dir_;
  std::optional<ServerProcess> server_;
};

TEST_F(BotTest, FliesAFewPilotsAndSummarises) {
  const ProcessResult r =
      Bot({"--db", server_->Database().string(), "--count", "3", "--seconds", "3"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("created and started session"), std::string::npos)
      << "no session ran, so it made one\n"
      << r.out;
  EXPECT_NE(r.out.find("connections: 3 of 3 connected, 3 joined"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("snapshot interval: p50 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("input-to-ack latency: p50 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bytes received: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("errors: 0"), std::string::npos) << r.out;
  EXPECT_GT(NumberAfter(r.out, "snapshots: received "), 0) << r.out;
  EXPECT_GE(NumberAfter(r.out, "missed "), 0) << r.out;
  EXPECT_GT(NumberAfter(r.out, "inputs sent: "), 0) << r.out;
  EXPECT_GT(NumberAfter(r.out, "acknowledged "), 0) << r.out;
}

TEST_F(BotTest, JoinsTheNewestRunningSession) {
  Session("older");
  const auto [newest, code] = Session("newer");
  ASSERT_NE(newest, 0u);
  const ProcessResult r = Bot({"--db", server_->Database().string(), "--count", "2", "--seconds",
                               "2", "--pattern", "level", "--callsign-prefix", "LEVEL"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("session " + std::to_string(newest) + ","), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("created and started"), std::string::npos) << r.out;
}

TEST_F(BotTest, GivenSessionAndJoinCodeNeedNoToken) {
  const auto [session, code] = Session("explicit");
  const ProcessResult r = Bot({"--db", (dir_ / "no-such.db").string(), "--session",
                               std::to_string(session), "--join-code", code, "--count", "1",
                               "--seconds", "2", "--pattern", "random", "--rate", "50"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_GT(NumberAfter(r.out, "snapshots: received "), 0) << r.out;
}

TEST_F(BotTest, WrongJoinCodeIsAnError) {
  const auto [session, code] = Session("guarded");
  const ProcessResult r = Bot({"--session", std::to_string(session), "--join-code", code + "9",
                               "--count", "2", "--seconds", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("ERROR_CODE_WRONG_JOIN_CODE"), std::string::npos) << r.out;
  EXPECT_EQ(NumberAfter(r.out, "errors: "), 2) << r.out;
}

TEST_F(BotTest, NoTokenAndNoSessionIsAnError) {
  const ProcessResult r =
      Bot({"--db", (dir_ / "no-such.db").string(), "--count", "1", "--seconds", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("no-such.db.token"), std::string::npos) << r.err;
}

TEST_F(BotTest, LosingTheServerIsAnError) {
  auto bot = ChildProcess::Start({SORTIE_BOT_PATH, "--server", server_->Address(), "--db",
                                  server_->Database().string(), "--count", "2", "--seconds", "60"},
                                 dir_);
  ASSERT_TRUE(bot) << bot.error();
  // Wait (bounded) until both pilots have their aircraft.
  link::Link watcher(io_);
  ASSERT_TRUE(watcher.Connect(server_->Host(), server_->Port()));
  ASSERT_TRUE(watcher.Hello({v1::ROLE_OBSERVER, "", "bot-test", ""}));
  bool flying = false;
  for (int i = 0; i < 400 && !flying; ++i) {
    auto list = watcher.ListSessions();
    ASSERT_TRUE(list) << list.error().message;
    flying = list->sessions_size() == 1 && list->sessions(0).aircraft() == 2;
    if (!flying) watcher.RunUntil([] { return false; }, std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(flying);
  auto code = server_->Stop();
  ASSERT_TRUE(code) << code.error();
  EXPECT_EQ(*code, 0);
  const ProcessResult r = bot->Wait(60s);
  ASSERT_FALSE(r.timed_out) << "the bot ends its pilots when their links end";
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(NumberAfter(r.out, "errors: "), 2) << r.out;
  EXPECT_TRUE(r.out.find("ERROR_CODE_SERVER_SHUTTING_DOWN") != std::string::npos ||
              r.out.find("closed the connection") != std::string::npos)
      << r.out;
}

TEST_F(BotTest, ACircuitNeedsARunwayAndSaysSo) {
  // The default range is flat ground without runways.
  const ProcessResult r = Bot({"--db", server_->Database().string(), "--count", "1", "--seconds", "2",
                               "--aircraft", "c172", "--pattern", "circuit"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("has no runway"), std::string::npos) << r.out;
}

TEST(BotCircuit, AC172StartsItsCircuitOnTheRangesRunway) {
  // A range with one runway on flat ground at the origin: the C172 spawns on it, brakes
  // on, and the circuit pilot releases them and rolls; a full circuit (five minutes,
  // client/bot/circuit_test.cc flies it in the World) is more than a test should wait.
  const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "bot-circuit");
  std::ofstream(dir / "range.toml") << "[[range.runway]]\nname = \"09\"\nthreshold_north_m = 0.0\n"
                                       "threshold_east_m = 0.0\nheading_deg = 90.0\nlength_m = 1500.0\n"
                                       "width_m = 30.0\n";
  auto server = ServerProcess::Start({SORTIE_SERVER_PATH, dir, "", {"--config", (dir / "range.toml").string()}});
  ASSERT_TRUE(server) << server.error();
  const ProcessResult r = RunProcess({SORTIE_BOT_PATH, "--server", server->Address(), "--db", server->Database().string(),
                                      "--count", "1", "--seconds", "4", "--aircraft", "c172", "--pattern", "circuit"},
                                     dir, 120s);
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("circuits: 0 of 1 landed and stopped; at the end: 1 take-off roll"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("errors: 0"), std::string::npos) << r.out;
  auto code = server->Stop();
  ASSERT_TRUE(code) << code.error();
  EXPECT_EQ(*code, 0) << server->Log();
}

TEST(BotUsage, BadUsageExitsTwo) {
  const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "bot-usage");
  const std::vector<std::vector<std::string>> cases = {
      {"--seconds", "1"},  // --count missing
      {"--count", "1", "--seconds", "1", "--pattern", "loop"},
      {"--count", "0", "--seconds", "1"},
      {"--count", "1", "--seconds", "1", "--server", "host:0"},
      {"--count", "1", "--seconds", "1", "--callsign-prefix", "AVERYLONGPREFIX"},
      {"--count", "1", "--seconds", "1", "--bogus"},
      {"--count", "1", "--seconds", "1", "--aircraft", "f16", "--pattern", "circuit"},  // no landing gear
      {"--count", "1", "--seconds", "1", "--aircraft", "c172", "--pattern", "strafe"},  // no gun
      {"--count", "1", "--seconds", "1", "--aircraft", "glider"},
  };
  for (const auto& args : cases) {
    std::vector<std::string> argv = {SORTIE_BOT_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult r = RunProcess(argv, dir, 60s);
    EXPECT_EQ(r.exit_code, 2) << args.back() << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("sortie-bot: "), std::string::npos) << r.err;
  }
  const ProcessResult help = RunProcess({SORTIE_BOT_PATH, "--help"}, dir, 60s);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--count"), std::string::npos);
}

}  // namespace
}  // namespace sortie::bot

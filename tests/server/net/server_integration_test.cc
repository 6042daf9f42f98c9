// The real sortie-server on 127.0.0.1: a bad-input suite (each case gets its specific
// error while a healthy client keeps receiving snapshots), pause/resume/end, twenty
// bots for ten seconds with the session in SQLite, and a kill -9 mid-session. Every
// wait is bounded; nothing passes or fails on how long something took.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/UTMUPS.hpp>

#include "db/store.h"
#include "server/net/asio.h"
#include "shared/wire/framing.h"
#include "sortie/v1/sortie.pb.h"
#include "tests/support/acmi_reader.h"
#include "tests/support/server_process.h"
#include "tests/support/tacview_observer.h"

namespace sortie::server {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

// A blocking protocol client with bounded reads, for driving the server by hand.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port) : socket_(io_) {
    socket_.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    socket_.set_option(tcp::no_delay(true));
  }

  void SendBytes(const std::string& bytes) { asio::write(socket_, asio::buffer(bytes)); }
  void Send(const v1::ClientMessage& m) { SendBytes(wire::EncodeFrame(m)); }

  // The next message, or nothing if none arrived within `timeout` or the connection closed.
  std::optional<v1::ServerMessage> Next(std::chrono::milliseconds timeout = 5000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      auto frame = reader_.Next();
      if (frame && *frame) {
        v1::ServerMessage m;
        if (!m.ParseFromArray((*frame)->data(), static_cast<int>((*frame)->size()))) return std::nullopt;
        return m;
      }
      if (!frame || closed_ || std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      ReadSome(deadline);
    }
  }

  // The next message satisfying `wanted`, skipping others (snapshots, events).
  template <class Pred>
  std::optional<v1::ServerMessage> NextWhere(Pred wanted, std::chrono::milliseconds timeout = 10000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto m = Next(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!m) return std::nullopt;
      if (wanted(*m)) return m;
    }
    return std::nullopt;
  }

  std::optional<v1::ServerMessage> NextError() {
    return NextWhere([](const v1::ServerMessage& m) { return m.has_error(); });
  }
  std::optional<v1::Snapshot> NextSnapshot() {
    auto m = NextWhere([](const v1::ServerMessage& m) { return m.has_snapshot(); });
    return m ? std::optional<v1::Snapshot>(m->snapshot()) : std::nullopt;
  }

  // True once the server has closed the connection (reads EOF within the timeout).
  bool ClosedByServer(std::chrono::milliseconds timeout = 5000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!closed_ && std::chrono::steady_clock::now() < deadline) ReadSome(deadline);
    return closed_;
  }

  v1::ServerMessage Hello(v1::Role role, const std::string& credentials = "", std::uint32_t version = 1) {
    v1::ClientMessage m;
    m.mutable_hello()->set_protocol_version(version);
    m.mutable_hello()->set_role(role);
    m.mutable_hello()->set_credentials(credentials);
    m.mutable_hello()->set_client_name("integration");
    Send(m);
    auto reply = Next();
    return reply.value_or(v1::ServerMessage{});
  }

  v1::ServerMessage Request(v1::ClientMessage m) {
    m.set_request_id(++request_id_);
    Send(m);
    auto reply = NextWhere([&](const v1::ServerMessage& r) { return r.request_id() == request_id_; });
    return reply.value_or(v1::ServerMessage{});
  }

 private:
  void ReadSome(std::chrono::steady_clock::time_point deadline) {
    std::array<char, 8192> buffer;
    // A bounded read: poll the socket until data or the deadline.
    socket_.non_blocking(true);
    boost::system::error_code ec;
    const std::size_t n = socket_.read_some(asio::buffer(buffer), ec);
    if (ec == asio::error::would_block) {
      if (std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
      return;
    }
    if (ec) {
      closed_ = true;
      return;
    }
    reader_.Append(buffer.data(), n);
  }

  asio::io_context io_;
  tcp::socket socket_;
  wire::FrameReader reader_{1 << 20};
  bool closed_ = false;
  std::uint32_t request_id_ = 0;
};

v1::ClientMessage CreateSessionMessage(const std::string& join_code) {
  v1::ClientMessage m;
  m.mutable_create_session()->set_name("integration");
  m.mutable_create_session()->set_join_code(join_code);
  return m;
}

v1::ClientMessage Join(std::uint32_t session, const std::string& code, const std::string& callsign) {
  v1::ClientMessage m;
  m.mutable_join_session()->set_session_id(session);
  m.mutable_join_session()->set_join_code(code);
  m.mutable_join_session()->set_callsign(callsign);
  m.mutable_join_session()->set_aircraft_type(v1::AIRCRAFT_TYPE_F16);
  return m;
}

v1::ClientMessage Input(std::uint32_t sequence, float roll, float pitch = 0.0f, float throttle = 0.5f) {
  v1::ClientMessage m;
  auto* p = m.mutable_pilot_input();
  p->set_sequence(sequence);
  p->set_stick_roll(roll);
  p->set_stick_pitch(pitch);
  p->set_throttle(throttle);
  return m;
}

v1::ClientMessage Command(std::uint32_t session, void (*fill)(v1::InstructorCommand&)) {
  v1::ClientMessage m;
  m.mutable_instructor_command()->set_session_id(session);
  fill(*m.mutable_instructor_command());
  return m;
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::ServerOptions options;
    options.binary = SORTIE_SERVER_PATH;
    options.directory = testing::UniqueTestDirectory(::testing::TempDir(), "server-integration");
    directory_ = options.directory;
    options.extra_args = {"--heartbeat-timeout-ms", "60000"};
    auto server = testing::ServerProcess::Start(options);
    ASSERT_TRUE(server.has_value()) << server.error();
    server_.emplace(std::move(*server));
    instructor_.emplace(server_->Port());
    ASSERT_TRUE(instructor_->Hello(v1::ROLE_INSTRUCTOR, server_->Token()).has_welcome());
    const v1::ServerMessage created = instructor_->Request(CreateSessionMessage("777777"));
    ASSERT_TRUE(created.has_session_info()) << created.DebugString();
    session_ = created.session_info().session_id();
    ASSERT_TRUE(instructor_->Request(Command(session_, [](v1::InstructorCommand& c) { c.mutable_start(); })).has_ack());
  }

  void TearDown() override {
    instructor_.reset();
    if (server_ && server_->Running()) {
      const auto code = server_->Stop();
      ASSERT_TRUE(code.has_value()) << code.error();
      EXPECT_EQ(*code, 0) << server_->Log();
    }
  }

  // A trainee flying in the session.
  std::unique_ptr<RawClient> Trainee(const std::string& callsign, std::uint32_t* entity = nullptr) {
    auto c = std::make_unique<RawClient>(server_->Port());
    EXPECT_TRUE(c->Hello(v1::ROLE_TRAINEE).has_welcome());
    const v1::ServerMessage joined = c->Request(Join(session_, "777777", callsign));
    EXPECT_TRUE(joined.has_joined()) << joined.DebugString();
    if (entity) *entity = joined.joined().entity_id();
    return c;
  }

  std::filesystem::path directory_;
  std::optional<testing::ServerProcess> server_;
  std::optional<RawClient> instructor_;
  std::uint32_t session_ = 0;
};

TEST_F(ServerTest, EveryBadInputGetsItsErrorWhileOthersFlyOn) {
  std::uint32_t healthy_entity = 0;
  auto healthy = Trainee("HEALTHY", &healthy_entity);
  std::uint32_t sequence = 0;
  // The healthy client keeps flying between every case; each check asks for a fresh
  // snapshot whose tick has moved on.
  std::uint64_t last_tick = 0;
  const auto still_served = [&] {
    healthy->Send(Input(++sequence, 0.1f));
    const auto s = healthy->NextSnapshot();
    ASSERT_TRUE(s.has_value());
    EXPECT_GT(s->tick(), last_tick);
    last_tick = s->tick();
  };
  const auto fatal = [&](const std::string& bytes, v1::ErrorCode code, bool hello_first) {
    RawClient c(server_->Port());
    if (hello_first) {
      ASSERT_TRUE(c.Hello(v1::ROLE_TRAINEE).has_welcome());
    }
    c.SendBytes(bytes);
    const auto error = c.NextError();
    ASSERT_TRUE(error.has_value()) << v1::ErrorCode_Name(code);
    EXPECT_EQ(error->error().code(), code) << error->error().message();
    EXPECT_TRUE(error->error().fatal());
    EXPECT_TRUE(c.ClosedByServer()) << v1::ErrorCode_Name(code);
    still_served();
  };
  still_served();

  // Random bytes: a length prefix of continuation bytes.
  fatal(std::string(8, static_cast<char>(0xff)), v1::ERROR_CODE_FRAME_TOO_LARGE, false);
  // A prefix announcing 1 MiB (limit 64 KiB), rejected before the payload.
  fatal(std::string("\x80\x80\x40", 3), v1::ERROR_CODE_FRAME_TOO_LARGE, false);
  // A frame of bytes that do not parse as a ClientMessage.
  fatal(std::string("\x04\xff\xff\xff\xff", 5), v1::ERROR_CODE_MALFORMED_FRAME, true);
  // A message before Hello.
  {
    v1::ClientMessage ping;
    ping.mutable_ping()->set_client_time_us(1);
    fatal(wire::EncodeFrame(ping), v1::ERROR_CODE_NOT_AUTHENTICATED, false);
  }
  // An empty message (no body: unknown to this server).
  fatal(wire::EncodeFrame(v1::ClientMessage{}), v1::ERROR_CODE_UNKNOWN_MESSAGE, true);
  // A wrong protocol version.
  {
    v1::ClientMessage hello;
    hello.mutable_hello()->set_protocol_version(2);
    hello.mutable_hello()->set_role(v1::ROLE_TRAINEE);
    fatal(wire::EncodeFrame(hello), v1::ERROR_CODE_UNSUPPORTED_VERSION, false);
  }
  // A wrong instructor token.
  {
    v1::ClientMessage hello;
    hello.mutable_hello()->set_protocol_version(1);
    hello.mutable_hello()->set_role(v1::ROLE_INSTRUCTOR);
    hello.mutable_hello()->set_credentials("guess");
    fatal(wire::EncodeFrame(hello), v1::ERROR_CODE_NOT_AUTHENTICATED, false);
  }
  // A truncated frame, then the client hangs up: nothing to answer, nothing breaks.
  {
    RawClient c(server_->Port());
    c.SendBytes(std::string("\x20\x01\x02", 3));
  }
  still_served();

  // Non-fatal errors: the connection stays and the client keeps flying.
  std::uint32_t entity = 0;
  auto trainee = Trainee("VIPER1", &entity);
  const auto expect_error = [&](RawClient& c, v1::ClientMessage m, v1::ErrorCode code, const std::string& text) {
    const v1::ServerMessage reply = c.Request(std::move(m));
    ASSERT_TRUE(reply.has_error()) << reply.DebugString();
    EXPECT_EQ(reply.error().code(), code) << reply.error().message();
    EXPECT_THAT(reply.error().message(), HasSubstr(text));
    EXPECT_FALSE(reply.error().fatal());
  };
  expect_error(*trainee, Input(1, std::numeric_limits<float>::quiet_NaN()), v1::ERROR_CODE_INVALID_INPUT,
               "stick.roll is not finite");
  expect_error(*trainee, Input(2, 0.0f, 2.0f), v1::ERROR_CODE_INVALID_INPUT, "stick.pitch is outside its range");
  expect_error(*trainee, Input(3, 0.0f, 0.0f, -0.5f), v1::ERROR_CODE_INVALID_INPUT, "stick.throttle");
  expect_error(*trainee, Join(999, "777777", "X"), v1::ERROR_CODE_UNKNOWN_SESSION, "no session 999");
  expect_error(*trainee, Command(session_, [](v1::InstructorCommand& c) { c.mutable_end(); }),
               v1::ERROR_CODE_PERMISSION_DENIED, "instructor role");
  {
    RawClient other(server_->Port());
    ASSERT_TRUE(other.Hello(v1::ROLE_TRAINEE).has_welcome());
    expect_error(other, Join(session_, "123456", "VIPER2"), v1::ERROR_CODE_WRONG_JOIN_CODE, "wrong join code");
    expect_error(other, Join(session_, "777777", "VIPER1"), v1::ERROR_CODE_DUPLICATE_CALLSIGN, "taken");
  }
  // After all that the trainee still flies: its next input is applied and acknowledged.
  trainee->Send(Input(10, 0.5f));
  bool acknowledged = false;
  for (int i = 0; i < 200 && !acknowledged; ++i) {
    const auto s = trainee->NextSnapshot();
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->state(), v1::SESSION_STATE_RUNNING);  // the trainee's End was refused
    for (const auto& e : s->entities())
      if (e.entity_id() == entity && e.last_input_sequence() == 10) acknowledged = true;
  }
  EXPECT_TRUE(acknowledged);
  still_served();
  EXPECT_THAT(server_->Log(), HasSubstr("ERROR_CODE_FRAME_TOO_LARGE"));
}

TEST_F(ServerTest, PauseFreezesSimTimeAndEndClosesTheSessionInTheDatabase) {
  auto observer = std::make_unique<RawClient>(server_->Port());
  ASSERT_TRUE(observer->Hello(v1::ROLE_OBSERVER).has_welcome());
  ASSERT_TRUE(observer->Request(Join(session_, "777777", "")).has_joined());
  auto trainee = Trainee("VIPER1");
  ASSERT_TRUE(instructor_->Request(Command(session_, [](v1::InstructorCommand& c) { c.mutable_pause(); })).has_ack());
  // Everyone sees the pause: snapshots keep coming (60 Hz) with the tick frozen.
  std::optional<v1::Snapshot> first;
  for (int i = 0; i < 50; ++i) {
    auto s = observer->NextSnapshot();
    ASSERT_TRUE(s.has_value());
    if (s->state() != v1::SESSION_STATE_PAUSED) continue;
    if (!first) first = s;
    EXPECT_EQ(s->tick(), first->tick());
  }
  ASSERT_TRUE(first.has_value());
  // The trainee may still have snapshots from before the pause queued: skip those.
  std::optional<v1::Snapshot> paused;
  for (int i = 0; i < 50 && !(paused && paused->state() == v1::SESSION_STATE_PAUSED); ++i)
    paused = trainee->NextSnapshot();
  ASSERT_TRUE(paused.has_value());
  EXPECT_EQ(paused->state(), v1::SESSION_STATE_PAUSED);
  EXPECT_EQ(paused->tick(), first->tick());
  ASSERT_TRUE(instructor_->Request(Command(session_, [](v1::InstructorCommand& c) { c.mutable_resume(); })).has_ack());
  std::optional<v1::Snapshot> moving;
  for (int i = 0; i < 100 && !(moving && moving->tick() > first->tick() + 50); ++i) moving = observer->NextSnapshot();
  ASSERT_TRUE(moving.has_value());
  EXPECT_EQ(moving->state(), v1::SESSION_STATE_RUNNING);
  EXPECT_GT(moving->tick(), first->tick() + 50);
  ASSERT_TRUE(instructor_->Request(Command(session_, [](v1::InstructorCommand& c) { c.mutable_end(); })).has_ack());
  // The end is announced to the session.
  const auto ended = observer->NextWhere([](const v1::ServerMessage& m) {
    for (const auto& e : m.events().events())
      if (e.type() == v1::EVENT_TYPE_SESSION_ENDED) return true;
    return false;
  });
  ASSERT_TRUE(ended.has_value());
  observer.reset();
  trainee.reset();
  instructor_.reset();
  const auto code = server_->Stop();
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  auto store = db::SessionStore::Open(server_->Database(), {.read_only = true});
  ASSERT_TRUE(store.has_value()) << store.error().message;
  const auto session = store->GetSession(session_);
  ASSERT_TRUE(session.has_value());
  EXPECT_EQ(session->state, db::SessionState::kEnded);
  EXPECT_FALSE(session->started_utc.empty());
  EXPECT_FALSE(session->ended_utc.empty());
  const auto events = store->Events(session_);
  ASSERT_TRUE(events.has_value());
  std::vector<std::string> types;
  for (const auto& e : *events) types.push_back(e.type);
  EXPECT_THAT(types, ::testing::IsSupersetOf({"session_started", "session_paused", "session_resumed", "session_ended"}));
}

TEST_F(ServerTest, TwentyBotsForTenSecondsAreServedAndRecorded) {
  const auto run = testing::RunProcess({SORTIE_BOT_PATH, "--server", server_->Address(), "--db",
                                        server_->Database().string(), "--session", std::to_string(session_),
                                        "--join-code", "777777", "--count", "20", "--seconds", "10"},
                                       directory_, std::chrono::seconds(120));
  ASSERT_FALSE(run.timed_out);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  // Every bot got at least 95 % of the snapshots it should have (rate x time joined):
  // the summary's worst pilot.
  const std::regex worst(R"(worst pilot ([0-9.]+) % of its expected)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(run.out, m, worst)) << run.out;
  EXPECT_GE(std::stod(m[1]), 95.0) << run.out;
  EXPECT_THAT(run.out, HasSubstr("errors: 0"));
  instructor_.reset();
  ASSERT_EQ(server_->Stop().value_or(-1), 0) << server_->Log();
  auto store = db::SessionStore::Open(server_->Database(), {.read_only = true});
  ASSERT_TRUE(store.has_value()) << store.error().message;
  const auto participants = store->Participants(session_);
  ASSERT_TRUE(participants.has_value());
  int trainees = 0;
  for (const auto& p : *participants) trainees += p.role == "trainee";
  EXPECT_EQ(trainees, 20);
  // About 50 samples per second of sim time per aircraft: count each aircraft's
  // samples against its recorded span (sim ticks, not the wall clock).
  std::map<db::EntityId, std::pair<db::Tick, db::Tick>> span;
  std::map<db::EntityId, int> count;
  ASSERT_TRUE(store->ForEachSample(session_, [&](const db::SampleRecord& s) {
    auto [it, fresh] = span.try_emplace(s.entity_id, s.tick, s.tick);
    it->second.second = s.tick;
    ++count[s.entity_id];
    return true;
  }));
  EXPECT_EQ(span.size(), 20u);
  for (const auto& [entity, ticks] : span) {
    const double expected_samples = (ticks.second - ticks.first) / 20.0 + 1.0;  // one per 20 ms
    EXPECT_NEAR(count[entity], expected_samples, 1.0) << entity;
    EXPECT_GT(ticks.second - ticks.first, 5000u) << entity;  // each flew for several seconds
  }
}

TEST_F(ServerTest, AKilledServerLeavesAnAbortedSessionRecordedToTheEnd) {
  auto trainee = Trainee("VIPER1");
  auto observer = std::make_unique<RawClient>(server_->Port());
  ASSERT_TRUE(observer->Hello(v1::ROLE_OBSERVER).has_welcome());
  ASSERT_TRUE(observer->Request(Join(session_, "777777", "")).has_joined());
  // Fly for a couple of seconds of sim time, then kill -9.
  std::uint64_t last_seen = 0;
  for (std::uint32_t i = 1; last_seen < 2000; ++i) {
    trainee->Send(Input(i, 0.2f));
    const auto s = observer->NextSnapshot();
    ASSERT_TRUE(s.has_value());
    last_seen = s->tick();
  }
  ::kill(server_->Pid(), SIGKILL);
  // What the observer saw last: the server's tick at the kill, within the snapshot
  // interval and the network's delivery.
  while (auto s = observer->NextSnapshot()) last_seen = s->tick();
  trainee.reset();
  observer.reset();
  instructor_.reset();
  const std::filesystem::path database = server_->Database();
  server_->Stop();  // reaps the killed process

  // Restart on the same file: the session reads as aborted.
  testing::ServerOptions options;
  options.binary = SORTIE_SERVER_PATH;
  options.directory = database.parent_path();
  auto restarted = testing::ServerProcess::Start(options);
  ASSERT_TRUE(restarted.has_value()) << restarted.error();
  EXPECT_THAT(restarted->Log(), HasSubstr("marked aborted"));
  ASSERT_EQ(restarted->Stop().value_or(-1), 0);
  auto store = db::SessionStore::Open(database, {.read_only = true});
  ASSERT_TRUE(store.has_value()) << store.error().message;
  const auto session = store->GetSession(session_);
  ASSERT_TRUE(session.has_value());
  EXPECT_EQ(session->state, db::SessionState::kAborted);
  // The samples reach to within 100 ms of the kill: the recorder commits at least every
  // 100 ms, samples come every 20 ms, and the last snapshot seen trails the kill by at
  // most one snapshot interval (17 ms). 100 + 20 ticks is the bound.
  const auto last_sample = store->LastSampleTick(session_);
  ASSERT_TRUE(last_sample.has_value());
  EXPECT_GE(*last_sample + 120, last_seen) << "last sample " << *last_sample << ", last snapshot " << last_seen;
}

TEST_F(ServerTest, AClientThatDoesNotReadIsCutOffAndNobodyElseWaits) {
  // A second server with a tiny per-client queue, so the overflow comes quickly.
  testing::ServerOptions options;
  options.binary = SORTIE_SERVER_PATH;
  options.directory = testing::UniqueTestDirectory(::testing::TempDir(), "server-overflow");
  options.extra_args = {"--max-queued-bytes", "4096", "--heartbeat-timeout-ms", "60000"};
  auto server = testing::ServerProcess::Start(options);
  ASSERT_TRUE(server.has_value()) << server.error();
  RawClient instructor(server->Port());
  ASSERT_TRUE(instructor.Hello(v1::ROLE_INSTRUCTOR, server->Token()).has_welcome());
  const auto created = instructor.Request(CreateSessionMessage("1"));
  const std::uint32_t sid = created.session_info().session_id();
  ASSERT_TRUE(instructor.Request(Command(sid, [](v1::InstructorCommand& c) { c.mutable_start(); })).has_ack());
  RawClient watcher(server->Port());
  ASSERT_TRUE(watcher.Hello(v1::ROLE_OBSERVER).has_welcome());
  ASSERT_TRUE(watcher.Request(Join(sid, "1", "")).has_joined());

  // The stalled client asks for a great many replies and never reads one: once the
  // kernel's buffers are full, its queue at the server passes 4 KiB.
  RawClient stalled(server->Port());
  ASSERT_TRUE(stalled.Hello(v1::ROLE_OBSERVER).has_welcome());
  std::string pings;
  v1::ClientMessage ping;
  ping.mutable_ping()->set_client_time_us(1);
  for (int i = 0; i < 20000; ++i) pings += wire::EncodeFrame(ping);
  bool cut_off = false;
  for (int round = 0; round < 100 && !cut_off; ++round) {
    try {
      stalled.SendBytes(pings);
    } catch (const boost::system::system_error&) {
      cut_off = true;  // the server closed it: writing fails
    }
    // Meanwhile the watcher is served as ever.
    ASSERT_TRUE(watcher.NextSnapshot().has_value());
    cut_off = cut_off || server->Log().find("ERROR_CODE_QUEUE_OVERFLOW") != std::string::npos;
  }
  EXPECT_TRUE(cut_off);
  EXPECT_TRUE(stalled.ClosedByServer(std::chrono::seconds(10)));
  EXPECT_THAT(server->Log(), HasSubstr("ERROR_CODE_QUEUE_OVERFLOW"));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(watcher.NextSnapshot().has_value());
  ASSERT_EQ(server->Stop().value_or(-1), 0);
}

TEST(ServerTacview, AnObserverWatchesASessionLiveWhileItFlies) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-tacview");
  testing::ServerOptions options;
  options.binary = SORTIE_SERVER_PATH;
  options.directory = dir;
  options.extra_args = {"--tacview-port", "0", "--tacview-password", "test"};
  auto server = testing::ServerProcess::Start(options);
  ASSERT_TRUE(server.has_value()) << server.error();
  // The log says a password is required; the port file says where telemetry listens.
  EXPECT_THAT(server->Log(), HasSubstr("(password required)"));
  const auto telemetry = testing::ServerProcess::ParseAddress(server->Listener("tacview"));
  ASSERT_TRUE(telemetry.has_value()) << telemetry.error();
  EXPECT_EQ(telemetry->first, "127.0.0.1");
  const std::uint16_t tacview_port = telemetry->second;

  RawClient instructor(server->Port());
  ASSERT_TRUE(instructor.Hello(v1::ROLE_INSTRUCTOR, server->Token()).has_welcome());
  const v1::ServerMessage created = instructor.Request(CreateSessionMessage("515151"));
  ASSERT_TRUE(created.has_session_info());
  const std::uint32_t session = created.session_info().session_id();
  RawClient trainee(server->Port());
  ASSERT_TRUE(trainee.Hello(v1::ROLE_TRAINEE).has_welcome());
  ASSERT_TRUE(trainee.Request(Join(session, "515151", "VIPER7")).has_joined());

  // A wrong password is refused; the right one streams.
  testing::TestObserver refused(tacview_port);
  refused.ReadGreeting();
  refused.Handshake("0");
  EXPECT_TRUE(refused.WaitClosed());
  testing::TestObserver observer(tacview_port);
  EXPECT_THAT(observer.ReadGreeting(), HasSubstr("Tacview.RealTimeTelemetry.0\n"));
  observer.Handshake("38e095a027baf2bc");
  ASSERT_TRUE(instructor.Request(Command(session, [](v1::InstructorCommand& c) { c.mutable_start(); })).has_ack());
  // Two seconds of flight arrive as ACMI: the aircraft declared, then moving.
  const std::regex moved("\n#[2-9](\\.[0-9]+)?\n");
  ASSERT_TRUE(observer.ReadUntil([&] { return std::regex_search(observer.Received(), moved); }))
      << observer.Received().substr(0, 1500) << server->Log();
  std::string error;
  const std::string text = observer.Received();
  const testing::AcmiFile acmi = testing::ReadAcmi(text.substr(0, text.rfind('\n') + 1), error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(acmi.introduced.size(), 1u);
  const std::uint64_t id = *acmi.introduced.begin();
  std::string pilot;
  for (const auto& [key, state] : acmi.states)
    if (key.first == id && state.properties.contains("Pilot")) pilot = state.properties.at("Pilot");
  EXPECT_EQ(pilot, "VIPER7");
  const auto stopped = server->Stop();
  ASSERT_TRUE(stopped.has_value()) << stopped.error();
  EXPECT_EQ(*stopped, 0) << server->Log();
  EXPECT_THAT(server->Log(), HasSubstr("tacview: Test client"));
}

TEST(ServerStart, AMalformedRangeMeshIsAConfigurationErrorNamingTheFile) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-bad-mesh");
  std::filesystem::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "ground-bunker.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n";
  const auto run = testing::RunProcess({SORTIE_SERVER_PATH, "--port", "0", "--db", (dir / "sortie.db").string(),
                                        "--meshes", (dir / "meshes").string()},
                                       dir, std::chrono::seconds(30));
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_THAT(run.out + run.err, HasSubstr("ground-bunker.obj:3"));
}

TEST(ServerStart, ABadDatabaseIsAClearErrorAtStart) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-bad-db");
  {
    std::ofstream garbage(dir / "sortie.db", std::ios::binary);
    for (int i = 0; i < 4096; ++i) garbage.put(static_cast<char>(i * 37 + 11));
  }
  const auto run = testing::RunProcess({SORTIE_SERVER_PATH, "--port", "0", "--db", (dir / "sortie.db").string()}, dir,
                                       std::chrono::seconds(30));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.out + run.err, HasSubstr("cannot open the session store"));
  EXPECT_THAT(run.out + run.err, HasSubstr("sortie.db"));
}

TEST(ServerStart, TheGeneratedTokenIsPrivateToItsOwner) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-token");
  testing::ServerOptions options;
  options.binary = SORTIE_SERVER_PATH;
  options.directory = dir;
  auto server = testing::ServerProcess::Start(options);
  ASSERT_TRUE(server.has_value()) << server.error();
  const auto token_file = dir / "sortie.db.token";
  ASSERT_TRUE(std::filesystem::exists(token_file));
  const auto perms = std::filesystem::status(token_file).permissions();
  EXPECT_EQ(perms & std::filesystem::perms::all, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_THAT(server->Log(), HasSubstr("instructor token: " + server->Token()));
  ASSERT_EQ(server->Stop().value_or(-1), 0);
  // The second start reads the same token and does not print it again.
  auto again = testing::ServerProcess::Start(options);
  ASSERT_TRUE(again.has_value()) << again.error();
  EXPECT_EQ(again->Token(), server->Token());
  EXPECT_THAT(again->Log(), ::testing::Not(HasSubstr("instructor token:")));
  ASSERT_EQ(again->Stop().value_or(-1), 0);
}


TEST(ServerStart, ThePortFileNamesTheListenerAndGoesAtACleanExit) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-port-file");
  testing::ServerOptions options;
  options.binary = SORTIE_SERVER_PATH;
  options.directory = dir;
  auto server = testing::ServerProcess::Start(options);
  ASSERT_TRUE(server.has_value()) << server.error();
  // Whole lines only, and the address the server really listens on.
  const std::string text = testing::detail::ReadWholeFile(dir / "server.port");
  EXPECT_EQ(text, "address=127.0.0.1:" + std::to_string(server->Port()) + "\n");
  EXPECT_THAT(server->Log(), HasSubstr("listening on 127.0.0.1:" + std::to_string(server->Port()) + ","));
  RawClient instructor(server->Port());
  EXPECT_TRUE(instructor.Hello(v1::ROLE_INSTRUCTOR, server->Token()).has_welcome());
  ASSERT_EQ(server->Stop().value_or(-1), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "server.port"));
}

TEST(ServerStart, APortFileThatCannotBeWrittenIsAStartErrorNamingIt) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-bad-port-file");
  const auto unwritable = dir / "no-such-directory" / "server.port";
  const auto run = testing::RunProcess({SORTIE_SERVER_PATH, "--port", "0", "--db", (dir / "sortie.db").string(),
                                        "--port-file", unwritable.string()},
                                       dir, std::chrono::seconds(30));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_THAT(run.out + run.err, HasSubstr("--port-file " + unwritable.string() + ": cannot create it"));
}


// ---- Gunnery over the sockets

v1::ClientMessage PlaceTargets(std::uint32_t session, const std::string& mesh, double north, double east,
                               std::uint32_t count, double radius, std::uint64_t seed) {
  v1::ClientMessage m;
  m.mutable_instructor_command()->set_session_id(session);
  auto* p = m.mutable_instructor_command()->mutable_place_targets();
  p->set_mesh(mesh);
  p->mutable_at()->set_north_m(north);
  p->mutable_at()->set_east_m(east);
  p->set_count(count);
  p->set_radius_m(radius);
  p->set_seed(seed);
  return m;
}

TEST_F(ServerTest, BadTargetPlacementsGetTheirErrorsAndATraineeCannotPlace) {
  const auto code_of = [&](const v1::ClientMessage& m) {
    const v1::ServerMessage reply = instructor_->Request(m);
    return std::pair(reply.has_error() ? reply.error().code() : v1::ERROR_CODE_UNSPECIFIED,
                     reply.has_error() ? reply.error().message() : reply.DebugString());
  };
  auto [unknown, unknown_text] = code_of(PlaceTargets(session_, "bunker", 1000, 0, 1, 0, 0));
  EXPECT_EQ(unknown, v1::ERROR_CODE_UNKNOWN_MESH) << unknown_text;
  EXPECT_THAT(unknown_text, HasSubstr("truck"));  // lists the known meshes
  auto [nan, nan_text] = code_of(PlaceTargets(session_, "truck", std::numeric_limits<double>::quiet_NaN(), 0, 1, 0, 0));
  EXPECT_EQ(nan, v1::ERROR_CODE_INVALID_INPUT) << nan_text;
  auto [far, far_text] = code_of(PlaceTargets(session_, "truck", 300'000, 0, 1, 0, 0));
  EXPECT_EQ(far, v1::ERROR_CODE_INVALID_ARGUMENT) << far_text;
  EXPECT_THAT(far_text, HasSubstr("beyond"));
  auto [many, many_text] = code_of(PlaceTargets(session_, "truck", 1000, 0, 5000, 1000, 0));
  EXPECT_EQ(many, v1::ERROR_CODE_INVALID_ARGUMENT) << many_text;
  auto [unknown_session, session_text] = code_of(PlaceTargets(session_ + 100, "truck", 1000, 0, 1, 0, 0));
  EXPECT_EQ(unknown_session, v1::ERROR_CODE_UNKNOWN_SESSION) << session_text;

  auto trainee = Trainee("VIPER1");
  v1::ClientMessage place = PlaceTargets(session_, "truck", 1000, 0, 1, 0, 0);
  const v1::ServerMessage refused = trainee->Request(place);
  ASSERT_TRUE(refused.has_error());
  EXPECT_EQ(refused.error().code(), v1::ERROR_CODE_PERMISSION_DENIED);
  // A good placement still works, and the target is in the snapshots.
  const v1::ServerMessage placed = instructor_->Request(place);
  ASSERT_TRUE(placed.has_ack()) << placed.DebugString();
  ASSERT_EQ(placed.ack().entity_ids_size(), 1);
  bool seen = false;
  for (int i = 0; i < 20 && !seen; ++i) {
    const auto s = trainee->NextSnapshot();
    ASSERT_TRUE(s.has_value());
    for (const auto& e : s->entities()) seen = seen || e.entity_id() == placed.ack().entity_ids(0);
  }
  EXPECT_TRUE(seen);
}

TEST_F(ServerTest, BotsStrafingRandomTargetsAreScoredAndRecorded) {
  // A low session for strafing: spawn at 600 m, targets 5 km north in a 400 m circle.
  v1::ClientMessage create = CreateSessionMessage("424242");
  create.mutable_create_session()->set_name("strafing");
  create.mutable_create_session()->set_spawn_altitude_m(600.0);
  create.mutable_create_session()->set_spawn_airspeed_mps(180.0);
  const v1::ServerMessage created = instructor_->Request(create);
  ASSERT_TRUE(created.has_session_info()) << created.DebugString();
  const std::uint32_t session = created.session_info().session_id();
  const v1::ServerMessage placed = instructor_->Request(PlaceTargets(session, "truck", 5000, 750, 8, 400, 99));
  ASSERT_TRUE(placed.has_ack()) << placed.DebugString();
  ASSERT_EQ(placed.ack().entity_ids_size(), 8);
  ASSERT_TRUE(instructor_->Request(Command(session, [](v1::InstructorCommand& c) { c.mutable_start(); })).has_ack());

  // An observer reads the session's events throughout (on its own thread: a client
  // that stops reading is cut off).
  RawClient observer(server_->Port());
  ASSERT_TRUE(observer.Hello(v1::ROLE_OBSERVER).has_welcome());
  ASSERT_TRUE(observer.Request(Join(session, "424242", "")).has_joined());
  std::atomic<bool> stop{false};
  std::map<v1::EventType, int> seen;
  std::thread watcher([&] {
    while (!stop) {
      auto m = observer.Next(200ms);
      if (m && m->has_events())
        for (const auto& e : m->events().events()) ++seen[e.type()];
    }
  });
  const auto run = testing::RunProcess({SORTIE_BOT_PATH, "--server", server_->Address(), "--session",
                                        std::to_string(session), "--join-code", "424242", "--count", "4",
                                        "--pattern", "strafe", "--seconds", "30"},
                                       directory_, std::chrono::seconds(120));
  stop = true;
  watcher.join();
  ASSERT_FALSE(run.timed_out);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_THAT(run.out, HasSubstr("errors: 0"));
  const std::regex gunnery(R"(gunnery: ([0-9]+) rounds fired, ([0-9]+) hits .* ([0-9]+) event batches received)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(run.out, m, gunnery)) << run.out;
  EXPECT_GT(std::stoi(m[1]), 0) << run.out;
  EXPECT_GT(std::stoi(m[2]), 0) << run.out;
  EXPECT_GT(std::stoi(m[3]), 0) << run.out;
  // The observer saw the rounds leave and strike.
  EXPECT_GT(seen[v1::EVENT_TYPE_ROUND_FIRED], 0);
  EXPECT_GT(seen[v1::EVENT_TYPE_HIT], 0);

  // The scores over the protocol, then in the database once the session has ended.
  const v1::ServerMessage scores = instructor_->Request([&] {
    v1::ClientMessage get;
    get.mutable_get_scores()->set_session_id(session);
    return get;
  }());
  ASSERT_TRUE(scores.has_scores()) << scores.DebugString();
  EXPECT_EQ(scores.scores().shooters_size(), 4);
  std::uint32_t live_hits = 0, live_rounds = 0;
  for (const auto& s : scores.scores().shooters()) {
    live_hits += s.hits();
    live_rounds += s.rounds_fired();
  }
  ASSERT_TRUE(instructor_->Request(Command(session, [](v1::InstructorCommand& c) { c.mutable_end(); })).has_ack());
  instructor_.reset();
  ASSERT_EQ(server_->Stop().value_or(-1), 0) << server_->Log();
  auto store = db::SessionStore::Open(server_->Database(), {.read_only = true});
  ASSERT_TRUE(store.has_value()) << store.error().message;
  const auto stored = store->Scores(session);
  ASSERT_TRUE(stored.has_value()) << stored.error().message;
  ASSERT_EQ(stored->size(), 4u);
  std::uint32_t stored_hits = 0, stored_rounds = 0, stored_kills = 0;
  for (const auto& s : *stored) {
    stored_hits += s.hits;
    stored_rounds += s.rounds_fired;
    stored_kills += s.targets_destroyed;
  }
  // The bots left after the scores were asked for: nothing fired since.
  EXPECT_EQ(stored_hits, live_hits);
  EXPECT_EQ(stored_rounds, live_rounds);
  const auto events = store->Events(session);
  ASSERT_TRUE(events.has_value());
  std::map<std::string, std::uint32_t> counts;
  for (const auto& e : *events) {
    ++counts[e.type];
    if (e.type == "hit") {
      EXPECT_NE(e.other_entity_id, 0u);
      EXPECT_TRUE(e.point_local_m.has_value());
    }
  }
  EXPECT_EQ(counts["round_fired"], stored_rounds);
  EXPECT_EQ(counts["hit"], stored_hits);
  EXPECT_EQ(counts["destroyed"], stored_kills);
  EXPECT_EQ(counts["target_placed"], 8u);
  std::cout << "strafing bots: " << stored_rounds << " rounds, " << stored_hits << " hits, " << stored_kills
            << " kills; observer saw " << seen[v1::EVENT_TYPE_ROUND_FIRED] << " round_fired events\n"
            << run.out;
}


// ---- The range's terrain and weather

// A server configuration whose [range] takes `dem` (with `runway_north_m` for runway
// "27"'s threshold, or no runway if NaN), the origin at the synthetic DEM's centre
// (tests/data/terrain/README.md), written into `dir`.
std::filesystem::path RangeConfig(const std::filesystem::path& dir, const std::string& dem,
                                  double runway_north_m = std::numeric_limits<double>::quiet_NaN()) {
  double lat = 0.0, lon = 0.0;
  GeographicLib::UTMUPS::Reverse(11, true, 640000.0, 4000000.0, lat, lon);
  char origin[160];
  std::snprintf(origin, sizeof origin, "[origin]\nlatitude_deg = %.10f\nlongitude_deg = %.10f\naltitude_m = 200.0\n",
                lat, lon);
  const std::filesystem::path file = dir / "range.toml";
  std::ofstream out(file);
  out << origin << "\n[range]\ndem = \"" << dem << "\"\ngrid_spacing_m = 50.0\nradius_m = 5000.0\n";
  if (!std::isnan(runway_north_m))
    out << "\n[[range.runway]]\nname = \"27\"\nthreshold_north_m = " << runway_north_m
        << "\nthreshold_east_m = 1000.0\nheading_deg = 270.0\nlength_m = 2000.0\nwidth_m = 45.0\n";
  return file;
}

testing::ProcessResult RunWithConfig(const std::filesystem::path& dir, const std::filesystem::path& config) {
  return testing::RunProcess({SORTIE_SERVER_PATH, "--port", "0", "--db", (dir / "sortie.db").string(), "--config",
                              config.string()},
                             dir, std::chrono::seconds(60));
}

const std::string kSyntheticDem = std::string(SORTIE_TERRAIN_DATA_DIR) + "/synthetic-utm11.tif";

TEST(ServerStart, ARangeDemThatDoesNotExistIsAConfigurationErrorNamingIt) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-no-dem");
  const auto run = RunWithConfig(dir, RangeConfig(dir, "terrain/missing-range.tif"));
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  // Relative to the configuration file, so named with its directory.
  EXPECT_THAT(run.out + run.err, HasSubstr((dir / "terrain" / "missing-range.tif").string()));
  EXPECT_THAT(run.out + run.err, HasSubstr("range terrain"));
}

TEST(ServerStart, ARangeDemThatDoesNotParseIsAConfigurationErrorNamingIt) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-bad-dem");
  std::ofstream(dir / "garbage.tif") << "II*\0 this is not a GeoTIFF, whatever its name says\n";
  const auto run = RunWithConfig(dir, RangeConfig(dir, "garbage.tif"));
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_THAT(run.out + run.err, HasSubstr((dir / "garbage.tif").string()));
}

TEST(ServerStart, ARunwayOffTheDemIsAConfigurationErrorNamingTheRunway) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-runway-off-dem");
  // The grid is 5 km about the origin; the threshold 50 km north of it.
  const auto run = RunWithConfig(dir, RangeConfig(dir, kSyntheticDem, 50'000.0));
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_THAT(run.out + run.err, HasSubstr("runway 27"));
  EXPECT_THAT(run.out + run.err, HasSubstr("synthetic-utm11.tif"));
}

TEST(ServerStart, TheRangeDemLoadsAndSessionsAtTheOriginFlyOverIt) {
  // The control for the three above: the same configuration with the runway on the
  // valley floor starts, and a session at the range's origin names the DEM's terrain.
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-dem");
  testing::ServerOptions options;
  options.binary = SORTIE_SERVER_PATH;
  options.directory = dir;
  options.extra_args = {"--config", RangeConfig(dir, kSyntheticDem, -1000.0).string()};
  auto server = testing::ServerProcess::Start(options);
  ASSERT_TRUE(server.has_value()) << server.error();
  EXPECT_THAT(server->Log(), HasSubstr("range terrain 'synthetic-utm11.tif': 201 x 201 samples"));
  RawClient instructor(server->Port());
  ASSERT_TRUE(instructor.Hello(v1::ROLE_INSTRUCTOR, server->Token()).has_welcome());
  const v1::ServerMessage created = instructor.Request(CreateSessionMessage("555555"));
  ASSERT_TRUE(created.has_session_info()) << created.DebugString();
  const v1::TerrainInfo& terrain = created.session_info().terrain();
  EXPECT_EQ(terrain.name(), "synthetic-utm11.tif");
  EXPECT_NE(terrain.checksum(), 0u);
  ASSERT_EQ(terrain.runways_size(), 1);
  EXPECT_EQ(terrain.runways(0).name(), "27");
  EXPECT_NEAR(terrain.runways(0).elevation_m(), 200.0, 0.01);  // the valley floor, from the DEM
  ASSERT_EQ(server->Stop().value_or(-1), 0) << server->Log();
}

v1::Weather WeatherMessage(double wind_mps, double from_deg, v1::Turbulence turbulence, std::uint64_t seed) {
  v1::Weather w;
  w.set_wind_speed_mps(wind_mps);
  w.set_wind_from_deg(from_deg);
  w.set_turbulence(turbulence);
  w.set_seed(seed);
  return w;
}

TEST_F(ServerTest, BadWeatherIsRefusedNamingTheFieldWhileOthersFlyOnAndGoodWeatherIsAnnounced) {
  std::uint32_t healthy_entity = 0;
  auto healthy = Trainee("HEALTHY", &healthy_entity);
  std::uint32_t sequence = 0;
  std::uint64_t last_tick = 0;
  const auto still_served = [&] {
    healthy->Send(Input(++sequence, 0.1f));
    const auto s = healthy->NextSnapshot();
    ASSERT_TRUE(s.has_value());
    EXPECT_GT(s->tick(), last_tick);
    last_tick = s->tick();
  };
  still_served();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double kt500 = 500.0 * 1852.0 / 3600.0;
  const auto refused = [&](const v1::ClientMessage& m, const std::string& field, const std::string& value) {
    const v1::ServerMessage reply = instructor_->Request(m);
    ASSERT_TRUE(reply.has_error()) << reply.DebugString();
    EXPECT_EQ(reply.error().code(), v1::ERROR_CODE_INVALID_ARGUMENT) << reply.error().message();
    EXPECT_THAT(reply.error().message(), HasSubstr(field));
    EXPECT_THAT(reply.error().message(), HasSubstr(value));
    EXPECT_FALSE(reply.error().fatal());
    still_served();
  };
  const auto set_weather = [&](const v1::Weather& w) {
    v1::ClientMessage m;
    m.mutable_instructor_command()->set_session_id(session_);
    *m.mutable_instructor_command()->mutable_set_weather() = w;
    return m;
  };
  const auto create_with = [&](const v1::Weather& w) {
    v1::ClientMessage m = CreateSessionMessage("888888");
    *m.mutable_create_session()->mutable_weather() = w;
    return m;
  };
  refused(set_weather(WeatherMessage(nan, 250, v1::TURBULENCE_NONE, 1)), "SetWeather.wind_speed_mps", "nan");
  refused(set_weather(WeatherMessage(kt500, 250, v1::TURBULENCE_NONE, 1)), "SetWeather.wind_speed_mps", "(500 kt)");
  refused(set_weather(WeatherMessage(5, nan, v1::TURBULENCE_NONE, 1)), "SetWeather.wind_from_deg", "nan");
  refused(set_weather(WeatherMessage(5, 400, v1::TURBULENCE_NONE, 1)), "SetWeather.wind_from_deg", "400 deg");
  refused(set_weather(WeatherMessage(5, 250, static_cast<v1::Turbulence>(42), 1)), "SetWeather.turbulence", "42");
  refused(create_with(WeatherMessage(nan, 250, v1::TURBULENCE_NONE, 1)), "CreateSession.weather.wind_speed_mps",
          "nan");
  refused(create_with(WeatherMessage(kt500, 250, v1::TURBULENCE_MODERATE, 1)),
          "CreateSession.weather.wind_speed_mps", "(500 kt)");
  const auto clouds = [&](std::uint32_t oktas, double base_m, double tops_m) {
    v1::Weather w = WeatherMessage(5, 250, v1::TURBULENCE_NONE, 1);
    w.set_cloud_coverage_oktas(oktas);
    w.set_cloud_base_m(base_m);
    w.set_cloud_tops_m(tops_m);
    return w;
  };
  refused(set_weather(clouds(9, 1000, 2000)), "SetWeather.cloud_coverage_oktas",
          "9 oktas is outside 0..8");
  refused(set_weather(clouds(8, nan, 2000)), "SetWeather.cloud_base_m", "nan");
  refused(set_weather(clouds(8, 30000, 31000)), "SetWeather.cloud_base_m", "30000 m");
  refused(set_weather(clouds(8, 1000, 1010)), "SetWeather.cloud_tops_m",
          "1010 m is outside the base + 30 m (1030)");
  refused(create_with(clouds(3, 1000, 500)), "CreateSession.weather.cloud_tops_m", "500 m");

  // A good one is acknowledged and every member is told.
  const v1::ServerMessage ack = instructor_->Request(set_weather([&] {
    v1::Weather w = WeatherMessage(15.0 * 1852.0 / 3600.0, 250, v1::TURBULENCE_MODERATE, 4242);
    w.set_cloud_coverage_oktas(6);
    w.set_cloud_base_m(1200);
    w.set_cloud_tops_m(2500);
    return w;
  }()));
  ASSERT_TRUE(ack.has_ack()) << ack.DebugString();
  std::optional<v1::Event> announced;
  for (int i = 0; i < 500 && !announced; ++i) {
    const auto m = healthy->NextWhere([](const v1::ServerMessage& r) { return r.has_events(); });
    ASSERT_TRUE(m.has_value()) << "no event batch";
    for (const v1::Event& e : m->events().events())
      if (e.type() == v1::EVENT_TYPE_WEATHER) announced = e;
  }
  ASSERT_TRUE(announced.has_value());
  EXPECT_EQ(announced->text(),
            "weather: wind from 250 deg at 7.7 m/s, turbulence moderate, clouds BKN 6/8 base 1200 "
            "m tops 2500 m, "
            "seed 4242");
  // The event carries the weather itself, for the stations' clouds.
  ASSERT_TRUE(announced->has_weather());
  EXPECT_EQ(announced->weather().cloud_coverage_oktas(), 6u);
  EXPECT_EQ(announced->weather().cloud_base_m(), 1200.0);
  EXPECT_EQ(announced->weather().cloud_tops_m(), 2500.0);
  EXPECT_EQ(announced->weather().seed(), 4242u);
  EXPECT_GE(announced->tick(), ack.ack().tick());
  still_served();
  // The session flies on in its new weather: the healthy aircraft is still there.
  const auto s = healthy->NextSnapshot();
  ASSERT_TRUE(s.has_value());
  bool present = false;
  for (const auto& e : s->entities()) present = present || e.entity_id() == healthy_entity;
  EXPECT_TRUE(present);
}

}  // namespace
}  // namespace sortie::server

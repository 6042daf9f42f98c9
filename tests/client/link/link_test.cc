// The link against the real sortie-server (a child process on a free port of
// 127.0.0.1, its own database per test). Every wait is bounded and ends on a condition,
// not on a clock.
#include "client/link/link.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "tests/support/server_process.h"

namespace sortie::link {
namespace {

using namespace std::chrono_literals;
using sortie::testing::ServerProcess;

// Generous: a sanitizer build on a busy machine answers slowly, and a test that passes
// never waits this long.
constexpr auto kWait = 20s;

class LinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "link-test");
    auto server = ServerProcess::Start({SORTIE_SERVER_PATH, dir, "", {}});
    ASSERT_TRUE(server) << server.error();
    server_.emplace(std::move(*server));
  }

  void TearDown() override {
    if (!server_ || !server_->Running()) return;
    auto code = server_->Stop();
    ASSERT_TRUE(code) << code.error() << "\n" << server_->Log();
    EXPECT_EQ(*code, 0) << server_->Log();
  }

  // A link that has said Hello in `role` (instructors with the server's token).
  std::unique_ptr<Link> Open(v1::Role role, const std::string& name, LinkOptions options = {}) {
    auto l = std::make_unique<Link>(io_, options);
    auto connected = l->Connect(server_->Host(), server_->Port());
    EXPECT_TRUE(connected) << connected.error().message;
    if (!connected) return nullptr;
    HelloRequest hello;
    hello.role = role;
    hello.credentials = role == v1::ROLE_INSTRUCTOR ? server_->Token() : "";
    hello.client_name = name;
    auto welcome = l->Hello(hello);
    EXPECT_TRUE(welcome) << welcome.error().message;
    if (!welcome) return nullptr;
    return l;
  }

  v1::SessionInfo Create(Link& instructor, const std::string& join_code, bool start) {
    v1::CreateSession create;
    create.set_name("link-test");
    create.set_join_code(join_code);
    auto info = instructor.CreateSession(create);
    EXPECT_TRUE(info) << info.error().message;
    if (!info) return {};
    if (start) {
      v1::InstructorCommand command;
      command.set_session_id(info->session_id());
      command.mutable_start();
      auto ack = instructor.Command(command);
      EXPECT_TRUE(ack) << ack.error().message;
    }
    return *info;
  }

  static v1::JoinSession Join(std::uint32_t session, const std::string& code,
                              const std::string& callsign) {
    v1::JoinSession join;
    join.set_session_id(session);
    join.set_join_code(code);
    join.set_callsign(callsign);
    join.set_aircraft_type(v1::AIRCRAFT_TYPE_F16);
    return join;
  }

  boost::asio::io_context io_;  // first: outlives every link below
  std::optional<ServerProcess> server_;
};

TEST_F(LinkTest, HelloGetsWelcome) {
  Link l(io_);
  ASSERT_TRUE(l.Connect(server_->Host(), server_->Port()));
  EXPECT_TRUE(l.IsOpen());
  EXPECT_EQ(l.GetWelcome(), nullptr);
  auto welcome = l.Hello({v1::ROLE_TRAINEE, "", "link-test", ""});
  ASSERT_TRUE(welcome) << welcome.error().message;
  EXPECT_EQ(welcome->welcome.protocol_version(), 1u);
  EXPECT_EQ(welcome->welcome.tick_rate_hz(), 1000u);
  EXPECT_GT(welcome->welcome.heartbeat_timeout_ms(), 0u);
  EXPECT_NE(welcome->welcome.client_id(), 0u);
  EXPECT_FALSE(welcome->resumed);
  ASSERT_NE(l.GetWelcome(), nullptr);
  EXPECT_GT(l.Stats().bytes_received, 0u);
  EXPECT_GT(l.Stats().bytes_sent, 0u);
}

TEST_F(LinkTest, WrongInstructorTokenIsRefusedAndCloses) {
  Link l(io_);
  ASSERT_TRUE(l.Connect(server_->Host(), server_->Port()));
  auto welcome = l.Hello({v1::ROLE_INSTRUCTOR, "not-the-token", "link-test", ""});
  ASSERT_FALSE(welcome);
  EXPECT_EQ(welcome.error().kind, LinkErrorKind::kRefused);
  EXPECT_EQ(welcome.error().code, v1::ERROR_CODE_NOT_AUTHENTICATED);
  EXPECT_TRUE(welcome.error().fatal);
  EXPECT_NE(welcome.error().message.find("ERROR_CODE_NOT_AUTHENTICATED"), std::string::npos);
  EXPECT_FALSE(l.IsOpen());
  // Whatever comes next fails at once with the reason the connection ended.
  auto list = l.ListSessions();
  ASSERT_FALSE(list);
  EXPECT_EQ(list.error().code, v1::ERROR_CODE_NOT_AUTHENTICATED);
}

TEST_F(LinkTest, RequestsBeforeTheWelcomeFailWithoutAsking) {
  Link l(io_);
  auto early = l.ListSessions();
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().kind, LinkErrorKind::kNotConnected);
  ASSERT_TRUE(l.Connect(server_->Host(), server_->Port()));
  auto before_hello = l.ListSessions();
  ASSERT_FALSE(before_hello);
  EXPECT_EQ(before_hello.error().kind, LinkErrorKind::kNotConnected);
  EXPECT_TRUE(l.IsOpen());
  auto input = l.SendInput({});
  EXPECT_TRUE(input);  // inputs are not requests; the server says NOT_AUTHENTICATED
}

TEST_F(LinkTest, CreateJoinAndLeave) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "4242", /*start=*/false);
  ASSERT_NE(info.session_id(), 0u);
  EXPECT_EQ(info.join_code(), "4242");
  EXPECT_EQ(info.state(), v1::SESSION_STATE_CREATED);
  EXPECT_EQ(info.snapshot_rate_hz(), 60u);
  EXPECT_EQ(info.entities_size(), 0);

  auto list = instructor->ListSessions();
  ASSERT_TRUE(list) << list.error().message;
  ASSERT_EQ(list->sessions_size(), 1);
  EXPECT_EQ(list->sessions(0).session_id(), info.session_id());
  EXPECT_EQ(list->sessions(0).name(), "link-test");

  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  auto joined = trainee->JoinSession(Join(info.session_id(), "4242", "VIPER1"));
  ASSERT_TRUE(joined) << joined.error().message;
  EXPECT_NE(joined->entity_id(), 0u);
  EXPECT_FALSE(joined->resume_token().empty());
  EXPECT_EQ(joined->session().session_id(), info.session_id());
  EXPECT_TRUE(joined->session().join_code().empty()) << "only instructors see the join code";
  ASSERT_EQ(joined->session().entities_size(), 1);
  EXPECT_EQ(joined->session().entities(0).callsign(), "VIPER1");
  EXPECT_EQ(trainee->JoinedSessionId(), info.session_id());
  EXPECT_EQ(trainee->OwnEntityId(), joined->entity_id());
  EXPECT_EQ(trainee->SnapshotRateHz(), 60u);
  EXPECT_TRUE(trainee->JoinedAt());

  // An instructor joining sees the join code and the trainee's aircraft.
  auto watching = instructor->JoinSession(Join(info.session_id(), "", ""));
  ASSERT_TRUE(watching) << watching.error().message;
  EXPECT_EQ(watching->entity_id(), 0u);
  EXPECT_EQ(watching->session().join_code(), "4242");
  ASSERT_EQ(watching->session().entities_size(), 1);

  auto left = trainee->LeaveSession(info.session_id());
  ASSERT_TRUE(left) << left.error().message;
  EXPECT_EQ(left->session_id(), info.session_id());
  EXPECT_EQ(trainee->JoinedSessionId(), 0u);
  EXPECT_EQ(trainee->OwnEntityId(), 0u);

  // Leaving twice: the server says so, and the connection stays.
  auto again = trainee->LeaveSession(info.session_id());
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, v1::ERROR_CODE_NOT_IN_SESSION);
  EXPECT_FALSE(again.error().fatal);
  EXPECT_TRUE(trainee->IsOpen());

  // The aircraft is gone from what the instructor watches (bounded wait).
  bool gone = false;
  trainee.reset();
  for (int i = 0; i < 200 && !gone; ++i) {
    auto s = instructor->WaitForSnapshot(kWait);
    ASSERT_TRUE(s) << s.error().message;
    gone = s->entities_size() == 0;
  }
  EXPECT_TRUE(gone);
}

TEST_F(LinkTest, InputsAreAcknowledgedThroughLastInputSequence) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "1111", /*start=*/true);
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  ASSERT_TRUE(trainee->JoinSession(Join(info.session_id(), "1111", "ACK")));

  std::uint64_t snapshots_seen = 0;
  std::uint32_t own_sequence = 0;
  trainee->SetSnapshotHandler([&](const v1::Snapshot& s) {
    ++snapshots_seen;
    if (const v1::EntityState* own = FindEntity(s, trainee->OwnEntityId()))
      own_sequence = own->last_input_sequence();
  });
  // Twenty inputs, one after each snapshot, then wait until the last is acknowledged.
  std::uint32_t last = 0;
  for (int i = 0; i < 20; ++i) {
    Input input;
    input.stick_roll = 0.1;
    input.throttle = 0.6;
    auto sent = trainee->SendInput(input);
    ASSERT_TRUE(sent) << sent.error().message;
    EXPECT_EQ(*sent, last + 1) << "sequences increase by one";
    last = *sent;
    const std::uint64_t before = snapshots_seen;
    ASSERT_TRUE(trainee->RunUntil([&] { return snapshots_seen > before; }, kWait));
  }
  ASSERT_TRUE(trainee->RunUntil([&] { return own_sequence >= last; }, kWait))
      << "acknowledged " << own_sequence;
  EXPECT_EQ(own_sequence, last);
  const LinkStats& stats = trainee->Stats();
  EXPECT_EQ(stats.inputs_sent, 20u);
  EXPECT_EQ(stats.inputs_acknowledged, 20u);
  EXPECT_EQ(stats.last_acknowledged_sequence, last);
  EXPECT_EQ(stats.input_ack_us.Count(), 20u);
  EXPECT_GT(stats.snapshots_received, 0u);
  EXPECT_GT(stats.snapshot_interval_us.Count(), 0u);
  EXPECT_EQ(stats.errors_received, 0u);
}

TEST_F(LinkTest, ErrorsAboutInputsReachTheErrorHandlerAndTheLinkStays) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "1212", /*start=*/true);
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  std::vector<LinkError> errors;
  trainee->SetErrorHandler([&](const LinkError& e) { errors.push_back(e); });

  ASSERT_TRUE(trainee->SendInput({}));  // not in a session yet
  ASSERT_TRUE(trainee->RunUntil([&] { return errors.size() == 1; }, kWait));
  EXPECT_EQ(errors[0].code, v1::ERROR_CODE_NOT_IN_SESSION);
  EXPECT_FALSE(errors[0].fatal);

  ASSERT_TRUE(trainee->JoinSession(Join(info.session_id(), "1212", "NAN")));
  Input bad;
  bad.stick_roll = std::nan("");
  ASSERT_TRUE(trainee->SendInput(bad));
  ASSERT_TRUE(trainee->RunUntil([&] { return errors.size() == 2; }, kWait));
  EXPECT_EQ(errors[1].code, v1::ERROR_CODE_INVALID_INPUT);
  EXPECT_NE(errors[1].message.find("roll"), std::string::npos) << errors[1].message;
  EXPECT_TRUE(trainee->IsOpen());

  Input good;
  good.throttle = 0.5;
  auto sent = trainee->SendInput(good);
  ASSERT_TRUE(sent);
  ASSERT_TRUE(trainee->RunUntil(
      [&] { return trainee->Stats().last_acknowledged_sequence >= *sent; }, kWait));
  EXPECT_EQ(trainee->Stats().errors_received, 2u);
}

TEST_F(LinkTest, TraineeInstructorCommandIsDeniedAndSnapshotsContinue) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "2222", /*start=*/false);
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  ASSERT_TRUE(trainee->JoinSession(Join(info.session_id(), "2222", "ROGUE")));
  ASSERT_TRUE(trainee->WaitForSnapshot(kWait));

  v1::InstructorCommand start;
  start.set_session_id(info.session_id());
  start.mutable_start();
  auto denied = trainee->Command(start);
  ASSERT_FALSE(denied);
  EXPECT_EQ(denied.error().kind, LinkErrorKind::kRefused);
  EXPECT_EQ(denied.error().code, v1::ERROR_CODE_PERMISSION_DENIED);
  EXPECT_FALSE(denied.error().fatal);
  EXPECT_TRUE(trainee->IsOpen());

  const std::uint64_t before = trainee->Stats().snapshots_received;
  for (int i = 0; i < 3; ++i) {
    auto s = trainee->WaitForSnapshot(kWait);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->session_id(), info.session_id());
    EXPECT_EQ(s->state(), v1::SESSION_STATE_CREATED) << "the denied start changed nothing";
    EXPECT_NE(FindEntity(*s, trainee->OwnEntityId()), nullptr);
  }
  EXPECT_GE(trainee->Stats().snapshots_received, before + 3);
}

TEST_F(LinkTest, WrongJoinCodeIsRefusedAndTheRightOneWorks) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "3333", /*start=*/false);
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  auto wrong = trainee->JoinSession(Join(info.session_id(), "0000", "GOOSE"));
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().code, v1::ERROR_CODE_WRONG_JOIN_CODE);
  EXPECT_FALSE(wrong.error().fatal);
  EXPECT_EQ(trainee->JoinedSessionId(), 0u);
  auto right = trainee->JoinSession(Join(info.session_id(), "3333", "GOOSE"));
  ASSERT_TRUE(right) << right.error().message;
  EXPECT_NE(right->entity_id(), 0u);
}

TEST_F(LinkTest, UnknownSessionIsRefused) {
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  auto joined = trainee->JoinSession(Join(987654, "1", "NOBODY"));
  ASSERT_FALSE(joined);
  EXPECT_EQ(joined.error().code, v1::ERROR_CODE_UNKNOWN_SESSION);
}

TEST_F(LinkTest, DuplicateCallsignIsRefused) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "4444", /*start=*/false);
  auto first = Open(v1::ROLE_TRAINEE, "first");
  auto second = Open(v1::ROLE_TRAINEE, "second");
  ASSERT_TRUE(first && second);
  ASSERT_TRUE(first->JoinSession(Join(info.session_id(), "4444", "MAVERICK")));
  auto duplicate = second->JoinSession(Join(info.session_id(), "4444", "MAVERICK"));
  ASSERT_FALSE(duplicate);
  EXPECT_EQ(duplicate.error().code, v1::ERROR_CODE_DUPLICATE_CALLSIGN);
  EXPECT_NE(duplicate.error().message.find("MAVERICK"), std::string::npos);
  EXPECT_TRUE(second->JoinSession(Join(info.session_id(), "4444", "ICEMAN")));
}

TEST_F(LinkTest, PingMeasuresTheRoundTrip) {
  auto l = Open(v1::ROLE_OBSERVER, "observer");
  ASSERT_TRUE(l);
  auto rtt = l->Ping();
  ASSERT_TRUE(rtt) << rtt.error().message;
  EXPECT_GE(rtt->count(), 0);
  EXPECT_EQ(l->Stats().round_trip_us.Count(), 1u);
  // A fire-and-forget ping feeds the same figure.
  l->SendPing();
  ASSERT_TRUE(l->RunUntil([&] { return l->Stats().round_trip_us.Count() == 2; }, kWait));
}

TEST_F(LinkTest, EventsReachTheMembers) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "5555", /*start=*/false);
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  ASSERT_TRUE(trainee->JoinSession(Join(info.session_id(), "5555", "EVENTS")));
  bool started = false;
  trainee->SetEventHandler([&](const v1::EventBatch& batch) {
    for (const v1::Event& e : batch.events())
      started = started || e.type() == v1::EVENT_TYPE_SESSION_STARTED;
  });
  v1::InstructorCommand start;
  start.set_session_id(info.session_id());
  start.mutable_start();
  auto ack = instructor->Command(start);
  ASSERT_TRUE(ack) << ack.error().message;
  ASSERT_TRUE(trainee->RunUntil([&] { return started; }, kWait));
  EXPECT_GT(trainee->Stats().event_batches_received, 0u);
}

TEST_F(LinkTest, ResumeTokenGivesTheAircraftBack) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "6666", /*start=*/true);
  // The instructor watches first, so it hears the server notice the drop.
  ASSERT_TRUE(instructor->JoinSession(Join(info.session_id(), "", "")));
  bool dropped = false;
  instructor->SetEventHandler([&](const v1::EventBatch& batch) {
    for (const v1::Event& e : batch.events())
      dropped = dropped || e.type() == v1::EVENT_TYPE_DISCONNECTED;
  });
  std::string token;
  std::uint32_t entity = 0;
  {
    auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
    ASSERT_TRUE(trainee);
    auto joined = trainee->JoinSession(Join(info.session_id(), "6666", "PHOENIX"));
    ASSERT_TRUE(joined);
    token = joined->resume_token();
    entity = joined->entity_id();
  }  // the connection drops: the server holds the aircraft for the grace period
  ASSERT_TRUE(instructor->RunUntil([&] { return dropped; }, kWait));

  Link back(io_);
  ASSERT_TRUE(back.Connect(server_->Host(), server_->Port()));
  auto resumed = back.Hello({v1::ROLE_TRAINEE, "", "trainee", token});
  ASSERT_TRUE(resumed) << resumed.error().message;
  ASSERT_TRUE(resumed->resumed);
  EXPECT_EQ(resumed->resumed->entity_id(), entity);
  EXPECT_EQ(back.OwnEntityId(), entity);
  EXPECT_EQ(back.JoinedSessionId(), info.session_id());
  auto s = back.WaitForSnapshot(kWait);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_NE(FindEntity(*s, entity), nullptr);
}

TEST_F(LinkTest, ServerShutdownReachesTheErrorHandler) {
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  std::optional<LinkError> failure;
  trainee->SetErrorHandler([&](const LinkError& e) { failure = e; });
  auto code = server_->Stop();
  ASSERT_TRUE(code) << code.error();
  EXPECT_EQ(*code, 0) << server_->Log();
  ASSERT_TRUE(trainee->RunUntil([&] { return failure.has_value(); }, kWait));
  EXPECT_TRUE(failure->fatal);
  EXPECT_FALSE(trainee->IsOpen());
  // The server says why before it closes; a close without the reply is a lost link.
  if (failure->kind == LinkErrorKind::kRefused)
    EXPECT_EQ(failure->code, v1::ERROR_CODE_SERVER_SHUTTING_DOWN);
  else
    EXPECT_EQ(failure->kind, LinkErrorKind::kDisconnected);
  auto after = trainee->Ping();
  EXPECT_FALSE(after);
}

TEST_F(LinkTest, ManyAsynchronousLinksOnOneContext) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "7777", /*start=*/true);
  constexpr int kLinks = 5;
  std::vector<std::unique_ptr<Link>> links;
  int joined = 0, failed = 0;
  std::vector<int> snapshots(kLinks, 0);
  for (int k = 0; k < kLinks; ++k) {
    links.push_back(std::make_unique<Link>(io_));
    Link* l = links.back().get();
    l->SetSnapshotHandler([&snapshots, k](const v1::Snapshot&) { ++snapshots[k]; });
    l->AsyncConnect(server_->Host(), server_->Port(), [&, l, k](Result<void> c) {
      if (!c) return void(++failed);
      l->AsyncHello({v1::ROLE_TRAINEE, "", "async-" + std::to_string(k), ""},
                    [&, l, k](Result<HelloResult> h) {
                      if (!h) return void(++failed);
                      l->AsyncJoinSession(
                          Join(info.session_id(), "7777", "ASYNC-" + std::to_string(k)),
                          [&](Result<v1::Joined> j) {
                            if (j)
                              ++joined;
                            else
                              ++failed;
                          });
                    });
    });
  }
  ASSERT_TRUE(instructor->RunUntil([&] { return joined + failed == kLinks; }, kWait));
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(joined, kLinks);
  ASSERT_TRUE(instructor->RunUntil(
      [&] { return std::all_of(snapshots.begin(), snapshots.end(), [](int n) { return n >= 2; }); },
      kWait));
  std::set<std::uint32_t> entities;
  for (auto& l : links) entities.insert(l->OwnEntityId());
  EXPECT_EQ(entities.size(), static_cast<std::size_t>(kLinks));
}

// SessionSummary.tick (ListSessions, Welcome) and Pong.server_tick follow the running
// session (the server refreshes its session list every 100 ms), so after 500 ticks of
// snapshots both have moved on by at least 500 - 100.
TEST_F(LinkTest, PongAndSessionListCarryTheCurrentTick) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, "instructor");
  ASSERT_TRUE(instructor);
  const v1::SessionInfo info = Create(*instructor, "8888", /*start=*/true);
  auto trainee = Open(v1::ROLE_TRAINEE, "trainee");
  ASSERT_TRUE(trainee);
  ASSERT_TRUE(trainee->JoinSession(Join(info.session_id(), "8888", "TICK")));
  std::uint64_t first_snapshot_tick = 0, last_snapshot_tick = 0;
  trainee->SetSnapshotHandler([&](const v1::Snapshot& s) {
    if (first_snapshot_tick == 0) first_snapshot_tick = s.tick();
    last_snapshot_tick = s.tick();
  });
  auto list_before = instructor->ListSessions();
  ASSERT_TRUE(list_before);
  ASSERT_TRUE(trainee->Ping());
  const std::uint64_t pong_before = trainee->Stats().last_pong_server_tick;
  ASSERT_TRUE(trainee->RunUntil(
      [&] { return first_snapshot_tick > 0 && last_snapshot_tick > first_snapshot_tick + 500; },
      kWait));
  auto list_after = instructor->ListSessions();
  ASSERT_TRUE(list_after);
  EXPECT_GE(list_after->sessions(0).tick(), list_before->sessions(0).tick() + 400)
      << "the session ran 500 ticks; its summary should say so";
  ASSERT_TRUE(trainee->Ping());
  EXPECT_GE(trainee->Stats().last_pong_server_tick, pong_before + 400)
      << "Pong.server_tick: the session's tick";
}

TEST(LinkKeepalive, QuietLinksStayOpenOnlyWithKeepalive) {
  const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "link-keepalive");
  auto server =
      ServerProcess::Start({SORTIE_SERVER_PATH, dir, "", {"--heartbeat-timeout-ms", "1000"}});
  ASSERT_TRUE(server) << server.error();
  {
    boost::asio::io_context io;
    LinkOptions no_keepalive;
    no_keepalive.keepalive = false;
    Link quiet(io, no_keepalive), kept(io);
    std::optional<LinkError> quiet_error, kept_error;
    quiet.SetErrorHandler([&](const LinkError& e) { quiet_error = e; });
    kept.SetErrorHandler([&](const LinkError& e) { kept_error = e; });
    for (Link* l : {&quiet, &kept}) {
      ASSERT_TRUE(l->Connect(server->Host(), server->Port()));
      ASSERT_TRUE(l->Hello({v1::ROLE_OBSERVER, "", "keepalive", ""}));
    }
    ASSERT_TRUE(kept.RunUntil([&] { return quiet_error.has_value(); }, kWait));
    EXPECT_EQ(quiet_error->code, v1::ERROR_CODE_TIMEOUT) << quiet_error->message;
    EXPECT_FALSE(quiet.IsOpen());
    EXPECT_FALSE(kept_error) << kept_error->message;
    EXPECT_TRUE(kept.IsOpen());
    EXPECT_GT(kept.Stats().round_trip_us.Count(), 0u) << "the keepalive pings were answered";
  }
  auto code = server->Stop();
  ASSERT_TRUE(code) << code.error();
  EXPECT_EQ(*code, 0) << server->Log();
}

}  // namespace
}  // namespace sortie::link

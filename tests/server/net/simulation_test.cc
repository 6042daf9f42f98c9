// The server's simulation side without sockets: requests in, frames out, records to an
// in-memory log. Roles, join codes, inputs, commands, reconnection and the recorder's
// failures.
#include "server/net/simulation.h"

#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"

#include "shared/wire/entity_codec.h"
#include "shared/wire/framing.h"

namespace sortie::server {
namespace {

using ::testing::HasSubstr;


// Keeps everything the simulation reports.
struct MemoryLog : SessionLog {
  std::vector<db::SessionRecord> sessions;
  std::vector<std::pair<db::SessionId, db::SessionState>> states;
  std::vector<db::ParticipantRecord> participants;
  std::vector<db::EntityRecord> entities;
  std::vector<db::EntityId> removed;
  std::vector<db::SampleRecord> samples;
  std::vector<db::EventRecord> events;
  std::vector<db::ScoreRecord> scores;
  void SessionCreated(const db::SessionRecord& s) override { sessions.push_back(s); }
  void SessionStateChanged(db::SessionId id, db::SessionState s, db::Tick) override { states.emplace_back(id, s); }
  void ParticipantJoined(const db::ParticipantRecord& p) override { participants.push_back(p); }
  void EntityAdded(const db::EntityRecord& e) override { entities.push_back(e); }
  void EntityRemoved(db::SessionId, db::EntityId e, db::Tick) override { removed.push_back(e); }
  void Record(std::vector<db::SampleRecord> s, std::vector<db::EventRecord> e) override {
    samples.insert(samples.end(), s.begin(), s.end());
    events.insert(events.end(), e.begin(), e.end());
  }
  void ScoresFinal(db::SessionId, std::vector<db::ScoreRecord> s) override {
    scores.insert(scores.end(), s.begin(), s.end());
  }
};

v1::ServerMessage Decode(const Frame& frame) {
  wire::FrameReader reader;
  reader.Append(frame->data(), frame->size());
  const auto payload = reader.Next();
  v1::ServerMessage m;
  EXPECT_TRUE(payload && *payload && m.ParseFromArray((*payload)->data(), static_cast<int>((*payload)->size())));
  return m;
}

class SimulationTest : public ::testing::Test {
 protected:
  static constexpr ConnectionId kInstructor = 1, kTrainee = 2, kObserver = 3, kSecond = 4;

  void SetUp() override {
    SimulationOptions options;
    options.reconnect_grace_ticks = 2000;
    // Trims come back through the same inbound path as everything else: the test feeds
    // what the worker delivers into Handle (TickAndCollect).
    trims_ = std::make_unique<TrimWorker>([this](Inbound done) {
      std::lock_guard lock(trimmed_mutex_);
      trimmed_.push_back(std::move(done));
    });
    sim_ = std::make_unique<Simulation>(testing::TestAssets(), log_, *trims_, options);
    Open(kInstructor, v1::ROLE_INSTRUCTOR, "ctl");
    Open(kTrainee, v1::ROLE_TRAINEE, "station-1");
    Open(kObserver, v1::ROLE_OBSERVER, "tv");
    Open(kSecond, v1::ROLE_TRAINEE, "station-2");
  }

  void Open(ConnectionId c, v1::Role role, const std::string& name) { sim_->Handle({c, 0, ConnectionOpened{role, name}}); }

  // Sends a request, runs a tick, returns the replies to `from`.
  std::vector<v1::ServerMessage> Request(ConnectionId from, decltype(Inbound::body) body, std::uint32_t request_id = 9) {
    sim_->Handle({from, request_id, std::move(body)});
    return TickAndCollect(from);
  }

  std::vector<v1::ServerMessage> TickAndCollect(ConnectionId to) {
    {
      std::lock_guard lock(trimmed_mutex_);
      for (Inbound& done : trimmed_) sim_->Handle(std::move(done));
      trimmed_.clear();
    }
    sim_->Tick(loop_tick_++);
    last_ = sim_->TakeOutbound();
    std::vector<v1::ServerMessage> replies;
    for (const auto& r : last_.replies)
      if (r.connection == to) replies.push_back(Decode(r.frame));
    return replies;
  }

  range::SessionId CreateSession() {
    CreateSessionRequest request;
    request.config.name = "range day";
    request.config.origin = {22.99, 120.21, 10.0};
    request.config.join_code = "424242";
    request.origin = *geodesy::RangeOrigin::Make(request.config.origin);
    request.terrain = {&testing::FlatTerrain(10.0), nullptr};
    request.spawn = testing::TestSpawn();
    const auto replies = Request(kInstructor, std::move(request));
    EXPECT_EQ(replies.size(), 1u);
    EXPECT_EQ(replies.at(0).session_info().join_code(), "424242");
    EXPECT_EQ(replies.at(0).request_id(), 9u);
    return replies.at(0).session_info().session_id();
  }

  v1::ServerMessage Command(ConnectionId from, range::SessionId session, v1::InstructorCommand command) {
    command.set_session_id(session);
    const auto replies = Request(from, CommandRequest{session, command});
    EXPECT_EQ(replies.size(), 1u);
    return replies.empty() ? v1::ServerMessage{} : replies.front();
  }

  MemoryLog log_;
  std::mutex trimmed_mutex_;
  std::vector<Inbound> trimmed_;  // guarded by trimmed_mutex_
  std::unique_ptr<Simulation> sim_;
  // After the simulation: destroyed first, so no trim runs against a session gone.
  std::unique_ptr<TrimWorker> trims_;
  std::uint64_t loop_tick_ = 1;
  Outbound last_;
};

TEST_F(SimulationTest, TraineesJoinWithTheCodeAndUniqueCallsigns) {
  const auto sid = CreateSession();
  EXPECT_EQ(Request(kTrainee, JoinSessionRequest{99, "424242", "VIPER1", ""}).at(0).error().code(),
            v1::ERROR_CODE_UNKNOWN_SESSION);
  EXPECT_EQ(Request(kTrainee, JoinSessionRequest{sid, "000000", "VIPER1", ""}).at(0).error().code(),
            v1::ERROR_CODE_WRONG_JOIN_CODE);
  const auto joined = Request(kTrainee, JoinSessionRequest{sid, "424242", "VIPER1", "st-1"});
  ASSERT_TRUE(joined.at(0).has_joined());
  EXPECT_EQ(joined.at(0).joined().entity_id(), 1u);
  EXPECT_FALSE(joined.at(0).joined().resume_token().empty());
  EXPECT_TRUE(joined.at(0).joined().session().join_code().empty());  // only instructors see it
  ASSERT_EQ(last_.memberships.size(), 1u);
  EXPECT_EQ(last_.memberships[0].session, sid);
  EXPECT_EQ(last_.memberships[0].entity, 1u);
  EXPECT_EQ(Request(kSecond, JoinSessionRequest{sid, "424242", "VIPER1", ""}).at(0).error().code(),
            v1::ERROR_CODE_DUPLICATE_CALLSIGN);
  // Observers need the code but get no aircraft.
  const auto watching = Request(kObserver, JoinSessionRequest{sid, "424242", "", ""});
  EXPECT_EQ(watching.at(0).joined().entity_id(), 0u);
  ASSERT_EQ(log_.entities.size(), 1u);
  EXPECT_EQ(log_.entities[0].callsign, "VIPER1");
  EXPECT_EQ(log_.participants.size(), 2u);
}

TEST_F(SimulationTest, OnlyInstructorsCommandAndTheirCommandsTakeEffect) {
  const auto sid = CreateSession();
  Request(kTrainee, JoinSessionRequest{sid, "424242", "VIPER1", ""});
  v1::InstructorCommand start;
  start.mutable_start();
  EXPECT_EQ(Command(kTrainee, sid, start).error().code(), v1::ERROR_CODE_PERMISSION_DENIED);
  EXPECT_EQ(sim_->FindSessionForTest(sid)->State(), range::SessionState::kCreated);
  EXPECT_TRUE(Command(kInstructor, sid, start).has_ack());
  EXPECT_EQ(sim_->FindSessionForTest(sid)->State(), range::SessionState::kRunning);
  EXPECT_EQ(Command(kInstructor, sid, start).error().code(), v1::ERROR_CODE_INVALID_ARGUMENT);
  v1::InstructorCommand freeze;
  freeze.mutable_freeze()->set_entity_id(7);
  freeze.mutable_freeze()->set_frozen(true);
  EXPECT_EQ(Command(kInstructor, sid, freeze).error().code(), v1::ERROR_CODE_UNKNOWN_ENTITY);
  freeze.mutable_freeze()->set_entity_id(1);
  EXPECT_TRUE(Command(kInstructor, sid, freeze).has_ack());
  EXPECT_TRUE(sim_->FindSessionForTest(sid)->GetWorld().Find(1)->frozen);
  v1::InstructorCommand rate;
  rate.mutable_set_snapshot_rate()->set_hz(5);
  EXPECT_EQ(Command(kInstructor, sid, rate).error().code(), v1::ERROR_CODE_INVALID_ARGUMENT);
  v1::InstructorCommand end;
  end.mutable_end();
  EXPECT_TRUE(Command(kInstructor, sid, end).has_ack());
  EXPECT_EQ(Request(kSecond, JoinSessionRequest{sid, "424242", "LATE", ""}).at(0).error().code(),
            v1::ERROR_CODE_SESSION_CLOSED);
  ASSERT_GE(log_.states.size(), 2u);
  EXPECT_EQ(log_.states.front().second, db::SessionState::kRunning);
  EXPECT_EQ(log_.states.back().second, db::SessionState::kEnded);
}

TEST_F(SimulationTest, SnapshotsCarryEveryAircraftAndTheAppliedInput) {
  const auto sid = CreateSession();
  Request(kTrainee, JoinSessionRequest{sid, "424242", "VIPER1", ""});
  v1::InstructorCommand start;
  start.mutable_start();
  Command(kInstructor, sid, start);
  range::PilotInput input;
  input.sequence = 17;
  input.controls.stick = {0.2, 0.0, 0.0, 0.5};
  sim_->Handle({kTrainee, 0, InputRequest{input}});
  // Run until a snapshot is published after the input.
  v1::Snapshot snapshot;
  for (int i = 0; i < 100 && snapshot.entities_size() == 0; ++i) {
    TickAndCollect(kTrainee);
    for (const auto& b : last_.broadcasts)
      if (b.snapshot) snapshot = Decode(b.frame).snapshot();
  }
  ASSERT_EQ(snapshot.entities_size(), 1);
  EXPECT_EQ(snapshot.session_id(), sid);
  EXPECT_EQ(snapshot.state(), v1::SESSION_STATE_RUNNING);
  const auto entity = wire::DecodeEntity(snapshot.entities(0));
  ASSERT_TRUE(entity.has_value()) << entity.error().message;
  EXPECT_EQ(entity->last_input_sequence, 17u);
  EXPECT_EQ(entity->entity_id, 1u);
  EXPECT_EQ(sim_->Stats().inputs_applied, 1u);
  // 60 Hz: 60 snapshots per 1000 loop ticks.
  const auto before = sim_->Stats().snapshots_published;
  for (int i = 0; i < 1000; ++i) TickAndCollect(kTrainee);
  EXPECT_EQ(sim_->Stats().snapshots_published - before, 60u);
  // 50 Hz samples of the one aircraft over about a second of sim time.
  EXPECT_GE(log_.samples.size(), 50u);
  EXPECT_NEAR(log_.samples.back().latitude_deg, 22.99, 0.1);
}

TEST_F(SimulationTest, ADroppedTraineeGetsItsAircraftBackWithinTheGrace) {
  const auto sid = CreateSession();
  const auto joined = Request(kTrainee, JoinSessionRequest{sid, "424242", "VIPER1", ""});
  const std::string token = joined.at(0).joined().resume_token();
  sim_->Handle({kTrainee, 0, ConnectionClosed{}});
  TickAndCollect(kTrainee);
  EXPECT_NE(sim_->FindSessionForTest(sid)->GetWorld().Find(1), nullptr);  // held
  constexpr ConnectionId kBack = 10;
  Open(kBack, v1::ROLE_TRAINEE, "station-1");
  EXPECT_EQ(Request(kBack, ResumeRequest{"not-a-token"}).at(0).error().code(), v1::ERROR_CODE_INVALID_ARGUMENT);
  const auto resumed = Request(kBack, ResumeRequest{token});
  ASSERT_TRUE(resumed.at(0).has_joined());
  EXPECT_EQ(resumed.at(0).joined().entity_id(), 1u);
  // Dropped again and not back within the grace (2000 loop ticks here): removed.
  sim_->Handle({kBack, 0, ConnectionClosed{}});
  for (int i = 0; i < 2100; ++i) TickAndCollect(kBack);
  EXPECT_EQ(sim_->FindSessionForTest(sid)->GetWorld().Find(1), nullptr);
  EXPECT_THAT(log_.removed, ::testing::ElementsAre(1u));
}

TEST_F(SimulationTest, RecorderFailuresReachInstructorsOnly) {
  const auto sid = CreateSession();
  Request(kTrainee, JoinSessionRequest{sid, "424242", "VIPER1", ""});
  sim_->Handle({0, 0, RecorderFailure{"sortie.db: database or disk is full"}});
  TickAndCollect(kInstructor);
  bool to_instructors = false;
  for (const auto& b : last_.broadcasts) {
    if (b.snapshot) continue;
    const v1::ServerMessage m = Decode(b.frame);
    for (const auto& e : m.events().events())
      if (e.type() == v1::EVENT_TYPE_RECORDER_ERROR) {
        EXPECT_TRUE(b.instructors_only);
        EXPECT_THAT(e.text(), HasSubstr("disk is full"));
        to_instructors = true;
      }
  }
  EXPECT_TRUE(to_instructors);
}

TEST_F(SimulationTest, LeavingRemovesTheAircraftAndEndingEndsEverything) {
  const auto sid = CreateSession();
  Request(kTrainee, JoinSessionRequest{sid, "424242", "VIPER1", ""});
  EXPECT_EQ(Request(kSecond, LeaveSessionRequest{sid}).at(0).error().code(), v1::ERROR_CODE_NOT_IN_SESSION);
  EXPECT_TRUE(Request(kTrainee, LeaveSessionRequest{sid}).at(0).has_ack());
  EXPECT_EQ(sim_->FindSessionForTest(sid)->GetWorld().Find(1), nullptr);
  sim_->EndAllSessions("shutdown");
  TickAndCollect(kInstructor);
  EXPECT_EQ(sim_->FindSessionForTest(sid)->State(), range::SessionState::kEnded);
  EXPECT_EQ(log_.states.back().second, db::SessionState::kEnded);
}

TEST_F(SimulationTest, SessionsRunSideBySideWithoutTouchingEachOther) {
  const auto first = CreateSession();
  const auto second = CreateSession();
  ASSERT_NE(first, second);
  Request(kTrainee, JoinSessionRequest{first, "424242", "VIPER1", ""});
  Request(kSecond, JoinSessionRequest{second, "424242", "VIPER1", ""});  // same callsign, other session
  v1::InstructorCommand start;
  start.mutable_start();
  Command(kInstructor, first, start);
  for (int i = 0; i < 500; ++i) TickAndCollect(kTrainee);
  // Only the started session's time moved; each has its own aircraft 1.
  EXPECT_GE(sim_->FindSessionForTest(first)->GetWorld().CurrentTick(), 499u);
  EXPECT_EQ(sim_->FindSessionForTest(second)->GetWorld().CurrentTick(), 0u);
  EXPECT_NE(sim_->FindSessionForTest(first)->GetWorld().Find(1), nullptr);
  EXPECT_NE(sim_->FindSessionForTest(second)->GetWorld().Find(1), nullptr);
  // Snapshots go to each session's own members.
  std::set<range::SessionId> published;
  for (const auto& b : last_.broadcasts)
    if (b.snapshot) published.insert(b.session);
  for (int i = 0; i < 20 && published.size() < 2; ++i) {
    TickAndCollect(kTrainee);
    for (const auto& b : last_.broadcasts)
      if (b.snapshot) published.insert(b.session);
  }
  EXPECT_EQ(published, (std::set<range::SessionId>{first, second}));
}

}  // namespace
}  // namespace sortie::server

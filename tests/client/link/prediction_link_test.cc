// The own aircraft's prediction against the real sortie-server, through a proxy that
// adds 20 ms in each direction on 127.0.0.1; and a resumed trainee's stick working
// from its first input. Every wait is bounded and ends on a condition.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "client/link/link.h"
#include "client/link/own_prediction.h"
#include "shared/environment/terrain.h"
#include "tests/support/delay_proxy.h"
#include "tests/support/server_process.h"

namespace sortie::link {
namespace {

using namespace std::chrono_literals;
using sortie::testing::DelayProxy;
using sortie::testing::ServerProcess;

constexpr auto kWait = 20s;

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class PredictionLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "prediction-link-test");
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

  std::unique_ptr<Link> Open(v1::Role role, std::uint16_t port, const std::string& resume_token = "") {
    auto l = std::make_unique<Link>(io_);
    auto connected = l->Connect(server_->Host(), port);
    EXPECT_TRUE(connected) << connected.error().message;
    if (!connected) return nullptr;
    auto welcome = l->Hello({role, role == v1::ROLE_INSTRUCTOR ? server_->Token() : "", "prediction-test", resume_token});
    EXPECT_TRUE(welcome) << welcome.error().message;
    if (!welcome) return nullptr;
    if (!resume_token.empty()) {
      EXPECT_TRUE(welcome->resumed);
    }
    return l;
  }

  // A started session.
  std::uint32_t StartSession(Link& instructor) {
    v1::CreateSession create;
    create.set_name("prediction");
    create.set_join_code("2020");
    auto info = instructor.CreateSession(create);
    EXPECT_TRUE(info) << info.error().message;
    v1::InstructorCommand start;
    start.set_session_id(info->session_id());
    start.mutable_start();
    EXPECT_TRUE(instructor.Command(start));
    return info->session_id();
  }

  v1::Joined Join(Link& trainee, std::uint32_t session) {
    v1::JoinSession join;
    join.set_session_id(session);
    join.set_join_code("2020");
    join.set_callsign("PRED");
    join.set_aircraft_type(v1::AIRCRAFT_TYPE_F16);
    auto joined = trainee.JoinSession(join);
    EXPECT_TRUE(joined) << joined.error().message;
    return joined ? *joined : v1::Joined{};
  }

  boost::asio::io_context io_;
  std::optional<ServerProcess> server_;
};

TEST_F(PredictionLinkTest, CorrectionsOverTwentyMillisecondsEachWayMeetTheGoal) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, server_->Port());
  ASSERT_TRUE(instructor);
  const std::uint32_t session = StartSession(*instructor);
  DelayProxy proxy(server_->Host(), server_->Port(), 20ms);
  auto trainee = Open(v1::ROLE_TRAINEE, proxy.Port());
  ASSERT_TRUE(trainee);
  const v1::Joined joined = Join(*trainee, session);
  ASSERT_NE(joined.entity_id(), 0u);

  const auto models = vehicle::VehicleModels::Load();
  ASSERT_TRUE(models) << models.error().message;
  const auto terrain = environment::Terrain::Flat(joined.session().range_origin().altitude_m());
  ASSERT_TRUE(terrain);
  OwnPrediction prediction(*models, *terrain, control::ControlMode::kNormal);
  std::uint64_t states = 0;
  trainee->SetOwnStateHandler([&](const v1::OwnVehicleState& own) {
    ASSERT_TRUE(prediction.OnServerState(own)) << "own state refused";
    ++states;
  });

  // Inputs at 250 Hz and frames at 60 Hz, each from its own timer, for about 3 s of
  // rolls snapped side to side.
  const double start_s = NowS();
  boost::asio::steady_timer inputs(io_), frames(io_);
  std::function<void()> send_input = [&] {
    Input input;
    const double t = NowS() - start_s;
    input.stick_roll = std::fmod(t, 1.0) < 0.5 ? 0.8 : -0.8;
    input.stick_pitch = 0.2 * std::sin(2.0 * M_PI * 0.3 * t);
    input.throttle = 0.7;
    const double sent = NowS();
    if (auto sequence = trainee->SendInput(input)) prediction.OnInputSent(*sequence, ControlsOf(input), sent);
    inputs.expires_after(4ms);
    inputs.async_wait([&](const boost::system::error_code& ec) { if (!ec) send_input(); });
  };
  std::function<void()> draw_frame = [&] {
    prediction.PoseAt(NowS());
    frames.expires_after(16ms);
    frames.async_wait([&](const boost::system::error_code& ec) { if (!ec) draw_frame(); });
  };
  send_input();
  draw_frame();
  ASSERT_TRUE(trainee->RunUntil([&] { return states >= 180; }, kWait)) << "own states received: " << states;
  inputs.cancel();
  frames.cancel();

  const PredictionStats& s = prediction.Stats();
  std::printf("over 20 ms each way, %llu server states: position p50 %.0f mm p95 %.0f mm max %lld mm; "
              "attitude p50 %.0f mdeg p95 %.0f mdeg max %lld mdeg; %llu ticks replayed\n",
              static_cast<unsigned long long>(s.server_states), s.correction_mm.Percentile(0.5),
              s.correction_mm.Percentile(0.95), static_cast<long long>(s.correction_mm.Max()),
              s.correction_mdeg.Percentile(0.5), s.correction_mdeg.Percentile(0.95),
              static_cast<long long>(s.correction_mdeg.Max()), static_cast<unsigned long long>(s.ticks_simulated));
  ASSERT_GT(s.correction_mm.Count(), 100u);
  // The goal: median corrections below 0.1 m and 0.1 degrees.
  EXPECT_LT(s.correction_mm.Percentile(0.5), 100.0);
  EXPECT_LT(s.correction_mdeg.Percentile(0.5), 100.0);
  EXPECT_EQ(s.rejected_states, 0u);
  // The prediction ran ahead of the server: more ticks replayed than the server's.
  EXPECT_GT(s.ticks_simulated, 3000u);
}

TEST_F(PredictionLinkTest, AResumedTraineeFliesFromItsFirstInput) {
  auto instructor = Open(v1::ROLE_INSTRUCTOR, server_->Port());
  ASSERT_TRUE(instructor);
  const std::uint32_t session = StartSession(*instructor);
  auto first = Open(v1::ROLE_TRAINEE, server_->Port());
  ASSERT_TRUE(first);
  const v1::Joined joined = Join(*first, session);
  ASSERT_FALSE(joined.resume_token().empty());
  // The first connection flies 300 inputs, all applied.
  std::uint32_t acknowledged = 0;
  first->SetSnapshotHandler([&](const v1::Snapshot& s) {
    if (const v1::EntityState* own = FindEntity(s, joined.entity_id())) acknowledged = own->last_input_sequence();
  });
  Input level;
  level.throttle = 0.7;
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(first->SendInput(level));
  ASSERT_TRUE(first->RunUntil([&] { return acknowledged == 300; }, kWait)) << "acknowledged " << acknowledged;
  first.reset();  // the station goes away; the server keeps the aircraft for its grace period

  // A restarted station takes the aircraft back and counts its inputs from 1 again.
  auto second = Open(v1::ROLE_TRAINEE, server_->Port(), joined.resume_token());
  ASSERT_TRUE(second);
  std::uint32_t own_state_sequence = 0;
  acknowledged = 0;
  second->SetSnapshotHandler([&](const v1::Snapshot& s) {
    if (const v1::EntityState* own = FindEntity(s, joined.entity_id())) acknowledged = own->last_input_sequence();
  });
  second->SetOwnStateHandler([&](const v1::OwnVehicleState& own) { own_state_sequence = own.last_input_sequence(); });
  Input roll = level;
  roll.stick_roll = 1.0;
  auto sent = second->SendInput(roll);
  ASSERT_TRUE(sent);
  EXPECT_EQ(*sent, 1u);
  ASSERT_TRUE(second->RunUntil([&] { return acknowledged == 1 && own_state_sequence == 1; }, kWait))
      << "the resumed connection's first input was not applied (acknowledged " << acknowledged << ")";
}

}  // namespace
}  // namespace sortie::link

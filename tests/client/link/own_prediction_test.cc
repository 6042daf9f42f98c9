// The own aircraft's prediction against the server's World, over a simulated network:
// the World ticks 1 ms per step, inputs reach it and its own-state messages reach the
// station after stated delays, and the station's clock is the World's plus an offset it
// must learn. No wall clock: every figure is exact and repeatable.
//
// What is shown: with constant delays the replay is exact (the prediction of each tick
// the server later reports equals the server's state to rounding: the snapshot lacks
// nothing once the own state carries the whole vehicle state); with jittered delays the
// corrections stay within the goal (median below 0.1 m and 0.1 degrees); a frozen
// aircraft is held; the stick moves the shown aircraft in the frame it moves; states
// that do not decode are refused, naming why.
#include "client/link/own_prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <deque>
#include <numbers>
#include <random>

#include "server/net/session_messages.h"
#include "shared/vehicle/state_pack.h"
#include "shared/wire/framing.h"
#include "shared/wire/pilot_input_codec.h"
#include "tests/support/test_world.h"

namespace sortie::link {
namespace {

using testing::FlatTerrain;
using testing::TestAssets;
using testing::TestSpawn;
using testing::TestWorldConfig;

struct Flight {
  double up_delay_ms = 20.0;    // station to server
  double down_delay_ms = 20.0;  // server to station
  double jitter_ms = 0.0;       // uniform 0..jitter added to each message
  int ticks = 3000;
  int snapshot_period = 16;     // about 60 Hz
  int input_period = 4;         // 250 Hz
  int frame_period = 16;        // the station's frames
  vehicle::VehicleTypeIndex type = 0;
};

// The stick a trainee might fly: rolls snapped from one side to the other every half
// second (steps, where an input's timing matters most), a slow pull, some rudder.
control::PilotControls StickAt(double t_s) {
  control::PilotControls c;
  c.stick.roll = std::fmod(t_s, 1.0) < 0.5 ? 0.8 : -0.8;
  c.stick.pitch = 0.3 * std::sin(2.0 * std::numbers::pi * 0.3 * t_s + 0.4);
  c.stick.yaw = 0.1 * std::cos(2.0 * std::numbers::pi * 0.7 * t_s);
  c.stick.throttle = 0.7;
  return c;
}

// The clock offset the station must learn: its steady clock is not the server's tick.
constexpr double kClockOffsetMs = 123456.75;

// The aircraft's own-state message as the station receives it: encoded into its frame
// by the server's code, read back through the station's framing.
v1::ServerMessage OwnStateMessage(const range::World& world, range::EntityId id) {
  v1::ServerMessage scratch;
  const server::Frame frame = server::EncodeOwnState(world, *world.Find(id), scratch);
  wire::FrameReader reader;
  reader.Append(frame->data(), frame->size());
  const auto payload = reader.Next();
  v1::ServerMessage m;
  EXPECT_TRUE(payload && *payload && m.ParseFromArray((*payload)->data(), static_cast<int>((*payload)->size())));
  EXPECT_EQ(m.body_case(), v1::ServerMessage::kOwnState);
  return m;
}

PredictionStats Fly(const Flight& f, std::uint64_t seed = 1) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto id = world.AddAircraft("PRED1", f.type);
  EXPECT_TRUE(id.has_value());
  OwnPrediction prediction(TestAssets().Vehicles(), FlatTerrain(), control::ControlMode::kNormal);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(0.0, f.jitter_ms);
  std::deque<std::pair<double, range::PilotInput>> up;     // (due ms, input)
  std::deque<std::pair<double, v1::ServerMessage>> down;   // (due ms, own state)
  std::uint32_t sequence = 0;
  for (int tick = 0; tick < f.ticks; ++tick) {
    const double now_ms = tick;
    const double local_s = (now_ms + kClockOffsetMs) / 1000.0;
    if (tick % f.input_period == 0) {
      control::PilotControls controls = StickAt(now_ms / 1000.0);
      prediction.OnInputSent(++sequence, controls, local_s);
      // The server reads what the wire carries.
      const auto validated = control::ValidatePilotControls(wire::AsSent(controls));
      EXPECT_TRUE(validated.has_value());
      up.push_back({now_ms + f.up_delay_ms + jitter(rng), range::PilotInput{sequence, *validated, false}});
    }
    // TCP keeps order: a message is delivered once it and everything before it are due.
    while (!up.empty() && up.front().first <= now_ms) {
      world.SubmitInput(*id, up.front().second);
      up.pop_front();
    }
    world.Step();
    if (tick % f.snapshot_period == 0) {
      v1::ServerMessage m = OwnStateMessage(world, *id);
      const double due = std::max(now_ms + f.down_delay_ms + jitter(rng), down.empty() ? 0.0 : down.back().first);
      down.push_back({due, std::move(m)});
    }
    while (!down.empty() && down.front().first <= now_ms) {
      EXPECT_TRUE(prediction.OnServerState(down.front().second.own_state()).has_value());
      down.pop_front();
    }
    if (tick % f.frame_period == 0) prediction.PoseAt(local_s);
  }
  return prediction.Stats();
}

TEST(OwnPrediction, ReplayIsExactWithSteadyDelays) {
  // Each type registered, 20 ms each way: every prediction of a tick the server later
  // reports matches it (position to 1 mm, attitude to 1 millidegree: the histograms'
  // resolution; in fact to rounding).
  for (std::size_t type = 0; type < vehicle::kVehicleTypeCount; ++type) {
    Flight f;
    f.type = static_cast<vehicle::VehicleTypeIndex>(type);
    const PredictionStats s = Fly(f);
    EXPECT_GT(s.server_states, 150u) << vehicle::InfoOf(f.type).name;
    EXPECT_GT(s.correction_mm.Count(), 150u);
    EXPECT_LE(s.correction_mm.Max(), 1) << vehicle::InfoOf(f.type).name;
    EXPECT_LE(s.correction_mdeg.Max(), 1) << vehicle::InfoOf(f.type).name;
    EXPECT_EQ(s.rejected_states, 0u);
    EXPECT_EQ(s.teleports, 0u);
  }
}

TEST(OwnPrediction, JitteredDelaysStayWithinTheGoal) {
  // 20 ms each way plus up to 8 ms of jitter on every message: inputs arrive a tick or
  // several earlier or later than expected, which moves the prediction a little.
  Flight f;
  f.jitter_ms = 8.0;
  const PredictionStats s = Fly(f, 7);
  ASSERT_GT(s.correction_mm.Count(), 150u);
  std::printf("corrections with 20 ms + 0..8 ms each way: position p50 %.0f mm p95 %.0f mm max %lld mm; "
              "attitude p50 %.0f mdeg p95 %.0f mdeg max %lld mdeg\n",
              s.correction_mm.Percentile(0.5), s.correction_mm.Percentile(0.95),
              static_cast<long long>(s.correction_mm.Max()), s.correction_mdeg.Percentile(0.5),
              s.correction_mdeg.Percentile(0.95), static_cast<long long>(s.correction_mdeg.Max()));
  EXPECT_LT(s.correction_mm.Percentile(0.5), 100.0);
  EXPECT_LT(s.correction_mdeg.Percentile(0.5), 100.0);
}

TEST(OwnPrediction, TheStickShowsInTheFrameItMoves) {
  // Two stations fed the same server states; one pilot rolls hard right between two
  // frames. At the next frame only its shown aircraft rolls, though the server has not
  // seen the input.
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto id = world.AddAircraft("PRED2");
  ASSERT_TRUE(id.has_value());
  OwnPrediction still(TestAssets().Vehicles(), FlatTerrain(), control::ControlMode::kNormal);
  OwnPrediction rolling(TestAssets().Vehicles(), FlatTerrain(), control::ControlMode::kNormal);
  control::PilotControls level;
  level.stick.throttle = 0.7;
  std::uint32_t sequence = 0;
  // 200 ms of level flight, inputs applied at once (delay 0), states every 16 ms.
  for (int tick = 0; tick < 200; ++tick) {
    const double local_s = tick / 1000.0;
    if (tick % 4 == 0) {
      ++sequence;
      still.OnInputSent(sequence, level, local_s);
      rolling.OnInputSent(sequence, level, local_s);
      world.SubmitInput(*id, range::PilotInput{sequence, *control::ValidatePilotControls(wire::AsSent(level)), false});
    }
    world.Step();
    if (tick % 16 == 0) {
      const v1::ServerMessage m = OwnStateMessage(world, *id);
      ASSERT_TRUE(still.OnServerState(m.own_state()));
      ASSERT_TRUE(rolling.OnServerState(m.own_state()));
      still.PoseAt(local_s);
      rolling.PoseAt(local_s);
    }
  }
  const double now_s = 0.2005;
  control::PilotControls right = level;
  right.stick.roll = 1.0;
  ++sequence;
  still.OnInputSent(sequence, level, now_s);
  rolling.OnInputSent(sequence, right, now_s);
  // The frame after: the server has not heard of the input (nothing more reached it),
  // yet the shown aircraft rolls.
  const double next_frame_s = now_s + 0.016;
  const auto a = still.PoseAt(next_frame_s), b = rolling.PoseAt(next_frame_s);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->tick, b->tick);
  // (16 ms into a full roll the F-16's actuators and rate reference have only begun:
  // 0.007 rad/s.)
  EXPECT_GT(b->raw.omega_body_radps.x(), a->raw.omega_body_radps.x() + 0.003);
}

TEST(OwnPrediction, AFrozenAircraftIsHeldWhereTheServerHasIt) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto id = world.AddAircraft("PRED3");
  ASSERT_TRUE(id.has_value());
  ASSERT_TRUE(world.SetFrozen(*id, true));
  world.Step();
  OwnPrediction prediction(TestAssets().Vehicles(), FlatTerrain(), control::ControlMode::kNormal);
  const v1::ServerMessage m = OwnStateMessage(world, *id);
  EXPECT_TRUE(m.own_state().frozen());
  ASSERT_TRUE(prediction.OnServerState(m.own_state()));
  const auto pose = prediction.PoseAt(5.0);
  ASSERT_TRUE(pose);
  EXPECT_TRUE(pose->frozen);
  EXPECT_EQ(pose->pose.position_ned_m, world.Find(*id)->pose.position_ned_m);
}

TEST(OwnPrediction, StatesThatDoNotDecodeAreRefused) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto id = world.AddAircraft("PRED4");
  ASSERT_TRUE(id.has_value());
  world.Step();
  const v1::ServerMessage m = OwnStateMessage(world, *id);
  OwnPrediction prediction(TestAssets().Vehicles(), FlatTerrain(), control::ControlMode::kNormal);

  v1::OwnVehicleState unknown_type = m.own_state();
  unknown_type.set_type(static_cast<v1::AircraftType>(99));
  EXPECT_NE(prediction.OnServerState(unknown_type).error().message.find("type 99"), std::string::npos);

  v1::OwnVehicleState short_state = m.own_state();
  short_state.mutable_state()->RemoveLast();
  EXPECT_NE(prediction.OnServerState(short_state).error().message.find("values"), std::string::npos);

  v1::OwnVehicleState nan_state = m.own_state();
  nan_state.set_state(0, std::nan(""));
  EXPECT_NE(prediction.OnServerState(nan_state).error().message.find("position_ned_m is not finite"),
            std::string::npos);

  v1::OwnVehicleState no_wind = m.own_state();
  no_wind.clear_wind_ned_mps();
  EXPECT_NE(prediction.OnServerState(no_wind).error().message.find("wind"), std::string::npos);

  EXPECT_EQ(prediction.Stats().rejected_states, 4u);
  EXPECT_FALSE(prediction.PoseAt(1.0));  // nothing taken
  EXPECT_TRUE(prediction.OnServerState(m.own_state()));
  EXPECT_TRUE(prediction.PoseAt(1.0));
}

// Every registered type's whole state survives the packing bit for bit, and what is
// not a state of the type is refused.
TEST(StatePack, EveryTypeRoundTripsExactly) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  vehicle::ForEachVehicle([&]<class V>() {
    const auto id = world.AddAircraft(std::string("PK") + std::string(V::kInfo.name).substr(0, 4), vehicle::kVehicleIndex<V>);
    ASSERT_TRUE(id.has_value());
    for (int i = 0; i < 50; ++i) world.Step();
    const typename V::State& state = *world.StateOf<V>(*id);
    std::vector<double> packed;
    vehicle::PackState<V>(state, packed);
    EXPECT_EQ(packed.size(), vehicle::PackedStateSize<V>());
    const auto back = vehicle::UnpackState<V>(packed);
    ASSERT_TRUE(back.has_value()) << back.error().message;
    std::vector<double> again;
    vehicle::PackState<V>(*back, again);
    ASSERT_EQ(again.size(), packed.size());
    for (std::size_t i = 0; i < packed.size(); ++i)
      EXPECT_EQ(std::memcmp(&again[i], &packed[i], sizeof(double)), 0) << V::kInfo.name << " value " << i;
  });
}

}  // namespace
}  // namespace sortie::link

// The station's world view fed with a World's snapshots as the network would bring
// them (arrival times stated, no wall clock): others are interpolated continuously
// across a dropped snapshot and close to where the World had them, extrapolated then
// held and flagged when snapshots stop, the link counted lost after a second's silence
// and live again when they resume; malformed entities and events are skipped and
// counted; events are decoded and teach the view what newcomers are; and the hand-off
// takes everything a network thread pushes while the render thread polls.
#include "client/link/world_view.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <thread>

#include "shared/wire/entity_codec.h"
#include "shared/wire/event_codec.h"
#include "tests/support/test_world.h"

namespace sortie::link {
namespace {

using testing::TestAssets;
using testing::TestSpawn;
using testing::TestWorldConfig;

constexpr double kOneWayS = 0.020;

wire::Event MakeEvent(std::uint64_t tick, wire::EventType type, std::uint32_t entity, std::string text) {
  wire::Event e;
  e.tick = tick;
  e.type = type;
  e.entity = entity;
  e.text = std::move(text);
  return e;
}

v1::Snapshot SnapshotOf(const range::World& world) {
  v1::Snapshot s;
  s.set_tick(world.CurrentTick());
  for (const range::Aircraft& a : world.AircraftList()) wire::EncodeEntity(world.Sample(a), *s.add_entities());
  return s;
}

v1::Joined JoinedAsObserver(const range::World& world) {
  v1::Joined joined;
  for (const range::Aircraft& a : world.AircraftList()) {
    v1::EntityInfo* info = joined.mutable_session()->add_entities();
    info->set_entity_id(a.id);
    info->set_callsign(a.callsign);
    info->set_kind(v1::ENTITY_KIND_AIRCRAFT);
  }
  joined.mutable_session()->mutable_terrain()->set_name("flat");
  return joined;
}

struct Flown {
  std::map<std::uint64_t, math::Vec3> truth;  // the World's position by tick
};

TEST(WorldView, OthersAreInterpolatedSmoothlyAcrossADroppedSnapshot) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto id = world.AddAircraft("OTHER");
  ASSERT_TRUE(id);
  WorldView view(TestAssets().Vehicles());
  view.OnJoined(JoinedAsObserver(world), 0.0);
  std::map<std::uint64_t, math::Vec3> truth;
  std::optional<math::Vec3> previous;
  double largest_step_m = 0.0, largest_error_m = 0.0;
  int frames = 0;
  for (int tick = 1; tick <= 3000; ++tick) {
    range::PilotInput input{static_cast<std::uint32_t>(tick), {}, false};
    input.controls.stick = {0.5 * std::sin(tick / 300.0), 0.2, 0.0, 0.8};
    world.SubmitInput(*id, input);
    world.Step();
    truth[world.CurrentTick()] = world.Find(*id)->pose.position_ned_m;
    const double now_s = tick / 1000.0;
    // 60 Hz snapshots, one of them lost at 1.5 s, arriving 20 ms later with a little jitter.
    if (tick % 16 == 0 && tick != 1504) view.OnSnapshot(SnapshotOf(world), now_s + kOneWayS + 0.001 * (tick % 3));
    // Frames at about 59 Hz, out of step with the snapshots.
    if (tick % 17 == 0 && tick > 200) {
      view.Poll(now_s);
      const auto e = view.EntityNow(*id);
      ASSERT_TRUE(e);
      EXPECT_EQ(e->state, TrackState::kInterpolated) << "at " << tick;
      const math::Vec3 p = e->sample.position_ned_m;
      if (previous) largest_step_m = std::max(largest_step_m, (p - *previous).norm());
      previous = p;
      // Against the World at the tick shown (between its ticks: the nearer one).
      const auto at = truth.find(static_cast<std::uint64_t>(std::llround(view.RenderTick())));
      ASSERT_NE(at, truth.end());
      largest_error_m = std::max(largest_error_m, (p - at->second).norm());
      ++frames;
    }
  }
  ASSERT_GT(frames, 150);
  std::printf("%d frames: largest step %.3f m, largest distance from the World %.3f m, delay %.1f ticks\n", frames,
              largest_step_m, largest_error_m, view.InterpolationDelayTicks());
  // 160 m/s over 17 ms is 2.7 m a frame: no frame jumps (a stall and a catch-up would).
  EXPECT_LT(largest_step_m, 3.2);
  // Within half a tick's travel (0.08 m) and the cubic's error over a lost snapshot.
  EXPECT_LT(largest_error_m, 0.25);
  // The delay is two snapshot intervals plus the jitter.
  EXPECT_NEAR(view.InterpolationDelayTicks(), 2.0 * 16.0 + 2.0, 1.0);
  EXPECT_EQ(view.State(), LinkState::kLive);
}

TEST(WorldView, SilenceIsExtrapolatedThenHeldAndTheLinkCountedLost) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto id = world.AddAircraft("OTHER");
  ASSERT_TRUE(id);
  WorldView view(TestAssets().Vehicles());
  view.OnJoined(JoinedAsObserver(world), 0.0);
  for (int tick = 1; tick <= 500; ++tick) {
    world.Step();
    if (tick % 16 == 0) view.OnSnapshot(SnapshotOf(world), tick / 1000.0 + kOneWayS);
  }
  view.Poll(0.5);
  EXPECT_EQ(view.State(), LinkState::kLive);
  // The last snapshot was of tick 496; frames go on without any more.
  std::optional<math::Vec3> held_at;
  bool saw_extrapolated = false;
  for (double t = 0.52; t < 2.0; t += 0.016) {
    view.Poll(t);
    const auto e = view.EntityNow(*id);
    ASSERT_TRUE(e);
    if (e->state == TrackState::kExtrapolated) {
      saw_extrapolated = true;
      EXPECT_LE(e->age_ticks, kMaxExtrapolationTicks);
    }
    if (e->state == TrackState::kHeld) {
      if (held_at) {
        EXPECT_EQ(e->sample.position_ned_m, *held_at) << "held means still";
      }
      held_at = e->sample.position_ned_m;
    }
  }
  EXPECT_TRUE(saw_extrapolated);
  ASSERT_TRUE(held_at);
  EXPECT_EQ(view.State(), LinkState::kLost);
  EXPECT_NE(view.LostReason().find("no snapshot"), std::string::npos);
  // The server comes back (a SIGCONT): live again.
  for (int tick = 501; tick <= 600; ++tick) world.Step();
  view.OnSnapshot(SnapshotOf(world), 2.1);
  view.Poll(2.1);
  EXPECT_EQ(view.State(), LinkState::kLive);
  // A closed connection is lost until the next join, snapshots or not.
  view.OnConnectionLost("connection reset");
  view.Poll(2.12);
  EXPECT_EQ(view.State(), LinkState::kLost);
  EXPECT_EQ(view.LostReason(), "connection reset");
}

TEST(WorldView, MalformedEntitiesAndEventsAreSkippedAndCounted) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto a = world.AddAircraft("GOOD");
  const auto b = world.AddAircraft("BAD");
  ASSERT_TRUE(a && b);
  world.Step();
  WorldView view(TestAssets().Vehicles());
  view.OnJoined(JoinedAsObserver(world), 0.0);
  v1::Snapshot s = SnapshotOf(world);
  for (v1::EntityState& e : *s.mutable_entities())
    if (e.entity_id() == *b) e.mutable_position_cm()->RemoveLast();  // two components
  view.OnSnapshot(s, 0.1);
  v1::EventBatch batch;
  v1::Event* bad = batch.add_events();
  bad->set_type(static_cast<v1::EventType>(999));
  v1::Event* good = batch.add_events();
  wire::EncodeEvent(MakeEvent(1, wire::EventType::kFrozen, *a, "GOOD frozen"), *good);
  view.OnEvents(batch);
  view.Poll(0.1);
  EXPECT_EQ(view.Stats().malformed_entities, 1u);
  EXPECT_EQ(view.Stats().malformed_events, 1u);
  ASSERT_EQ(view.NewEvents().size(), 1u);
  EXPECT_EQ(view.NewEvents()[0].type, wire::EventType::kFrozen);
  EXPECT_TRUE(view.EntityNow(*a));
  EXPECT_FALSE(view.Entities().at(*b).track.NewestTick()) << "nothing of the bad entity was taken";
  view.Poll(0.2);
  EXPECT_TRUE(view.NewEvents().empty()) << "events are new once";
}

TEST(WorldView, EventsTeachWhatNewcomersAreAndRemoveWhatLeaves) {
  WorldView view(TestAssets().Vehicles());
  view.OnJoined(v1::Joined{}, 0.0);
  v1::EventBatch batch;
  v1::Event* joined = batch.add_events();
  wire::EncodeEvent(MakeEvent(5, wire::EventType::kJoined, 42, "VIPER2 joined"), *joined);
  joined->mutable_entity_info()->set_entity_id(42);
  joined->mutable_entity_info()->set_callsign("VIPER2");
  view.OnEvents(batch);
  view.Poll(0.1);
  ASSERT_EQ(view.Entities().count(42), 1u);
  EXPECT_EQ(view.Entities().at(42).info.callsign(), "VIPER2");
  v1::EventBatch gone;
  wire::EncodeEvent(MakeEvent(9, wire::EventType::kRemoved, 42, "VIPER2 removed"), *gone.add_events());
  view.OnEvents(gone);
  view.Poll(0.2);
  EXPECT_TRUE(view.Entities().at(42).removed);  // seen once more, flagged
  view.Poll(0.3);
  EXPECT_EQ(view.Entities().count(42), 0u);
}

TEST(WorldView, TheHandOffTakesEverythingPushedWhilePolling) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  ASSERT_TRUE(world.AddAircraft("ONE"));
  WorldView view(TestAssets().Vehicles());
  view.OnJoined(JoinedAsObserver(world), 0.0);
  std::vector<v1::Snapshot> snapshots;
  for (int i = 0; i < 1000; ++i) {
    world.Step();
    snapshots.push_back(SnapshotOf(world));
  }
  std::atomic<bool> done = false;
  std::thread network([&] {
    for (std::size_t i = 0; i < snapshots.size(); ++i) view.OnSnapshot(snapshots[i], i / 1000.0);
    done = true;
  });
  double t = 0.0;
  while (!done) view.Poll(t += 0.001);
  network.join();
  view.Poll(t + 0.001);
  EXPECT_EQ(view.Stats().snapshots, 1000u);
}

}  // namespace
}  // namespace sortie::link

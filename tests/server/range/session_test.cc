// A range session's state machine and its publication schedule.
#include "server/range/session.h"

#include <gtest/gtest.h>

#include "tests/support/test_assets.h"
#include "tests/support/test_world.h"

namespace sortie::range {
namespace {

RangeSession MakeSession(std::uint32_t snapshot_rate, std::uint32_t sample_rate = 50) {
  SessionConfig config;
  config.name = "test";
  config.origin = {22.99, 120.21, 10.0};
  config.snapshot_rate_hz = snapshot_rate;
  config.sample_rate_hz = sample_rate;
  return RangeSession(1, config, *geodesy::RangeOrigin::Make(config.origin), testing::TestAssets(),
                      SessionTerrain{&testing::FlatTerrain(10.0), nullptr}, testing::TestSpawn());
}

TEST(RangeSession, StateMachineAllowsOnlyItsTransitions) {
  RangeSession s = MakeSession(60);
  EXPECT_EQ(s.State(), SessionState::kCreated);
  EXPECT_FALSE(s.Pause());
  EXPECT_FALSE(s.Resume());
  EXPECT_FALSE(s.Advance());  // sim time waits for the start
  EXPECT_TRUE(s.Start());
  EXPECT_FALSE(s.Start());
  EXPECT_TRUE(s.Advance());
  EXPECT_TRUE(s.Pause());
  EXPECT_FALSE(s.Advance());  // paused: frozen for everyone
  const Tick paused_at = s.GetWorld().CurrentTick();
  EXPECT_TRUE(s.Resume());
  EXPECT_TRUE(s.Advance());
  EXPECT_EQ(s.GetWorld().CurrentTick(), paused_at + 1);
  EXPECT_TRUE(s.End());
  EXPECT_FALSE(s.End());
  EXPECT_FALSE(s.Accepting());
  EXPECT_FALSE(s.Advance());
}

TEST(RangeSession, SnapshotsComeExactlyAtTheirRate) {
  for (std::uint32_t rate : {10u, 60u, 144u, 250u}) {
    RangeSession s = MakeSession(rate);
    int due = 0, longest_gap = 0, gap = 0;
    for (std::uint64_t tick = 1; tick <= 10'000; ++tick) {
      ++gap;
      if (s.SnapshotDue(tick)) {
        ++due;
        longest_gap = std::max(longest_gap, gap);
        gap = 0;
      }
    }
    EXPECT_EQ(due, static_cast<int>(10 * rate)) << rate;
    // Evenly spaced to the millisecond: no gap longer than ceil(1000 / rate).
    EXPECT_LE(longest_gap, static_cast<int>((1000 + rate - 1) / rate)) << rate;
  }
  RangeSession s = MakeSession(60);
  EXPECT_FALSE(s.SetSnapshotRate(9));
  EXPECT_FALSE(s.SetSnapshotRate(251));
  EXPECT_TRUE(s.SetSnapshotRate(120));
  EXPECT_EQ(s.Config().snapshot_rate_hz, 120u);
}

TEST(RangeSession, SamplesFollowSimTime) {
  RangeSession s = MakeSession(60, 50);
  s.Start();
  int samples = 0;
  for (int i = 0; i < 1000; ++i)
    if (s.Advance() && s.SampleDue()) ++samples;
  EXPECT_EQ(samples, 50);
  s.Pause();
  for (int i = 0; i < 1000; ++i)
    if (s.Advance() && s.SampleDue()) ++samples;
  EXPECT_EQ(samples, 50);  // nothing recorded while paused
}

}  // namespace
}  // namespace sortie::range

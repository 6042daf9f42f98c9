// The supervisor: neutral held for the home time, the cue eased in and out at the
// stated rate and acceleration without overshoot, every reason to park parks, and the
// emergency stop is latched until released.
#include "shared/motion/motion_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sortie::motion {
namespace {

constexpr double kDt = 0.005;  // 200 Hz

SupervisorInput AllWell() {
  SupervisorInput in;
  in.connected = in.following = in.session_running = true;
  in.snapshot_age_s = 0.01;
  return in;
}

TEST(MotionSupervisorTest, HomesThenEngagesWithinRateAndAccelerationWithoutOvershoot) {
  const SupervisorParams p;
  MotionSupervisor s(p);
  double previous = 0.0, previous_rate = 0.0, t = 0.0;
  while (t < p.home_time_s - kDt) {
    ASSERT_EQ(s.Update(AllWell(), kDt), 0.0);
    EXPECT_EQ(s.Mode(), MotionMode::kHoming);
    t += kDt;
  }
  for (int k = 0; k < 2000; ++k) {
    const double e = s.Update(AllWell(), kDt);
    const double rate = (e - previous) / kDt;
    ASSERT_LE(e, 1.0);
    ASSERT_LE(rate, 1.0 / p.engage_time_s + 1e-9);
    ASSERT_LE(std::abs(rate - previous_rate), p.max_accel_per_s2 * kDt + 1e-9);
    previous = e;
    previous_rate = rate;
  }
  EXPECT_EQ(s.Engagement(), 1.0);
  EXPECT_EQ(s.Mode(), MotionMode::kCueing);
}

TEST(MotionSupervisorTest, EveryReasonParksAndTheEmergencyStopIsLatched) {
  const SupervisorParams p;
  struct Case {
    SupervisorInput in;
    ParkReason reason;
  };
  std::vector<Case> cases;
  auto with = [](auto change) {
    SupervisorInput in = AllWell();
    change(in);
    return in;
  };
  cases.push_back({with([](auto& i) { i.shutdown = true; }), ParkReason::kShutdown});
  cases.push_back({with([](auto& i) { i.device_ok = false; }), ParkReason::kDeviceError});
  cases.push_back({with([](auto& i) { i.connected = false; }), ParkReason::kConnectionLost});
  cases.push_back({with([](auto& i) { i.following = false; }), ParkReason::kNotFollowing});
  cases.push_back({with([](auto& i) { i.snapshot_age_s = 0.25; }), ParkReason::kSnapshotsMissing});
  cases.push_back(
      {with([](auto& i) { i.snapshot_age_s = std::numeric_limits<double>::quiet_NaN(); }),
       ParkReason::kSnapshotsMissing});
  cases.push_back(
      {with([](auto& i) { i.session_running = false; }), ParkReason::kSessionNotRunning});
  cases.push_back({with([](auto& i) { i.crashed = true; }), ParkReason::kCrashed});
  cases.push_back({with([](auto& i) { i.frozen = true; }), ParkReason::kFrozen});
  cases.push_back({with([](auto& i) { i.emergency_stop = true; }), ParkReason::kEmergencyStop});
  for (const Case& c : cases) {
    MotionSupervisor s(p);
    for (int k = 0; k < 2000; ++k) s.Update(AllWell(), kDt);
    ASSERT_EQ(s.Engagement(), 1.0);
    double previous = 1.0;
    for (int k = 0; k < 2000; ++k) {
      const double e = s.Update(c.in, kDt);
      ASSERT_GE(previous - e, -1e-12);                              // only down
      ASSERT_LE((previous - e) / kDt, 1.0 / p.ease_time_s + 1e-9);  // at the ease rate
      previous = e;
    }
    EXPECT_EQ(s.Reason(), c.reason) << ToString(c.reason);
    EXPECT_EQ(s.Mode(), MotionMode::kParked) << ToString(c.reason);
    EXPECT_TRUE(s.AtNeutral());
    // All well again: it engages again, except after an emergency stop until released.
    for (int k = 0; k < 2000; ++k) s.Update(AllWell(), kDt);
    if (c.reason == ParkReason::kEmergencyStop) {
      EXPECT_EQ(s.Engagement(), 0.0);
      s.ReleaseEmergencyStop();
      for (int k = 0; k < 2000; ++k) s.Update(AllWell(), kDt);
    }
    EXPECT_EQ(s.Engagement(), 1.0) << ToString(c.reason);
  }
}

TEST(MotionSupervisorTest, BadStepsChangeNothing) {
  MotionSupervisor s{SupervisorParams{}};
  for (double dt :
       {std::numeric_limits<double>::quiet_NaN(), -1.0, std::numeric_limits<double>::infinity()})
    EXPECT_EQ(s.Update(AllWell(), dt), 0.0);
}

}  // namespace
}  // namespace sortie::motion

// The special effects: off means nothing, on means the stated amplitude (RMS of the
// noise effects, peak of the touchdown bump), scaled by what drives it, and the same
// seed gives the same run.
#include "shared/motion/motion_effects.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sortie::motion {
namespace {

EffectsParams NoneOn() {
  EffectsParams p;
  p.buffet = p.gun = p.rumble = p.touchdown = p.turbulence = false;
  return p;
}

double HeaveRms(MotionEffects& effects, const EffectsInput& input, int steps) {
  double sum = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double h = effects.Step(input).position_m.z();
    sum += h * h;
  }
  return std::sqrt(sum / steps);
}

TEST(MotionEffectsTest, EverythingOffGivesNothingWhateverTheInput) {
  MotionEffects effects(NoneOn(), 1);
  EffectsInput input{1.0, true, true, 50.0, 3.0, 5.0};
  for (int k = 0; k < 2000; ++k) {
    const PlatformPose o = effects.Step(input);
    ASSERT_EQ(o.position_m.norm() + std::abs(o.roll_rad) + std::abs(o.pitch_rad), 0.0);
  }
}

TEST(MotionEffectsTest, BuffetHasItsRmsAtFullIntensityAndScalesWithIt) {
  EffectsParams p = NoneOn();
  p.buffet = true;
  MotionEffects full(p, 7), half(p, 7);
  // 20 s of a 12 Hz three-tone noise: the tones' cross terms average out to < 1 %.
  EXPECT_NEAR(HeaveRms(full, EffectsInput{.buffet_intensity = 1.0}, 20000), p.buffet_heave_m,
              0.02 * p.buffet_heave_m);
  EXPECT_NEAR(HeaveRms(half, EffectsInput{.buffet_intensity = 0.5}, 20000), 0.5 * p.buffet_heave_m,
              0.02 * p.buffet_heave_m);
}

TEST(MotionEffectsTest, RumbleGrowsWithGroundSpeedAndStopsInTheAir) {
  EffectsParams p = NoneOn();
  p.rumble = true;
  MotionEffects effects(p, 3);
  const double taxi =
      HeaveRms(effects, EffectsInput{.on_ground = true, .ground_speed_mps = 10.0}, 20000);
  const double roll =
      HeaveRms(effects, EffectsInput{.on_ground = true, .ground_speed_mps = 40.0}, 20000);
  const double air =
      HeaveRms(effects, EffectsInput{.on_ground = false, .ground_speed_mps = 40.0}, 2000);
  EXPECT_NEAR(taxi, p.rumble_heave_m / 3.0, 0.03 * p.rumble_heave_m);
  EXPECT_NEAR(roll, p.rumble_heave_m, 0.03 * p.rumble_heave_m);  // capped at full speed
  EXPECT_EQ(air, 0.0);
}

TEST(MotionEffectsTest, TouchdownBumpFollowsTheSinkRateAndDiesAway) {
  EffectsParams p = NoneOn();
  p.touchdown = true;
  MotionEffects effects(p, 5);
  for (int k = 0; k < 100; ++k) effects.Step(EffectsInput{.on_ground = false});
  double peak = 0.0, last = 0.0;
  for (int k = 0; k < 2000; ++k) {
    last = effects.Step(EffectsInput{.on_ground = true, .sink_rate_mps = 1.5}).position_m.z();
    peak = std::max(peak, last);
  }
  // Peak of e^-t/tau sin(2 pi f t): below the amplitude, above its first quarter period's decay.
  const double amplitude = p.touchdown_m_per_mps * 1.5;
  EXPECT_LT(peak, amplitude);
  EXPECT_GT(peak, amplitude * std::exp(-0.25 / p.touchdown_hz / p.touchdown_decay_s));
  EXPECT_LT(std::abs(last), 1e-6);
  // A session that starts on the ground has no bump.
  MotionEffects parked(p, 5);
  for (int k = 0; k < 500; ++k)
    ASSERT_EQ(parked.Step(EffectsInput{.on_ground = true, .sink_rate_mps = 2.0}).position_m.z(),
              0.0);
}

TEST(MotionEffectsTest, GunShakesOnlyWhileFiring) {
  EffectsParams p = NoneOn();
  p.gun = true;
  MotionEffects effects(p, 9);
  EXPECT_EQ(HeaveRms(effects, EffectsInput{.firing = false}, 1000), 0.0);
  EXPECT_NEAR(HeaveRms(effects, EffectsInput{.firing = true}, 20000), p.gun_heave_m,
              0.03 * p.gun_heave_m);
}

TEST(MotionEffectsTest, TurbulenceFollowsSigmaAndNonFiniteInputsCountAsNone) {
  EffectsParams p = NoneOn();
  p.turbulence = true;
  MotionEffects effects(p, 11);
  EXPECT_NEAR(HeaveRms(effects, EffectsInput{.turbulence_sigma_mps = 2.0}, 20000),
              2.0 * p.turbulence_heave_m_per_mps, 0.03 * 2.0 * p.turbulence_heave_m_per_mps);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(HeaveRms(effects, EffectsInput{.turbulence_sigma_mps = nan}, 1000), 0.0);
}

TEST(MotionEffectsTest, SameSeedSameRunOtherSeedOtherRun) {
  EffectsParams p;
  MotionEffects a(p, 42), b(p, 42), c(p, 43);
  const EffectsInput in{.buffet_intensity = 1.0, .firing = true};
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const double ya = a.Step(in).position_m.z();
    ASSERT_EQ(ya, b.Step(in).position_m.z());
    differs |= ya != c.Step(in).position_m.z();
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace sortie::motion

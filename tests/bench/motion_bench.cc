// What one motion update costs (docs/PERFORMANCE.md): the washout's 1 ms step, the
// effects, the inverse kinematics of each kind of platform, the bisection that scales an
// unreachable pose back, the actuator limiter and a frame's encoding. The loop runs a
// few washout steps and one of each of the rest per update. Run on demand.
#include <benchmark/benchmark.h>

#include <cmath>

#include "client/motion/command_format.h"
#include "client/motion/platform_config.h"
#include "shared/motion/actuator_limiter.h"
#include "shared/motion/platform_kinematics.h"
#include "shared/motion/washout.h"

namespace sortie::motion {
namespace {

MotionConfig Load(const char* name) {
  auto config = LoadMotionConfig(std::string(SORTIE_SOURCE_DIR "/deploy/motion/") + name);
  if (!config) std::abort();
  return *config;
}

void BM_WashoutStep(benchmark::State& state) {
  Washout washout{WashoutParams{}};
  WashoutInput in;
  double t = 0.0;
  for (auto _ : state) {
    in.specific_force_body_mps2 = math::Vec3(std::sin(t), 0.5, -9.8 - std::cos(t));
    in.omega_body_radps = math::Vec3(0.3 * std::sin(t), 0.1, 0.05);
    benchmark::DoNotOptimize(washout.Step(in));
    t += 0.001;
  }
}
BENCHMARK(BM_WashoutStep);

void BM_EffectsStep(benchmark::State& state) {
  MotionEffects effects(EffectsParams{}, 1);
  const EffectsInput in{.buffet_intensity = 0.5,
                        .firing = true,
                        .on_ground = true,
                        .ground_speed_mps = 20.0,
                        .sink_rate_mps = 1.0,
                        .turbulence_sigma_mps = 1.0};
  for (auto _ : state) benchmark::DoNotOptimize(effects.Step(in));
}
BENCHMARK(BM_EffectsStep);

// Solve for a reachable pose, and ReachablePose for one twice out of reach (the
// bisection's 32 solves), per kind of platform.
void Kinematics(benchmark::State& state, const char* file, bool out_of_reach) {
  const MotionConfig config = Load(file);
  PlatformPose pose;
  pose.position_m = math::Vec3(0.005, -0.004, 0.006);
  pose.roll_rad = 0.05;
  pose.pitch_rad = -0.04;
  pose.yaw_rad = 0.03;
  if (out_of_reach) pose = Scaled(pose, 20.0);
  for (auto _ : state) {
    if (out_of_reach)
      benchmark::DoNotOptimize(ReachablePose(config.geometry, pose));
    else
      benchmark::DoNotOptimize(Solve(config.geometry, pose));
  }
}
BENCHMARK_CAPTURE(Kinematics, stewart_linear_solve, "stewart-linear.toml", false);
BENCHMARK_CAPTURE(Kinematics, stewart_linear_scale_back, "stewart-linear.toml", true);
BENCHMARK_CAPTURE(Kinematics, stewart_rotary_solve, "stewart-rotary.toml", false);
BENCHMARK_CAPTURE(Kinematics, stewart_rotary_scale_back, "stewart-rotary.toml", true);
BENCHMARK_CAPTURE(Kinematics, rps3_solve, "3rps-trainer.toml", false);
BENCHMARK_CAPTURE(Kinematics, rps3_scale_back, "3rps-trainer.toml", true);
BENCHMARK_CAPTURE(Kinematics, seat_2dof_solve, "2dof-seat.toml", false);

void BM_LimiterStep(benchmark::State& state) {
  const MotionConfig config = Load("stewart-linear.toml");
  const ActuatorCommand neutral = *Solve(config.geometry, PlatformPose{});
  ActuatorLimiter limiter(LimitsOf(config.geometry), neutral);
  ActuatorCommand target = neutral;
  double t = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < target.count; ++i)
      target.value[i] = neutral.value[i] + 0.02 * std::sin(t + i);
    benchmark::DoNotOptimize(limiter.Step(target, 0.005));
    t += 0.005;
  }
}
BENCHMARK(BM_LimiterStep);

void Encode(benchmark::State& state, const char* preset) {
  auto spec = PresetSpec(preset);
  auto format = CommandFormat::Parse(*spec);
  SinkFrame frame;
  frame.actuators.count = 6;
  for (std::size_t i = 0; i < 6; ++i) frame.actuators.value[i] = 0.1 * static_cast<double>(i) / 6.0;
  FrameBuffer buffer;
  for (auto _ : state) benchmark::DoNotOptimize(format->Encode(frame, buffer));
}
BENCHMARK_CAPTURE(Encode, smc3, "smc3");
BENCHMARK_CAPTURE(Encode, aa55, "aa55");
BENCHMARK_CAPTURE(Encode, flypt_udp, "flypt-udp");

}  // namespace
}  // namespace sortie::motion

BENCHMARK_MAIN();

// The angular-rate loop: its required moment inverts the rigid-body moment equation,
// the reference model and the integral advance as the header says, and with the F-16's
// gains the closed loop settles on an ideal plant and on one with the actuators' lag.
#include "shared/control/rate_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/aircraft/f16/f16_model.h"

namespace sortie::control {
namespace {

using math::Vec3;

constexpr double kDt = 1e-3;  // the simulation's 1 kHz step
constexpr double kEps = std::numeric_limits<double>::epsilon();
// The F-16's actuator time constant (shared/aircraft/f16/data/model_constants.csv).
constexpr double kActuatorTau = 0.0495;

const dynamics::MassProperties& F16Mass() {
  static const dynamics::MassProperties mass = aircraft::MakeEmbeddedF16Model({})->mass;
  return mass;
}

// Gains with distinct values per axis, so an axis wired to another's gain shows.
RateLoopGains TestGains() {
  RateLoopGains g;
  g.kp_per_s = Vec3(10.0, 7.0, 4.0);
  g.ki_per_s2 = Vec3(30.0, 20.0, 6.0);
  g.reference_time_constant_s = Vec3(0.1, 0.2, 0.4);
  return g;
}

Vec3 Uniform3(std::mt19937_64& rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  const double x = u(rng), y = u(rng), z = u(rng);
  return Vec3(x, y, z);
}

TEST(RateLoop, MakeRateLoopPreparesTheReferenceDecay) {
  const RateLoop loop = MakeRateLoop(TestGains(), kDt);
  EXPECT_EQ(loop.dt_s, kDt);
  EXPECT_EQ(loop.gains.kp_per_s, TestGains().kp_per_s);
  EXPECT_EQ(loop.gains.ki_per_s2, TestGains().ki_per_s2);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(loop.reference_decay[i], std::exp(-kDt / TestGains().reference_time_constant_s[i]))
        << i;
}

TEST(RateLoop, RequiredMomentGivesTheDesiredAccelerationThroughTheRigidBody) {
  const dynamics::MassProperties& mass = F16Mass();
  ASSERT_NE(mass.rotor_momentum_body, Vec3::Zero());  // the engine's gyroscopics take part
  const RateLoop loop = MakeRateLoop(aircraft::F16RateLoopGains(), kDt);
  std::mt19937_64 rng(20240611);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    RateLoopState state;
    state.reference_radps = Uniform3(rng, 1.5);
    state.error_integral_rad = Uniform3(rng, 0.2);
    const Vec3 omega = Uniform3(rng, 1.5);  // nonzero: the omega x (J omega + h) term counts
    const Vec3 command = Uniform3(rng, 2.0);
    const RateLoopOutput out = ComputeRateLoop(loop, mass, state, omega, command);
    const Vec3& nu = out.desired_acceleration_radps2;

    // The simulation's own moment equations (c1..c9) with M_req applied. Attitude,
    // velocity and force do not enter omega'.
    dynamics::RigidBodyState body;
    body.omega_body_radps = omega;
    body.velocity_body_mps = Vec3(200.0, 0.0, 10.0);
    const dynamics::RigidBodyRate rate = dynamics::RigidBodyDerivative(
        mass, body, dynamics::NedFromBody(body), Vec3::Zero(), out.required_moment_nm, 9.81);
    // And J omega' = M - omega x (J omega + h) solved directly.
    const Vec3 direct = mass.inertia_kg_m2.inverse() *
                        (out.required_moment_nm -
                         omega.cross(mass.inertia_kg_m2 * omega + mass.rotor_momentum_body));
    // M_req is about 1e6 N m here and c3..c9 about 1e-5 per kg m^2: a few roundings of
    // terms of order 10 rad/s^2 each (measured: at most 4e-15 rad/s^2). 1e-12 leaves
    // that a wide margin and is still 1e-10 of the accelerations checked.
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(rate.omega_body_radps2[i], nu[i], 1e-12) << i;
      EXPECT_NEAR(direct[i], nu[i], 1e-12) << i;
    }
    // Without the gyroscopic term the moment would be wrong by far more than that.
    const Vec3 without_gyroscopics = mass.inertia_kg_m2 * nu;
    EXPECT_GT((out.required_moment_nm - without_gyroscopics).norm(), 1.0);
  }
}

TEST(RateLoop, FeedForwardIsTheReferenceModelsRate) {
  const RateLoop loop = MakeRateLoop(TestGains(), kDt);
  RateLoopState state;
  state.reference_radps = Vec3(0.3, -0.2, 0.05);
  state.error_integral_rad = Vec3(0.01, -0.02, 0.03);
  const Vec3 omega(0.25, -0.1, 0.0);
  const Vec3 command(1.0, 0.4, -0.3);
  const RateLoopOutput out = ComputeRateLoop(loop, F16Mass(), state, omega, command);
  const RateLoopGains g = TestGains();
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    // The same division as the header's formula: bit-identical.
    EXPECT_EQ(out.reference_rate_radps2[i],
              (command[i] - state.reference_radps[i]) / g.reference_time_constant_s[i]);
    EXPECT_EQ(out.reference_radps[i], state.reference_radps[i]);
    EXPECT_EQ(out.error_radps[i], state.reference_radps[i] - omega[i]);
    // nu = omega_ref' + Kp e + Ki integral, to the rounding of the sum (4 ulps).
    EXPECT_DOUBLE_EQ(out.desired_acceleration_radps2[i],
                     out.reference_rate_radps2[i] + g.kp_per_s[i] * out.error_radps[i] +
                         g.ki_per_s2[i] * state.error_integral_rad[i]);
  }
}

TEST(RateLoop, ReferenceFollowsTheExactFirstOrderFilter) {
  const RateLoopGains g = TestGains();
  const RateLoop loop = MakeRateLoop(g, kDt);
  const Vec3 start(0.2, -0.5, 0.1);
  const Vec3 command(1.0, 0.5, -0.4);
  RateLoopState state;
  state.reference_radps = start;
  const bool frozen[3] = {false, false, false};
  constexpr int kSteps = 1000;
  for (int n = 1; n <= kSteps; ++n) {
    const RateLoopOutput out = ComputeRateLoop(loop, F16Mass(), state, Vec3::Zero(), command);
    AdvanceRateLoop(loop, out, command, frozen, state);
    for (int i = 0; i < 3; ++i) {
      const double tau = g.reference_time_constant_s[i];
      const double exact = command[i] + (start[i] - command[i]) * std::exp(-n * kDt / tau);
      // The product of n rounded decays departs from the exponential by about n eps,
      // and each update rounds once: 4 n eps of the step and 4 eps of the command bound
      // both. An Euler filter would be off by 1e-3 of the step after the first step.
      EXPECT_NEAR(
          state.reference_radps[i], exact,
          4.0 * n * kEps * std::fabs(start[i] - command[i]) + 4.0 * kEps * std::fabs(command[i]))
          << i << " " << n;
    }
  }
}

TEST(RateLoop, FrozenAxesKeepTheirIntegralAndOthersAccumulateError) {
  const RateLoop loop = MakeRateLoop(TestGains(), kDt);
  const Vec3 command(0.4, -0.6, 0.2);
  const Vec3 omega(0.1, 0.3, -0.2);
  for (int mask = 0; mask < 8; ++mask) {
    SCOPED_TRACE(mask);
    const bool frozen[3] = {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    RateLoopState state;
    state.reference_radps = Vec3(0.3, -0.2, 0.1);
    state.error_integral_rad = Vec3(0.05, -0.07, 0.02);
    const RateLoopState before = state;
    const RateLoopOutput out = ComputeRateLoop(loop, F16Mass(), state, omega, command);
    AdvanceRateLoop(loop, out, command, frozen, state);
    for (int i = 0; i < 3; ++i) {
      const double expected_integral =
          frozen[i] ? before.error_integral_rad[i]
                    : before.error_integral_rad[i] + out.error_radps[i] * kDt;
      EXPECT_EQ(state.error_integral_rad[i], expected_integral) << i;
      // Freezing holds only the integral: the reference moves on every axis.
      EXPECT_EQ(state.reference_radps[i],
                command[i] + (before.reference_radps[i] - command[i]) * loop.reference_decay[i])
          << i;
    }
  }
}

TEST(RateLoop, F16GainsMeetTheRouthHurwitzConditionWithTheActuatorLag) {
  // With a first-order actuator lag tau between nu and omega', the error obeys
  // tau e''' + e'' + Kp e' + Ki e = 0, stable if and only if Kp, Ki > 0 and Kp > tau Ki.
  const RateLoopGains g = aircraft::F16RateLoopGains();
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_GT(g.kp_per_s[i], 0.0);
    EXPECT_GT(g.ki_per_s2[i], 0.0);
    EXPECT_GT(g.kp_per_s[i], kActuatorTau * g.ki_per_s2[i]);
    EXPECT_GT(g.reference_time_constant_s[i], 0.0);
  }
}

// Closed loop on a plant with unit inertia per axis: omega' = a + disturbance, where
// the achieved acceleration a is nu itself (ideal) or nu through a first-order lag
// (the actuators). Euler on omega, exact on the lag, for whole seconds at 1 kHz.
struct ClosedLoopRun {
  Vec3 final_error = Vec3::Zero();          // command - omega at the end
  std::vector<Vec3> peak_error_per_second;  // max |command - omega| in each second
  Vec3 final_integral = Vec3::Zero();
};

ClosedLoopRun RunClosedLoop(const RateLoopGains& gains, const Vec3& command, double lag_tau_s,
                            const Vec3& disturbance, int seconds) {
  const RateLoop loop = MakeRateLoop(gains, kDt);
  const double lag_decay = lag_tau_s > 0.0 ? std::exp(-kDt / lag_tau_s) : 0.0;
  const bool frozen[3] = {false, false, false};
  RateLoopState state;
  Vec3 omega = Vec3::Zero(), achieved = Vec3::Zero();
  ClosedLoopRun run;
  run.peak_error_per_second.assign(seconds, Vec3::Zero());
  for (int n = 0; n < seconds * 1000; ++n) {
    const RateLoopOutput out = ComputeRateLoop(loop, F16Mass(), state, omega, command);
    const Vec3& nu = out.desired_acceleration_radps2;
    achieved = nu + (achieved - nu) * lag_decay;  // lag_decay 0: ideal, a = nu
    omega += (achieved + disturbance) * kDt;
    AdvanceRateLoop(loop, out, command, frozen, state);
    Vec3& peak = run.peak_error_per_second[n / 1000];
    peak = peak.cwiseMax((command - omega).cwiseAbs());
  }
  run.final_error = command - omega;
  run.final_integral = state.error_integral_rad;
  return run;
}

// A step of every axis at once (the ideal plant decouples them), of the size of the
// F-16's full-stick rates.
const Vec3 kStepCommand(3.0, 0.5, 0.05);

TEST(RateLoop, F16ClosedLoopSettlesOnAnIdealPlant) {
  const ClosedLoopRun run =
      RunClosedLoop(aircraft::F16RateLoopGains(), kStepCommand, 0.0, Vec3::Zero(), 5);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    // The feed-forward makes omega track the reference model; what is left decays with
    // the reference (exp(-5 s / 0.3 s) = 6e-8 for yaw) and the slowest PI mode
    // (exp(-zeta wn 5 s) = exp(-13.5) for yaw). Measured: yaw 5e-8 of its step, the
    // others far less; an unstable or undamped loop would not get near 1e-6.
    EXPECT_LT(std::fabs(run.final_error[i]), 1e-6 * kStepCommand[i]);
    // And decayed, not oscillated up: the fifth second's peak is far below the first's
    // (measured: 1.5e-6 of it for yaw, less for the others).
    EXPECT_LT(run.peak_error_per_second[4][i], 1e-3 * run.peak_error_per_second[0][i]);
  }
}

TEST(RateLoop, F16ClosedLoopSettlesWithTheActuatorLag) {
  const ClosedLoopRun run =
      RunClosedLoop(aircraft::F16RateLoopGains(), kStepCommand, kActuatorTau, Vec3::Zero(), 5);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    // The lag (a tenth of 1 / wn) moves the closed-loop poles only slightly, but delays
    // the feed-forward, so more of the step shows as error. Measured: yaw 4.9e-7 of its
    // step (the bound's tightest axis: its wn is the lowest), roll 7e-14, pitch 8e-11.
    EXPECT_LT(std::fabs(run.final_error[i]), 1e-6 * kStepCommand[i]);
    EXPECT_LT(run.peak_error_per_second[4][i], 1e-3 * run.peak_error_per_second[0][i]);
  }
}

TEST(RateLoop, ClosedLoopWithTheLagGrowsWhenRouthHurwitzFails) {
  // The harness above can tell: with Kp = tau Ki / 2 the lagged loop has a growing
  // oscillation (real part about (tau wn^2 - Kp) / 2 > 0, 0.1 /s for yaw), so once the
  // reference model's transient has gone (by second 2) each second's peak error exceeds
  // the one before, where the stable loop's falls by orders of magnitude.
  RateLoopGains g = aircraft::F16RateLoopGains();
  for (int i = 0; i < 3; ++i) g.kp_per_s[i] = 0.5 * kActuatorTau * g.ki_per_s2[i];
  const ClosedLoopRun run = RunClosedLoop(g, kStepCommand, kActuatorTau, Vec3::Zero(), 8);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    for (int second = 3; second < 8; ++second)
      EXPECT_GT(run.peak_error_per_second[second][i], run.peak_error_per_second[second - 1][i])
          << second;
  }
}

TEST(RateLoop, IntegralRemovesAConstantDisturbance) {
  // An unmodelled constant angular acceleration (a moment the inversion cannot see).
  const Vec3 disturbance(0.8, -0.4, 0.1);
  const RateLoopGains g = aircraft::F16RateLoopGains();
  const ClosedLoopRun with_integral = RunClosedLoop(g, Vec3::Zero(), kActuatorTau, disturbance, 5);
  RateLoopGains proportional_only = g;
  proportional_only.ki_per_s2.setZero();
  const ClosedLoopRun without =
      RunClosedLoop(proportional_only, Vec3::Zero(), kActuatorTau, disturbance, 5);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    // The slowest mode has decayed by exp(-13.5) = 1.4e-6 from a peak of about d / Kp.
    EXPECT_LT(std::fabs(with_integral.final_error[i]),
              1e-5 * std::fabs(disturbance[i]) / g.kp_per_s[i]);
    // The integral holds what cancels it: Ki integral = -d. The remaining error bounds
    // the difference (times Ki and Kp, 1e-5 of d).
    EXPECT_NEAR(g.ki_per_s2[i] * with_integral.final_integral[i], -disturbance[i],
                1e-4 * std::fabs(disturbance[i]));
    // Proportional alone settles where Kp (0 - omega) = -d: omega = d / Kp, so the error
    // command - omega is -d / Kp (to 1e-3 of d: its transient has long decayed).
    EXPECT_NEAR(without.final_error[i], -disturbance[i] / g.kp_per_s[i],
                1e-3 * std::fabs(disturbance[i]));
  }
}

}  // namespace
}  // namespace sortie::control

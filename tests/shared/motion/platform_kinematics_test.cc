// Platform kinematics against hand computations: linear and rotary Stewart, 3-RPS and
// the 2-DOF seat at neutral, in pure heave, roll and pitch; the rotary closed form and
// the 3-RPS joint constraints on random poses; reachability and its scaling back; and
// Validate() on geometries that cannot reach neutral.
#include "shared/motion/platform_kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "shared/math/units.h"
#include "shared/motion/platform_geometry.h"

namespace sortie::motion {
namespace {

using math::Vec3;
using units::DegToRad;

// Double arithmetic on O(1) m sizes: each hand value and each solved one carry a few
// ulps (~1e-16 m); 1e-12 leaves room for the sqrt and trig without hiding a real error.
constexpr double kLengthTolerance = 1e-12;
constexpr double kAngleTolerance = 1e-12;

ActuatorLimits Limits(double min, double max) { return ActuatorLimits{min, max, 1.0, 10.0}; }

// Six legs on easy points: base anchors a on the axes and the diagonal, platform
// anchors b = a/2, neutral height 1 m. Every leg length below is Pythagoras on
// P = c + R·b with R worked out by hand for the one angle involved.
StewartGeometry AxisStewart() {
  StewartGeometry g;
  g.base_anchors_m = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                      Vec3(0, -1, 0), Vec3(1, 1, 0),  Vec3(-1, -1, 0)};
  for (std::size_t i = 0; i < kStewartLegs; ++i)
    g.platform_anchors_m[i] = 0.5 * g.base_anchors_m[i];
  g.neutral_height_m = 1.0;
  g.limits.fill(Limits(0.5, 2.0));
  return g;
}

ActuatorCommand SolveOrFail(const PlatformGeometry& g, const PlatformPose& pose) {
  const std::optional<ActuatorCommand> c = Solve(g, pose);
  EXPECT_TRUE(c.has_value());
  return c.value_or(ActuatorCommand{});
}

TEST(StewartLinear, NeutralAndPureMotionsMatchHandLengths) {
  const PlatformGeometry g = AxisStewart();

  // Neutral: horizontal offset |a - b| = 0.5 (axis legs) or √0.5 (diagonal), height 1:
  // l = √(0.25 + 1) = √1.25 and √(0.5 + 1) = √1.5.
  ActuatorCommand c = SolveOrFail(g, PlatformPose{});
  ASSERT_EQ(c.count, 6);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c.value[i], std::sqrt(1.25), kLengthTolerance) << i;
  EXPECT_NEAR(c.value[4], std::sqrt(1.5), kLengthTolerance);
  EXPECT_NEAR(c.value[5], std::sqrt(1.5), kLengthTolerance);

  // Heave 0.1 m up (z down, so -0.1): height 1.1, l = √(0.25 + 1.21), √(0.5 + 1.21).
  PlatformPose heave;
  heave.position_m.z() = -0.1;
  c = SolveOrFail(g, heave);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c.value[i], std::sqrt(1.46), kLengthTolerance) << i;
  EXPECT_NEAR(c.value[4], std::sqrt(1.71), kLengthTolerance);

  // Roll φ right wing down: Rx(φ)(0, y, 0) = (0, y cos φ, y sin φ), so the right anchor
  // (y = +0.5) drops to -1 + 0.5 sin φ and comes in to 0.5 cos φ:
  //   leg 2 (a = (0, 1, 0)):   l² = (1 - 0.5 cos φ)² + (1 - 0.5 sin φ)²
  //   leg 3 (a = (0, -1, 0)):  l² = (1 - 0.5 cos φ)² + (1 + 0.5 sin φ)²
  //   leg 4 (a = (1, 1, 0)):   l² = 0.25 + (1 - 0.5 cos φ)² + (1 - 0.5 sin φ)²
  //   leg 0 on the roll axis:  l = √1.25 unchanged.
  const double phi = 0.2;
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), phi, 0.0, 0.0});
  const double cphi = 1 - 0.5 * std::cos(phi);
  EXPECT_NEAR(c.value[0], std::sqrt(1.25), kLengthTolerance);
  EXPECT_NEAR(c.value[2], std::hypot(cphi, 1 - 0.5 * std::sin(phi)), kLengthTolerance);
  EXPECT_NEAR(c.value[3], std::hypot(cphi, 1 + 0.5 * std::sin(phi)), kLengthTolerance);
  EXPECT_NEAR(c.value[4], std::sqrt(0.25 + cphi * cphi + std::pow(1 - 0.5 * std::sin(phi), 2)),
              kLengthTolerance);
  EXPECT_LT(c.value[2], c.value[3]);  // the right side went down

  // Pitch θ nose up: Ry(θ)(x, 0, 0) = (x cos θ, 0, -x sin θ): the front anchor rises.
  //   leg 0 (a = (1, 0, 0)):   l² = (1 - 0.5 cos θ)² + (1 + 0.5 sin θ)²
  //   leg 1 (a = (-1, 0, 0)):  l² = (1 - 0.5 cos θ)² + (1 - 0.5 sin θ)²
  //   leg 2 on the pitch axis: √1.25.
  const double theta = -0.15;
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), 0.0, theta, 0.0});
  const double ctheta = 1 - 0.5 * std::cos(theta);
  EXPECT_NEAR(c.value[0], std::hypot(ctheta, 1 + 0.5 * std::sin(theta)), kLengthTolerance);
  EXPECT_NEAR(c.value[1], std::hypot(ctheta, 1 - 0.5 * std::sin(theta)), kLengthTolerance);
  EXPECT_NEAR(c.value[2], std::sqrt(1.25), kLengthTolerance);

  // Yaw ψ: leg 0's top goes to (0.5 cos ψ, 0.5 sin ψ): l² = 2.25 - cos ψ.
  // Surge s: leg 0's top goes to (0.5 + s, 0): l² = (s - 0.5)² + 1.
  const double psi = 0.3;
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), 0.0, 0.0, psi});
  EXPECT_NEAR(c.value[0], std::sqrt(2.25 - std::cos(psi)), kLengthTolerance);
  c = SolveOrFail(g, PlatformPose{Vec3(0.2, 0, 0), 0.0, 0.0, 0.0});
  EXPECT_NEAR(c.value[0], std::sqrt(0.09 + 1.0), kLengthTolerance);
}

TEST(StewartLinear, OutOfRangeAndNonFinitePosesAreUnreachable) {
  const PlatformGeometry g = AxisStewart();
  PlatformPose high;
  high.position_m.z() = -1.0;  // 2 m above the base: axis legs √(0.25 + 4) > 2 m
  EXPECT_FALSE(Solve(g, high).has_value());
  high.position_m.z() = -0.9;  // 1.9 m: √(0.25 + 3.61) ≈ 1.965 and √(0.5 + 3.61) ≈ 2.027
  const ActuatorCommand values = ActuatorValuesUnchecked(g, high);
  EXPECT_NEAR(values.value[4], std::sqrt(4.11), kLengthTolerance);
  EXPECT_FALSE(Solve(g, high).has_value());  // the diagonal legs alone are too long
  PlatformPose low;
  low.position_m = Vec3(0.5, 0.0, 0.7);  // leg 0's top right above its foot, 0.3 m up
  EXPECT_NEAR(ActuatorValuesUnchecked(g, low).value[0], 0.3, kLengthTolerance);
  EXPECT_FALSE(Solve(g, low).has_value());
  PlatformPose nan;
  nan.roll_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Solve(g, nan).has_value());
  PlatformPose inf;
  inf.position_m.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Solve(g, inf).has_value());
}

TEST(StewartLinear, PairedAnchorsFollowTheNotesLayout) {
  // Base 120°k ± 10°, platform 120°k + 60° ± 5°, turned by 90°: leg 0 from base
  // 0 + 10 + 90 = 100° to platform 60 - 5 + 90 = 145°, leg 1 from base
  // 120 - 10 + 90 = 200° to platform 60 + 5 + 90 = 155°.
  const StewartAnchors a = PairedAnchors(0.5, 0.3, DegToRad(20.0), DegToRad(10.0), DegToRad(90.0));
  const auto angle_deg = [](const Vec3& v) { return units::RadToDeg(std::atan2(v.y(), v.x())); };
  EXPECT_NEAR(angle_deg(a.base_m[0]), 100.0, 1e-12);
  EXPECT_NEAR(angle_deg(a.base_m[1]), -160.0, 1e-12);
  EXPECT_NEAR(angle_deg(a.platform_m[0]), 145.0, 1e-12);
  EXPECT_NEAR(angle_deg(a.platform_m[1]), 155.0, 1e-12);
  EXPECT_NEAR(angle_deg(a.base_m[5]), 90.0 - 10.0, 1e-12);  // 240° + 120° - 10° + 90°
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    EXPECT_NEAR(a.base_m[i].norm(), 0.5, 1e-15);
    EXPECT_NEAR(a.platform_m[i].norm(), 0.3, 1e-15);
    EXPECT_EQ(a.base_m[i].z(), 0.0);
  }
}

// Rotary servos directly under their platform joints (vertical legs, r = 0.1 m), arms
// tangential (β = leg angle + 90°), arm 0.02 m, rod 0.1 m, neutral height 0.1 m. For
// the legs on the axes the pure motions below move the joint only radially and
// vertically, so the arm's plane sees the joint at height h above the shaft and
// offset e along the radius (perpendicular to the arm). The law of cosines on
// |tip - joint| = rod, with tip = (a cos α along the arm, a sin α up), gives
//   a² + e² + h² - 2·a·h·sin α = s²  →  sin α = (a² + e² + h² - s²) / (2·a·h).
constexpr double kArm = 0.02, kRod = 0.1, kHeight = 0.1, kRadius = 0.1;

StewartGeometry VerticalRotary() {
  StewartGeometry g;
  const double angles_deg[kStewartLegs] = {0, 90, 180, 270, 45, 225};
  RotaryServos servos{kArm, kRod, {}, {}};
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    const double t = DegToRad(angles_deg[i]);
    g.base_anchors_m[i] = Vec3(kRadius * std::cos(t), kRadius * std::sin(t), 0.0);
    g.platform_anchors_m[i] = g.base_anchors_m[i];
    servos.arm_beta_rad[i] = t + std::numbers::pi / 2;
  }
  g.rotary = servos;
  g.neutral_height_m = kHeight;
  g.limits.fill(Limits(DegToRad(-80), DegToRad(80)));
  return g;
}

double HandArmAngle(double e, double h) {
  return std::asin((kArm * kArm + e * e + h * h - kRod * kRod) / (2 * kArm * h));
}

TEST(StewartRotary, NeutralAndPureMotionsMatchTheLawOfCosines) {
  const PlatformGeometry g = VerticalRotary();

  // Neutral: e = 0, h = 0.1: sin α = (0.0004 + 0.01 - 0.01)/(0.004) = 0.1.
  ActuatorCommand c = SolveOrFail(g, PlatformPose{});
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c.value[i], std::asin(0.1), kAngleTolerance) << i;

  // Heave 5 mm up: h = 0.105.
  PlatformPose heave;
  heave.position_m.z() = -0.005;
  c = SolveOrFail(g, heave);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c.value[i], HandArmAngle(0.0, 0.105), kAngleTolerance);

  // Roll φ: the joint on +y (leg 1) goes to (0, r cos φ, -(H - r sin φ)):
  // e = r(1 - cos φ), h = H - r sin φ; the one on -y (leg 3) to h = H + r sin φ.
  const double phi = DegToRad(10);
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), phi, 0.0, 0.0});
  const double e_roll = kRadius * (1 - std::cos(phi));
  EXPECT_NEAR(c.value[1], HandArmAngle(e_roll, kHeight - kRadius * std::sin(phi)), kAngleTolerance);
  EXPECT_NEAR(c.value[3], HandArmAngle(e_roll, kHeight + kRadius * std::sin(phi)), kAngleTolerance);

  // Pitch θ nose up: the joint on +x (leg 0) rises, h = H + r sin θ; -x (leg 2) drops.
  const double theta = DegToRad(-7);
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), 0.0, theta, 0.0});
  const double e_pitch = kRadius * (1 - std::cos(theta));
  EXPECT_NEAR(c.value[0], HandArmAngle(e_pitch, kHeight + kRadius * std::sin(theta)),
              kAngleTolerance);
  EXPECT_NEAR(c.value[2], HandArmAngle(e_pitch, kHeight - kRadius * std::sin(theta)),
              kAngleTolerance);
}

TEST(StewartRotary, NoSolutionWhenTheRodCannotReach) {
  const PlatformGeometry g = VerticalRotary();
  PlatformPose up;
  up.position_m.z() = -0.03;  // joint 0.13 m above the shaft > arm + rod = 0.12 m
  EXPECT_FALSE(Solve(g, up).has_value());
  EXPECT_TRUE(std::isnan(ActuatorValuesUnchecked(g, up).value[0]));
}

// The Mini-6DOF platform (github.com/knaufinator/Mini-6DOF: README and Controller
// InverseKinematics.cpp), in metres. The firmware puts the servo shafts on the 16.00 mm
// circle at 30° either side of the pair centres (so every 60°) and the platform joints
// on the 15.75 mm circle at ±10°; its README's table swaps the two radii's names. In our layout:
// base pair separation 60°, platform 20°, turned by -30°; arms tangential, alternately ∓90° from
// the shaft's radius (the firmware's theta_s 150, -90, 30, ... at the same shafts).
StewartGeometry Mini6Dof() {
  StewartGeometry g;
  const StewartAnchors a =
      PairedAnchors(0.016, 0.01575, DegToRad(60.0), DegToRad(20.0), DegToRad(-30.0));
  g.base_anchors_m = a.base_m;
  g.platform_anchors_m = a.platform_m;
  g.neutral_height_m = 0.025517;
  RotaryServos servos{0.00725, 0.0285, {}, {false, true, false, true, false, true}};
  const double beta_deg[kStewartLegs] = {-90, 150, 30, -90, 150, 30};
  for (std::size_t i = 0; i < kStewartLegs; ++i) servos.arm_beta_rad[i] = DegToRad(beta_deg[i]);
  g.rotary = servos;
  g.limits.fill(ActuatorLimits{DegToRad(-60), DegToRad(60), DegToRad(400), DegToRad(6000)});
  return g;
}

TEST(StewartRotary, Mini6DofReachesItsNeutralHeightWithArmsLevel) {
  const PlatformGeometry g = Mini6Dof();
  ASSERT_TRUE(Validate(g).has_value());
  const ActuatorCommand c = SolveOrFail(g, PlatformPose{});
  // Measured: every arm at -0.00060° (the published 25.517 mm is rounded to 1 µm;
  // 1 µm of height is about 0.008° of arm here). Within 0.01° of level.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(units::RadToDeg(c.value[i]), 0.0, 0.01) << i;
    EXPECT_NEAR(c.value[i], c.value[0], 1e-12) << "the six legs are alike at neutral";
  }
  std::printf("Mini-6DOF neutral arm angle: %.5f deg\n", units::RadToDeg(c.value[0]));
}

// Arm tip in base axes (up = -z).
Vec3 ArmTip(const StewartGeometry& g, std::size_t i, double alpha) {
  const double beta = g.rotary->arm_beta_rad[i];
  return g.base_anchors_m[i] + g.rotary->arm_length_m * Vec3(std::cos(alpha) * std::cos(beta),
                                                             std::cos(alpha) * std::sin(beta),
                                                             -std::sin(alpha));
}

TEST(StewartRotary, RodLengthHoldsAtSolvedAnglesOnRandomPoses) {
  std::mt19937_64 rng(20240611);
  for (const StewartGeometry& g : {Mini6Dof(), VerticalRotary()}) {
    const double scale = g.neutral_height_m;
    std::uniform_real_distribution<double> move(-0.15 * scale, 0.15 * scale);
    std::uniform_real_distribution<double> turn(DegToRad(-12), DegToRad(12));
    int reachable = 0;
    double worst = 0.0;
    for (int n = 0; n < 2000; ++n) {
      const PlatformPose pose{Vec3(move(rng), move(rng), move(rng)), turn(rng), turn(rng),
                              turn(rng)};
      const std::optional<ActuatorCommand> c = Solve(g, pose);
      if (!c) continue;
      ++reachable;
      const math::Mat3 r = RotationOf(pose);
      const Vec3 centre = Vec3(0, 0, -g.neutral_height_m) + pose.position_m;
      for (std::size_t i = 0; i < kStewartLegs; ++i) {
        const Vec3 joint = centre + r * g.platform_anchors_m[i];
        const double error =
            std::abs((joint - ArmTip(g, i, c->value[i])).norm() - g.rotary->rod_length_m);
        worst = std::max(worst, error);
        // Rounding on mm-sized vectors is ~1e-18 m; 1e-9 m is the brief's bound.
        ASSERT_LT(error, 1e-9) << "leg " << i;
        // The branch nearer level: |α| < 90°.
        ASSERT_LT(std::abs(c->value[i]), std::numbers::pi / 2);
      }
    }
    EXPECT_GT(reachable, 500);
    std::printf("rotary: %d of 2000 random poses reachable, worst |tip-joint| - rod = %.3g m\n",
                reachable, worst);
  }
}

// g = 0.30 m, h = 0.20 m (the notes' check), neutral height 0.5 m.
Rps3Geometry Notes3Rps() {
  Rps3Geometry g;
  g.base_radius_m = 0.30;
  g.platform_radius_m = 0.20;
  g.neutral_height_m = 0.5;
  g.limits.fill(Limits(0.3, 0.8));
  return g;
}

TEST(Rps3, NeutralAndPureMotionsMatchHandLengths) {
  const Rps3Geometry rps = Notes3Rps();
  const PlatformGeometry g = rps;
  const double gr = rps.base_radius_m, h = rps.platform_radius_m, H = rps.neutral_height_m;
  const double s3 = std::sqrt(3.0) / 2;

  // Neutral: each leg spans g - h = 0.1 horizontally and 0.5 up: √(0.01 + 0.25).
  ActuatorCommand c = SolveOrFail(g, PlatformPose{});
  ASSERT_EQ(c.count, 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.value[i], std::sqrt(0.26), kLengthTolerance);

  // Heave 50 mm up: √(0.01 + 0.55²).
  PlatformPose heave;
  heave.position_m.z() = -0.05;
  c = SolveOrFail(g, heave);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.value[i], std::sqrt(0.01 + 0.3025), kLengthTolerance);

  // Pure roll φ: no yaw, no y; x = (h/2)(r11 - r22) = (h/2)(1 - cos φ). Leg 0's joint
  // (h, 0, 0) stays on the roll axis; leg 1's, h(-1/2, √3/2, 0), turns to
  // (-h/2, √3/2 h cos φ, √3/2 h sin φ) and leg 2's is its mirror in y:
  //   l0² = (x + h - g)² + H²
  //   l1² = (x - h/2 + g/2)² + 3/4 (g - h cos φ)² + (H - √3/2 h sin φ)²
  //   l2² = (x - h/2 + g/2)² + 3/4 (g - h cos φ)² + (H + √3/2 h sin φ)²
  const double phi = DegToRad(12);
  const double x_roll = h / 2 * (1 - std::cos(phi));
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), phi, 0.0, 0.0});
  EXPECT_NEAR(c.value[0], std::hypot(x_roll + h - gr, H), kLengthTolerance);
  const double side =
      std::pow(x_roll - h / 2 + gr / 2, 2) + 0.75 * std::pow(gr - h * std::cos(phi), 2);
  EXPECT_NEAR(c.value[1], std::sqrt(side + std::pow(H - s3 * h * std::sin(phi), 2)),
              kLengthTolerance);
  EXPECT_NEAR(c.value[2], std::sqrt(side + std::pow(H + s3 * h * std::sin(phi), 2)),
              kLengthTolerance);

  // Pure pitch θ: x = (h/2)(cos θ - 1); leg 0's joint goes to (x + h cos θ, 0, -H - h sin θ)
  // and legs 1 and 2, h(-1/2, ±√3/2, 0), to (x - h/2 cos θ, ±√3/2 h, -H + h/2 sin θ):
  //   l0² = (x + h cos θ - g)² + (H + h sin θ)²
  //   l1² = l2² = (x - h/2 cos θ + g/2)² + 3/4 (h - g)² + (H - h/2 sin θ)²
  const double theta = DegToRad(-9);
  const double x_pitch = h / 2 * (std::cos(theta) - 1);
  c = SolveOrFail(g, PlatformPose{Vec3::Zero(), 0.0, theta, 0.0});
  EXPECT_NEAR(c.value[0], std::hypot(x_pitch + h * std::cos(theta) - gr, H + h * std::sin(theta)),
              kLengthTolerance);
  const double l12 =
      std::sqrt(std::pow(x_pitch - h / 2 * std::cos(theta) + gr / 2, 2) +
                0.75 * std::pow(h - gr, 2) + std::pow(H - h / 2 * std::sin(theta), 2));
  EXPECT_NEAR(c.value[1], l12, kLengthTolerance);
  EXPECT_NEAR(c.value[2], l12, kLengthTolerance);

  // What the platform cannot do is ignored: asking surge, sway and yaw changes nothing.
  const ActuatorCommand asked_more =
      SolveOrFail(g, PlatformPose{Vec3(0.1, -0.2, 0.0), 0.0, theta, 0.4});
  for (int i = 0; i < 3; ++i) EXPECT_EQ(asked_more.value[i], c.value[i]);
}

// The yaw that makes r12 = r21 (notes 1a, condition 1), found by bisection on RotationOf
// rather than from the closed form.
double YawWithoutTwist(double roll, double pitch) {
  const auto twist = [&](double yaw) {
    const math::Mat3 r = RotationOf(PlatformPose{Vec3::Zero(), roll, pitch, yaw});
    return r(0, 1) - r(1, 0);
  };
  double lo = -0.5, hi = 0.5;  // twist(lo) and twist(hi) differ in sign for |angles| < 60°
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (twist(mid) > 0) == (twist(lo) > 0) ? lo = mid : hi = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Rps3, NotesExampleParasiticMotion) {
  // The notes (1a): g = 0.30, h = 0.20, roll -7.6°, pitch 18.1° → yaw -1.20°,
  // x -4.1 mm, y +4.0 mm. At exactly those angles we find yaw -1.2123°, x -4.156 mm,
  // y +4.022 mm (printed below). The notes' inputs are quoted to 0.1° (their check drew
  // random poses), and ±0.05° on both moves yaw by ±0.012°, x by ±0.02 mm and y by ±0.04 mm:
  // at roll -7.55°, pitch 18.05° this gives -1.201°, -4.139 mm, +3.985 mm, the notes'
  // figures. So the tolerances are the notes' last digit (±0.005°, ±0.05 mm) plus that.
  // The signs hold in our axes: the three conditions (r12 = r21, y = -h r21,
  // x = (h/2)(r11 - r22)) involve only x, y and the top-left 2x2 of R, never z, and R is
  // the same function of roll, pitch and yaw (Rz Ry Rx) in both. Read in our axes: with
  // the left wing down and the nose up, the platform centre moves 4.2 mm aft and 4.0 mm
  // right and yaws 1.2° nose left.
  const double roll = DegToRad(-7.6), pitch = DegToRad(18.1);
  const Rps3Parasitic p = ParasiticMotion(Notes3Rps(), roll, pitch);
  std::printf("3-RPS notes example: yaw %.4f deg, x %.4f mm, y %.4f mm\n",
              units::RadToDeg(p.yaw_rad), p.x_m * 1e3, p.y_m * 1e3);
  EXPECT_NEAR(units::RadToDeg(p.yaw_rad), -1.20, 0.005 + 0.012);
  EXPECT_NEAR(p.x_m * 1e3, -4.1, 0.05 + 0.02);
  EXPECT_NEAR(p.y_m * 1e3, 4.0, 0.05 + 0.04);
  const Rps3Parasitic rounded = ParasiticMotion(Notes3Rps(), DegToRad(-7.55), DegToRad(18.05));
  EXPECT_NEAR(units::RadToDeg(rounded.yaw_rad), -1.20, 0.005);
  EXPECT_NEAR(rounded.x_m * 1e3, -4.1, 0.05);
  EXPECT_NEAR(rounded.y_m * 1e3, 4.0, 0.05);

  // The closed form against conditions 1-3 worked from R itself: bisection to 1e-15 rad.
  const double yaw = YawWithoutTwist(roll, pitch);
  EXPECT_NEAR(p.yaw_rad, yaw, 1e-14);
  const math::Mat3 r = RotationOf(PlatformPose{Vec3::Zero(), roll, pitch, yaw});
  EXPECT_NEAR(p.y_m, -0.2 * r(1, 0), 1e-15);
  EXPECT_NEAR(p.x_m, 0.1 * (r(0, 0) - r(1, 1)), 1e-15);

  // The small-angle forms: yaw ≈ roll·pitch/2, x ≈ (h/4)(roll² - pitch²),
  // y ≈ -h·roll·pitch/2, to second order in the angles (relative 1e-3 at 0.02 rad).
  const Rps3Parasitic small = ParasiticMotion(Notes3Rps(), 0.01, 0.02);
  EXPECT_NEAR(small.yaw_rad, 0.01 * 0.02 / 2, 1e-3 * 1e-4);
  EXPECT_NEAR(small.x_m, 0.05 * (1e-4 - 4e-4), 1e-3 * 1.5e-5);
  EXPECT_NEAR(small.y_m, -0.2 * 0.01 * 0.02 / 2, 1e-3 * 2e-5);
}

TEST(Rps3, RandomPosesKeepEachJointInItsLegPlane) {
  const Rps3Geometry rps = Notes3Rps();
  const PlatformGeometry g = rps;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(DegToRad(-20), DegToRad(20));
  std::uniform_real_distribution<double> heave(-0.08, 0.08);
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    PlatformPose wanted{Vec3(0.0, 0.0, heave(rng)), angle(rng), angle(rng), 0.0};
    const PlatformPose actual = ActualPose(g, wanted);
    const math::Mat3 r = RotationOf(actual);
    const Vec3 centre = Vec3(0, 0, -rps.neutral_height_m) + actual.position_m;
    const std::optional<ActuatorCommand> c = Solve(g, wanted);
    for (int i = 0; i < 3; ++i) {
      const double t = i * 2 * std::numbers::pi / 3;
      const Vec3 radial(std::cos(t), std::sin(t), 0.0);
      const Vec3 tangent(-std::sin(t), std::cos(t), 0.0);
      const Vec3 joint = centre + r * (rps.platform_radius_m * radial);
      const double residual = std::abs(tangent.dot(joint));
      worst = std::max(worst, residual);
      ASSERT_LT(residual, 1e-9);  // metres; rounding on 0.3 m vectors is ~1e-17
      if (c) {
        EXPECT_NEAR(c->value[i], (joint - rps.base_radius_m * radial).norm(), kLengthTolerance);
      }
    }
  }
  std::printf("3-RPS: worst joint-plane residual over 5000 poses = %.3g m\n", worst);
}

TEST(Seat2Dof, PitchAndRollMapToTheTwoActuatorsByHand) {
  Seat2DofGeometry seat;
  seat.neutral_height_m = 0.3;
  seat.actuator_x_m = -0.25;  // behind the pivot
  seat.actuator_y_m = 0.2;
  seat.limits.fill(Limits(0.15, 0.45));
  const PlatformGeometry g = seat;
  // R = Ry(θ) Rx(φ) on (x, ∓y, 0): z = -x sin θ ± y sin φ cos θ (left: -y), and the
  // actuator's length is the height above the base, H - z:
  //   left  = H + x sin θ + y sin φ cos θ,  right = H + x sin θ - y sin φ cos θ.
  const auto left = [&](double phi, double theta) {
    return 0.3 - 0.25 * std::sin(theta) + 0.2 * std::sin(phi) * std::cos(theta);
  };
  const auto right = [&](double phi, double theta) {
    return 0.3 - 0.25 * std::sin(theta) - 0.2 * std::sin(phi) * std::cos(theta);
  };
  for (const auto& [phi, theta] :
       {std::pair{0.0, 0.0}, std::pair{0.2, 0.0}, std::pair{0.0, 0.3}, std::pair{-0.15, -0.25}}) {
    const ActuatorCommand c = SolveOrFail(g, PlatformPose{Vec3::Zero(), phi, theta, 0.0});
    ASSERT_EQ(c.count, 2);
    EXPECT_NEAR(c.value[0], left(phi, theta), kLengthTolerance);
    EXPECT_NEAR(c.value[1], right(phi, theta), kLengthTolerance);
    // Heave, surge, sway and yaw are not the seat's: ignored.
    const ActuatorCommand more =
        SolveOrFail(g, PlatformPose{Vec3(0.1, 0.1, -0.1), phi, theta, 0.5});
    EXPECT_EQ(more.value[0], c.value[0]);
    EXPECT_EQ(more.value[1], c.value[1]);
  }
  // Nose up lowers actuators behind the pivot; roll right lowers the right one.
  const ActuatorCommand up = SolveOrFail(g, PlatformPose{Vec3::Zero(), 0.0, 0.1, 0.0});
  EXPECT_LT(up.value[0], 0.3);
  const ActuatorCommand rolled = SolveOrFail(g, PlatformPose{Vec3::Zero(), 0.1, 0.0, 0.0});
  EXPECT_LT(rolled.value[1], rolled.value[0]);
}

TEST(PlatformDofs, EachKindNamesWhatItCanDo) {
  const DofSet stewart = PlatformDofs(AxisStewart());
  for (Dof d : {Dof::kSurge, Dof::kSway, Dof::kHeave, Dof::kRoll, Dof::kPitch, Dof::kYaw})
    EXPECT_TRUE(stewart.Has(d));
  const DofSet rps = PlatformDofs(Notes3Rps());
  EXPECT_EQ(rps.bits, DofSet{}.With(Dof::kHeave).With(Dof::kRoll).With(Dof::kPitch).bits);
  const DofSet seat = PlatformDofs(Seat2DofGeometry{});
  EXPECT_TRUE(seat.Has(Dof::kRoll) && seat.Has(Dof::kPitch));
  EXPECT_FALSE(seat.Has(Dof::kHeave) || seat.Has(Dof::kSurge) || seat.Has(Dof::kYaw));
  EXPECT_EQ(ActuatorCount(AxisStewart()), 6u);
  EXPECT_EQ(ActuatorCount(Notes3Rps()), 3u);
  EXPECT_EQ(ActuatorCount(Seat2DofGeometry{}), 2u);
}

// An SFX-100-like linear platform: base 0.30 m, platform 0.20 m, pairs 20° and 20°,
// neutral 0.5 m, each leg neutral ± 50 mm.
StewartGeometry TightStewart() {
  StewartGeometry g;
  const StewartAnchors a = PairedAnchors(0.30, 0.20, DegToRad(20), DegToRad(20));
  g.base_anchors_m = a.base_m;
  g.platform_anchors_m = a.platform_m;
  g.neutral_height_m = 0.5;
  const double neutral = (Vec3(0, 0, -0.5) + a.platform_m[0] - a.base_m[0]).norm();
  g.limits.fill(Limits(neutral - 0.05, neutral + 0.05));
  return g;
}

// The t with pose = Scaled(wanted, t), checked component by component.
double ScaleOf(const PlatformPose& pose, const PlatformPose& wanted) {
  const double w[6] = {wanted.position_m.x(), wanted.position_m.y(), wanted.position_m.z(),
                       wanted.roll_rad,       wanted.pitch_rad,      wanted.yaw_rad};
  const double p[6] = {pose.position_m.x(), pose.position_m.y(), pose.position_m.z(),
                       pose.roll_rad,       pose.pitch_rad,      pose.yaw_rad};
  int k = 0;
  for (int i = 1; i < 6; ++i)
    if (std::abs(w[i]) > std::abs(w[k])) k = i;
  const double t = p[k] / w[k];
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p[i], t * w[i], 1e-15 * std::abs(w[k]) + 1e-300);
  return t;
}

TEST(ReachablePose, ScalesBackAlongTheLineToTheEdge) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> move(-0.3, 0.3), turn(-0.8, 0.8);
  Rps3Geometry tight_rps = Notes3Rps();
  tight_rps.limits.fill(Limits(0.46, 0.56));  // neutral √0.26 ≈ 0.51 m ± 50 mm
  const PlatformGeometry geometries[] = {
      TightStewart(), Mini6Dof(), tight_rps,
      Seat2DofGeometry{0.3, -0.25, 0.2, {Limits(0.25, 0.35), Limits(0.25, 0.35)}}};
  for (const PlatformGeometry& g : geometries) {
    ASSERT_TRUE(Validate(g).has_value());
    const double size = std::visit([](const auto& x) { return x.neutral_height_m; }, g);
    int scaled = 0;
    for (int n = 0; n < 300; ++n) {
      const PlatformPose wanted{Vec3(move(rng), move(rng), move(rng)) * size, turn(rng), turn(rng),
                                turn(rng)};
      const PlatformPose got = ReachablePose(g, wanted);
      ASSERT_TRUE(IsReachable(g, got));
      if (IsReachable(g, wanted)) {
        EXPECT_EQ(got.roll_rad, wanted.roll_rad);
        EXPECT_EQ(got.position_m, wanted.position_m);
        continue;
      }
      ++scaled;
      const double t = ScaleOf(got, wanted);
      EXPECT_GE(t, 0.0);
      EXPECT_LT(t, 1.0);
      // 2^-32 ≈ 2.3e-10 is the bisection's bracket: 1e-6 further is out.
      EXPECT_FALSE(IsReachable(g, Scaled(wanted, t + 1e-6))) << "t = " << t;
    }
    EXPECT_GT(scaled, 100) << "geometry kind " << g.index();
  }
}

TEST(ReachablePose, ReachableNonFiniteAndHugePoses) {
  const PlatformGeometry g = TightStewart();
  PlatformPose small;
  small.position_m.z() = -0.01;
  small.pitch_rad = 0.02;
  const PlatformPose same = ReachablePose(g, small);
  EXPECT_EQ(same.position_m, small.position_m);
  EXPECT_EQ(same.pitch_rad, small.pitch_rad);

  PlatformPose nan = small;
  nan.yaw_rad = std::numeric_limits<double>::quiet_NaN();
  const PlatformPose neutral = ReachablePose(g, nan);
  EXPECT_EQ(neutral.position_m, Vec3::Zero());
  EXPECT_EQ(neutral.roll_rad, 0.0);
  EXPECT_EQ(neutral.yaw_rad, 0.0);
  PlatformPose inf = small;
  inf.position_m.x() = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(ReachablePose(g, inf).position_m, Vec3::Zero());

  const PlatformPose huge{Vec3(1e300, -1e300, 1e300), 1e300, -1e300, 1e300};
  EXPECT_TRUE(IsReachable(g, ReachablePose(g, huge)));
  // 3-RPS asked a NaN yaw it would ignore: still not a pose to act on.
  EXPECT_FALSE(Solve(Notes3Rps(), nan).has_value());
}

TEST(Validate, AcceptsTheTestGeometries) {
  for (const PlatformGeometry& g :
       {PlatformGeometry{AxisStewart()}, PlatformGeometry{VerticalRotary()},
        PlatformGeometry{Mini6Dof()}, PlatformGeometry{Notes3Rps()},
        PlatformGeometry{TightStewart()}}) {
    const auto r = Validate(g);
    EXPECT_TRUE(r.has_value()) << r.error().message;
  }
}

TEST(Validate, RejectsAGeometryThatCannotReachNeutral) {
  StewartGeometry linear = AxisStewart();
  linear.limits[4] = Limits(1.3, 2.0);  // neutral √1.5 ≈ 1.2247 m
  auto r = Validate(linear);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("actuator 4"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("neutral"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("1.22474"), std::string::npos) << r.error().message;

  StewartGeometry rotary = VerticalRotary();
  rotary.rotary->rod_length_m = 0.05;  // 0.05 + 0.02 < 0.1: no arm angle reaches
  r = Validate(rotary);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("no servo arm angle"), std::string::npos) << r.error().message;

  Rps3Geometry rps = Notes3Rps();
  rps.limits[1].max = 0.4;  // neutral √0.26 ≈ 0.51 m
  r = Validate(rps);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("actuator 1"), std::string::npos) << r.error().message;
}

TEST(Validate, RejectsNonFiniteAndNonPositiveSizesAndLimits) {
  Rps3Geometry rps = Notes3Rps();
  rps.base_radius_m = std::numeric_limits<double>::quiet_NaN();
  auto r = Validate(rps);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("base radius"), std::string::npos) << r.error().message;

  StewartGeometry linear = AxisStewart();
  linear.neutral_height_m = std::numeric_limits<double>::infinity();
  r = Validate(linear);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("neutral height"), std::string::npos) << r.error().message;

  linear = AxisStewart();
  linear.platform_anchors_m[2].y() = std::numeric_limits<double>::quiet_NaN();
  r = Validate(linear);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("leg 2: platform anchor"), std::string::npos);

  StewartGeometry rotary = VerticalRotary();
  rotary.rotary->arm_length_m = -0.02;
  r = Validate(rotary);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("arm length"), std::string::npos) << r.error().message;

  Seat2DofGeometry seat{0.3, 0.0, 0.2, {Limits(0.2, 0.4), Limits(0.2, 0.4)}};
  r = Validate(seat);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("actuator x"), std::string::npos) << r.error().message;

  rps = Notes3Rps();
  rps.limits[2].max_speed = 0.0;
  r = Validate(rps);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("actuator 2: max speed"), std::string::npos);
  rps = Notes3Rps();
  rps.limits[0].min = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Validate(rps).has_value());
}

}  // namespace
}  // namespace sortie::motion

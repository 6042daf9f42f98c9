// The rigid-body equations and RK4 with every aerodynamic force and thrust switched
// off: what remains has exact solutions and conservation laws to check against.
#include "shared/dynamics/rigid_body.h"

#include <gtest/gtest.h>

#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::dynamics {
namespace {

using math::Vec3;

// The F-16's exact inertia (with its product Ixz) and engine angular momentum, so the
// test exercises the same coupled moment equations the aircraft flies with.
MassProperties F16LikeMass() {
  MassProperties m;
  m.mass_kg = 9295.44;
  m.inverse_mass_per_kg = 1.0 / m.mass_kg;
  const double k = units::kKgM2PerSlugFt2;
  m.inertia_kg_m2 << 9496.0 * k, 0, -982.0 * k, 0, 55814.0 * k, 0, -982.0 * k, 0, 63100.0 * k;
  m.constants = InertiaConstantsFromInertia(m.inertia_kg_m2(0, 0), m.inertia_kg_m2(1, 1),
                                            m.inertia_kg_m2(2, 2), -m.inertia_kg_m2(0, 2));
  m.rotor_momentum_body = Vec3(160.0 * k, 0, 0);
  return m;
}

RigidBodyState Step(const MassProperties& mass, const RigidBodyState& x, double gravity) {
  RigidBodyState next = Rk4Step(x, kStepSeconds, [&](const RigidBodyState& s) {
    return RigidBodyDerivative(mass, s, NedFromBody(s), Vec3::Zero(), Vec3::Zero(), gravity);
  });
  NormaliseAttitude(next);
  return next;
}

TEST(RigidBody, InertiaConstantsInvertTheInertiaTensor) {
  // c1..c9 must reproduce omega' = J^-1 (M - omega x J omega) for any omega and M.
  const MassProperties mass = F16LikeMass();
  MassProperties no_rotor = mass;
  no_rotor.rotor_momentum_body.setZero();
  RigidBodyState x;
  x.omega_body_radps = Vec3(0.7, -0.4, 0.9);
  const Vec3 moment(1.5e5, -2.0e5, 3.0e4);
  const RigidBodyRate rate = RigidBodyDerivative(no_rotor, x, NedFromBody(x), Vec3::Zero(), moment, 0.0);
  const Vec3& w = x.omega_body_radps;
  const Vec3 expected = mass.inertia_kg_m2.inverse() * (moment - w.cross(mass.inertia_kg_m2 * w));
  // Tolerance: rounding of a 3x3 inverse, relative 1e-12.
  EXPECT_LT((rate.omega_body_radps2 - expected).norm(), 1e-12 * expected.norm());
}

TEST(RigidBody, FreeFallFollowsTheExactParabola) {
  const MassProperties mass = F16LikeMass();
  const double g = 9.80665;
  RigidBodyState x;
  x.q_ned_from_body = math::QuatFromEuler({0.3, -0.2, 1.1});
  x.velocity_body_mps = Vec3(200.0, -5.0, 12.0);
  x.position_ned_m = Vec3(100.0, -50.0, -3000.0);
  const Vec3 p0 = x.position_ned_m;
  const Vec3 v0_ned = x.q_ned_from_body * x.velocity_body_mps;
  constexpr int kSteps = 10000;  // 10 s
  for (int i = 0; i < kSteps; ++i) x = Step(mass, x, g);
  const double t = kSteps * kStepSeconds;
  const Vec3 expected = p0 + v0_ned * t + Vec3(0, 0, 0.5 * g * t * t);
  // RK4 integrates a quadratic exactly; what remains is rounding over 10^4 steps of a
  // 3 km coordinate (about 10^4 * 3e3 * 1e-16 = 3e-9 m), bounded at 1e-8 m.
  EXPECT_LT((x.position_ned_m - expected).norm(), 1e-8);
  EXPECT_LT((x.q_ned_from_body * x.velocity_body_mps - (v0_ned + Vec3(0, 0, g * t))).norm(), 1e-9);
}

TEST(RigidBody, TorqueFreeSpinConservesMomentumAndEnergy) {
  const MassProperties mass = F16LikeMass();
  RigidBodyState x;
  x.q_ned_from_body = math::QuatFromEuler({0.2, 0.4, -0.7});
  x.omega_body_radps = Vec3(2.0, 0.6, -0.9);  // a tumble far harsher than flight
  const auto momentum_ned = [&](const RigidBodyState& s) -> Vec3 {
    return s.q_ned_from_body * (mass.inertia_kg_m2 * s.omega_body_radps + mass.rotor_momentum_body);
  };
  const auto energy = [&](const RigidBodyState& s) {
    return 0.5 * s.omega_body_radps.dot(mass.inertia_kg_m2 * s.omega_body_radps);
  };
  const Vec3 h0 = momentum_ned(x);
  const double e0 = energy(x);
  double worst_norm_error = 0.0;
  for (int i = 0; i < 10000; ++i) {
    x = Step(mass, x, 0.0);
    worst_norm_error = std::max(worst_norm_error, std::fabs(x.q_ned_from_body.norm() - 1.0));
  }
  // RK4's local error at |omega| dt = 2.3e-3 is of order (|omega| dt)^5 = 6e-14 per
  // step; over 10^4 steps that stays below 1e-9 relative. Measured: about 1e-12.
  EXPECT_LT((momentum_ned(x) - h0).norm(), 1e-9 * h0.norm());
  EXPECT_LT(std::fabs(energy(x) - e0), 1e-9 * e0);
  // Renormalised after every step: unit to rounding.
  EXPECT_LT(worst_norm_error, 4e-16);
}

TEST(RigidBody, QuaternionNormChangesOnlyAtSixthOrderWithinAStep) {
  // Why one normalisation per step suffices. For constant omega, RK4 applies the
  // fourth-order Taylor polynomial of exp(theta), theta = |omega| h / 2 as a rotation
  // angle, whose modulus is 1 - theta^6 / 144 + O(theta^8): negligible at 1 ms, and
  // measurably that at a long step, which shows the formula is the right explanation.
  const MassProperties mass = F16LikeMass();
  MassProperties no_rotor = mass;
  no_rotor.rotor_momentum_body.setZero();
  no_rotor.constants = {};  // omega' = 0: constant rates, exact solution known
  RigidBodyState x;
  x.omega_body_radps = Vec3(3.0, -1.0, 0.5);
  const auto norm_after = [&](double h) {
    const RigidBodyState next = Rk4Step(x, h, [&](const RigidBodyState& s) {
      return RigidBodyDerivative(no_rotor, s, NedFromBody(s), Vec3::Zero(), Vec3::Zero(), 0.0);
    });
    return next.q_ned_from_body.norm();
  };
  const double theta_long = x.omega_body_radps.norm() * 0.05 / 2.0;
  const double predicted = -std::pow(theta_long, 6) / 144.0;
  // The O(theta^8) term is theta^2 ~ 1 % of the leading one; 5 % leaves room.
  EXPECT_NEAR(norm_after(0.05) - 1.0, predicted, 0.05 * std::fabs(predicted));
  EXPECT_LT(std::fabs(norm_after(kStepSeconds) - 1.0), 1e-15);
}

}  // namespace
}  // namespace sortie::dynamics

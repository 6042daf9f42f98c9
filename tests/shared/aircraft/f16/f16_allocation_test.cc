// F-16 control allocation: surfaces found from required moment coefficients reproduce
// them through the aerodynamic build-up, saturate on the right side with the right
// shortfall, stay finite for any input, and choose among several elevator roots the one
// nearest the present elevator.
#include "shared/aircraft/f16/f16_allocation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "shared/aircraft/f16/f16_aero.h"
#include "shared/aircraft/f16/f16_step.h"

namespace sortie::aircraft {
namespace {

using math::Vec3;

// The surface limits of the data set, deg (shared/aircraft/f16/data/model_constants.csv).
constexpr double kElevatorMaxDeg = 25.0;
constexpr double kAileronMaxDeg = 21.5;
constexpr double kRudderMaxDeg = 30.0;

// Models at the book's forward, nominal and aft c.g. (the c.g. transfer of CZ and CY
// makes the elevator and the yaw equations depend on it).
const F16Model& ModelAt(int index) {
  static const std::array<F16Model, 3> models = {
      *MakeEmbeddedF16Model({0.30}), *MakeEmbeddedF16Model({0.35}), *MakeEmbeddedF16Model({0.40})};
  return models[index];
}
const F16Model& Nominal() { return ModelAt(1); }

F16AeroInput AeroInputOf(const F16AllocationInput& in) {
  F16AeroInput a;
  a.alpha_deg = in.alpha_deg;
  a.beta_deg = in.beta_deg;
  a.p_radps = in.omega_body_radps.x();
  a.q_radps = in.omega_body_radps.y();
  a.r_radps = in.omega_body_radps.z();
  a.airspeed_mps = in.airspeed_mps;
  return a;
}

// (Cl, Cm, Cn) at the flight condition of `in` with the given surfaces, by the
// aerodynamic model itself (not by the allocation's own algebra).
Vec3 MomentsWith(const F16Model& model, const F16AllocationInput& in, double el_deg, double ail_deg,
                 double rdr_deg) {
  const F16Coefficients c = F16AeroCoefficients(
      model, AeroInputOf(in), F16PrepareSurfaces(model, el_deg, ail_deg, rdr_deg));
  return Vec3(c.cl, c.cm, c.cn);
}

Vec3 MomentsOf(const F16Model& model, const F16AllocationInput& in, const F16Allocation& a) {
  return MomentsWith(model, in, a.elevator_deg, a.aileron_deg, a.rudder_deg);
}

F16AllocationInput Condition(double alpha_deg, double beta_deg, const Vec3& omega,
                             double airspeed_mps) {
  F16AllocationInput in;
  in.alpha_deg = alpha_deg;
  in.beta_deg = beta_deg;
  in.omega_body_radps = omega;
  in.airspeed_mps = airspeed_mps;
  return in;
}

void ExpectWithinLimits(const F16Allocation& a) {
  EXPECT_LE(std::fabs(a.elevator_deg), kElevatorMaxDeg);
  EXPECT_LE(std::fabs(a.aileron_deg), kAileronMaxDeg);
  EXPECT_LE(std::fabs(a.rudder_deg), kRudderMaxDeg);
}

TEST(F16Allocation, ModelLimitsAreTheDataSetsOnes) {
  // The constants above are what the allocation must respect.
  EXPECT_EQ(Nominal().data.limits.elevator_max_deg, kElevatorMaxDeg);
  EXPECT_EQ(Nominal().data.limits.aileron_max_deg, kAileronMaxDeg);
  EXPECT_EQ(Nominal().data.limits.rudder_max_deg, kRudderMaxDeg);
}

TEST(F16Allocation, ReachableMomentsAreReproducedExactly) {
  std::mt19937_64 rng(1538);
  std::uniform_real_distribution<double> alpha(-5.0, 40.0), beta(-10.0, 10.0), rate(-1.0, 1.0),
      airspeed(100.0, 300.0), el(-20.0, 20.0), ail(-18.0, 18.0), rdr(-25.0, 25.0);
  for (int m = 0; m < 3; ++m) {
    const F16Model& model = ModelAt(m);
    for (int trial = 0; trial < 300; ++trial) {
      SCOPED_TRACE("xcg " + std::to_string(model.xcg) + " trial " + std::to_string(trial));
      const double a = alpha(rng), b = beta(rng);
      const double p = rate(rng), q = rate(rng), r = rate(rng);
      F16AllocationInput in = Condition(a, b, Vec3(p, q, r), airspeed(rng));
      const double el_deg = el(rng), ail_deg = ail(rng), rdr_deg = rdr(rng);
      in.required_coefficients = MomentsWith(model, in, el_deg, ail_deg, rdr_deg);
      // Where Cm0 is not monotonic in the elevator (alpha above about 33 deg) another
      // root may exist; the surface that made the moments is the nearest one.
      in.present_elevator_deg = el_deg;

      const F16Allocation out = AllocateF16(model, in);
      EXPECT_FALSE(out.elevator_saturated);
      EXPECT_FALSE(out.aileron_saturated);
      EXPECT_FALSE(out.rudder_saturated);
      ExpectWithinLimits(out);
      // Coefficients are at most 0.3 here; rounding in the build-up and the solve is a
      // few 1e-17 (measured: 6e-17). 1e-10 on the moments is far above that and far
      // below any error of the method; 1e-12 on the shortfall, the allocation's own
      // account of the same residual.
      const Vec3 achieved = MomentsOf(model, in, out);
      for (int i = 0; i < 3; ++i) {
        EXPECT_LT(std::fabs(achieved[i] - in.required_coefficients[i]), 1e-10) << i;
        EXPECT_LT(std::fabs(out.coefficient_shortfall[i]), 1e-12) << i;
      }
      // The moments determine the surfaces: Cramer's 2x2 is well conditioned and Cm's
      // slope is at least 1e-4 per deg, so rounding of 1e-17 in the coefficients moves
      // them by about 1e-13 deg (measured: at most 2.3e-13). 1e-10 deg leaves margin.
      EXPECT_NEAR(out.elevator_deg, el_deg, 1e-10);
      EXPECT_NEAR(out.aileron_deg, ail_deg, 1e-10);
      EXPECT_NEAR(out.rudder_deg, rdr_deg, 1e-10);
    }
  }
}

TEST(F16Allocation, PitchBeyondReachSaturatesTheElevatorOnTheRightSide) {
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> beta(-10.0, 10.0), rate(-1.0, 1.0), airspeed(100.0, 300.0);
  // Up to alpha 30 Cm0 falls monotonically with the elevator, so the extreme moments
  // are at the limits (above about 33 deg see PitchBeyondReachAtHighAlphaUsesTheBestElevator).
  for (double alpha = -5.0; alpha <= 30.0; alpha += 2.5) {
    for (int m = 0; m < 3; ++m) {
      SCOPED_TRACE("alpha " + std::to_string(alpha) + " xcg " + std::to_string(ModelAt(m).xcg));
      F16AllocationInput in =
          Condition(alpha, beta(rng), Vec3(rate(rng), rate(rng), rate(rng)), airspeed(rng));
      // Roll and yaw as neutral ailerons and rudder give them: certainly reachable.
      const Vec3 neutral = MomentsWith(ModelAt(m), in, 0.0, 0.0, 0.0);
      for (const double cm : {2.0, -2.0}) {
        in.required_coefficients = Vec3(neutral.x(), cm, neutral.z());
        const F16Allocation out = AllocateF16(ModelAt(m), in);
        EXPECT_TRUE(out.elevator_saturated);
        // Nose up (positive Cm) needs trailing edge up: -25 deg; nose down +25 deg.
        EXPECT_EQ(out.elevator_deg, cm > 0.0 ? -kElevatorMaxDeg : kElevatorMaxDeg);
        const Vec3 achieved = MomentsOf(ModelAt(m), in, out);
        // Achieved minus required: short of a nose-up demand is negative, of a
        // nose-down one positive; and it is what the aerodynamics give (1e-12: rounding
        // of coefficients of order 1).
        EXPECT_EQ(out.coefficient_shortfall.y() < 0.0, cm > 0.0);
        EXPECT_NEAR(out.coefficient_shortfall.y(), achieved.y() - cm, 1e-12);
        // The other limit would fall shorter still.
        const double other = -out.elevator_deg;
        EXPECT_GT(
            std::fabs(MomentsWith(ModelAt(m), in, other, out.aileron_deg, out.rudder_deg).y() - cm),
            std::fabs(achieved.y() - cm));
        // Roll and yaw are unaffected: still met exactly (1e-10 as in the round trip).
        EXPECT_FALSE(out.aileron_saturated);
        EXPECT_FALSE(out.rudder_saturated);
        EXPECT_LT(std::fabs(achieved.x() - neutral.x()), 1e-10);
        EXPECT_LT(std::fabs(achieved.z() - neutral.z()), 1e-10);
      }
    }
  }
}

TEST(F16Allocation, RollBeyondReachSaturatesTheAileronAndKeepsYaw) {
  std::mt19937_64 rng(215);
  std::uniform_real_distribution<double> alpha(-5.0, 40.0), beta(-10.0, 10.0), rate(-1.0, 1.0),
      airspeed(100.0, 300.0);
  int yaw_met = 0;
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    const F16Model& model = ModelAt(trial % 3);
    F16AllocationInput in =
        Condition(alpha(rng), beta(rng), Vec3(rate(rng), rate(rng), rate(rng)), airspeed(rng));
    // A yaw moment the rudder can give (the one of neutral surfaces), a roll moment
    // about ten times what full aileron gives.
    const Vec3 neutral = MomentsWith(model, in, 0.0, 0.0, 0.0);
    for (const double cl : {0.5, -0.5}) {
      in.required_coefficients = Vec3(cl, neutral.y(), neutral.z());
      const F16Allocation out = AllocateF16(model, in);
      ExpectWithinLimits(out);
      EXPECT_TRUE(out.aileron_saturated);
      EXPECT_EQ(std::fabs(out.aileron_deg), kAileronMaxDeg);
      const Vec3 achieved = MomentsOf(model, in, out);
      EXPECT_EQ(out.coefficient_shortfall.x() < 0.0, cl > 0.0);
      // Shortfall as the aerodynamics give it (1e-12: rounding of order-1 terms).
      EXPECT_NEAR(out.coefficient_shortfall.x(), achieved.x() - cl, 1e-12);
      // On the side that helps: the other stop (same rudder) falls shorter.
      EXPECT_GT(
          std::fabs(MomentsWith(model, in, out.elevator_deg, -out.aileron_deg, out.rudder_deg).x() -
                    cl),
          std::fabs(achieved.x() - cl));
      // The rudder was re-solved for the yaw equation with the aileron at its stop: met
      // exactly whenever the rudder stayed within its limits.
      if (!out.rudder_saturated) {
        ++yaw_met;
        EXPECT_LT(std::fabs(achieved.z() - in.required_coefficients.z()), 1e-10);
        EXPECT_LT(std::fabs(out.coefficient_shortfall.z()), 1e-12);
      }
      EXPECT_FALSE(out.elevator_saturated);
      EXPECT_LT(std::fabs(achieved.y() - in.required_coefficients.y()), 1e-10);
    }
  }
  // The conditional check above ran in (nearly) every case.
  EXPECT_GT(yaw_met, 300);
}

TEST(F16Allocation, YawBeyondReachSaturatesTheRudderAndKeepsRoll) {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> alpha(-5.0, 40.0), beta(-10.0, 10.0), rate(-1.0, 1.0),
      airspeed(100.0, 300.0);
  int roll_met = 0;
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    const F16Model& model = ModelAt(trial % 3);
    F16AllocationInput in =
        Condition(alpha(rng), beta(rng), Vec3(rate(rng), rate(rng), rate(rng)), airspeed(rng));
    const Vec3 neutral = MomentsWith(model, in, 0.0, 0.0, 0.0);
    for (const double cn : {0.5, -0.5}) {
      in.required_coefficients = Vec3(neutral.x(), neutral.y(), cn);
      const F16Allocation out = AllocateF16(model, in);
      ExpectWithinLimits(out);
      EXPECT_TRUE(out.rudder_saturated);
      EXPECT_EQ(std::fabs(out.rudder_deg), kRudderMaxDeg);
      const Vec3 achieved = MomentsOf(model, in, out);
      EXPECT_EQ(out.coefficient_shortfall.z() < 0.0, cn > 0.0);
      EXPECT_NEAR(out.coefficient_shortfall.z(), achieved.z() - cn, 1e-12);
      EXPECT_GT(
          std::fabs(MomentsWith(model, in, out.elevator_deg, out.aileron_deg, -out.rudder_deg).z() -
                    cn),
          std::fabs(achieved.z() - cn));
      if (!out.aileron_saturated) {
        ++roll_met;
        EXPECT_LT(std::fabs(achieved.x() - in.required_coefficients.x()), 1e-10);
        EXPECT_LT(std::fabs(out.coefficient_shortfall.x()), 1e-12);
      }
      EXPECT_FALSE(out.elevator_saturated);
      EXPECT_LT(std::fabs(achieved.y() - in.required_coefficients.y()), 1e-10);
    }
  }
  EXPECT_GT(roll_met, 300);
}

TEST(F16Allocation, ExtremeInputsGiveFiniteSurfacesWithinLimits) {
  const double values[] = {0.0, 1e-300, -1e-300, 1e300, -1e300, 1e6, -1e6};
  const double alphas[] = {-30.0, -10.0, 12.3, 45.0, 90.0};
  const double betas[] = {-60.0, 0.0, 7.0, 45.0};
  const double airspeeds[] = {kF16DampingMinAirspeedMps, 250.0, 1e300};
  const Vec3 rates[] = {Vec3::Zero(), Vec3(1.0, -1.0, 1.0), Vec3(1e6, -1e6, 1e6)};
  int cases = 0;
  for (const double v : values)
    for (const double a : alphas)
      for (const double b : betas)
        for (const double speed : airspeeds)
          for (const Vec3& w : rates) {
            F16AllocationInput in = Condition(a, b, w, speed);
            in.required_coefficients = Vec3(v, -v, 0.5 * v);
            in.present_elevator_deg = v;
            const F16Allocation out = AllocateF16(Nominal(), in);
            ++cases;
            const std::string where = std::to_string(v) + " " + std::to_string(a) + " " +
                                      std::to_string(b) + " " + std::to_string(speed) + " " +
                                      std::to_string(w.x());
            ASSERT_TRUE(std::isfinite(out.elevator_deg)) << where;
            ASSERT_TRUE(std::isfinite(out.aileron_deg)) << where;
            ASSERT_TRUE(std::isfinite(out.rudder_deg)) << where;
            ASSERT_TRUE(out.coefficient_shortfall.allFinite()) << where;
            ExpectWithinLimits(out);
          }
  EXPECT_EQ(cases, 7 * 5 * 4 * 3 * 3);
}

// The elevator deflections in [-25, 25] where Cm (with the other surfaces neutral)
// crosses `cm`, by brute force on a 0.001 deg grid, refined by the secant on the cell.
std::vector<double> ElevatorRoots(const F16Model& model, const F16AllocationInput& in, double cm) {
  std::vector<double> roots;
  const auto g = [&](double el) { return MomentsWith(model, in, el, 0.0, 0.0).y() - cm; };
  double previous_el = -kElevatorMaxDeg, previous = g(previous_el);
  for (int i = 1; i <= 50000; ++i) {
    const double el = -kElevatorMaxDeg + i * 0.001;
    const double now = g(el);
    if ((previous < 0.0) != (now < 0.0))
      roots.push_back(previous_el + (el - previous_el) * previous / (previous - now));
    previous_el = el;
    previous = now;
  }
  return roots;
}

// At alpha 40 deg Cm0 falls from el -24 to +12 deg (-0.069) and rises again to +24
// (-0.041): a nose-down requirement between those has two elevator roots.
TEST(F16Allocation, PicksTheElevatorRootNearestThePresentElevator) {
  F16AllocationInput in = Condition(40.0, 0.0, Vec3::Zero(), 150.0);
  const double cm = -0.05;
  in.required_coefficients = Vec3(0.0, cm, 0.0);
  const std::vector<double> roots = ElevatorRoots(Nominal(), in, cm);
  ASSERT_EQ(roots.size(), 2u);
  // Between the 12 deg kink and each end of the bracketing segments.
  ASSERT_LT(roots[0], 12.0);
  ASSERT_GT(roots[1], 12.0);
  const double midpoint = 0.5 * (roots[0] + roots[1]);
  for (const double present :
       {-25.0, 0.0, roots[0], midpoint - 0.1, midpoint + 0.1, roots[1], 25.0}) {
    SCOPED_TRACE(present);
    in.present_elevator_deg = present;
    const F16Allocation out = AllocateF16(Nominal(), in);
    const double nearest =
        std::fabs(present - roots[0]) < std::fabs(present - roots[1]) ? roots[0] : roots[1];
    // The brute-force root is exact (g is linear on each cell) up to rounding of the
    // table arithmetic over a 0.001 deg cell: 1e-9 deg.
    EXPECT_NEAR(out.elevator_deg, nearest, 1e-9);
    EXPECT_FALSE(out.elevator_saturated);
    EXPECT_LT(std::fabs(MomentsOf(Nominal(), in, out).y() - cm), 1e-10);
  }
}

TEST(F16Allocation, ElevatorMovesContinuouslyAsTheRequirementChanges) {
  // Follow each root branch at alpha 40 deg while the nose-down requirement deepens
  // towards the bottom of the Cm curve, the present elevator tracking the allocation.
  for (const double start : {5.0, 20.0}) {
    SCOPED_TRACE(start);
    F16AllocationInput in = Condition(40.0, 0.0, Vec3::Zero(), 150.0);
    // Onto the branch nearest `start` first.
    in.present_elevator_deg = start;
    in.required_coefficients = Vec3(0.0, -0.045, 0.0);
    in.present_elevator_deg = AllocateF16(Nominal(), in).elevator_deg;
    for (int i = 1; i <= 200; ++i) {
      const double cm = -0.045 - i * 1e-4;  // down to -0.065, above the bottom (-0.069)
      in.required_coefficients = Vec3(0.0, cm, 0.0);
      const F16Allocation out = AllocateF16(Nominal(), in);
      // A step of 1e-4 in Cm over the curve's slopes (0.0023 and 0.0047 per deg) moves
      // the elevator by at most 0.05 deg; a jump to the other branch would be 5 deg or more.
      EXPECT_LT(std::fabs(out.elevator_deg - in.present_elevator_deg), 0.05) << cm;
      EXPECT_FALSE(out.elevator_saturated) << cm;
      // It stayed on its branch.
      EXPECT_EQ(out.elevator_deg > 12.0, start > 12.0) << cm;
      in.present_elevator_deg = out.elevator_deg;
    }
  }
}

// Beyond the bottom of that curve there is no root. The most nose-down moment the
// elevator gives is then at the 12 deg kink, not at the +25 deg stop (Cm -0.069 against
// -0.039 at alpha 40): the allocation must choose it, and reach it without a jump.
TEST(F16Allocation, PitchBeyondReachAtHighAlphaUsesTheBestElevator) {
  for (const double alpha : {36.0, 40.0, 44.0}) {
    for (int m = 0; m < 3; ++m) {
      SCOPED_TRACE("alpha " + std::to_string(alpha) + " xcg " + std::to_string(ModelAt(m).xcg));
      F16AllocationInput in = Condition(alpha, 0.0, Vec3::Zero(), 150.0);
      const double cm = -2.0;
      in.required_coefficients = Vec3(0.0, cm, 0.0);
      in.present_elevator_deg = kElevatorMaxDeg;
      const F16Allocation out = AllocateF16(ModelAt(m), in);
      EXPECT_TRUE(out.elevator_saturated);
      // The smallest shortfall any elevator gives, by brute force on a 0.01 deg grid
      // (g is piecewise linear, so its extremes lie on the grid's kinks at 12 deg).
      double best = std::fabs(MomentsWith(ModelAt(m), in, -kElevatorMaxDeg, 0.0, 0.0).y() - cm);
      for (int i = 1; i <= 5000; ++i)
        best = std::fmin(
            best,
            std::fabs(MomentsWith(ModelAt(m), in, -kElevatorMaxDeg + i * 0.01, 0.0, 0.0).y() - cm));
      // 1e-12: rounding of order-1 coefficients.
      EXPECT_LT(std::fabs(out.coefficient_shortfall.y()), best + 1e-12);
      EXPECT_NEAR(out.coefficient_shortfall.y(), MomentsOf(ModelAt(m), in, out).y() - cm, 1e-12);
    }
  }
  // Deepening the requirement through the bottom of the curve moves the elevator on
  // smoothly (it stays at the kink), not over to the stop.
  F16AllocationInput in = Condition(40.0, 0.0, Vec3::Zero(), 150.0);
  // Onto the upper branch (above 12 deg) first.
  in.present_elevator_deg = 20.0;
  in.required_coefficients = Vec3(0.0, -0.06, 0.0);
  in.present_elevator_deg = AllocateF16(Nominal(), in).elevator_deg;
  ASSERT_GT(in.present_elevator_deg, 12.0);
  for (int i = 1; i <= 400; ++i) {
    in.required_coefficients = Vec3(0.0, -0.06 - i * 1e-4, 0.0);  // -0.06 .. -0.10
    const F16Allocation out = AllocateF16(Nominal(), in);
    // 0.05 deg per 1e-4 of Cm on the curve (as above); the stop is 13 deg away.
    EXPECT_LT(std::fabs(out.elevator_deg - in.present_elevator_deg), 0.05)
        << in.required_coefficients.y();
    in.present_elevator_deg = out.elevator_deg;
  }
}

}  // namespace
}  // namespace sortie::aircraft

// The Newton-Raphson solver finds known roots of small nonlinear systems and says so
// when there is none.
#include "shared/math/newton.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sortie::math {
namespace {

using Vec2 = Eigen::Matrix<double, 2, 1>;

// A Jacobian of order one near the roots below turns the residual tolerance (1e-11)
// into an error in x of the same order; 1e-9 leaves a hundredfold margin.
constexpr double kRootTolerance = 1e-9;

// x^2 + y^2 = 5 and x y = 2: roots (1, 2), (2, 1) and their negatives.
Vec2 CircleAndHyperbola(const Vec2& v) {
  return Vec2(v[0] * v[0] + v[1] * v[1] - 5, v[0] * v[1] - 2);
}

TEST(Newton, SolvesTwoByTwoSystem) {
  const NewtonResult<2> result = SolveNewton<2>(CircleAndHyperbola, Vec2(0.7, 2.6));
  ASSERT_TRUE(result.converged);
  EXPECT_NEAR(result.x[0], 1.0, kRootTolerance);
  EXPECT_NEAR(result.x[1], 2.0, kRootTolerance);
  EXPECT_LT(result.residual.cwiseAbs().maxCoeff(), NewtonOptions{}.tolerance);
  EXPECT_GT(result.iterations, 0);
  EXPECT_LT(result.iterations, NewtonOptions{}.max_iterations);
}

TEST(Newton, SolvesThreeByThreeSystemWithTranscendentalTerms) {
  using Vec3d = Eigen::Matrix<double, 3, 1>;
  // Constructed so that (0.5, -1, 2) is a root; the Jacobian there is regular.
  const auto f = [](const Vec3d& v) {
    const double x = v[0], y = v[1], z = v[2];
    return Vec3d(std::exp(x) + y * z - (std::exp(0.5) - 2),
                 std::sin(y) + x * x * z - (std::sin(-1.0) + 0.5), x + y + z * z * z - 7.5);
  };
  const NewtonResult<3> result = SolveNewton<3>(f, Vec3d(0.3, -0.8, 1.8));
  ASSERT_TRUE(result.converged);
  EXPECT_NEAR(result.x[0], 0.5, kRootTolerance);
  EXPECT_NEAR(result.x[1], -1.0, kRootTolerance);
  EXPECT_NEAR(result.x[2], 2.0, kRootTolerance);
  EXPECT_LT(f(result.x).cwiseAbs().maxCoeff(), NewtonOptions{}.tolerance);
}

TEST(Newton, StartingOnTheRootTakesNoIteration) {
  const NewtonResult<2> result = SolveNewton<2>(CircleAndHyperbola, Vec2(2.0, 1.0));
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.x, Vec2(2.0, 1.0));
}

TEST(Newton, ReportsNonConvergenceWhenThereIsNoRoot) {
  // x^2 + 1 never vanishes: the best Newton can do is |f| = 1 at x = 0.
  const auto no_root = [](const Vec2& v) { return Vec2(v[0] * v[0] + 1, v[1] - 3); };
  const NewtonResult<2> result = SolveNewton<2>(no_root, Vec2(1.5, 0.0));
  EXPECT_FALSE(result.converged);
  EXPECT_GE(result.residual.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LE(result.iterations, NewtonOptions{}.max_iterations);
}

TEST(Newton, ReportsNonConvergenceWhenOutOfIterations) {
  NewtonOptions options;
  options.max_iterations = 2;
  const NewtonResult<2> result = SolveNewton<2>(CircleAndHyperbola, Vec2(0.1, 4.0), options);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.iterations, 2);
}

TEST(Newton, StopsOnNonFiniteResidual) {
  const auto log_of_negative = [](const Vec2& v) { return Vec2(std::log(v[0]), v[1]); };
  const NewtonResult<2> result = SolveNewton<2>(log_of_negative, Vec2(-1.0, 0.0));
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.iterations, 0);
}

}  // namespace
}  // namespace sortie::math

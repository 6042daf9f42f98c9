// A small Newton-Raphson solver for square nonlinear systems of fixed size, with a
// finite-difference Jacobian and a backtracking line search. For trim and other
// load-time problems, not for the step. Header-only; any thread may call it.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

namespace sortie::math {

template <int N>
struct NewtonResult {
  Eigen::Matrix<double, N, 1> x;
  Eigen::Matrix<double, N, 1> residual;
  int iterations = 0;
  bool converged = false;
};

struct NewtonOptions {
  double tolerance = 1e-11;       // converged when max |residual_i| is below this
  int max_iterations = 50;
  double relative_step = 1e-7;    // finite-difference step, relative to max(1, |x_j|)
};

// Solves f(x) = 0 from x0. f maps Eigen::Matrix<double, N, 1> to the same type.
template <int N, class F>
NewtonResult<N> SolveNewton(F&& f, Eigen::Matrix<double, N, 1> x0, const NewtonOptions& options = {}) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  NewtonResult<N> result;
  result.x = x0;
  result.residual = f(result.x);
  for (; result.iterations < options.max_iterations; ++result.iterations) {
    if (!result.residual.allFinite()) return result;
    if (result.residual.cwiseAbs().maxCoeff() < options.tolerance) {
      result.converged = true;
      return result;
    }
    // Central differences: second-order accurate, so the Newton step stays good
    // close to the root where the residual is tiny.
    Mat jacobian;
    for (int j = 0; j < N; ++j) {
      const double h = options.relative_step * std::fmax(1.0, std::fabs(result.x[j]));
      Vec plus = result.x, minus = result.x;
      plus[j] += h;
      minus[j] -= h;
      jacobian.col(j) = (f(plus) - f(minus)) / (2.0 * h);
    }
    const Eigen::FullPivLU<Mat> lu(jacobian);
    if (!lu.isInvertible()) return result;
    const Vec step = lu.solve(-result.residual);
    // Halve the step until the residual shrinks (or give up after 30 halvings).
    double scale = 1.0;
    const double norm = result.residual.norm();
    for (int halving = 0; halving < 30; ++halving, scale *= 0.5) {
      const Vec candidate = result.x + scale * step;
      const Vec r = f(candidate);
      if (r.allFinite() && r.norm() < norm) {
        result.x = candidate;
        result.residual = r;
        break;
      }
      if (halving == 29) return result;
    }
  }
  result.converged = result.residual.cwiseAbs().maxCoeff() < options.tolerance;
  return result;
}

}  // namespace sortie::math

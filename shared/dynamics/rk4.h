// Classical fourth-order Runge-Kutta over any state type that offers
// Advanced(state, rate, h) and rates that add and scale. Header-only, allocation-free;
// any thread may call it.
#pragma once

namespace sortie::dynamics {

// The fixed step of every Sortie simulation: 1 kHz, as the F-16 paper runs its model.
inline constexpr double kStepSeconds = 1e-3;

// One RK4 step of length h from x, where derivative(state) returns the state's rate.
// The derivative is called four times, in stage order, at x, two midpoints and the end.
template <class State, class Derivative>
State Rk4Step(const State& x, double h, Derivative&& derivative) {
  const auto k1 = derivative(x);
  const auto k2 = derivative(Advanced(x, k1, 0.5 * h));
  const auto k3 = derivative(Advanced(x, k2, 0.5 * h));
  const auto k4 = derivative(Advanced(x, k3, h));
  return Advanced(x, k1 + 2.0 * k2 + 2.0 * k3 + k4, h / 6.0);
}

}  // namespace sortie::dynamics

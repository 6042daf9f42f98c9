// Bisection for a sign change of f on [lo, hi]: nothing when f(lo) and f(hi) have the
// same sign (or either is NaN). Stops after `max_iterations` halvings or once the
// bracket is narrower than `relative_tolerance` of max(1, |lo|). Header-only, pure.
#pragma once

#include <cmath>
#include <optional>

namespace sortie::math {

template <class F>
std::optional<double> Bisect(F&& f, double lo, double hi, int max_iterations, double relative_tolerance) {
  double f_lo = f(lo);
  const double f_hi = f(hi);
  if (!(f_lo * f_hi <= 0.0)) return std::nullopt;
  for (int i = 0; i < max_iterations && hi - lo > relative_tolerance * std::fmax(1.0, std::fabs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace sortie::math

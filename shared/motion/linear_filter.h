// A continuous-time transfer function of order N run at a fixed step: the washout's and
// the effects' filters. The coefficients come from the bilinear (Tustin) transform at
// construction, so the discrete response equals the continuous one at the pre-warped
// frequency (2/T) tan(w T / 2): within 1e-6 relative below 5 rad/s at the cueing's 1 kHz
// step. Plain value, no allocation; one thread at a time.
#pragma once

#include <array>
#include <cassert>
#include <cmath>

namespace sortie::motion {

template <int N>
class LinearFilter {
 public:
  // H(s) = (num[0] s^N + ... + num[N]) / (den[0] s^N + ... + den[N]), stepped every
  // step_s seconds. Pre: den[0] != 0 (the filter is proper), step_s > 0.
  LinearFilter(const std::array<double, N + 1>& num, const std::array<double, N + 1>& den,
               double step_s) {
    assert(den[0] != 0.0 && step_s > 0.0);
    // s = c (1 - z^-1) / (1 + z^-1), c = 2 / T; multiply through by (1 + z^-1)^N so
    // the term of s^k becomes c^k (1 - z^-1)^k (1 + z^-1)^(N - k), a polynomial in z^-1.
    const double c = 2.0 / step_s;
    std::array<double, N + 1> b{}, a{};
    for (int k = 0; k <= N; ++k) {
      const std::array<double, N + 1> term = Binomials(k, N - k);
      const double scale = std::pow(c, k);
      for (int i = 0; i <= N; ++i) {
        b[i] += num[N - k] * scale * term[i];
        a[i] += den[N - k] * scale * term[i];
      }
    }
    for (int i = 0; i <= N; ++i) {
      b_[i] = b[i] / a[0];
      a_[i] = a[i] / a[0];
    }
  }

  // One step with input u; returns the output.
  double Step(double u) {
    // Direct form II, transposed: the best-conditioned of the simple forms for the
    // washout's poles near z = 1.
    const double y = b_[0] * u + s_[0];
    for (int i = 1; i < N; ++i) s_[i - 1] = b_[i] * u - a_[i] * y + s_[i];
    s_[N - 1] = b_[N] * u - a_[N] * y;
    return y;
  }

  // Back to rest (zero input for ever).
  void Reset() { s_.fill(0.0); }

  double DiscreteNumerator(int i) const { return b_[i]; }
  double DiscreteDenominator(int i) const { return a_[i]; }

 private:
  // Coefficients of (1 - x)^minus (1 + x)^plus in powers of x.
  static std::array<double, N + 1> Binomials(int minus, int plus) {
    std::array<double, N + 1> p{};
    p[0] = 1.0;
    int degree = 0;
    auto multiply = [&](double sign) {
      for (int i = degree + 1; i > 0; --i) p[i] += sign * p[i - 1];
      ++degree;
    };
    for (int i = 0; i < minus; ++i) multiply(-1.0);
    for (int i = 0; i < plus; ++i) multiply(1.0);
    return p;
  }

  std::array<double, N + 1> b_{}, a_{};
  std::array<double, N> s_{};
};

}  // namespace sortie::motion

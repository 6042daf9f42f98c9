// Table look-up with the interpolation rule of the Stevens & Lewis F-16 program: piecewise
// linear between neighbouring breakpoints, linear extrapolation of the end segments.
// Tables are immutable after load; look-ups are pure, allocation-free and may be called
// from any thread.
//
// The rule, exactly as the reference program writes it: with breakpoints x_k = k * step
// for k = first..last, s = x / step, k = trunc(s) clamped to [first + 1, last - 1],
// d = s - k, and the neighbour l = k + sign(d) (l = k + 1 when d = 0). The value is
// A[k] + |d| (A[l] - A[k]); a 2-D table applies this along rows, then columns.
// Clamping k (not s) is what makes values beyond the table extrapolate the last segment.
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>

namespace sortie::tables {

// Breakpoints x_k = k * step for k = first_index..last_index. The rule needs at least
// three: with two, a value below the first would pick a neighbour outside the table.
struct UniformAxis {
  double step = 1.0;
  int first_index = 0;
  int last_index = 1;
  // 1 / step. The reference scales by a constant (0.2 * alpha, 0.1 * beta, 1e-4 * h) for
  // most axes, which is this product; a multiply is also several times cheaper than
  // a divide on the 1 kHz path.
  double per_step = 1.0;

  constexpr UniformAxis() = default;
  constexpr UniformAxis(double step_value, int first, int last)
      : step(step_value), first_index(first), last_index(last), per_step(1.0 / step_value) {}

  constexpr int Count() const { return last_index - first_index + 1; }
  constexpr double Breakpoint(int storage_index) const {
    return (first_index + storage_index) * step;
  }
  constexpr double Min() const { return first_index * step; }
  constexpr double Max() const { return last_index * step; }
};

// Where a value falls on an axis: value = A[near] + weight * (A[far] - A[near]), with
// storage indices counted from the first breakpoint. weight >= 0; above 1 it extrapolates.
struct AxisPosition {
  int near = 0;
  int far = 1;
  double weight = 0.0;
};

// Locates x on the axis by the reference's rule (see the file comment). A NaN x gives a
// NaN weight (and so a NaN result) without undefined behaviour.
inline AxisPosition Locate(const UniformAxis& axis, double x) {
  assert(axis.last_index - axis.first_index >= 2);
  const double s = x * axis.per_step;
  // Truncating a clamped copy keeps the int conversion defined for huge or NaN s (NaN
  // maps to the first index); the index clamp below makes the result the same as
  // truncating s itself. std::min/max compile to single instructions, fmin/fmax do not.
  const double bounded = std::max<double>(axis.first_index, std::min<double>(s, axis.last_index));
  int k = static_cast<int>(bounded);
  if (k <= axis.first_index) k = axis.first_index + 1;
  if (k >= axis.last_index) k = axis.last_index - 1;
  const double d = s - k;
  const int l = d >= 0.0 ? k + 1 : k - 1;
  return AxisPosition{k - axis.first_index, l - axis.first_index, std::fabs(d)};
}

// Interpolates between two values the way the reference does.
inline double Blend(double at_near, double at_far, double weight) {
  return at_near + weight * (at_far - at_near);
}

// A 1-D table of kColumns values per breakpoint (kColumns = 1 for a plain table;
// the damping table has nine columns sharing one alpha axis).
template <int kRows, int kColumns = 1>
struct Table1D {
  UniformAxis axis;
  std::array<std::array<double, kColumns>, kRows> values{};  // [row][column]

  double At(const AxisPosition& p, int column = 0) const {
    return Blend(values[p.near][column], values[p.far][column], p.weight);
  }
  std::array<double, kColumns> AllAt(const AxisPosition& p) const {
    std::array<double, kColumns> out;
    for (int c = 0; c < kColumns; ++c) out[c] = At(p, c);
    return out;
  }
};

// A 2-D table over a row axis and a column axis, row-major.
template <int kRows, int kColumns>
struct Table2D {
  UniformAxis row_axis;
  UniformAxis column_axis;
  std::array<std::array<double, kColumns>, kRows> values{};  // [row][column]

  // Bilinear: along the row axis at both column neighbours, then across columns.
  double At(const AxisPosition& row, const AxisPosition& column) const {
    const auto& near_row = values[row.near];
    const auto& far_row = values[row.far];
    const double v = Blend(near_row[column.near], far_row[column.near], row.weight);
    const double w = Blend(near_row[column.far], far_row[column.far], row.weight);
    return Blend(v, w, column.weight);
  }
  double At(double row_value, double column_value) const {
    return At(Locate(row_axis, row_value), Locate(column_axis, column_value));
  }
};

}  // namespace sortie::tables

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

// Several 2-D tables on the same two axes, stored interleaved: every cell holds one
// value per table. One look-up then serves all of them with one set of indices, over
// contiguous memory the compiler can process two values at a time. Each channel's
// arithmetic is exactly Table2D::At's, so the results are bit-identical.
template <int kRows, int kColumns, int kChannels>
struct PackedTable2D {
  using Values = std::array<double, kChannels>;
  UniformAxis row_axis;
  UniformAxis column_axis;
  std::array<std::array<Values, kColumns>, kRows> values{};  // [row][column][channel]

  Values At(const AxisPosition& row, const AxisPosition& column) const {
    const Values& nn = values[row.near][column.near];
    const Values& fn = values[row.far][column.near];
    const Values& nf = values[row.near][column.far];
    const Values& ff = values[row.far][column.far];
    Values out;
    for (int k = 0; k < kChannels; ++k) {
      const double v = Blend(nn[k], fn[k], row.weight);
      const double w = Blend(nf[k], ff[k], row.weight);
      out[k] = Blend(v, w, column.weight);
    }
    return out;
  }
};

// Interleaves tables that share both axes. Pre: every table has the first's axes.
template <int kRows, int kColumns, class... Tables>
PackedTable2D<kRows, kColumns, sizeof...(Tables) + 1> Pack(const Table2D<kRows, kColumns>& first,
                                                           const Tables&... rest) {
  PackedTable2D<kRows, kColumns, sizeof...(Tables) + 1> packed;
  packed.row_axis = first.row_axis;
  packed.column_axis = first.column_axis;
  const std::array<const Table2D<kRows, kColumns>*, sizeof...(Tables) + 1> sources = {&first, &rest...};
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kColumns; ++c)
      for (size_t k = 0; k < sources.size(); ++k) packed.values[r][c][k] = sources[k]->values[r][c];
  return packed;
}

}  // namespace sortie::tables

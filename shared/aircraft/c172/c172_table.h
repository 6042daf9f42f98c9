// Look-up tables on non-uniform breakpoints, as the JSBSim c172p data are printed:
// linear (bilinear in 2-D) between breakpoints and clamped at both ends, which is
// JSBSim's rule. Sizes are fixed at compile time by the loader's expected layout, so a
// look-up allocates nothing. Immutable after load; look-ups are pure and any thread may
// call them.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace sortie::aircraft {

// Where a value falls on a breakpoint axis: value = A[index] + weight (A[index + 1] -
// A[index]), weight in [0, 1] (clamped: beyond the ends the end value holds). A NaN
// input gives a NaN weight, so the result is NaN and the step's finiteness check sees it.
struct BreakpointPosition {
  int index = 0;
  double weight = 0.0;
};

template <int kCount>
struct BreakpointAxis {
  static_assert(kCount >= 2, "an axis needs two breakpoints to interpolate");
  static_assert(kCount <= 255, "segment indices are stored in a byte");
  // The axis is cut into this many equal buckets, each remembering the segment its
  // start falls in: a look-up goes straight to that segment and steps past at most the
  // breakpoints inside the bucket (none for the shipped tables but the propeller's last
  // wide segment), instead of scanning from the first breakpoint.
  static constexpr int kBuckets = 64;

  std::array<double, kCount> x{};                    // strictly increasing (the loader checks)
  std::array<double, kCount - 1> inverse_spacing{};  // 1 / (x[i+1] - x[i]), set by Finish()
  std::array<std::uint8_t, kBuckets> bucket_segment{};
  double buckets_per_unit = 0.0;

  // Prepares the look-up; call once the breakpoints are set.
  void Finish() {
    for (int i = 0; i + 1 < kCount; ++i) inverse_spacing[i] = 1.0 / (x[i + 1] - x[i]);
    const double width = (x[kCount - 1] - x[0]) / kBuckets;
    buckets_per_unit = 1.0 / width;
    int segment = 0;
    for (int b = 0; b < kBuckets; ++b) {
      const double start = x[0] + b * width;
      while (segment < kCount - 2 && start >= x[segment + 1]) ++segment;
      bucket_segment[b] = static_cast<std::uint8_t>(segment);
    }
  }

  BreakpointPosition Locate(double v) const {
    // Clamp before converting: NaN and values far off the axis must not make the int
    // conversion undefined (std::max(0, NaN) is 0).
    const double bucket = std::max(0.0, std::min((v - x[0]) * buckets_per_unit, kBuckets - 1.0));
    int i = bucket_segment[static_cast<int>(bucket)];
    while (i < kCount - 2 && v >= x[i + 1]) ++i;
    const double t = (v - x[i]) * inverse_spacing[i];
    const double clamped = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return {i, t != t ? t : clamped};
  }
};

template <int kCount>
struct BreakpointTable1D {
  BreakpointAxis<kCount> axis;
  std::array<double, kCount> y{};

  double At(const BreakpointPosition& p) const {
    return y[p.index] + p.weight * (y[p.index + 1] - y[p.index]);
  }
  double At(double v) const { return At(axis.Locate(v)); }
};

template <int kRows, int kColumns>
struct BreakpointTable2D {
  BreakpointAxis<kRows> rows;
  BreakpointAxis<kColumns> columns;
  std::array<std::array<double, kColumns>, kRows> values{};  // [row][column]

  double At(const BreakpointPosition& r, const BreakpointPosition& c) const {
    const auto& lo = values[r.index];
    const auto& hi = values[r.index + 1];
    const double v0 = lo[c.index] + r.weight * (hi[c.index] - lo[c.index]);
    const double v1 = lo[c.index + 1] + r.weight * (hi[c.index + 1] - lo[c.index + 1]);
    return v0 + c.weight * (v1 - v0);
  }
  double At(double row_value, double column_value) const {
    return At(rows.Locate(row_value), columns.Locate(column_value));
  }
};

}  // namespace sortie::aircraft

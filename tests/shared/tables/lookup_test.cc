// Table look-up: exact at the breakpoints, linear between them and beyond the ends,
// agreeing with an independently written piecewise-linear reference, safe for NaN and
// huge inputs, and faithful to every table of the real F-16 data.
#include "shared/tables/lookup.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "shared/aircraft/f16/f16_data.h"

namespace sortie::tables {
namespace {

using aircraft::kAbsBetaAxisDeg;
using aircraft::kAlphaAxisDeg;
using aircraft::kAltitudeAxisFt;
using aircraft::kBetaAxisDeg;
using aircraft::kElevatorAxisDeg;
using aircraft::kMachAxis;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kSeed = 0x5eed'0004;

// At a breakpoint the rule returns A[k] + w (A[l] - A[k]) with w ideally 0 (interior) or
// 1 (the end breakpoints, reached from the interior neighbour). But w comes from
// s = x / step, which carries an ulp of |s| (|s| <= 9 on these axes: 2e-15; 0.6 / 0.2 is
// not exactly 3), and times |A[l] - A[k]| <= 2 max|A| that is 4e-15 of the table's
// largest entry; the blends' own roundings add a few ulps of it. So agreement is
// measured against the largest magnitude, not the entry itself (a tiny entry next to a
// large one cannot be recovered to its own relative precision).
constexpr double kAtBreakpoint = 5e-15;
// Interpolated values are compared with a reference that rounds differently. Each blend
// a + w (b - a) rounds at the scale of its terms, which extrapolation enlarges by up to
// 1 + 2 w (w being 1 plus the steps beyond the end); the tolerance is kAtBreakpoint of
// the largest entry times that growth along each axis.
double Growth(const UniformAxis& axis, double x) {
  const double beyond = std::max({0.0, (axis.Min() - x) / axis.step, (x - axis.Max()) / axis.step});
  return 1 + 2 * (1 + beyond);
}

const UniformAxis kAxes[] = {kAlphaAxisDeg, kElevatorAxisDeg, kAbsBetaAxisDeg,
                             kBetaAxisDeg,  kMachAxis,        kAltitudeAxisFt};

// A straightforward piecewise-linear function through (xs[i], ys[i]) that extends its
// first and last segments; written independently of the reference's index rule.
double PiecewiseLinear(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  size_t i = 0;
  while (i + 2 < xs.size() && x > xs[i + 1]) ++i;
  return ys[i] + (x - xs[i]) * (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]);
}

std::vector<double> Breakpoints(const UniformAxis& axis) {
  std::vector<double> xs;
  for (int i = 0; i < axis.Count(); ++i) xs.push_back(axis.Breakpoint(i));
  return xs;
}

template <int kRows, int kColumns>
Table2D<kRows, kColumns> RandomTable2D(const UniformAxis& rows, const UniformAxis& columns,
                                       std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> value(-scale, scale);
  Table2D<kRows, kColumns> t;
  t.row_axis = rows;
  t.column_axis = columns;
  for (auto& row : t.values)
    for (double& v : row) v = value(rng);
  return t;
}

template <int kRows, int kColumns>
double MaxMagnitude(const std::array<std::array<double, kColumns>, kRows>& values) {
  double m = 0;
  for (const auto& row : values)
    for (const double v : row) m = std::max(m, std::fabs(v));
  return m;
}

// The bilinear reference: interpolate each row along the columns, then across rows.
template <int kRows, int kColumns>
double ReferenceBilinear(const Table2D<kRows, kColumns>& t, double row_value, double column_value) {
  const std::vector<double> row_xs = Breakpoints(t.row_axis),
                            column_xs = Breakpoints(t.column_axis);
  std::vector<double> along_rows;
  for (const auto& row : t.values)
    along_rows.push_back(
        PiecewiseLinear(column_xs, std::vector<double>(row.begin(), row.end()), column_value));
  return PiecewiseLinear(row_xs, along_rows, row_value);
}

// Runs `check` on random tables over every pair of the F-16 axes that the data uses.
void ForEachRandomTable(const std::function<void(const Table2D<12, 7>&, const char*)>& check7,
                        const std::function<void(const Table2D<12, 5>&, const char*)>& check5,
                        const std::function<void(const Table2D<6, 6>&, const char*)>& check6) {
  std::mt19937_64 rng(kSeed);
  for (const double scale : {1.0, 1e-3, 25000.0}) {
    for (int repeat = 0; repeat < 20; ++repeat) {
      check5(RandomTable2D<12, 5>(kAlphaAxisDeg, kElevatorAxisDeg, rng, scale), "alpha x elevator");
      check7(RandomTable2D<12, 7>(kAlphaAxisDeg, kAbsBetaAxisDeg, rng, scale), "alpha x |beta|");
      check7(RandomTable2D<12, 7>(kAlphaAxisDeg, kBetaAxisDeg, rng, scale), "alpha x beta");
      check6(RandomTable2D<6, 6>(kMachAxis, kAltitudeAxisFt, rng, scale), "mach x altitude");
    }
  }
}

template <int kRows, int kColumns>
void ExpectBreakpointsExact(const Table2D<kRows, kColumns>& t, const char* name) {
  const double tolerance = kAtBreakpoint * MaxMagnitude<kRows, kColumns>(t.values);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kColumns; ++c)
      EXPECT_NEAR(t.At(t.row_axis.Breakpoint(r), t.column_axis.Breakpoint(c)), t.values[r][c],
                  tolerance)
          << name << " [" << r << "][" << c << "]";
}

template <int kRows, int kColumns>
void ExpectMidpointsAreAverages(const Table2D<kRows, kColumns>& t, const char* name) {
  const double tolerance = kAtBreakpoint * MaxMagnitude<kRows, kColumns>(t.values);
  const double row_half = t.row_axis.step / 2, column_half = t.column_axis.step / 2;
  for (int r = 0; r + 1 < kRows; ++r) {
    for (int c = 0; c + 1 < kColumns; ++c) {
      const double row_mid = t.row_axis.Breakpoint(r) + row_half;
      const double column_mid = t.column_axis.Breakpoint(c) + column_half;
      // Midpoint of a row segment on a column breakpoint, and the centre of a cell.
      EXPECT_NEAR(t.At(row_mid, t.column_axis.Breakpoint(c)),
                  0.5 * (t.values[r][c] + t.values[r + 1][c]), tolerance)
          << name << " [" << r << "+1/2][" << c << "]";
      EXPECT_NEAR(t.At(row_mid, column_mid),
                  0.25 * (t.values[r][c] + t.values[r + 1][c] + t.values[r][c + 1] +
                          t.values[r + 1][c + 1]),
                  2 * tolerance)  // four entries, one more rounding
          << name << " [" << r << "+1/2][" << c << "+1/2]";
    }
  }
}

template <int kRows, int kColumns>
void ExpectAgreesWithReference(const Table2D<kRows, kColumns>& t, const char* name,
                               std::mt19937_64& rng) {
  const double scale = MaxMagnitude<kRows, kColumns>(t.values);
  // Two steps beyond each end, so both extrapolations are exercised.
  std::uniform_real_distribution<double> row(t.row_axis.Min() - 2 * t.row_axis.step,
                                             t.row_axis.Max() + 2 * t.row_axis.step);
  std::uniform_real_distribution<double> column(t.column_axis.Min() - 2 * t.column_axis.step,
                                                t.column_axis.Max() + 2 * t.column_axis.step);
  for (int i = 0; i < 50; ++i) {
    const double r = row(rng), c = column(rng);
    const double tolerance =
        kAtBreakpoint * scale * Growth(t.row_axis, r) * Growth(t.column_axis, c);
    EXPECT_NEAR(t.At(r, c), ReferenceBilinear(t, r, c), tolerance)
        << name << " at (" << r << ", " << c << ")";
  }
}

TEST(Lookup, TabulatedValueAtEveryBreakpoint) {
  ForEachRandomTable(ExpectBreakpointsExact<12, 7>, ExpectBreakpointsExact<12, 5>,
                     ExpectBreakpointsExact<6, 6>);
}

TEST(Lookup, MidpointsAreAveragesOfTheirNeighbours) {
  ForEachRandomTable(ExpectMidpointsAreAverages<12, 7>, ExpectMidpointsAreAverages<12, 5>,
                     ExpectMidpointsAreAverages<6, 6>);
}

TEST(Lookup, RandomPointsAgreeWithAPiecewiseLinearReference) {
  std::mt19937_64 rng(kSeed + 1);
  ForEachRandomTable(
      [&](const Table2D<12, 7>& t, const char* name) { ExpectAgreesWithReference(t, name, rng); },
      [&](const Table2D<12, 5>& t, const char* name) { ExpectAgreesWithReference(t, name, rng); },
      [&](const Table2D<6, 6>& t, const char* name) { ExpectAgreesWithReference(t, name, rng); });
}

TEST(Lookup, OneDimensionalTablesInterpolateEachColumn) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> value(-30.0, 30.0);
  Table1D<12, 9> t;
  t.axis = kAlphaAxisDeg;
  for (auto& row : t.values)
    for (double& v : row) v = value(rng);
  const double scale = MaxMagnitude<12, 9>(t.values);
  const std::vector<double> xs = Breakpoints(t.axis);
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 9; ++c)
      EXPECT_NEAR(t.At(Locate(t.axis, t.axis.Breakpoint(r)), c), t.values[r][c],
                  kAtBreakpoint * scale);
  std::uniform_real_distribution<double> alpha(-25.0, 60.0);
  for (int i = 0; i < 200; ++i) {
    const double x = alpha(rng);
    const AxisPosition p = Locate(t.axis, x);
    const std::array<double, 9> all = t.AllAt(p);
    for (int c = 0; c < 9; ++c) {
      std::vector<double> ys;
      for (const auto& row : t.values) ys.push_back(row[c]);
      EXPECT_NEAR(t.At(p, c), PiecewiseLinear(xs, ys, x), kAtBreakpoint * scale * Growth(t.axis, x))
          << x;
      EXPECT_EQ(all[c], t.At(p, c));
    }
  }
}

// --- The reference's index rule and extrapolation ---------------------------------------

TEST(Lookup, LocateFollowsTheReferenceRule) {
  // Alpha axis -10..45 step 5, storage index = k + 2. k = trunc(alpha / 5) clamped to
  // [-1, 8]; the neighbour is on the side of the remainder.
  const struct {
    double alpha_deg;
    int near, far;
    double weight;
  } kCases[] = {
      {7.5, 3, 4, 0.5},     // s = 1.5: k = 1
      {-2.5, 2, 1, 0.5},    // s = -0.5 truncates towards zero: k = 0, neighbour below
      {-7.5, 1, 0, 0.5},    // s = -1.5: k = -1
      {0.0, 2, 3, 0.0},     // on a breakpoint, the neighbour is above
      {45.0, 10, 11, 1.0},  // the last breakpoint is reached from k = 8
      {-10.0, 1, 0, 1.0},   // the first from k = -1
      {50.0, 10, 11, 2.0},  // beyond the end: the last segment, extrapolated
      {-20.0, 1, 0, 3.0},   // below the start: the first segment, extrapolated
  };
  for (const auto& c : kCases) {
    const AxisPosition p = Locate(kAlphaAxisDeg, c.alpha_deg);
    EXPECT_EQ(p.near, c.near) << c.alpha_deg;
    EXPECT_EQ(p.far, c.far) << c.alpha_deg;
    EXPECT_NEAR(p.weight, c.weight, 4e-16 * (1 + c.weight))
        << c.alpha_deg;  // s is alpha / 5, rounded
  }
}

TEST(Lookup, ExtrapolatesTheEndSegmentsLinearly) {
  // Different slopes in the first, middle and last segments, so extrapolating the wrong
  // segment (or clamping) shows.
  Table1D<12> t;
  t.axis = kAlphaAxisDeg;
  for (int r = 0; r < 12; ++r) t.values[r][0] = 0.01 * r * r - 0.3 * r + 2;
  const auto value = [&](double alpha) { return t.At(Locate(t.axis, alpha)); };
  const double first = t.values[0][0], second = t.values[1][0];
  const double last = t.values[11][0], before_last = t.values[10][0];
  // Entries below 3 and weights below 10: a few roundings of terms below 100, ~1e-14.
  for (const double beyond : {0.1, 2.5, 7.3, 40.0}) {
    EXPECT_NEAR(value(-10.0 - beyond), first + (first - second) * beyond / 5.0, 1e-13) << beyond;
    EXPECT_NEAR(value(45.0 + beyond), last + (last - before_last) * beyond / 5.0, 1e-13) << beyond;
  }
}

TEST(Lookup, ReproducesALinearFunctionEverywhere) {
  for (const UniformAxis& axis : kAxes) {
    Table1D<12> t;
    t.axis = axis;
    const auto f = [&](double x) { return 3.0 - 0.25 * x / axis.step; };
    for (int r = 0; r < axis.Count(); ++r) t.values[r][0] = f(axis.Breakpoint(r));
    for (double u = -3.0; u <= axis.Count() + 3.0; u += 0.37) {
      const double x = axis.Min() + u * axis.step;
      // Exact in exact arithmetic; values up to ~6, a few roundings each.
      EXPECT_NEAR(t.At(Locate(axis, x)), f(x), 1e-14 * 8) << x;
    }
  }
}

// --- Inputs that are not numbers or are enormous --------------------------------------

void ExpectIndicesInRange(const AxisPosition& p, const UniformAxis& axis, double x) {
  EXPECT_GE(p.near, 0) << x;
  EXPECT_LT(p.near, axis.Count()) << x;
  EXPECT_GE(p.far, 0) << x;
  EXPECT_LT(p.far, axis.Count()) << x;
  EXPECT_EQ(std::abs(p.far - p.near), 1) << x;
}

TEST(Lookup, NaNGivesNaNWithIndicesInRange) {
  std::mt19937_64 rng(kSeed);
  const Table2D<12, 5> t = RandomTable2D<12, 5>(kAlphaAxisDeg, kElevatorAxisDeg, rng, 1.0);
  for (const UniformAxis& axis : kAxes) {
    const AxisPosition p = Locate(axis, kNaN);
    ExpectIndicesInRange(p, axis, kNaN);
    EXPECT_TRUE(std::isnan(p.weight));
  }
  EXPECT_TRUE(std::isnan(t.At(kNaN, 0.0)));
  EXPECT_TRUE(std::isnan(t.At(0.0, kNaN)));
  EXPECT_TRUE(std::isnan(t.At(kNaN, kNaN)));
}

TEST(Lookup, HugeInputsExtrapolateWithoutOverflowingTheIndex) {
  for (const UniformAxis& axis : kAxes) {
    for (const double x : {1e300, -1e300, 3e9, -3e9, std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(), kInf, -kInf}) {
      ExpectIndicesInRange(Locate(axis, x), axis, x);
    }
  }
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Table1D<12> t;
  t.axis = kAlphaAxisDeg;
  std::vector<double> ys;
  for (auto& row : t.values) ys.push_back(row[0] = value(rng));
  for (const double x : {1e300, -1e300, 3e9, -3e9}) {
    const double expected = PiecewiseLinear(Breakpoints(t.axis), ys, x);
    // Far out, the value is the end segment's line: the rule and the reference differ
    // only in the rounding of the scaled coordinate and the slope (1e-16 relative each).
    EXPECT_NEAR(t.At(Locate(t.axis, x)), expected, 1e-12 * std::fabs(expected)) << x;
  }
  EXPECT_FALSE(std::isfinite(t.At(Locate(t.axis, kInf))));
  std::mt19937_64 rng2d(kSeed);
  const Table2D<12, 5> t2 = RandomTable2D<12, 5>(kAlphaAxisDeg, kElevatorAxisDeg, rng2d, 1.0);
  EXPECT_FALSE(std::isfinite(t2.At(kInf, 0.0)));
  EXPECT_TRUE(std::isfinite(t2.At(1e300, 0.0)));
}

// --- The real F-16 tables -------------------------------------------------------------

// The cells of one data file, read here with a deliberately simple parser so the check
// does not share code with the loader: header fields, then per row its first field and
// the values.
struct FileGrid {
  std::vector<std::string> header;
  std::vector<double> row_breakpoints;
  std::vector<std::vector<double>> values;
};

FileGrid ReadGrid(std::string_view text) {
  FileGrid grid;
  size_t start = 0;
  bool first_line = true;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(start, end - start));
    start = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    size_t field_start = 0;
    while (true) {
      const size_t comma = line.find(',', field_start);
      fields.push_back(line.substr(field_start, comma - field_start));
      if (comma == std::string::npos) break;
      field_start = comma + 1;
    }
    if (first_line) {
      grid.header = fields;
      first_line = false;
      continue;
    }
    grid.row_breakpoints.push_back(std::strtod(fields[0].c_str(), nullptr));
    std::vector<double> row;
    for (size_t i = 1; i < fields.size(); ++i)
      row.push_back(std::strtod(fields[i].c_str(), nullptr));
    grid.values.push_back(row);
  }
  return grid;
}

template <int kRows, int kColumns>
void ExpectTableMatchesFile(const Table2D<kRows, kColumns>& t, const FileGrid& file,
                            std::string_view name) {
  ASSERT_EQ(file.values.size(), static_cast<size_t>(kRows)) << name;
  ASSERT_EQ(file.header.size(), static_cast<size_t>(kColumns + 1)) << name;
  const double tolerance = kAtBreakpoint * MaxMagnitude<kRows, kColumns>(t.values);
  for (int r = 0; r < kRows; ++r) {
    ASSERT_EQ(file.values[r].size(), static_cast<size_t>(kColumns)) << name;
    for (int c = 0; c < kColumns; ++c) {
      // Look up at the breakpoints as the file prints them ("0.6" for 3 x 0.2).
      const double column_breakpoint = std::strtod(file.header[c + 1].c_str(), nullptr);
      EXPECT_NEAR(t.At(file.row_breakpoints[r], column_breakpoint), file.values[r][c], tolerance)
          << name << " row " << file.row_breakpoints[r] << " column " << column_breakpoint;
    }
  }
}

template <int kRows, int kColumns>
void ExpectTableMatchesFile(const Table1D<kRows, kColumns>& t, const FileGrid& file,
                            std::string_view name) {
  ASSERT_EQ(file.values.size(), static_cast<size_t>(kRows)) << name;
  const double tolerance = kAtBreakpoint * MaxMagnitude<kRows, kColumns>(t.values);
  for (int r = 0; r < kRows; ++r) {
    ASSERT_EQ(file.values[r].size(), static_cast<size_t>(kColumns)) << name;
    const AxisPosition p = Locate(t.axis, file.row_breakpoints[r]);
    for (int c = 0; c < kColumns; ++c)
      EXPECT_NEAR(t.At(p, c), file.values[r][c], tolerance)
          << name << " row " << file.row_breakpoints[r] << " column " << file.header[c + 1];
  }
}

TEST(Lookup, EveryRealF16TableReturnsItsFileValueAtEveryBreakpoint) {
  const auto loaded = aircraft::LoadEmbeddedF16Data();
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const aircraft::F16Data& d = *loaded;
  using Check = std::function<void(const FileGrid&, std::string_view)>;
  const auto check = [](const auto& table) -> Check {
    return [&table](const FileGrid& file, std::string_view name) {
      ExpectTableMatchesFile(table, file, name);
    };
  };
  const std::map<std::string_view, Check> kChecks = {
      {"cx.csv", check(d.aero.cx)},
      {"cz.csv", check(d.aero.cz)},
      {"cm.csv", check(d.aero.cm)},
      {"cl.csv", check(d.aero.cl)},
      {"cn.csv", check(d.aero.cn)},
      {"dlda.csv", check(d.aero.dlda)},
      {"dldr.csv", check(d.aero.dldr)},
      {"dnda.csv", check(d.aero.dnda)},
      {"dndr.csv", check(d.aero.dndr)},
      {"damping.csv", check(d.aero.damping)},
      {"thrust_idle.csv", check(d.engine.thrust_idle_lbf)},
      {"thrust_mil.csv", check(d.engine.thrust_mil_lbf)},
      {"thrust_max.csv", check(d.engine.thrust_max_lbf)},
  };
  // Key-value files hold constants, not tables.
  const std::string_view kNotTables[] = {"mass_properties.csv", "model_constants.csv"};
  int checked = 0;
  for (const EmbeddedFile& file : aircraft::EmbeddedF16DataFiles()) {
    if (std::find(std::begin(kNotTables), std::end(kNotTables), file.name) != std::end(kNotTables))
      continue;
    const auto found = kChecks.find(file.name);
    if (found == kChecks.end()) {
      ADD_FAILURE() << "no check for the table file " << file.name;
      continue;
    }
    found->second(ReadGrid(file.text), file.name);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(kChecks.size()));
}

TEST(Lookup, PackedTablesAreBitIdenticalToTheirSources) {
  // The step reads interleaved copies of the F-16 tables; they must give exactly what
  // the separate tables give, including beyond the table ends.
  const auto data = aircraft::LoadEmbeddedF16Data();
  ASSERT_TRUE(data.has_value()) << data.error().message;
  const auto& a = data->aero;
  const auto packed = Pack(a.dlda, a.dldr, a.dnda, a.dndr);
  std::mt19937_64 random(kSeed);
  std::uniform_real_distribution<double> alpha(-20.0, 60.0), beta(-40.0, 40.0);
  for (int i = 0; i < 2000; ++i) {
    const AxisPosition row = Locate(kAlphaAxisDeg, alpha(random));
    const AxisPosition column = Locate(kBetaAxisDeg, beta(random));
    const auto values = packed.At(row, column);
    EXPECT_EQ(values[0], a.dlda.At(row, column));
    EXPECT_EQ(values[1], a.dldr.At(row, column));
    EXPECT_EQ(values[2], a.dnda.At(row, column));
    EXPECT_EQ(values[3], a.dndr.At(row, column));
  }
}

}  // namespace
}  // namespace sortie::tables

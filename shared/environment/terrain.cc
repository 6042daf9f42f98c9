#include "shared/environment/terrain.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <utility>

namespace sortie::environment {
namespace {

constexpr double kFlatRunwayTolerance_m = 0.5;
constexpr std::size_t kMaxRunwayName = 16;
constexpr std::size_t kMaxRunways = 64;

// FNV-1a, 64-bit, over raw bytes.
struct Fnv1a {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  void Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash ^= bytes[i];
      hash *= 0x100000001b3ull;
    }
  }
  void Add(double v) { Add(&v, sizeof v); }
};

std::expected<void, Error> CheckRunway(const Runway& r) {
  const bool printable = std::all_of(r.name.begin(), r.name.end(),
                                     [](unsigned char c) { return std::isprint(c) != 0; });
  if (r.name.empty() || r.name.size() > kMaxRunwayName || !printable)
    return std::unexpected(
        Error{"runway name must be 1..16 printable characters, got '" + r.name + "'"});
  const auto bad = [&](const char* field, double value, const char* expected) {
    return std::unexpected(
        Error{"runway " + r.name + ": " + field + " " + std::to_string(value) + " " + expected});
  };
  if (!std::isfinite(r.threshold_north_m))
    return bad("threshold north", r.threshold_north_m, "is not finite");
  if (!std::isfinite(r.threshold_east_m))
    return bad("threshold east", r.threshold_east_m, "is not finite");
  if (!std::isfinite(r.elevation_m) || r.elevation_m < -500.0 || r.elevation_m > 9000.0)
    return bad("elevation", r.elevation_m, "m is outside -500..9000 m");
  if (!std::isfinite(r.heading_rad)) return bad("heading", r.heading_rad, "is not finite");
  if (!(r.length_m >= 100.0 && r.length_m <= 6000.0))
    return bad("length", r.length_m, "m is outside 100..6000 m");
  if (!(r.width_m >= 5.0 && r.width_m <= 150.0))
    return bad("width", r.width_m, "m is outside 5..150 m");
  return {};
}

// Where a point falls in a grid: the cell's lower corner (row, col) and the fractions
// across it. Coordinates are clamped before converting to int, so a NaN (taken as 0:
// the comparisons below are false for NaN) or far-away point cannot index outside the
// grid; the clamp also extends the grid by its border.
struct Cell {
  int row = 0, col = 0;
  double fr = 0.0, fc = 0.0;  // fractional row and column, clamped to the grid
  double tr = 0.0, tc = 0.0;  // fractions across the cell, 0..1
};

inline double ClampIndex(double v, double max) {
  if (!(v > 0.0)) return 0.0;  // also NaN
  return v < max ? v : max;
}

inline Cell Locate(const HeightGrid& g, double north_m, double east_m) {
  Cell c;
  c.fr = ClampIndex((north_m - g.north0_m) / g.spacing_m, g.rows - 1);
  c.fc = ClampIndex((east_m - g.east0_m) / g.spacing_m, g.cols - 1);
  c.row = std::min(static_cast<int>(c.fr), g.rows - 2);
  c.col = std::min(static_cast<int>(c.fc), g.cols - 2);
  c.tr = c.fr - c.row;
  c.tc = c.fc - c.col;
  return c;
}

inline double Bilinear(const HeightGrid& g, const Cell& c) {
  const float* row0 = g.height_m.data() + static_cast<std::size_t>(c.row) * g.cols + c.col;
  const float* row1 = row0 + g.cols;
  const double h00 = row0[0], h01 = row0[1], h10 = row1[0], h11 = row1[1];
  const double south = h00 + (h01 - h00) * c.tc;
  const double north = h10 + (h11 - h10) * c.tc;
  return south + (north - south) * c.tr;
}

// The first zero in (0, 1] of the quadratic through (0, c0), (1/2, cm), (1, c1), if it
// reaches zero there. Pre: c0 > 0.
std::optional<double> FirstRoot(double c0, double cm, double c1) {
  // q(s) = c0 + b s + c s^2
  const double c = 2.0 * (c0 + c1 - 2.0 * cm);
  const double b = c1 - c0 - c;
  if (cm > 0.0 && c1 > 0.0) {
    // Both samples above the ground: only a convex piece can dip between them.
    if (!(c > 0.0)) return std::nullopt;
    const double s_min = -b / (2.0 * c);
    if (!(s_min > 0.0 && s_min < 1.0) || c0 + (b + c * s_min) * s_min > 0.0) return std::nullopt;
  }
  double best = 2.0;
  if (std::abs(c) <= 1e-12 * (std::abs(b) + c0)) {
    if (b < 0.0) best = -c0 / b;
  } else {
    const double disc = std::max(0.0, b * b - 4.0 * c * c0);
    // The two roots without cancellation: q / c and c0 / q.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    if (q != 0.0)
      for (const double r : {q / c, c0 / q})
        if (r >= 0.0 && r <= 1.0 + 1e-9) best = std::min(best, r);
  }
  if (best > 1.0 + 1e-9) {
    // Rounding hid the root the samples show: fall back to the chord.
    best = cm <= 0.0 ? 0.5 * c0 / (c0 - cm) : 0.5 + 0.5 * cm / (cm - c1);
  }
  return std::min(best, 1.0);
}

// The fractions t in (t_begin, t_end), in order, where u0 + du * t crosses an integer
// grid line 0..max_index: the breakpoints of the bilinear surface along a segment.
// Lines are counted in doubles, so a far-away segment cannot overflow an int.
class LineCrossings {
 public:
  LineCrossings(double u0, double du, double max_index, double t_begin, double t_end)
      : u0_(u0), du_(du) {
    if (du == 0.0) return;
    const double ub = u0 + du * t_begin, ue = u0 + du * t_end;
    if (du > 0.0) {
      k_ = std::max(0.0, std::floor(ub) + 1.0);
      last_ = std::min(max_index, std::ceil(ue) - 1.0);
      step_ = 1.0;
    } else {
      k_ = std::min(max_index, std::ceil(ub) - 1.0);
      last_ = std::max(0.0, std::floor(ue) + 1.0);
      step_ = -1.0;
    }
  }
  bool Done() const { return step_ > 0.0 ? k_ > last_ : step_ < 0.0 ? k_ < last_ : true; }
  double T() const { return (k_ - u0_) / du_; }
  void Next() { k_ += step_; }

 private:
  double u0_, du_;
  double k_ = 0.0, last_ = 0.0, step_ = 0.0;  // step 0: no crossings
};

}  // namespace

double GridHeightAt(const HeightGrid& grid, double north_m, double east_m) {
  return Bilinear(grid, Locate(grid, north_m, east_m));
}

const char* ToString(Surface surface) {
  switch (surface) {
    case Surface::kGrass:
      return "grass";
    case Surface::kRunway:
      return "runway";
    case Surface::kWater:
      return "water";
  }
  return "unknown";
}

std::expected<Terrain, Error> Terrain::Flat(double elevation_m, std::vector<Runway> runways,
                                            std::string name) {
  if (!std::isfinite(elevation_m) || elevation_m < -500.0 || elevation_m > 9000.0)
    return std::unexpected(Error{"flat terrain elevation " + std::to_string(elevation_m) +
                                 " m is outside -500..9000 m"});
  Terrain t;
  t.name_ = std::move(name);
  t.flat_elevation_m_ = elevation_m;
  for (const Runway& r : runways)
    if (std::abs(r.elevation_m - elevation_m) > kFlatRunwayTolerance_m)
      return std::unexpected(Error{"runway " + r.name + " at " + std::to_string(r.elevation_m) +
                                   " m is not on the flat terrain at " +
                                   std::to_string(elevation_m) + " m"});
  if (auto added = t.AddRunways(std::move(runways)); !added) return std::unexpected(added.error());
  t.Finish();
  return t;
}

std::expected<Terrain, Error> Terrain::FromGrid(HeightGrid grid, std::vector<Runway> runways,
                                                std::string name) {
  if (grid.rows < 2 || grid.cols < 2)
    return std::unexpected(Error{"terrain grid must have at least 2 x 2 samples, got " +
                                 std::to_string(grid.rows) + " x " + std::to_string(grid.cols)});
  if (!(grid.spacing_m > 0.0) || !std::isfinite(grid.spacing_m))
    return std::unexpected(
        Error{"terrain grid spacing must be positive, got " + std::to_string(grid.spacing_m)});
  if (!std::isfinite(grid.north0_m) || !std::isfinite(grid.east0_m))
    return std::unexpected(Error{"terrain grid corner is not finite"});
  const std::size_t n = static_cast<std::size_t>(grid.rows) * static_cast<std::size_t>(grid.cols);
  if (grid.height_m.size() != n)
    return std::unexpected(Error{"terrain grid has " + std::to_string(grid.height_m.size()) +
                                 " heights for " + std::to_string(n) + " samples"});
  if (!grid.surface.empty() && grid.surface.size() != n)
    return std::unexpected(Error{"terrain grid has " + std::to_string(grid.surface.size()) +
                                 " surface types for " + std::to_string(n) + " samples"});
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(grid.height_m[i]) || grid.height_m[i] < -500.0f ||
        grid.height_m[i] > 9000.0f)
      return std::unexpected(Error{"terrain grid height " + std::to_string(grid.height_m[i]) +
                                   " m at sample " + std::to_string(i) + " (row " +
                                   std::to_string(i / grid.cols) + ", column " +
                                   std::to_string(i % grid.cols) + ") is outside -500..9000 m"});
  Terrain t;
  t.name_ = std::move(name);
  t.grid_ = std::move(grid);
  if (auto added = t.AddRunways(std::move(runways)); !added) return std::unexpected(added.error());
  t.Finish();
  return t;
}

std::expected<void, Error> Terrain::AddRunways(std::vector<Runway> runways) {
  if (runways.size() > kMaxRunways)
    return std::unexpected(
        Error{std::to_string(runways.size()) + " runways: at most " + std::to_string(kMaxRunways)});
  for (const Runway& r : runways) {
    if (auto ok = CheckRunway(r); !ok) return ok;
    for (const Runway& other : runways_)
      if (other.name == r.name)
        return std::unexpected(Error{"runway " + r.name + " is listed twice"});
    if (!IsFlat()) {
      // Every corner of the rectangle must be on the grid.
      const double north1 = grid_.north0_m + (grid_.rows - 1) * grid_.spacing_m;
      const double east1 = grid_.east0_m + (grid_.cols - 1) * grid_.spacing_m;
      const double c = std::cos(r.heading_rad), s = std::sin(r.heading_rad);
      for (const double along : {0.0, r.length_m})
        for (const double across : {-0.5 * r.width_m, 0.5 * r.width_m}) {
          const double north = r.threshold_north_m + along * c - across * s;
          const double east = r.threshold_east_m + along * s + across * c;
          if (north < grid_.north0_m || north > north1 || east < grid_.east0_m || east > east1)
            return std::unexpected(
                Error{"runway " + r.name + " is off the terrain grid (corner at north " +
                      std::to_string(north) + " m, east " + std::to_string(east) +
                      " m; the grid covers north " + std::to_string(grid_.north0_m) + ".." +
                      std::to_string(north1) + " m, east " + std::to_string(grid_.east0_m) + ".." +
                      std::to_string(east1) + " m)"});
        }
    }
    runways_.push_back(r);
  }
  if (IsFlat()) return {};
  // Which runway flattened each sample, to catch overlapping runways at different
  // elevations; only needed with more than one.
  std::vector<std::uint16_t> owner;
  if (runways_.size() > 1) owner.assign(grid_.height_m.size(), 0);
  for (std::size_t i = 0; i < runways_.size(); ++i)
    if (auto ok = FlattenUnder(runways_[i], i, owner); !ok) return ok;
  return {};
}

std::expected<void, Error> Terrain::FlattenUnder(const Runway& r, std::size_t index,
                                                 std::vector<std::uint16_t>& owner) {
  // The samples under the runway and 1.5 spacings around it: every corner of every cell
  // the rectangle touches is within spacing * sqrt(2) of it along either runway axis,
  // so the bilinear surface is level over the whole rectangle.
  const double margin = 1.5 * grid_.spacing_m;
  const double c = std::cos(r.heading_rad), s = std::sin(r.heading_rad);
  double north_lo = r.threshold_north_m, north_hi = north_lo, east_lo = r.threshold_east_m,
         east_hi = east_lo;
  for (const double along : {-margin, r.length_m + margin})
    for (const double across : {-0.5 * r.width_m - margin, 0.5 * r.width_m + margin}) {
      const double north = r.threshold_north_m + along * c - across * s;
      const double east = r.threshold_east_m + along * s + across * c;
      north_lo = std::min(north_lo, north);
      north_hi = std::max(north_hi, north);
      east_lo = std::min(east_lo, east);
      east_hi = std::max(east_hi, east);
    }
  const auto index_range = [&](double lo, double hi, double origin, int count) {
    const double first = std::clamp(std::floor((lo - origin) / grid_.spacing_m), 0.0, count - 1.0);
    const double last = std::clamp(std::ceil((hi - origin) / grid_.spacing_m), 0.0, count - 1.0);
    return std::pair<int, int>(static_cast<int>(first), static_cast<int>(last));
  };
  const auto [row_first, row_last] = index_range(north_lo, north_hi, grid_.north0_m, grid_.rows);
  const auto [col_first, col_last] = index_range(east_lo, east_hi, grid_.east0_m, grid_.cols);
  const float elevation = static_cast<float>(r.elevation_m);
  for (int row = row_first; row <= row_last; ++row)
    for (int col = col_first; col <= col_last; ++col) {
      const double dn = grid_.north0_m + row * grid_.spacing_m - r.threshold_north_m;
      const double de = grid_.east0_m + col * grid_.spacing_m - r.threshold_east_m;
      const double along = dn * c + de * s, across = -dn * s + de * c;
      if (along < -margin || along > r.length_m + margin ||
          std::abs(across) > 0.5 * r.width_m + margin)
        continue;
      const std::size_t i = static_cast<std::size_t>(row) * grid_.cols + col;
      if (!owner.empty()) {
        if (owner[i] != 0) {
          const Runway& first = runways_[owner[i] - 1];
          if (std::abs(first.elevation_m - r.elevation_m) > kFlatRunwayTolerance_m)
            return std::unexpected(Error{"runways " + first.name + " and " + r.name +
                                         " overlap at different elevations (" +
                                         std::to_string(first.elevation_m) + " m and " +
                                         std::to_string(r.elevation_m) + " m)"});
          continue;  // the first runway's level wins where they share samples
        }
        owner[i] = static_cast<std::uint16_t>(index + 1);
      }
      grid_.height_m[i] = elevation;
    }
  return {};
}

void Terrain::Finish() {
  runway_axes_.clear();
  for (const Runway& r : runways_)
    runway_axes_.push_back({std::cos(r.heading_rad), std::sin(r.heading_rad)});
  Fnv1a h;
  h.Add(flat_elevation_m_);
  h.Add(grid_.north0_m);
  h.Add(grid_.east0_m);
  h.Add(grid_.spacing_m);
  h.Add(&grid_.rows, sizeof grid_.rows);
  h.Add(&grid_.cols, sizeof grid_.cols);
  if (!grid_.height_m.empty()) h.Add(grid_.height_m.data(), grid_.height_m.size() * sizeof(float));
  if (!grid_.surface.empty()) h.Add(grid_.surface.data(), grid_.surface.size() * sizeof(Surface));
  for (const Runway& r : runways_) {
    h.Add(r.name.data(), r.name.size());
    for (double v : {r.threshold_north_m, r.threshold_east_m, r.elevation_m, r.heading_rad,
                     r.length_m, r.width_m})
      h.Add(v);
  }
  checksum_ = h.hash;
  if (IsFlat()) {
    min_height_m_ = max_height_m_ = flat_elevation_m_;
  } else {
    const auto [lo, hi] = std::minmax_element(grid_.height_m.begin(), grid_.height_m.end());
    min_height_m_ = *lo;
    max_height_m_ = *hi;
  }
}

double Terrain::HeightAt(double north_m, double east_m) const {
  if (IsFlat()) return flat_elevation_m_;
  return Bilinear(grid_, Locate(grid_, north_m, east_m));
}

TerrainPoint Terrain::At(double north_m, double east_m) const {
  TerrainPoint p;
  if (IsFlat()) {
    p.height_m = flat_elevation_m_;
  } else {
    const Cell cell = Locate(grid_, north_m, east_m);
    p.height_m = Bilinear(grid_, cell);
    const std::size_t i00 = static_cast<std::size_t>(cell.row) * grid_.cols + cell.col;
    const double h00 = grid_.height_m[i00], h01 = grid_.height_m[i00 + 1];
    const double h10 = grid_.height_m[i00 + grid_.cols], h11 = grid_.height_m[i00 + grid_.cols + 1];
    // Gradient of the bilinear patch (height up per metre north and east); off the grid
    // the surface is its border extended, flat across the border.
    const double u = (north_m - grid_.north0_m) / grid_.spacing_m;
    const double v = (east_m - grid_.east0_m) / grid_.spacing_m;
    const bool inside_rows = u >= 0.0 && u <= grid_.rows - 1.0;
    const bool inside_cols = v >= 0.0 && v <= grid_.cols - 1.0;
    const double dh_dn =
        inside_rows ? ((h10 - h00) * (1.0 - cell.tc) + (h11 - h01) * cell.tc) / grid_.spacing_m
                    : 0.0;
    const double dh_de =
        inside_cols ? ((h01 - h00) * (1.0 - cell.tr) + (h11 - h10) * cell.tr) / grid_.spacing_m
                    : 0.0;
    // The surface z = -h(n, e) has tangents (1, 0, -dh/dn) and (0, 1, -dh/de); the
    // normal orthogonal to both with negative z (up) is (-dh/dn, -dh/de, -1).
    p.normal_ned = math::Vec3(-dh_dn, -dh_de, -1.0).normalized();
    if (!grid_.surface.empty()) {
      const int row = std::min(static_cast<int>(cell.fr + 0.5), grid_.rows - 1);
      const int col = std::min(static_cast<int>(cell.fc + 0.5), grid_.cols - 1);
      p.surface = grid_.surface[static_cast<std::size_t>(row) * grid_.cols + col];
    }
  }
  if (RunwayAt(north_m, east_m) != nullptr) p.surface = Surface::kRunway;
  return p;
}

const Runway* Terrain::RunwayAt(double north_m, double east_m) const {
  for (std::size_t i = 0; i < runways_.size(); ++i) {
    const Runway& r = runways_[i];
    const double dn = north_m - r.threshold_north_m, de = east_m - r.threshold_east_m;
    const double along = dn * runway_axes_[i].cos + de * runway_axes_[i].sin;
    const double across = -dn * runway_axes_[i].sin + de * runway_axes_[i].cos;
    if (along >= 0.0 && along <= r.length_m && std::abs(across) <= 0.5 * r.width_m) return &r;
  }
  return nullptr;
}

std::optional<double> Terrain::SegmentHit(const math::Vec3& a, const math::Vec3& b) const {
  if (!a.allFinite() || !b.allFinite()) return std::nullopt;
  const math::Vec3 d = b - a;
  // Height above the ground along the segment (positive above).
  const auto clearance = [&](double t) {
    const math::Vec3 p = a + d * t;
    return -p.z() - HeightAt(p.x(), p.y());
  };
  const double alt_a = -a.z(), alt_b = -b.z();
  // Entirely above the highest ground: no hit (most rounds, most of the time).
  if (alt_a > max_height_m_ && alt_b > max_height_m_) return std::nullopt;
  const double ca = clearance(0.0);
  if (!(ca > 0.0)) return 0.0;
  if (IsFlat()) {
    const double cb = alt_b - flat_elevation_m_;
    if (cb > 0.0) return std::nullopt;
    return ca / (ca - cb);
  }
  // The first crossing lies where the segment is between the highest and the lowest
  // ground: at t_end (if below 1) it is at or under the lowest ground.
  const double t_begin = alt_a > max_height_m_ ? (alt_a - max_height_m_) / (alt_a - alt_b) : 0.0;
  const double t_end = alt_b < min_height_m_ ? (alt_a - min_height_m_) / (alt_a - alt_b) : 1.0;
  LineCrossings rows((a.x() - grid_.north0_m) / grid_.spacing_m, d.x() / grid_.spacing_m,
                     grid_.rows - 1.0, t_begin, t_end);
  LineCrossings cols((a.y() - grid_.east0_m) / grid_.spacing_m, d.y() / grid_.spacing_m,
                     grid_.cols - 1.0, t_begin, t_end);
  double t0 = t_begin;
  double c0 = t_begin == 0.0 ? ca : clearance(t_begin);
  if (!(c0 > 0.0)) return t_begin;
  // Between consecutive grid-line crossings the point stays in one cell (or one border
  // strip), where the bilinear height along a straight line is quadratic in t: three
  // samples of the clearance give that quadratic exactly.
  while (t0 < t_end) {
    double t1 = t_end;
    if (!rows.Done()) t1 = std::min(t1, rows.T());
    if (!cols.Done()) t1 = std::min(t1, cols.T());
    while (!rows.Done() && rows.T() <= t1) rows.Next();
    while (!cols.Done() && cols.T() <= t1) cols.Next();
    if (!(t1 > t0)) continue;  // a crossing rounded onto the previous one
    const double cm = clearance(0.5 * (t0 + t1));
    const double c1 = t1 == 1.0 ? alt_b - HeightAt(b.x(), b.y()) : clearance(t1);
    if (const auto s = FirstRoot(c0, cm, c1)) return t0 + *s * (t1 - t0);
    t0 = t1;
    c0 = c1;
  }
  // Rounding left the segment a hair above the lowest ground at t_end.
  if (t_end < 1.0) return t_end;
  return std::nullopt;
}

}  // namespace sortie::environment

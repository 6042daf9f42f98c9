// The ground of a range: height above mean sea level, surface normal and surface type
// at any point in range coordinates, and the runways. Either flat (one elevation) or a
// regular height grid in range coordinates (a digital elevation model resampled onto the
// range's local grid at load; see shared/environment/dem/dem_loader.h). Immutable once
// made: any number of threads may query one Terrain; whoever loads it owns it and must
// keep it alive while Worlds use it.
//
// Heights between grid samples are bilinear. Inside a runway's rectangle the height is
// the runway's own elevation: the grid samples under a runway (and 1.5 spacings around
// it, enough for every cell the rectangle touches at any heading) are flattened at
// load, so a wheel rolls on a level surface and the bilinear look-up needs no runway
// test. Queries are total: a NaN or far-away point never reads outside the grid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shared/common/error.h"
#include "shared/math/types.h"

namespace sortie::environment {

enum class Surface : std::uint8_t { kGrass, kRunway, kWater };
const char* ToString(Surface surface);  // "grass", "runway", "water"

// A runway in range coordinates. The threshold is the centre of the runway's start;
// the runway extends `length_m` from it along `heading_rad` (true), `width_m` across.
struct Runway {
  std::string name;  // e.g. "05"; 1..16 printable characters
  double threshold_north_m = 0.0;
  double threshold_east_m = 0.0;
  double elevation_m = 0.0;  // above mean sea level
  double heading_rad = 0.0;  // true heading from the threshold along the runway
  double length_m = 0.0;
  double width_m = 0.0;
};

// A regular grid of heights in range coordinates: sample (row, col) is at
// north = north0_m + row * spacing_m, east = east0_m + col * spacing_m.
struct HeightGrid {
  double north0_m = 0.0;
  double east0_m = 0.0;
  double spacing_m = 0.0;
  int rows = 0;                 // along north
  int cols = 0;                 // along east
  std::vector<float> height_m;  // rows * cols, row-major (row = north index), above MSL
  // Per sample: water (a DEM's water mask or no-data over the sea), else grass. Empty
  // means grass everywhere.
  std::vector<Surface> surface;
};

// The bilinear height of a grid at a point, clamped to its border as Terrain::HeightAt
// does (for loaders, before runways are flattened). Pre: grid has at least 2 x 2
// samples and rows * cols heights.
double GridHeightAt(const HeightGrid& grid, double north_m, double east_m);

struct TerrainPoint {
  double height_m = 0.0;                               // above mean sea level
  math::Vec3 normal_ned = math::Vec3(0.0, 0.0, -1.0);  // unit, pointing up
  Surface surface = Surface::kGrass;
};

class Terrain {
 public:
  // Flat ground at `elevation_m` (-500..9000 m) everywhere. Runways must lie at that
  // elevation (within 0.5 m).
  static std::expected<Terrain, Error> Flat(double elevation_m, std::vector<Runway> runways = {},
                                            std::string name = "flat");
  // A height grid (at least 2 x 2 samples, spacing > 0, heights within -500..9000 m)
  // with runways, each of which must lie wholly on the grid; runways that overlap must
  // share their elevation (within 0.5 m). `name` identifies the range's terrain to the
  // stations (with the checksum). Fails naming the runway or field at fault.
  static std::expected<Terrain, Error> FromGrid(HeightGrid grid, std::vector<Runway> runways,
                                                std::string name);

  // Height above mean sea level at a point; outside the grid, the nearest edge value
  // (the grid is extended by its border). A NaN coordinate is treated as the grid's
  // first row or column: the result is always a height of the grid, never NaN.
  // The hot query (goal <= 20 ns): no allocation, no runway test.
  double HeightAt(double north_m, double east_m) const;
  // Height, normal and surface type at a point. The normal is the bilinear patch's
  // (continuous inside a cell, not across cell edges); off the grid, the extended
  // border's. Surface: the runway whose rectangle holds the point, else the nearest
  // grid sample's type (grass when the grid has none).
  TerrainPoint At(double north_m, double east_m) const;
  // Where the segment from `a` to `b` (range coordinates, metres, z down) first meets
  // the ground, as a fraction of the way from a to b, if it does; `a` on or below the
  // ground gives 0. Exact (to rounding) for flat terrain and for the grid's bilinear
  // surface: the segment is cut where it crosses grid lines, the clearance on each piece
  // is a quadratic in the fraction, and its first root is solved for. Only the part of
  // the segment between the grid's highest and lowest heights is examined. A segment
  // with a non-finite end never hits (the caller's own checks catch the NaN).
  std::optional<double> SegmentHit(const math::Vec3& a, const math::Vec3& b) const;

  // The runway whose rectangle holds the point, if any.
  const Runway* RunwayAt(double north_m, double east_m) const;

  bool IsFlat() const { return grid_.height_m.empty(); }
  double MinHeight() const { return min_height_m_; }
  double MaxHeight() const { return max_height_m_; }
  const HeightGrid& Grid() const { return grid_; }  // empty for flat terrain
  const std::vector<Runway>& Runways() const { return runways_; }
  const std::string& Name() const { return name_; }
  // FNV-1a over the grid's geometry, heights and surfaces and the runways: a station
  // that loaded the same terrain gets the same value.
  std::uint64_t Checksum() const { return checksum_; }

 private:
  Terrain() = default;
  std::expected<void, Error> AddRunways(std::vector<Runway> runways);
  std::expected<void, Error> FlattenUnder(const Runway& runway, std::size_t index,
                                          std::vector<std::uint16_t>& owner);
  void Finish();

  std::string name_;
  double flat_elevation_m_ = 0.0;
  HeightGrid grid_;
  std::vector<Runway> runways_;
  // Per runway, cos and sin of its heading: RunwayAt runs in At's path every tick.
  struct RunwayAxes {
    double cos = 1.0, sin = 0.0;
  };
  std::vector<RunwayAxes> runway_axes_;
  double min_height_m_ = 0.0;
  double max_height_m_ = 0.0;
  std::uint64_t checksum_ = 0;
};

// Height of a point (range coordinates, z down) above the ground under it.
inline double HeightAboveTerrain(const Terrain& terrain, const math::Vec3& position_ned_m) {
  return -position_ned_m.z() - terrain.HeightAt(position_ned_m.x(), position_ned_m.y());
}

}  // namespace sortie::environment

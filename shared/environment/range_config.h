// The description of a range's environment as configuration gives it: where the
// terrain comes from (a DEM file or flat ground), the runways, and the default weather.
// Plain data, no I/O: the server's configuration parser fills it (server/net/
// server_config.h), LoadRangeTerrain (shared/environment/dem/dem_loader.h) turns its
// terrain part into a Terrain and WindModel::Make its weather into a WindModel.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shared/environment/runway_spec.h"
#include "shared/environment/terrain.h"
#include "shared/environment/wind.h"

namespace sortie::environment {

// How a DEM is resampled onto the range's grid: a square of side 2 * radius_m about
// the origin, one sample every grid_spacing_m (the origin is a sample).
struct DemOptions {
  double grid_spacing_m = 30.0;  // 1..1000 m; best near the DEM's own resolution
  double radius_m = 20000.0;     // grid_spacing_m..200 km; at most 64 M samples in all
  // Where the DEM has no data (the sea in most DEMs; voids in SRTM's older releases,
  // which gdal_fillnodata.py fills before loading): this height and surface type.
  double no_data_height_m = 0.0;
  Surface no_data_surface = Surface::kWater;
  // Off: a grid sample outside the DEM fails the load (the radius is too large for the
  // file: mosaic tiles with gdalbuildvrt). On: such samples are treated as no data.
  bool allow_partial_coverage = false;
};

struct RangeTerrainConfig {
  std::filesystem::path dem;  // empty: flat ground at the origin's altitude
  DemOptions dem_options;
  std::vector<RunwaySpec> runways;
  std::string name;  // shown to the stations; empty: "flat" or the DEM's file name
  // An aerial image the stations drape over the terrain (LoadOrthophoto, dem/
  // orthophoto.h); empty: their procedural ground colours. The server does not read it.
  std::filesystem::path orthophoto;
};

struct RangeEnvironmentConfig {
  RangeTerrainConfig terrain;
  WeatherConfig weather;  // the sessions' weather until the instructor changes it
};

}  // namespace sortie::environment

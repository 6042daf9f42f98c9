// Loading a range's terrain: a digital elevation model read through GDAL (any raster
// GDAL reads, GeoTIFF foremost, in any CRS GDAL knows), resampled bilinearly onto the
// range's local north/east grid at load, or flat ground. Does file I/O: call it at
// start-up or when a range is configured, never from the simulation step. Any thread
// may call it (GDAL's error handler is set per thread); the Terrain returned is the
// caller's.
//
// Resampling: every grid sample's range coordinates go to latitude and longitude by
// the origin's azimuthal equidistant projection, then to the DEM's CRS through PROJ
// (computed exactly on a lattice every 16 samples and interpolated between, which is
// within a millimetre), then to pixel coordinates through the inverse geotransform,
// where the DEM is interpolated bilinearly between pixel centres. Heights are taken as
// above mean sea level (DEMs such as Copernicus GLO-30 and SRTM are referred to the
// EGM96/EGM2008 geoid); GDAL's scale, offset and a vertical unit of feet are applied.
// No data: where at least half of the bilinear weight falls on no-data (or NaN)
// pixels, the sample takes DemOptions::no_data_height_m and no_data_surface (sea level
// and water by default); with less, the valid pixels are reweighted, so coasts stay
// smooth. Point sampling: a grid spacing much coarser than the DEM's pixels picks
// values rather than averaging them; choose a spacing near the DEM's resolution.
#pragma once

#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "shared/common/error.h"
#include "shared/environment/range_config.h"
#include "shared/environment/runway_spec.h"
#include "shared/environment/terrain.h"
#include "shared/geodesy/range_origin.h"

namespace sortie::environment {

// The DEM resampled onto the range's grid (a square of side 2 * radius about the
// origin, the origin a sample), before any runway is flattened, with the surface types
// (water where no data). Errors name the file and the problem: no such file, not a
// raster GDAL reads (with GDAL's message), no geotransform, no coordinate reference
// system, no transformation from WGS84 to it, the origin outside the DEM, grid samples
// outside it (unless options.allow_partial_coverage), an unknown vertical unit, a read
// failure, options out of range (spacing 1..1000 m, radius spacing..200 km, at most 64 M
// samples).
std::expected<HeightGrid, Error> LoadDemGrid(const std::filesystem::path& file,
                                             const geodesy::RangeOrigin& origin,
                                             const DemOptions& options);

// LoadDemGrid, then the runways placed (ResolveRunway; an omitted elevation is the
// DEM's height at the threshold) and flattened into the grid (Terrain::FromGrid).
// Errors are LoadDemGrid's and the runways' (a runway off the grid: "runway 05 is off
// the terrain grid ..."), each prefixed with the file.
std::expected<Terrain, Error> LoadDemTerrain(const std::filesystem::path& file,
                                             const geodesy::RangeOrigin& origin,
                                             const DemOptions& options,
                                             std::vector<RunwaySpec> runways, std::string name);

// The range's terrain as its configuration describes it: the DEM when config.dem is
// set (a relative path is taken as it is, from the working directory: the server's
// configuration parser has already resolved it against the configuration file), else
// flat ground at the origin's altitude, with the runways (an omitted elevation is the
// ground's at the threshold). The name is config.name, else the DEM's file name, else
// "flat".
std::expected<Terrain, Error> LoadRangeTerrain(const RangeTerrainConfig& config,
                                               const geodesy::RangeOrigin& origin);

}  // namespace sortie::environment

// GDAL handles owned by std::unique_ptr and GDAL's error handler kept quiet while a
// file is read, shared by the DEM and orthophoto loaders (sortie_dem's own). Each
// QuietGdalErrors is per thread, as GDAL's handler stack is.
#pragma once

#include <cpl_error.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <expected>
#include <filesystem>
#include <memory>
#include <string>

namespace sortie::environment::detail {

class QuietGdalErrors {
 public:
  QuietGdalErrors() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdalErrors() { CPLPopErrorHandler(); }
  QuietGdalErrors(const QuietGdalErrors&) = delete;
  QuietGdalErrors& operator=(const QuietGdalErrors&) = delete;
};

inline std::string LastGdalMessage() {
  const char* message = CPLGetLastErrorMsg();
  return message != nullptr && *message != '\0' ? std::string(message)
                                                : std::string("no detail from GDAL");
}

struct DatasetCloser {
  void operator()(void* ds) const { GDALClose(ds); }
};
struct SrsReleaser {
  void operator()(void* srs) const {
    OSRDestroySpatialReference(static_cast<OGRSpatialReferenceH>(srs));
  }
};
struct TransformReleaser {
  void operator()(void* ct) const {
    OCTDestroyCoordinateTransformation(static_cast<OGRCoordinateTransformationH>(ct));
  }
};
using Dataset = std::unique_ptr<void, DatasetCloser>;
using Srs = std::unique_ptr<void, SrsReleaser>;
using Transform = std::unique_ptr<void, TransformReleaser>;

// A georeferenced raster open for reading: its size, its geotransform and inverse (in
// (easting or longitude, northing or latitude) order), its CRS and the transformation
// from WGS84 (longitude, latitude) into it. What the DEM and orthophoto loaders share.
struct GeoRaster {
  Dataset dataset;
  int width = 0, height = 0;
  double geotransform[6] = {}, inverse[6] = {};
  Srs srs;
  Transform from_wgs84;
};

// Opens `name` (a file that must exist, or a GDAL /vsi path) as a georeferenced raster;
// fails with what is wrong with it, worded to follow "<file>: <what the file is>: ".
// Pre: a QuietGdalErrors lives on this thread.
inline std::expected<GeoRaster, std::string> OpenGeoRaster(const std::string& name) {
  std::error_code ec;
  if (name.rfind("/vsi", 0) != 0 && !std::filesystem::exists(name, ec)) return std::unexpected("no such file");
  GDALAllRegister();
  GeoRaster r;
  r.dataset.reset(GDALOpenEx(name.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!r.dataset) return std::unexpected("GDAL cannot read it as a raster (" + LastGdalMessage() + ")");
  r.width = GDALGetRasterXSize(r.dataset.get());
  r.height = GDALGetRasterYSize(r.dataset.get());
  if (GDALGetGeoTransform(r.dataset.get(), r.geotransform) != CE_None)
    return std::unexpected("has no geotransform (it is not georeferenced)");
  if (!GDALInvGeoTransform(r.geotransform, r.inverse))
    return std::unexpected("its geotransform cannot be inverted");
  const OGRSpatialReferenceH srs = GDALGetSpatialRef(r.dataset.get());
  if (srs == nullptr)
    return std::unexpected("has no coordinate reference system (give it one: gdal_edit.py -a_srs EPSG:<code>)");
  // Geotransforms are in (easting or longitude, northing or latitude) order, whatever
  // the CRS's own axis order: ask PROJ for that order on both sides.
  r.srs.reset(OSRClone(srs));
  OSRSetAxisMappingStrategy(r.srs.get(), OAMS_TRADITIONAL_GIS_ORDER);
  const Srs wgs84(OSRNewSpatialReference(nullptr));
  if (OSRImportFromEPSG(wgs84.get(), 4326) != OGRERR_NONE)
    return std::unexpected("cannot set up WGS84 (EPSG:4326): " + LastGdalMessage());
  OSRSetAxisMappingStrategy(wgs84.get(), OAMS_TRADITIONAL_GIS_ORDER);
  r.from_wgs84.reset(OCTNewCoordinateTransformation(wgs84.get(), r.srs.get()));
  if (!r.from_wgs84) return std::unexpected("no transformation from WGS84 to its CRS (" + LastGdalMessage() + ")");
  return r;
}

}  // namespace sortie::environment::detail

// GDAL handles owned by std::unique_ptr and GDAL's error handler kept quiet while a
// file is read, shared by the DEM and orthophoto loaders (sortie_dem's own). Each
// QuietGdalErrors is per thread, as GDAL's handler stack is.
#pragma once

#include <cpl_error.h>
#include <gdal.h>
#include <ogr_srs_api.h>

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

}  // namespace sortie::environment::detail

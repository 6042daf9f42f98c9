// A runway as a range's configuration describes it: the threshold by latitude and
// longitude or in range coordinates, the elevation optional. ResolveRunway places it in
// range coordinates, the form Terrain takes. Pure functions of their arguments: any
// thread may call them; results are plain values the caller owns.
#pragma once

#include <expected>
#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "shared/common/error.h"
#include "shared/environment/terrain.h"
#include "shared/geodesy/range_origin.h"

namespace sortie::environment {

struct RangePoint {
  double north_m = 0.0;  // of the range origin
  double east_m = 0.0;
};

struct GeodeticPoint {
  double latitude_deg = 0.0;  // WGS84
  double longitude_deg = 0.0;
};

struct RunwaySpec {
  std::string name;                                   // e.g. "05"; 1..16 printable characters
  std::variant<RangePoint, GeodeticPoint> threshold;  // centre of the runway's start
  // Towards the far end. For a geodetic threshold: true heading there. For a range
  // threshold: from the range's north axis (which turns away from true north by the
  // projection's convergence, about 0.01 deg per km east of the origin at 45 deg).
  double heading_rad = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  std::optional<double> elevation_m;  // above mean sea level; absent: the ground at the threshold
};

// The spec of a runway already in range coordinates (its elevation given).
RunwaySpec SpecFromRunway(const Runway& runway);

// Places `spec` in range coordinates. A geodetic threshold is projected with the
// origin's azimuthal equidistant projection, and so is the far end (the point `length_m`
// along the geodesic at the true heading), so both ends are exact in range coordinates
// however far from the origin the runway lies (its length there is the projected one:
// longer by (d / R)^2 / 6 across the radials, 1 cm on 3 km at 30 km out). An omitted
// elevation is `ground_height_m(north, east)` at the threshold (the terrain before its
// runways are flattened); `ground_height_m` may be empty when every elevation is given.
// Fails naming the runway and field: a non-finite or out-of-range latitude, longitude
// or heading, a missing elevation with no ground to take it from. The rest (length,
// width, name) Terrain checks.
std::expected<Runway, Error> ResolveRunway(
    const RunwaySpec& spec, const geodesy::RangeOrigin& origin,
    const std::function<double(double north_m, double east_m)>& ground_height_m);

}  // namespace sortie::environment

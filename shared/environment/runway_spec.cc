#include "shared/environment/runway_spec.h"

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <numbers>

#include "shared/math/units.h"

namespace sortie::environment {

RunwaySpec SpecFromRunway(const Runway& r) {
  return RunwaySpec{r.name,        RangePoint{r.threshold_north_m, r.threshold_east_m},
                    r.heading_rad, r.length_m,
                    r.width_m,     r.elevation_m};
}

std::expected<Runway, Error> ResolveRunway(
    const RunwaySpec& spec, const geodesy::RangeOrigin& origin,
    const std::function<double(double, double)>& ground_height_m) {
  const auto bad = [&](const std::string& what) {
    return std::unexpected(Error{"runway " + spec.name + ": " + what});
  };
  if (!std::isfinite(spec.heading_rad))
    return bad("heading " + std::to_string(spec.heading_rad) + " is not finite");
  Runway r;
  r.name = spec.name;
  r.heading_rad = spec.heading_rad;
  r.length_m = spec.length_m;
  r.width_m = spec.width_m;
  if (const auto* p = std::get_if<RangePoint>(&spec.threshold)) {
    r.threshold_north_m = p->north_m;
    r.threshold_east_m = p->east_m;
  } else {
    const GeodeticPoint& g = std::get<GeodeticPoint>(spec.threshold);
    if (!std::isfinite(g.latitude_deg) || std::abs(g.latitude_deg) >= 90.0)
      return bad("threshold latitude " + std::to_string(g.latitude_deg) +
                 " deg is not within (-90, 90)");
    if (!std::isfinite(g.longitude_deg) || std::abs(g.longitude_deg) > 180.0)
      return bad("threshold longitude " + std::to_string(g.longitude_deg) +
                 " deg is not within [-180, 180]");
    if (!std::isfinite(spec.length_m) || !(spec.length_m > 0.0))
      return bad("length " + std::to_string(spec.length_m) + " m is not positive");
    double end_lat = 0.0, end_lon = 0.0;
    GeographicLib::Geodesic::WGS84().Direct(g.latitude_deg, g.longitude_deg,
                                            units::RadToDeg(spec.heading_rad), spec.length_m,
                                            end_lat, end_lon);
    const math::Vec3 start = origin.RangeFromGeodetic({g.latitude_deg, g.longitude_deg, 0.0});
    const math::Vec3 end = origin.RangeFromGeodetic({end_lat, end_lon, 0.0});
    r.threshold_north_m = start.x();
    r.threshold_east_m = start.y();
    double heading = std::atan2(end.y() - start.y(), end.x() - start.x());
    if (heading < 0.0) heading += 2.0 * std::numbers::pi;
    r.heading_rad = heading;
    // Both ends where the projection puts them: the projection stretches distances
    // across its radials by (d / R)^2 / 6, a centimetre on 3 km at 30 km out.
    r.length_m = std::hypot(end.y() - start.y(), end.x() - start.x());
  }
  if (spec.elevation_m) {
    r.elevation_m = *spec.elevation_m;
  } else {
    if (!ground_height_m) return bad("no elevation given and no terrain to take it from");
    r.elevation_m = ground_height_m(r.threshold_north_m, r.threshold_east_m);
  }
  return r;
}

}  // namespace sortie::environment

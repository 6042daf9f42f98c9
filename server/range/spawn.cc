#include "server/range/spawn.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace sortie::range {
namespace {

std::string Metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", v);
  return text;
}

template <class V>
TypeSpawn<V> PlanType(const typename V::Model& model, const SpawnRequest& request,
                      const environment::Terrain& terrain, const environment::WindModel& wind) {
  TypeSpawn<V> spawn;
  const vehicle::VehicleInfo& info = V::kInfo;
  if (info.landing_gear && !request.in_air && !terrain.Runways().empty()) {
    const environment::Runway& runway = terrain.Runways().front();
    const math::Vec3 along(std::cos(runway.heading_rad), std::sin(runway.heading_rad), 0.0);
    const math::Vec3 first =
        math::Vec3(runway.threshold_north_m, runway.threshold_east_m, -runway.elevation_m) + kRunwaySlotStartM * along;
    vehicle::TrimRequest trim;
    trim.kind = vehicle::TrimRequest::Kind::kOnGround;
    trim.north_m = first.x();
    trim.east_m = first.y();
    trim.altitude_m = runway.elevation_m;
    trim.heading_rad = runway.heading_rad;
    spawn.trim = V::Trim(model, trim, terrain);
    if (!spawn.trim)
      spawn.trim = std::unexpected(spawn.trim.error().WithContext("on runway " + runway.name));
    spawn.on_runway = true;
    spawn.layout.first_ned_m = spawn.trim ? V::PoseOf(spawn.trim->state).position_ned_m : first;
    spawn.layout.step_ned_m = kRunwaySlotSpacingM * along;
    spawn.layout.slots = static_cast<std::uint32_t>(
        std::max(1.0, std::floor((0.5 * runway.length_m - kRunwaySlotStartM) / kRunwaySlotSpacingM)));
    return spawn;
  }
  spawn.layout.first_ned_m = math::Vec3(0.0, 0.0, -request.altitude_m);
  spawn.layout.step_ned_m = math::Vec3(0.0, request.spacing_m, 0.0);
  spawn.layout.slots = 1000;
  const double ground_m = terrain.HeightAt(0.0, 0.0);
  if (request.altitude_m <= ground_m) {
    spawn.trim = std::unexpected(Error{"spawn altitude " + Metres(request.altitude_m) + " m is under the terrain (" +
                                       Metres(ground_m) + " m at the range origin)"});
    return spawn;
  }
  vehicle::TrimRequest trim;
  trim.kind = vehicle::TrimRequest::Kind::kAir;
  trim.altitude_m = request.altitude_m;
  trim.airspeed_mps = request.airspeed_mps;
  trim.wind_ned_mps = wind.SteadyWindNed(request.altitude_m - ground_m);
  std::string first_failure;
  if (request.airspeed_mps <= info.max_airspeed_mps) {
    auto at_request = V::Trim(model, trim, terrain);
    if (at_request) {
      spawn.trim = std::move(at_request);
      return spawn;
    }
    first_failure = "no trim at " + Metres(request.airspeed_mps) + " m/s (" + at_request.error().message + "), ";
  }
  // A type that cannot fly the session's airspeed starts at its own cruise speed.
  trim.airspeed_mps = info.cruise_airspeed_mps;
  spawn.trim = V::Trim(model, trim, terrain);
  if (!spawn.trim)
    spawn.trim = std::unexpected(Error{first_failure + "no trim at its cruise speed " +
                                       Metres(info.cruise_airspeed_mps) + " m/s (" + spawn.trim.error().message + ")"});
  return spawn;
}

}  // namespace

SpawnPlan PlanSpawn(const vehicle::VehicleModels& models, const SpawnRequest& request,
                    const environment::Terrain& terrain, const environment::WindModel& wind) {
  SpawnPlan plan;
  vehicle::ForEachVehicle(
      [&]<class V>() { vehicle::Get<V>(plan) = PlanType<V>(models.Get<V>(), request, terrain, wind); });
  return plan;
}

}  // namespace sortie::range

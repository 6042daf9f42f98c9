#include "shared/vehicle/quadrotor/quadrotor_vehicle.h"

#include "shared/aircraft/quadrotor/quadrotor_step.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/flight_path.h"

namespace sortie::vehicle {

std::expected<Trimmed<QuadrotorVehicle::State>, Error> QuadrotorVehicle::Trim(
    const Model& model, const TrimRequest& request, const environment::Terrain& terrain) {
  aircraft::QuadrotorTrimRequest r;
  r.on_ground = request.kind == TrimRequest::Kind::kOnGround;
  r.north_m = request.north_m;
  r.east_m = request.east_m;
  r.altitude_m = request.altitude_m;
  r.heading_rad = request.heading_rad;
  r.airspeed_mps = request.airspeed_mps;
  r.flight_path_angle_rad = request.flight_path_angle_rad;
  r.wind_ned_mps = request.wind_ned_mps;
  auto trim = aircraft::TrimQuadrotor(model, r, terrain);
  if (!trim) return std::unexpected(trim.error());
  return Trimmed<State>{trim->state, trim->throttle};
}

Observation QuadrotorVehicle::Observe(const Model& model, const State& s,
                                      const environment::Environment& env) {
  const aircraft::QuadrotorEvaluation e = aircraft::EvaluateQuadrotor(model, s, env);
  Observation o;
  o.specific_force_body_mps2 = e.specific_force_body_mps2;
  o.angular_accel_body_radps2 = e.rate.body.omega_body_radps2;
  const dynamics::AirAngles air = dynamics::AirAnglesOf(e.air_velocity_body_mps);
  o.airspeed_mps = air.airspeed_mps;
  o.alpha_rad = air.alpha_rad;
  o.beta_rad = air.beta_rad;
  o.mach = atmosphere::UsStandard1976(-s.body.position_ned_m.z(), air.airspeed_mps).mach;
  for (int i = 0; i < aircraft::kRotorCount; ++i) o.effectors[i] = s.rotor_speed_radps[i];
  for (int i = 0; i < aircraft::kSkidCount; ++i)
    o.effectors[aircraft::kRotorCount + i] = s.skid_compression_m[i];
  if (s.control_flags & (aircraft::kQuadrotorRollPitchSaturated | aircraft::kQuadrotorYawSaturated))
    o.status |= kStatusSurfaceSaturated;
  for (double c : s.skid_compression_m)
    if (c > 0.0) o.status |= kStatusOnGround;
  return o;
}

CrashCause QuadrotorVehicle::Crashed(const Model& model, const State& s,
                                     const environment::Terrain& terrain) {
  const auto crash = aircraft::CheckQuadrotorCrash(model, s, terrain);
  if (!crash) return std::nullopt;
  return aircraft::ToString(crash->reason);
}

}  // namespace sortie::vehicle

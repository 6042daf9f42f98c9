#include "shared/vehicle/c172/c172_vehicle.h"

#include <span>

#include "shared/aircraft/c172/c172_gear.h"
#include "shared/aircraft/c172/c172_step.h"
#include "shared/aircraft/c172/c172_trim.h"

namespace sortie::vehicle {

std::expected<C172Vehicle::Model, Error> C172Vehicle::LoadModel() { return aircraft::MakeEmbeddedC172Model({}); }

std::expected<C172Vehicle::Demand, Fault> C172Vehicle::DemandFrom(const Model& model,
                                                                 const control::PilotControls& controls,
                                                                 control::ControlMode mode) {
  return aircraft::C172DemandFromControls(model, controls, mode);
}

std::expected<void, Fault> C172Vehicle::Tick(const Model& model, const Demand& demand,
                                             const environment::Environment& env, State& state) {
  return aircraft::TickC172(model, demand, env, state);
}

std::expected<Trimmed<C172Vehicle::State>, Error> C172Vehicle::Trim(const Model& model, const TrimRequest& request,
                                                                     const environment::Terrain& terrain) {
  aircraft::C172TrimRequest r;
  r.north_m = request.north_m;
  r.east_m = request.east_m;
  r.heading_rad = request.heading_rad;
  if (request.kind == TrimRequest::Kind::kOnGround) {
    r.kind = aircraft::C172TrimKind::kGroundStart;
  } else {
    r.kind = aircraft::C172TrimKind::kStraight;
    r.altitude_m = request.altitude_m;
    r.airspeed_mps = request.airspeed_mps;
    r.flight_path_angle_rad = request.flight_path_angle_rad;
  }
  auto trim = aircraft::TrimC172(model, r, terrain);
  if (!trim) return std::unexpected(trim.error());
  Trimmed<State> out;
  out.state = trim->state;
  // Relative to the air: in a wind the aircraft moves with it (a ground start is at rest
  // on the ground whatever the wind).
  if (request.kind == TrimRequest::Kind::kAir && !request.wind_ned_mps.isZero(0.0))
    out.state.body.velocity_body_mps += out.state.body.q_ned_from_body.conjugate() * request.wind_ned_mps;
  out.throttle = trim->demand.stick.throttle;
  return out;
}

Pose C172Vehicle::PoseOf(const State& s) {
  return {s.body.position_ned_m, s.body.q_ned_from_body * s.body.velocity_body_mps, s.body.q_ned_from_body,
          s.body.omega_body_radps};
}

Observation C172Vehicle::Observe(const Model& model, const State& s, const environment::Environment& env) {
  const aircraft::C172Evaluation e = aircraft::EvaluateC172(model, s, env);
  Observation o;
  o.specific_force_body_mps2 = e.specific_force_body_mps2;
  o.angular_accel_body_radps2 = e.angular_acceleration_radps2;
  o.airspeed_mps = e.air.airspeed_mps;
  o.alpha_rad = e.air.alpha_rad;
  o.beta_rad = e.air.beta_rad;
  o.mach = e.air_data.mach;
  std::array<double, aircraft::kC172EffectorCount> effectors{};
  aircraft::WriteC172Effectors(s, effectors);
  for (std::size_t i = 0; i < effectors.size(); ++i) o.effectors[i] = effectors[i];
  // The flaps as Tacview shows them: the fraction of their full travel.
  const double full_flap_rad = 3.0 * model.flap_detent_rad;
  o.effectors[aircraft::kC172EffectorFlaps] = full_flap_rad > 0.0 ? s.flap_rad / full_flap_rad : 0.0;
  if (s.envelope_flags != 0) o.status |= kStatusOutsideTables;
  if (s.control_flags &
      (aircraft::kC172ElevatorSaturated | aircraft::kC172AileronSaturated | aircraft::kC172RudderSaturated))
    o.status |= kStatusSurfaceSaturated;
  if (s.gear_compression_m.maxCoeff() > 0.0) o.status |= kStatusOnGround;
  if (s.stall_branch >= 1.0) o.status |= kStatusStalled;
  return o;
}

CrashCause C172Vehicle::Crashed(const Model& model, const State& s, const environment::Terrain& terrain) {
  const auto crash = aircraft::CheckC172Crash(model, s, terrain);
  if (!crash) return std::nullopt;
  return aircraft::ToString(crash->reason);
}

}  // namespace sortie::vehicle

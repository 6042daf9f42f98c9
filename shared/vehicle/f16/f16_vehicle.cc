#include "shared/vehicle/f16/f16_vehicle.h"

#include <algorithm>

#include "shared/aircraft/f16/f16_step.h"
#include "shared/aircraft/f16/f16_trim.h"
#include "shared/dynamics/flight_path.h"

namespace sortie::vehicle {
namespace {

// The extremes of the F-16's collision mesh (shared/geometry/meshes/f16.obj), body axes
// from the c.g.: nose, tail cone, fin tip, wing tips, belly.
constexpr std::array<double, 18> kStructure = {6.0, 0.0, 0.0,   -9.0, 0.0, 0.0,  -8.0, 0.0, -2.9,
                                               -3.0, 4.725, 0.0, -3.0, -4.725, 0.0, 0.0, 0.0, 2.0};

std::array<math::Vec3, 6> StructurePoints() {
  std::array<math::Vec3, 6> p;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = math::Vec3(kStructure[3 * i], kStructure[3 * i + 1], kStructure[3 * i + 2]);
  return p;
}

constexpr std::array<std::string_view, 6> kStructureNames = {"nose", "tail", "fin", "right wing tip", "left wing tip",
                                                             "belly"};

// Immutable after static initialisation: the gun every F-16 carries.
const weapons::GunType kGun = weapons::F16M61A1();

}  // namespace

std::expected<F16Vehicle::Model, Error> F16Vehicle::LoadModel() {
  return aircraft::MakeEmbeddedF16Model({});
}

const weapons::GunType* F16Vehicle::Gun(const Model&) { return &kGun; }

std::expected<F16Vehicle::Demand, Fault> F16Vehicle::DemandFrom(const Model& model, const control::PilotControls& controls,
                                                               control::ControlMode) {
  return aircraft::F16DemandFromStick(model, controls.stick);
}

std::expected<void, Fault> F16Vehicle::Tick(const Model& model, const Demand& demand, const environment::Environment& env,
                                            State& state) {
  return aircraft::TickF16(model, demand, env, state);
}

std::expected<Trimmed<F16Vehicle::State>, Error> F16Vehicle::Trim(const Model& model, const TrimRequest& request,
                                                                   const environment::Terrain&) {
  if (request.kind != TrimRequest::Kind::kAir)
    return std::unexpected(Error{"the F-16 has no landing gear model: it starts in the air"});
  aircraft::F16TrimRequest r;
  r.kind = aircraft::F16TrimKind::kStraight;
  r.airspeed_mps = request.airspeed_mps;
  r.altitude_m = request.altitude_m;
  r.flight_path_angle_rad = request.flight_path_angle_rad;
  r.heading_rad = request.heading_rad;
  r.wind_ned_mps = request.wind_ned_mps;
  auto trim = aircraft::TrimF16(model, r);
  if (!trim) return std::unexpected(trim.error());
  // The trim is computed at the origin, headed as asked: move it to its place.
  Trimmed<State> out;
  out.state = trim->state;
  out.state.body.position_ned_m = math::Vec3(request.north_m, request.east_m, -request.altitude_m);
  aircraft::InitialiseF16FlightControl(model, trim->controls, out.state);
  out.throttle = trim->controls.throttle;
  return out;
}

Pose F16Vehicle::PoseOf(const State& s) {
  return {s.body.position_ned_m, s.body.q_ned_from_body * s.body.velocity_body_mps, s.body.q_ned_from_body,
          s.body.omega_body_radps};
}

Observation F16Vehicle::Observe(const Model& model, const State& s, const environment::Environment& env) {
  // Thrust follows the engine's power state, not the throttle (which only sets where the
  // power goes next), so the throttle is left out of this evaluation.
  const aircraft::F16Controls controls{0.0, s.surface_rad.x(), s.surface_rad.y(), s.surface_rad.z()};
  const aircraft::F16Evaluation e = aircraft::EvaluateF16(model, s, controls, env);
  Observation o;
  o.specific_force_body_mps2 = e.specific_force_body_mps2;
  o.angular_accel_body_radps2 = e.rate.body.omega_body_radps2;
  o.airspeed_mps = e.air.airspeed_mps;
  o.alpha_rad = e.air.alpha_rad;
  o.beta_rad = e.air.beta_rad;
  o.mach = e.air_data.mach;
  o.effectors = {s.surface_rad.x(), s.surface_rad.y(), s.surface_rad.z(), s.power_percent,
                 std::clamp((s.power_percent - model.data.engine.power_mil) / (100.0 - model.data.engine.power_mil), 0.0,
                            1.0)};
  if (s.envelope_flags != 0) o.status |= kStatusOutsideTables;
  if (s.control_flags & (aircraft::kElevatorSaturated | aircraft::kAileronSaturated | aircraft::kRudderSaturated))
    o.status |= kStatusSurfaceSaturated;
  return o;
}

CrashCause F16Vehicle::Crashed(const Model&, const State& s, const environment::Terrain& terrain) {
  const std::array<math::Vec3, 6> points = StructurePoints();
  if (auto part = FirstPointBelowGround(points, PoseOf(s), terrain)) return kStructureNames[*part];
  return std::nullopt;
}

void F16Vehicle::Hold(const Model& model, State& s) {
  aircraft::InitialiseF16FlightControl(model, {0.0, s.surface_rad.x(), s.surface_rad.y(), s.surface_rad.z()}, s);
}

}  // namespace sortie::vehicle

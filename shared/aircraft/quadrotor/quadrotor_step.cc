#include "shared/aircraft/quadrotor/quadrotor_step.h"

#include <algorithm>
#include <cmath>

#include "shared/dynamics/rk4.h"

namespace sortie::aircraft {
namespace {

bool AllFinite(const math::Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

double Clamp1(double x) { return x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x); }

// A rotor faster than this is not a motor at its limit but a numerical fault.
constexpr double kMaxRotorSpeedFactor = 1.5;

constexpr std::string_view kRotorFields[kRotorCount] = {
    "state.front_right_rotor_radps", "state.back_left_rotor_radps", "state.front_left_rotor_radps",
    "state.back_right_rotor_radps"};

std::expected<void, Fault> CheckFinite(const QuadrotorState& s) {
  const dynamics::RigidBodyState& b = s.body;
  if (!AllFinite(b.position_ned_m))
    return std::unexpected(Fault{"state.position_ned_m", "is not finite"});
  if (!AllFinite(b.velocity_body_mps))
    return std::unexpected(Fault{"state.velocity_body_mps", "is not finite"});
  if (!b.q_ned_from_body.coeffs().allFinite())
    return std::unexpected(Fault{"state.q_ned_from_body", "is not finite"});
  if (!AllFinite(b.omega_body_radps))
    return std::unexpected(Fault{"state.omega_body_radps", "is not finite"});
  for (int i = 0; i < kRotorCount; ++i)
    if (!std::isfinite(s.rotor_speed_radps[i]))
      return std::unexpected(Fault{kRotorFields[i], "is not finite", s.rotor_speed_radps[i]});
  if (!AllFinite(s.rate_reference_radps))
    return std::unexpected(Fault{"state.rate_reference_radps", "is not finite"});
  if (!AllFinite(s.rate_error_integral_rad))
    return std::unexpected(Fault{"state.rate_error_integral_rad", "is not finite"});
  if (!std::isfinite(s.climb_error_integral_m))
    return std::unexpected(
        Fault{"state.climb_error_integral_m", "is not finite", s.climb_error_integral_m});
  return {};
}

// Height of a body point above the sampled plane of skid i (negative: in the ground).
double HeightAbovePlane(const QuadrotorGround& g, int i, const math::Vec3& point_ned_m) {
  return (point_ned_m - g.point_ned_m[i]).dot(g.normal_ned[i]);
}

}  // namespace

QuadrotorRate operator+(const QuadrotorRate& a, const QuadrotorRate& b) {
  QuadrotorRate out;
  out.body = a.body + b.body;
  for (int i = 0; i < kRotorCount; ++i)
    out.rotor_acceleration_radps2[i] =
        a.rotor_acceleration_radps2[i] + b.rotor_acceleration_radps2[i];
  return out;
}

QuadrotorRate operator*(double s, const QuadrotorRate& a) {
  QuadrotorRate out;
  out.body = s * a.body;
  for (int i = 0; i < kRotorCount; ++i)
    out.rotor_acceleration_radps2[i] = s * a.rotor_acceleration_radps2[i];
  return out;
}

QuadrotorAirframeState Advanced(const QuadrotorAirframeState& x, const QuadrotorRate& rate,
                                double h) {
  QuadrotorAirframeState out;
  out.body = dynamics::Advanced(x.body, rate.body, h);
  for (int i = 0; i < kRotorCount; ++i)
    out.rotor_speed_radps[i] = x.rotor_speed_radps[i] + h * rate.rotor_acceleration_radps2[i];
  return out;
}

QuadrotorGround SampleQuadrotorGround(const QuadrotorModel& model,
                                      const dynamics::RigidBodyState& body,
                                      const environment::Terrain& terrain) {
  QuadrotorGround g;
  const math::Vec3& p = body.position_ned_m;
  const double altitude = -p.z();
  if (altitude - terrain.MaxHeight() > model.ground_proximity_m) return g;
  g.cg_terrain_height_m = terrain.HeightAt(p.x(), p.y());
  if (altitude - g.cg_terrain_height_m > model.ground_proximity_m) return g;
  g.near = true;
  const math::Mat3 r = dynamics::NedFromBody(body);
  for (int i = 0; i < kSkidCount; ++i) {
    const math::Vec3 s = p + r * model.skid_body_m[i];
    const environment::TerrainPoint t = terrain.At(s.x(), s.y());
    g.point_ned_m[i] = math::Vec3(s.x(), s.y(), -t.height_m);
    g.normal_ned[i] = t.normal_ned;
    g.surface[i] = t.surface;
  }
  return g;
}

void QuadrotorRotorDrag(const QuadrotorModel& model, const dynamics::RigidBodyState& body,
                        const math::Mat3& r, std::span<const double, kRotorCount> w,
                        const math::Vec3& wind_ned_mps, math::Vec3& force, math::Vec3& moment) {
  force.setZero();
  moment.setZero();
  const math::Vec3 air = body.velocity_body_mps - r.transpose() * wind_ned_mps;
  for (int i = 0; i < kRotorCount; ++i) {
    const math::Vec3& arm = model.rotor_body_m[i];
    const math::Vec3 hub = air + body.omega_body_radps.cross(arm);
    // The Gazebo motor plugin's term: against the hub's air velocity in the rotor plane.
    const math::Vec3 drag =
        -std::fabs(w[i]) * model.rotor_drag_coefficient * math::Vec3(hub.x(), hub.y(), 0.0);
    force += drag;
    moment += arm.cross(drag);
  }
}

void EvaluateQuadrotorInto(const QuadrotorModel& model, const QuadrotorAirframeState& x,
                           const QuadrotorStepInputs& in, QuadrotorEvaluation& e) {
  const dynamics::RigidBodyState& body = x.body;

  // 1. Kinematics and air data.
  const math::Mat3 r = dynamics::NedFromBody(body);
  e.air_velocity_body_mps = body.velocity_body_mps - r.transpose() * in.wind_ned_mps;

  // 2. Rotors: thrust along -z at each hub (its moment is arm x (0, 0, -f) = (-y f, x f,
  // 0)), the reaction of the rotor's drag torque about z, and rotor drag.
  math::Vec3 force = math::Vec3::Zero();
  math::Vec3 moment = math::Vec3::Zero();
  for (int i = 0; i < kRotorCount; ++i) {
    const double w = x.rotor_speed_radps[i];
    const double f = model.thrust_coefficient * w * w;
    e.thrust_n[i] = f;
    const math::Vec3& arm = model.rotor_body_m[i];
    force.z() -= f;
    moment += math::Vec3(-arm.y() * f, arm.x() * f, model.spin[i] * model.torque_per_thrust_m * f);
  }
  QuadrotorRotorDrag(model, body, r, x.rotor_speed_radps, in.wind_ned_mps,
                     e.rotor_drag_force_body_n, e.rotor_drag_moment_body_nm);
  force += e.rotor_drag_force_body_n;
  moment += e.rotor_drag_moment_body_nm;

  // 3. Skids: the spring pushes, never pulls; friction opposes the slide in the plane.
  for (int i = 0; i < kSkidCount; ++i) {
    e.skid_contact[i] = false;
    e.skid_normal_force_n[i] = 0.0;
    e.skid_compression_rate_mps[i] = 0.0;
    if (!in.ground.near) continue;
    const math::Vec3& arm = model.skid_body_m[i];
    const double height = HeightAbovePlane(in.ground, i, body.position_ned_m + r * arm);
    if (height >= 0.0) continue;
    const math::Vec3 normal = r.transpose() * in.ground.normal_ned[i];
    const math::Vec3 velocity = body.velocity_body_mps + body.omega_body_radps.cross(arm);
    const double rate = -velocity.dot(normal);
    const double n =
        std::max(0.0, model.skid_spring_n_per_m * -height + model.skid_damping_n_s_per_m * rate);
    e.skid_contact[i] = true;
    e.skid_normal_force_n[i] = n;
    e.skid_compression_rate_mps[i] = rate;
    const math::Vec3 slide = velocity + rate * normal;  // the velocity's part in the plane
    const double slide_speed = slide.norm();
    math::Vec3 f = n * normal;
    if (slide_speed > 1e-12) {
      const double mu = model.skid_friction[static_cast<int>(in.ground.surface[i])];
      constexpr double kPerSlip = 1.0 / kQuadrotorSkidSlipSpeedMps;
      f -= (mu * n * Clamp1(slide_speed * kPerSlip) / slide_speed) * slide;
    }
    force += f;
    moment += arm.cross(f);
  }

  // 4. Sum, and 5. the rigid body and the motors.
  e.force_body_n = force;
  e.moment_body_nm = moment;
  e.specific_force_body_mps2 = model.mass.inverse_mass_per_kg * force;
  e.rate.body =
      dynamics::RigidBodyDerivative(model.mass, body, r, force, moment, model.gravity_mps2);
  for (int i = 0; i < kRotorCount; ++i) {
    const double error = in.rotor_command_radps[i] - x.rotor_speed_radps[i];
    e.rate.rotor_acceleration_radps2[i] =
        error * (error > 0.0 ? model.inverse_time_constant_up_per_s
                             : model.inverse_time_constant_down_per_s);
  }
}

QuadrotorEvaluation EvaluateQuadrotor(const QuadrotorModel& model, const QuadrotorState& state,
                                      const environment::Environment& env) {
  QuadrotorStepInputs in;
  in.rotor_command_radps = state.rotor_command_radps;
  in.wind_ned_mps = env.wind_ned_mps;
  in.ground = SampleQuadrotorGround(model, state.body, *env.terrain);
  QuadrotorEvaluation e;
  EvaluateQuadrotorInto(model, QuadrotorAirframeState{state.body, state.rotor_speed_radps}, in, e);
  return e;
}

std::expected<void, Fault> ValidateQuadrotorState(const QuadrotorModel& model,
                                                  const QuadrotorState& s) {
  if (auto finite = CheckFinite(s); !finite) return finite;
  const double norm = s.body.q_ned_from_body.norm();
  if (std::fabs(norm - 1.0) > 1e-6)
    return std::unexpected(Fault{"state.q_ned_from_body", "is not unit length", norm});
  for (int i = 0; i < kRotorCount; ++i)
    if (s.rotor_speed_radps[i] < 0.0 ||
        s.rotor_speed_radps[i] > kMaxRotorSpeedFactor * model.max_rotor_speed_radps)
      return std::unexpected(
          Fault{kRotorFields[i], "is outside its range", s.rotor_speed_radps[i]});
  return {};
}

bool QuadrotorOnGround(const QuadrotorModel& model, const dynamics::RigidBodyState& body,
                       const QuadrotorGround& ground) {
  if (!ground.near) return false;
  const math::Mat3 r = dynamics::NedFromBody(body);
  for (int i = 0; i < kSkidCount; ++i)
    if (HeightAbovePlane(ground, i, body.position_ned_m + r * model.skid_body_m[i]) < 0.0)
      return true;
  return false;
}

std::expected<void, Fault> StepQuadrotorInto(const QuadrotorModel& model,
                                             std::span<const double, kRotorCount> command,
                                             const QuadrotorGround& ground, const math::Vec3& wind,
                                             double dt_s, const QuadrotorState& state,
                                             QuadrotorState& next) {
  if (ground.near && -state.body.position_ned_m.z() < ground.cg_terrain_height_m)
    return std::unexpected(Fault{"state.position_ned_m", "is under the terrain",
                                 -state.body.position_ned_m.z() - ground.cg_terrain_height_m});
  QuadrotorAirframeState start{state.body, state.rotor_speed_radps};
  dynamics::NormaliseAttitude(start.body);
  QuadrotorStepInputs inputs;
  for (int i = 0; i < kRotorCount; ++i) inputs.rotor_command_radps[i] = command[i];
  inputs.wind_ned_mps = wind;
  inputs.ground = ground;
  // One evaluation record for the four stages: each overwrites every field.
  QuadrotorEvaluation e;
  const QuadrotorAirframeState end =
      dynamics::Rk4Step(start, dt_s, [&](const QuadrotorAirframeState& x) {
        EvaluateQuadrotorInto(model, x, inputs, e);
        return e.rate;
      });

  next = state;
  next.body = end.body;
  dynamics::NormaliseAttitude(next.body);
  // The motor's lag never passes its command: what RK4 leaves below zero is rounding.
  for (int i = 0; i < kRotorCount; ++i)
    next.rotor_speed_radps[i] = std::max(0.0, end.rotor_speed_radps[i]);
  next.rotor_command_radps = inputs.rotor_command_radps;
  const math::Mat3 r = dynamics::NedFromBody(next.body);
  for (int i = 0; i < kSkidCount; ++i)
    next.skid_compression_m[i] =
        ground.near
            ? std::max(0.0, -HeightAbovePlane(ground, i,
                                              next.body.position_ned_m + r * model.skid_body_m[i]))
            : 0.0;
  if (auto finite = CheckFinite(next); !finite) return finite;
  for (int i = 0; i < kRotorCount; ++i)
    if (next.rotor_speed_radps[i] > kMaxRotorSpeedFactor * model.max_rotor_speed_radps)
      return std::unexpected(Fault{kRotorFields[i], "ran away", next.rotor_speed_radps[i]});
  return {};
}

const char* ToString(QuadrotorCrashReason reason) {
  switch (reason) {
    case QuadrotorCrashReason::kHardLanding:
      return "hard landing";
    case QuadrotorCrashReason::kStructureStrike:
      return "structure strike";
    case QuadrotorCrashReason::kSkidsInWater:
      return "skids in water";
  }
  return "unknown";
}

std::optional<QuadrotorCrash> CheckQuadrotorCrash(const QuadrotorModel& model,
                                                  const QuadrotorState& state,
                                                  const environment::Terrain& terrain) {
  const QuadrotorGround ground = SampleQuadrotorGround(model, state.body, terrain);
  if (!ground.near) return std::nullopt;
  const math::Mat3 r = dynamics::NedFromBody(state.body);
  for (int i = 0; i < kQuadrotorStructurePointCount; ++i) {
    const math::Vec3 p = state.body.position_ned_m + r * model.structure_body_m[i];
    const double depth = terrain.HeightAt(p.x(), p.y()) + p.z();
    if (depth > 0.0) return QuadrotorCrash{QuadrotorCrashReason::kStructureStrike, i, depth};
  }
  for (int i = 0; i < kSkidCount; ++i) {
    const math::Vec3 arm = model.skid_body_m[i];
    if (HeightAbovePlane(ground, i, state.body.position_ned_m + r * arm) >= 0.0) continue;
    const math::Vec3 normal = r.transpose() * ground.normal_ned[i];
    const double rate =
        -(state.body.velocity_body_mps + state.body.omega_body_radps.cross(arm)).dot(normal);
    if (rate > kQuadrotorCrashSinkRateMps)
      return QuadrotorCrash{QuadrotorCrashReason::kHardLanding, i, rate};
    if (ground.surface[i] == environment::Surface::kWater)
      return QuadrotorCrash{QuadrotorCrashReason::kSkidsInWater, i, rate};
  }
  return std::nullopt;
}

}  // namespace sortie::aircraft

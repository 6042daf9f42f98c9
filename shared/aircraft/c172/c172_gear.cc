#include "shared/aircraft/c172/c172_gear.h"

#include <algorithm>
#include <cmath>

namespace sortie::aircraft {
namespace {

double Clamp1(double x) { return x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x); }

}  // namespace

C172WheelControls MakeC172WheelControls(double brake_left, double brake_right,
                                        double nose_steer_rad) {
  C172WheelControls c;
  c.brake_left = brake_left;
  c.brake_right = brake_right;
  if (nose_steer_rad != 0.0) {  // pedals centred (most ticks): no trigonometry
    c.steer_cos = std::cos(nose_steer_rad);
    c.steer_sin = std::sin(nose_steer_rad);
  }
  return c;
}

C172Ground SampleC172Ground(const C172Model& model, const dynamics::RigidBodyState& body,
                            const environment::Terrain& terrain) {
  C172Ground g;
  const math::Vec3& p = body.position_ned_m;
  const double altitude = -p.z();
  // Above the highest ground of the range nothing needs a look-up.
  if (altitude - terrain.MaxHeight() > model.ground_proximity_m) return g;
  g.cg_terrain_height_m = terrain.HeightAt(p.x(), p.y());
  if (altitude - g.cg_terrain_height_m > model.ground_proximity_m) return g;
  g.near = true;
  const math::Mat3 r = dynamics::NedFromBody(body);
  for (int i = 0; i < kWheelCount; ++i) {
    const math::Vec3 w = p + r * model.wheel_body_m[i];
    const environment::TerrainPoint t = terrain.At(w.x(), w.y());
    g.wheels[i].point_ned_m = math::Vec3(w.x(), w.y(), -t.height_m);
    g.wheels[i].normal_ned = t.normal_ned;
    g.wheels[i].surface = t.surface;
  }
  const math::Vec3 wing = p + r * model.aero_ref_body_m;
  g.wing_terrain_height_m = terrain.HeightAt(wing.x(), wing.y());
  return g;
}

C172GearForces C172Gear(const C172Model& model, const dynamics::RigidBodyState& body,
                        const math::Mat3& r, const C172Ground& ground,
                        const C172WheelControls& controls) {
  C172GearForces out;
  C172GearInto(model, body, r, ground, controls, out);
  return out;
}

void C172GearInto(const C172Model& model, const dynamics::RigidBodyState& body, const math::Mat3& r,
                  const C172Ground& ground, const C172WheelControls& controls,
                  C172GearForces& out) {
  out.force_body_n.setZero();
  out.moment_body_nm.setZero();
  for (C172WheelForce& w : out.wheels) w = C172WheelForce{};
  if (!ground.near) return;
  const C172GearModel& gm = model.gear;
  const math::Vec3& omega = body.omega_body_radps;
  // Everything in body axes: one rotation of the ground normal per wheel instead of
  // rotating the wheel's position, velocity and force.
  math::Vec3 normal = r.transpose() * ground.wheels[0].normal_ned;
  for (int i = 0; i < kWheelCount; ++i) {
    const C172GroundPatch& patch = ground.wheels[i];
    const math::Vec3& arm = model.wheel_body_m[i];
    // On level ground (and most slopes a wheelbase across) the planes share a normal.
    if (i > 0 && patch.normal_ned != ground.wheels[i - 1].normal_ned)
      normal = r.transpose() * patch.normal_ned;
    const double height =
        (body.position_ned_m - patch.point_ned_m).dot(patch.normal_ned) + arm.dot(normal);
    if (height >= 0.0) continue;
    C172WheelForce& w = out.wheels[i];
    w.contact = true;
    w.compression_m = -height;
    // The wheel's velocity over the (static) ground.
    const math::Vec3 velocity = body.velocity_body_mps + omega.cross(arm);
    w.compression_rate_mps = -velocity.dot(normal);
    // The strut pushes, never pulls: damping can only reduce the spring force to zero.
    w.normal_force_n = std::max(0.0, gm.spring_n_per_m[i] * w.compression_m +
                                         gm.damping_n_s_per_m[i] * w.compression_rate_mps);

    // The wheel's rolling direction: body x, turned by the steering on the nose wheel,
    // projected into the ground plane.
    const math::Vec3 heading = i == kNoseWheel
                                   ? math::Vec3(controls.steer_cos, controls.steer_sin, 0.0)
                                   : math::Vec3(1.0, 0.0, 0.0);
    math::Vec3 roll_dir = heading - heading.dot(normal) * normal;
    const double roll_norm_squared = roll_dir.squaredNorm();
    math::Vec3 force = w.normal_force_n * normal;
    // A wheel lying flat on the ground (aircraft on its side) has no rolling direction;
    // the structure has struck long before, so only the normal force is kept.
    if (roll_norm_squared > 1e-12) {
      roll_dir /= std::sqrt(roll_norm_squared);
      const math::Vec3 side_dir = roll_dir.cross(normal);
      const double v_roll = velocity.dot(roll_dir);
      const double v_side = velocity.dot(side_dir);
      const C172SurfaceFriction& f = gm.friction[static_cast<int>(patch.surface)];
      const double brake = i == kLeftMainWheel
                               ? controls.brake_left
                               : (i == kRightMainWheel ? controls.brake_right : 0.0);
      const double mu_roll = f.rolling + brake * (f.braking - f.rolling);
      constexpr double kPerSlipSpeed = 1.0 / kC172FrictionSlipSpeedMps;
      double f_roll = -mu_roll * w.normal_force_n * Clamp1(v_roll * kPerSlipSpeed);
      const double slip = v_side / (kC172TyreSaturationSlipRad *
                                    std::max(std::fabs(v_roll), kC172CorneringMinRollSpeedMps));
      double f_side = -f.lateral * w.normal_force_n * Clamp1(slip);
      // The friction circle: together they cannot exceed the surface's peak.
      const double limit = f.peak * w.normal_force_n;
      const double total_squared = f_roll * f_roll + f_side * f_side;
      if (total_squared > limit * limit) {
        const double scale = limit / std::sqrt(total_squared);
        f_roll *= scale;
        f_side *= scale;
      }
      force += f_roll * roll_dir + f_side * side_dir;
    }
    w.force_body_n = force;
    out.force_body_n += force;
    out.moment_body_nm += arm.cross(force);
  }
}

const char* ToString(C172CrashReason reason) {
  switch (reason) {
    case C172CrashReason::kHardLanding:
      return "hard landing";
    case C172CrashReason::kStructureStrike:
      return "structure strike";
    case C172CrashReason::kWheelsInWater:
      return "wheels in water";
  }
  return "unknown";
}

std::optional<C172Crash> CheckC172Crash(const C172Model& model, const C172State& state,
                                        const environment::Environment& environment) {
  return CheckC172Crash(model, state, *environment.terrain);
}

std::optional<C172Crash> CheckC172Crash(const C172Model& model, const C172State& state,
                                        const environment::Terrain& terrain) {
  const C172Ground ground = SampleC172Ground(model, state.body, terrain);
  if (!ground.near) return std::nullopt;
  const math::Mat3 r = dynamics::NedFromBody(state.body);
  // The structure first: it is the worst of the three.
  for (int i = 0; i < kStructurePointCount; ++i) {
    const math::Vec3 p = state.body.position_ned_m + r * model.structure_body_m[i];
    const double depth = terrain.HeightAt(p.x(), p.y()) + p.z();
    if (depth > 0.0) return C172Crash{C172CrashReason::kStructureStrike, i, depth};
  }
  const C172WheelControls free_wheels;
  const C172GearForces gear = C172Gear(model, state.body, r, ground, free_wheels);
  for (int i = 0; i < kWheelCount; ++i) {
    const C172WheelForce& w = gear.wheels[i];
    if (!w.contact) continue;
    if (w.compression_rate_mps > kC172CrashSinkRateMps)
      return C172Crash{C172CrashReason::kHardLanding, i, w.compression_rate_mps};
    if (ground.wheels[i].surface == environment::Surface::kWater)
      return C172Crash{C172CrashReason::kWheelsInWater, i, w.compression_m};
  }
  return std::nullopt;
}

}  // namespace sortie::aircraft

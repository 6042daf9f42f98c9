// The C172's contact with the ground: the nose and two main wheels as spring-damper
// contacts with rolling, braking and cornering friction on the terrain's surface, the
// terrain sampled once per tick into a plane under each wheel, and the crash rules
// (a touchdown too hard, the structure meeting the ground, wheels in water). Pure and
// allocation-free; any thread may call these functions.
#pragma once

#include <array>
#include <optional>

#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_state.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/environment/environment.h"
#include "shared/environment/terrain.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

// Longitudinal friction (rolling, braking) reaches its coefficient at this slip speed
// and is proportional to the slip below it: Coulomb friction regularised so a wheel at
// rest is not a discontinuity. 1 cm/s keeps the stiffest case (full brakes, the
// friction coupled with pitch through the wheels' 1.3 m below the c.g.) at
// |lambda| dt = 0.7, inside RK4's stability region at 1 ms. The price is creep: a
// parked aircraft on level ground with the engine idling moves at about 5 mm/s with the
// brakes off and 0.3 mm/s with them on.
inline constexpr double kC172FrictionSlipSpeedMps = 0.01;
// Cornering: the side force grows with the tyre's slip angle up to the surface's
// lateral coefficient at 0.1 rad (light-aircraft tyres peak at 6-10 deg), the slip angle
// being v_side / max(|v_roll|, 0.2 m/s); the floor keeps the side friction of a wheel at
// rest within RK4's stability region (|lambda| dt about 0.6).
inline constexpr double kC172TyreSaturationSlipRad = 0.1;
inline constexpr double kC172CorneringMinRollSpeedMps = 0.2;

// The terrain under one wheel for one tick: the tangent plane at the point below the
// wheel at the tick's start, used in all four RK4 stages (a wheel moves at most about
// 6 cm in a tick).
struct C172GroundPatch {
  math::Vec3 point_ned_m = math::Vec3::Zero();         // on the terrain, range coordinates
  math::Vec3 normal_ned = math::Vec3(0.0, 0.0, -1.0);  // unit, pointing up
  environment::Surface surface = environment::Surface::kGrass;
};

struct C172Ground {
  // False while the c.g. is more than the model's ground proximity above the terrain:
  // then no terrain was sampled, and the gear, the structure and ground effect are off.
  bool near = false;
  std::array<C172GroundPatch, kWheelCount> wheels{};
  double wing_terrain_height_m = 0.0;  // terrain height under the wing's reference point
  double cg_terrain_height_m = 0.0;    // terrain height under the c.g. (when near)
};

// Samples the terrain for a tick starting at `body`: one HeightAt under the c.g. (none
// above the terrain's highest point plus the proximity), and if near, Terrain::At
// under each wheel and HeightAt under the wing.
C172Ground SampleC172Ground(const C172Model& model, const dynamics::RigidBodyState& body,
                            const environment::Terrain& terrain);

struct C172WheelForce {
  bool contact = false;
  double compression_m = 0.0;         // along the terrain normal
  double compression_rate_mps = 0.0;  // positive compressing
  double normal_force_n = 0.0;
  math::Vec3 force_body_n = math::Vec3::Zero();
};

struct C172GearForces {
  std::array<C172WheelForce, kWheelCount> wheels{};
  math::Vec3 force_body_n = math::Vec3::Zero();
  math::Vec3 moment_body_nm = math::Vec3::Zero();  // about the c.g.
};

struct C172WheelControls {
  double brake_left = 0.0, brake_right = 0.0;  // 0..1, on the main wheels
  // The nose wheel's angle (positive turning right) as its cosine and sine, computed
  // once per tick (MakeC172WheelControls), not in every RK4 stage.
  double steer_cos = 1.0, steer_sin = 0.0;
};
C172WheelControls MakeC172WheelControls(double brake_left, double brake_right,
                                        double nose_steer_rad);

// The wheels' forces at `body` (with its rotation matrix r_ned_from_body) on the
// sampled ground. Zero when the ground is not near.
C172GearForces C172Gear(const C172Model& model, const dynamics::RigidBodyState& body,
                        const math::Mat3& r_ned_from_body, const C172Ground& ground,
                        const C172WheelControls& controls);
// The same, overwriting `out` (the step's four stages reuse one record).
void C172GearInto(const C172Model& model, const dynamics::RigidBodyState& body,
                  const math::Mat3& r_ned_from_body, const C172Ground& ground,
                  const C172WheelControls& controls, C172GearForces& out);

// --- Crash rules.

// The sink rate at which a touchdown breaks the gear: 1.2 times the limit descent
// velocity of 14 CFR 23.473(d), 4.4 (W/S)^(1/4) ft/s (between 7 and 10 ft/s): 8.4 ft/s
// (2.56 m/s) at the C172's 13.2 lb/ft^2. The gear is shown to absorb the limit
// velocity and, in the reserve-energy drop test (23.727, 1.44 times the limit drop
// height), 1.2 times it without collapsing; beyond that the design says nothing.
// Measured at a wheel as its compression rate along the terrain normal.
inline constexpr double kC172LimitDescentVelocityMps = 2.56;
inline constexpr double kC172CrashSinkRateMps = 1.2 * kC172LimitDescentVelocityMps;

enum class C172CrashReason {
  kHardLanding,      // a wheel compressing faster than kC172CrashSinkRateMps
  kStructureStrike,  // a wing tip, the propeller, the tail or the belly below the terrain
  kWheelsInWater,    // a wheel in contact with a water surface
};
const char* ToString(
    C172CrashReason reason);  // "hard landing", "structure strike", "wheels in water"

struct C172Crash {
  C172CrashReason reason = C172CrashReason::kHardLanding;
  int part = 0;        // C172Wheel for the wheels, C172StructurePoint for a structure strike
  double value = 0.0;  // the sink rate (m/s) or the point's depth below the terrain (m)
};

// Why the aircraft in `state` has crashed, or nothing. Call after each tick. Cheap
// when the aircraft is away from the ground (one height query, or none). The wind
// plays no part, so the terrain alone will do.
std::optional<C172Crash> CheckC172Crash(const C172Model& model, const C172State& state,
                                        const environment::Terrain& terrain);
std::optional<C172Crash> CheckC172Crash(const C172Model& model, const C172State& state,
                                        const environment::Environment& environment);

}  // namespace sortie::aircraft

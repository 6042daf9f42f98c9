// The Cessna 172 model: the loaded data set turned into SI, with the choices that make
// it an aircraft (mass, the engine's calibration, gear and surface friction, the
// controls' gearing and the beginner's rate loop). Built once, then immutable; any
// number of aircraft and threads may share one model by const reference.
#pragma once

#include <array>
#include <expected>

#include "shared/aircraft/c172/c172_data.h"
#include "shared/common/error.h"
#include "shared/control/rate_loop.h"
#include "shared/control/stick_shaping.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/environment/terrain.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

enum C172Wheel { kNoseWheel, kLeftMainWheel, kRightMainWheel, kWheelCount };

// The drag polar of the wing, body and tail (flaps, elevator and sideslip terms are the
// data's either way):
//  * kDataTable (the model's): the c172p build-up as published, CD0 0.027 + CDwbh(alpha,
//    flaps), an effective K of 0.083 (e = 0.52).
//  * kParabolic: CD = CD0 + K CL^2 with the UIUC/LaRCsim pair, CD0 0.031 and K 0.054
//    (e = 0.80 at the aspect ratio 7.37; coefficients.csv rows xcheck.uiuc.*), CL the
//    wing's lift with its flaps on the attached branch at alpha, ground effect scaling
//    the lift-dependent part and the flaps' drag (kCDge, as the data's build-up does).
//    Kept as the cross-check. Measured with the model (docs/VALIDATION.md, "Cessna
//    172"): it does not cure the V_Y miss it was suspected of (best rate at 83 KCAS
//    against the table's 85), it overshoots the handbook's 770 fpm by 16 % (the table:
//    +4 %), and its lower drag at high alpha leaves the pilot idle in the full-flap
//    stall entry, the tail out of the slipstream and the stall elevator-limited at 50.2
//    KCAS (the table: 47.0). Its glide is the better one (9.1:1 at 65 KCAS against the
//    table's 7.4; the handbook's 65 KIAS at about 9:1).
enum class C172DragPolar { kParabolic, kDataTable };

// The propeller's blade angle at 0.75 R in NACA Report 640's charts. Calibrated, with
// two handbook constraints and nothing else: (1) the full-throttle static run-up at
// sea level, standard day, must lie in the 2,280-2,400 rpm the 1979 172N's handbook
// gives for its O-320-H2AD and McCauley 1C160/DTM7557 (Power Plant Limitations, as
// quoted at http://www.askacfi.com/7484/run-up.htm); (2) the 75 % power cruise at
// 8,000 ft, which the 172N flies at full throttle and the 2,700 rpm red line (the
// engine model's full-throttle power there at 2,700 rpm is Gagg and Ferrar's 75.8 %),
// must not need much more than 2,700 rpm. 18.5 deg (the range's middle, 2,339 rpm)
// needs 2,760 rpm for 75 % at 8,000 ft; 19.0 deg runs up to 2,292 rpm and cruises at
// 2,730 rpm (1 % over the red line); 19.5 deg runs up to 2,248 rpm, below the range.
// The climb and take-off figures are not used: they check the calibration. Cross-check:
// the propeller's designated 57 in of pitch is 17.9 deg at 0.75 R
// (kC172GeometricBladeAngleDeg), which runs up to 2,401 rpm, the range's top.
inline constexpr double kC172BladeAngleDeg = 19.0;
inline constexpr double kC172GeometricBladeAngleDeg = 17.88;  // atan(57 / (0.75 pi 75))

struct C172Options {
  // Take-off mass; 0 means the data's maximum gross weight (2,300 lb, 1,043 kg). It is
  // placed at the data's c.g. (no c.g. shift with loading), and the inertias, which
  // the data give for that weight, scale with it (radii of gyration held).
  double mass_kg = 0.0;
  C172DragPolar drag_polar = C172DragPolar::kDataTable;
  // The propeller's blade angle at 0.75 R, deg, within the charts' 15..30; 0 means the
  // calibrated kC172BladeAngleDeg.
  double blade_angle_deg = 0.0;
};

// Accepted mass: from below the data's empty weight (1,500 lb, 680 kg) to the 2,550 lb
// (1,157 kg) of the heaviest 172 variants; beyond that the data say nothing.
inline constexpr double kC172MinMassKg = 600.0;
inline constexpr double kC172MaxMassKg = 1160.0;

// The O-320's power model (c172_engine.h), prepared in SI.
struct C172EngineModel {
  double rated_power_w = 0.0;          // 160 hp
  double rated_speed_radps = 0.0;      // 2,700 rpm
  double inverse_rated_speed_s = 0.0;  // 1 / rated_speed_radps (the step multiplies)
  double rated_torque_nm = 0.0;        // rated power / rated speed
  double idle_speed_radps = 0.0;  // 550 rpm: the static idle the closed-throttle flow is set for
  // Manifold pressure at full throttle and at the rated speed at sea level (the data's
  // maximum, 28.5 inHg): the point at which the engine gives its rated power.
  double rated_manifold_pa = 0.0;
  double inverse_rated_manifold_per_pa = 0.0;
  // Induction flow coefficients: manifold pressure = ambient k / (k + rpm / rated rpm),
  // the throttle and the cylinders as two restrictions in series. Full throttle: set by
  // the rated point. Closed throttle: calibrated at load so the engine idles at the
  // data's idle rpm on the ground at sea level (c172_model.cc).
  double full_throttle_flow = 0.0;
  double closed_throttle_flow = 0.0;
  // Friction and pumping power at the rated point as a fraction of the rated brake
  // power: 0.132, the value that makes the model at full throttle and constant rpm the
  // Gagg-Ferrar altitude law P/P0 = 1.132 sigma - 0.132.
  double friction_fraction = 0.0;
  double standard_temperature_k = 288.15;
};

struct C172PropellerModel {
  // CT(J) and CP(J) at the blade angle: NACA Report 640's two-blade charts interpolated
  // linearly between their 5 deg columns, once, at load.
  double blade_angle_deg = 0.0;
  BreakpointTable1D<19> ct;
  BreakpointTable1D<19> cp;
  double diameter_m = 0.0;
  double disc_area_m2 = 0.0;
  double inverse_disc_area_per_m2 = 0.0;
  // The rotating inertia the engine torque accelerates: the propeller's 1.67 slug ft^2.
  // The crankshaft and accessories are not in the data and are left out (a few percent
  // of the propeller's).
  double rotating_inertia_kg_m2 = 0.0;
  double inverse_rotating_inertia_per_kg_m2 = 0.0;
};

// Tyre friction on a surface: rolling (brakes off), braking at full pedal, the
// cornering (side) coefficient once the tyre slides, and the friction circle's radius.
struct C172SurfaceFriction {
  double rolling = 0.0;
  double braking = 0.0;
  double lateral = 0.0;
  double peak = 0.0;
};

struct C172GearModel {
  std::array<double, kWheelCount> spring_n_per_m{};
  std::array<double, kWheelCount> damping_n_s_per_m{};
  // Indexed by environment::Surface (grass, runway, water); see c172_model.cc for the
  // values and their sources.
  std::array<C172SurfaceFriction, 3> friction{};
};

struct C172Model {
  C172Data data;  // as loaded (data units)

  // Mass: the rotor momentum is left zero here; each evaluation sets it from the
  // propeller speed (the propeller's angular momentum, along +x for the clockwise prop).
  dynamics::MassProperties mass;
  double gravity_mps2 = 0.0;
  double weight_n = 0.0;

  // Geometry, SI, body axes from the c.g.
  double wing_area_m2 = 0.0, span_m = 0.0, chord_m = 0.0;
  double inverse_span_per_m = 0.0;
  math::Vec3 aero_ref_body_m = math::Vec3::Zero();  // where the aerodynamic force acts
  math::Vec3 thrust_body_m = math::Vec3::Zero();    // the propeller hub; thrust along +x
  std::array<math::Vec3, kWheelCount> wheel_body_m{};
  std::array<math::Vec3, kStructurePointCount> structure_body_m{};
  // The farthest of the wheels and structure points from the c.g.: the ground cannot
  // touch the airframe while the c.g. is higher than this above it.
  double reach_m = 0.0;
  // Above this height of the c.g. over the terrain beneath it the gear, the structure
  // and ground effect are skipped: twice the reach plus 1 m (ground up to a 45 deg
  // slope under the farthest point, and a tick's travel), and at least 1.1 spans, where
  // the ground-effect tables reach 1.
  double ground_proximity_m = 0.0;

  // Control travel, rad. The aileron is the left one (positive trailing edge down); the
  // elevator is negative trailing edge up; the rudder positive trailing edge left.
  double elevator_min_rad = 0.0, elevator_max_rad = 0.0;
  double aileron_min_rad = 0.0, aileron_max_rad = 0.0;
  double rudder_max_rad = 0.0;
  double nose_steer_max_rad = 0.0;
  double flap_detent_rad = 0.0;             // 10 deg per detent
  std::array<double, 3> flap_rate_radps{};  // per 10 deg segment, from the traverse times

  // Drag (C172DragPolar): CD0 and the induced-drag factor of the parabolic polar.
  C172DragPolar drag_polar = C172DragPolar::kDataTable;
  double polar_cd0 = 0.0;
  double polar_k = 0.0;

  C172EngineModel engine;
  C172PropellerModel propeller;
  C172GearModel gear;

  // Controls (c172_flight_control.h).
  double trim_rate_per_s = 0.0;            // pitch trim travel (normalised) per second held
  control::StickShaping assisted_shaping;  // beginner's mode: stick to body-rate demand
  control::RateLoop rate_loop;
};

// Builds a model from loaded data. Fails if the mass is outside
// [kC172MinMassKg, kC172MaxMassKg] or not finite, the blade angle outside the charts'
// 15..30 deg, or if the engine cannot idle at the data's idle rpm (no closed-throttle
// flow balances it).
std::expected<C172Model, Error> MakeC172Model(const C172Data& data, const C172Options& options);

// MakeC172Model over the data compiled into the binary.
std::expected<C172Model, Error> MakeEmbeddedC172Model(const C172Options& options);

// The body-axis vector (x forward, y right, z down, metres) from the c.g. to a point of
// the structural frame (x aft, y right, z up, inches).
math::Vec3 C172BodyFromStation(const C172StationIn& cg, const C172StationIn& point);

}  // namespace sortie::aircraft

#include "shared/aircraft/c172/c172_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "shared/aircraft/c172/c172_engine.h"
#include "shared/aircraft/c172/c172_flight_control.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

using namespace sortie::units;

constexpr double kMetresPerInch = 0.0254;
constexpr double kKilogramsPerPound = 0.45359237;
constexpr double kWattsPerHorsepower = 745.69987158227022;  // mechanical horsepower, 550 ft lbf/s
constexpr double kRadpsPerRpm = 2.0 * std::numbers::pi / 60.0;

// Gagg and Ferrar's altitude law P/P0 = 1.132 sigma - 0.132 (NACA TN 504, 1934; the
// form every performance text uses for normally aspirated engines) is this model at
// constant rpm with friction and pumping power 0.132 of the rated brake power.
constexpr double kFrictionFraction = 0.132;

// Tyre friction by surface. Runway: the data's JSBSim coefficients (rolling 0.02,
// dynamic 0.5 for a braked or sliding tyre, static 0.8 as the friction circle). Dry
// grass, rolling: 0.05, the coefficient that reproduces Cessna's handbook note "for
// operation on a dry, grass runway, increase distances by 15 % of the ground roll" with
// the handbook's own acceleration (805 ft to about 57 KCAS: 1.8 kN of net force on
// average, 15 % of which is 0.03 more friction on the 0.7 of the weight the wheels
// carry on average through the roll) over the runway's 0.02. Braking and cornering on
// grass: 0.4, an estimate (a braked tyre on dry turf holds less than on pavement; wet
// grass slides at 0.2, Noon, Engineering Analysis of Vehicular Accidents, 1994); the
// peak keeps the runway's ratio to it. Water: a wheel in water is a crash
// (CheckC172Crash); until the World removes the aircraft it rolls as on grass.
constexpr C172SurfaceFriction kGrass{0.05, 0.4, 0.4, 0.64};

}  // namespace

math::Vec3 C172BodyFromStation(const C172StationIn& cg, const C172StationIn& p) {
  return kMetresPerInch * math::Vec3(-(p.x - cg.x), p.y - cg.y, -(p.z - cg.z));
}

std::expected<C172Model, Error> MakeC172Model(const C172Data& data, const C172Options& options) {
  const double data_mass_kg = data.mass.max_gross_weight_lbf * kKilogramsPerPound;
  const double mass_kg = options.mass_kg == 0.0 ? data_mass_kg : options.mass_kg;
  if (!std::isfinite(mass_kg) || mass_kg < kC172MinMassKg || mass_kg > kC172MaxMassKg) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "C172 mass must be within %.0f..%.0f kg (%.0f..%.0f lb), got %.1f kg",
                  kC172MinMassKg, kC172MaxMassKg, kC172MinMassKg / kKilogramsPerPound,
                  kC172MaxMassKg / kKilogramsPerPound, mass_kg);
    return std::unexpected(Error{text});
  }
  C172Model model;
  model.data = data;
  const C172GeometryData& g = data.geometry;

  // Mass.
  model.gravity_mps2 = kStandardGravityMps2;
  model.weight_n = mass_kg * model.gravity_mps2;
  dynamics::MassProperties& mass = model.mass;
  mass.mass_kg = mass_kg;
  mass.inverse_mass_per_kg = 1.0 / mass_kg;
  const double scale = mass_kg / data_mass_kg * kKgM2PerSlugFt2;
  const C172MassData& m = data.mass;
  mass.inertia_kg_m2 << m.ixx, 0.0, -m.ixz,  //
      0.0, m.iyy, 0.0,                       //
      -m.ixz, 0.0, m.izz;
  mass.inertia_kg_m2 *= scale;
  mass.constants =
      dynamics::InertiaConstantsFromInertia(mass.inertia_kg_m2(0, 0), mass.inertia_kg_m2(1, 1),
                                            mass.inertia_kg_m2(2, 2), -mass.inertia_kg_m2(0, 2));

  // Geometry.
  model.wing_area_m2 = g.wing_area_ft2 * kMetresPerFoot * kMetresPerFoot;
  model.span_m = FeetToMetres(g.wing_span_ft);
  model.inverse_span_per_m = 1.0 / model.span_m;
  model.chord_m = FeetToMetres(g.chord_ft);
  model.aero_ref_body_m = C172BodyFromStation(g.cg, g.aero_ref);
  model.thrust_body_m = C172BodyFromStation(g.cg, g.thrust);
  const C172GearData& gear = data.gear;
  model.wheel_body_m[kNoseWheel] = C172BodyFromStation(g.cg, gear.nose);
  model.wheel_body_m[kLeftMainWheel] =
      C172BodyFromStation(g.cg, {gear.main.x, -gear.main.y, gear.main.z});
  model.wheel_body_m[kRightMainWheel] = C172BodyFromStation(g.cg, gear.main);
  for (int i = 0; i < kStructurePointCount; ++i)
    model.structure_body_m[i] = C172BodyFromStation(g.cg, data.structure[i]);
  model.reach_m = 0.0;
  for (const math::Vec3& r : model.wheel_body_m) model.reach_m = std::max(model.reach_m, r.norm());
  for (const math::Vec3& r : model.structure_body_m)
    model.reach_m = std::max(model.reach_m, r.norm());
  model.ground_proximity_m = std::max(2.0 * model.reach_m + 1.0, 1.1 * model.span_m);

  // Controls.
  const C172LimitsData& l = data.limits;
  model.elevator_min_rad = DegToRad(l.elevator_min_deg);
  model.elevator_max_rad = DegToRad(l.elevator_max_deg);
  model.aileron_min_rad = DegToRad(l.aileron_min_deg);
  model.aileron_max_rad = DegToRad(l.aileron_max_deg);
  model.rudder_max_rad = DegToRad(l.rudder_max_deg);
  model.nose_steer_max_rad = DegToRad(l.nose_steer_max_deg);
  model.flap_detent_rad = DegToRad(10.0);
  for (int i = 0; i < 3; ++i)
    model.flap_rate_radps[i] = model.flap_detent_rad / l.flap_segment_time_s[i];

  // Drag polar.
  model.drag_polar = options.drag_polar;
  model.polar_cd0 = data.aero.cd0_polar;
  model.polar_k = data.aero.k_induced;

  // Propeller: the charts at the blade angle.
  C172PropellerModel& prop = model.propeller;
  const double blade = options.blade_angle_deg == 0.0 ? kC172BladeAngleDeg : options.blade_angle_deg;
  const C172PropellerData& charts = data.propeller;
  if (!std::isfinite(blade) || blade < charts.ct.columns.x.front() ||
      blade > charts.ct.columns.x.back()) {
    char text[120];
    std::snprintf(text, sizeof text,
                  "C172 blade angle must be within the charts' %.0f..%.0f deg, got %g deg",
                  charts.ct.columns.x.front(), charts.ct.columns.x.back(), blade);
    return std::unexpected(Error{text});
  }
  prop.blade_angle_deg = blade;
  const BreakpointPosition column = charts.ct.columns.Locate(blade);
  for (int r = 0; r < 19; ++r) {
    const BreakpointPosition row{r, 0.0};
    prop.ct.axis.x[r] = charts.ct.rows.x[r];
    prop.cp.axis.x[r] = charts.cp.rows.x[r];
    prop.ct.y[r] = charts.ct.At(row, column);
    prop.cp.y[r] = charts.cp.At(row, column);
  }
  prop.ct.axis.Finish();
  prop.cp.axis.Finish();
  prop.diameter_m = data.propeller.diameter_in * kMetresPerInch;
  prop.disc_area_m2 = std::numbers::pi * 0.25 * prop.diameter_m * prop.diameter_m;
  prop.inverse_disc_area_per_m2 = 1.0 / prop.disc_area_m2;
  prop.rotating_inertia_kg_m2 = data.propeller.ixx_slug_ft2 * kKgM2PerSlugFt2;
  prop.inverse_rotating_inertia_per_kg_m2 = 1.0 / prop.rotating_inertia_kg_m2;

  // Engine: the rated point, then the closed-throttle flow that idles it on the ground.
  C172EngineModel& e = model.engine;
  const C172EngineData& ed = data.engine;
  e.rated_power_w = ed.max_power_hp * kWattsPerHorsepower;
  e.rated_speed_radps = ed.max_rpm * kRadpsPerRpm;
  e.inverse_rated_speed_s = 1.0 / e.rated_speed_radps;
  e.rated_torque_nm = e.rated_power_w / e.rated_speed_radps;
  e.idle_speed_radps = ed.idle_rpm * kRadpsPerRpm;
  e.rated_manifold_pa = ed.max_manifold_inhg * kPascalsPerInchOfMercury;
  e.inverse_rated_manifold_per_pa = 1.0 / e.rated_manifold_pa;
  e.friction_fraction = kFrictionFraction;
  const atmosphere::AirData sea_level = atmosphere::UsStandard1976(0.0, 0.0);
  e.standard_temperature_k = sea_level.temperature_k;
  if (!(sea_level.static_pressure_pa > e.rated_manifold_pa))
    return std::unexpected(
        Error{"engine_max_manifold_inHg must be below the sea-level pressure (29.92 inHg)"});
  e.full_throttle_flow = e.rated_manifold_pa / (sea_level.static_pressure_pa - e.rated_manifold_pa);
  const double x_idle = e.idle_speed_radps / e.rated_speed_radps;
  const double idle_load = C172Propeller(model, e.idle_speed_radps, 0.0, sea_level.density_kg_m3,
                                         sea_level.speed_of_sound_mps)
                               .torque_nm;
  const double rated_torque = e.rated_power_w / e.rated_speed_radps;
  // At closed throttle MAP = p0 R with R = k / (k + x_idle); the torque balance gives R.
  const double ratio =
      (e.friction_fraction * x_idle + idle_load / rated_torque) /
      ((1.0 + e.friction_fraction) * sea_level.static_pressure_pa / e.rated_manifold_pa);
  if (!(ratio > 0.0 && ratio < 1.0))
    return std::unexpected(
        Error{"the engine cannot idle at engine_idle_rpm: no closed-throttle flow balances the "
              "propeller there"});
  e.closed_throttle_flow = ratio * x_idle / (1.0 - ratio);

  // Gear.
  const double n_per_m = kNewtonsPerPoundForce / kMetresPerFoot;
  C172GearModel& gm = model.gear;
  gm.spring_n_per_m = {gear.nose_spring_lbf_ft * n_per_m, gear.main_spring_lbf_ft * n_per_m,
                       gear.main_spring_lbf_ft * n_per_m};
  gm.damping_n_s_per_m = {gear.nose_damping_lbf_s_ft * n_per_m,
                          gear.main_damping_lbf_s_ft * n_per_m,
                          gear.main_damping_lbf_s_ft * n_per_m};
  const C172SurfaceFriction runway{gear.rolling_friction, gear.dynamic_friction,
                                   gear.dynamic_friction, gear.static_friction};
  gm.friction[static_cast<int>(environment::Surface::kGrass)] = kGrass;
  gm.friction[static_cast<int>(environment::Surface::kRunway)] = runway;
  gm.friction[static_cast<int>(environment::Surface::kWater)] = kGrass;

  model.trim_rate_per_s = kC172TrimRatePerS;
  model.assisted_shaping = C172AssistedShaping();
  model.rate_loop = control::MakeRateLoop(C172RateLoopGains(), dynamics::kStepSeconds);
  return model;
}

std::expected<C172Model, Error> MakeEmbeddedC172Model(const C172Options& options) {
  auto data = LoadEmbeddedC172Data();
  if (!data) return std::unexpected(data.error());
  return MakeC172Model(*data, options);
}

}  // namespace sortie::aircraft

#include "shared/aircraft/c172/c172_engine.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sortie::aircraft {

C172EngineOutput C172Engine(const C172EngineModel& e, double throttle, double speed_radps,
                            double ambient_pressure_pa, double ambient_temperature_k) {
  const double x = std::max(speed_radps, 0.0) * e.inverse_rated_speed_s;
  const double closed = ambient_pressure_pa * e.closed_throttle_flow / (e.closed_throttle_flow + x);
  const double full = ambient_pressure_pa * e.full_throttle_flow / (e.full_throttle_flow + x);
  C172EngineOutput out;
  out.manifold_pressure_pa = closed + throttle * (full - closed);
  // The charge per cycle goes with the manifold air's density (pressure over the
  // ambient temperature the induction air has).
  const double charge = out.manifold_pressure_pa * e.inverse_rated_manifold_per_pa *
                        (e.standard_temperature_k / ambient_temperature_k);
  out.torque_nm =
      e.rated_torque_nm * ((1.0 + e.friction_fraction) * charge - e.friction_fraction * x);
  out.power_w = out.torque_nm * std::max(speed_radps, 0.0);
  return out;
}

C172PropellerOutput C172Propeller(const C172Model& model, double speed_radps,
                                  double axial_airspeed_mps, double density,
                                  double speed_of_sound) {
  const C172PropellerModel& p = model.propeller;
  const C172PropellerData& tables = model.data.propeller;
  constexpr double kRevolutionsPerRadian = 0.5 / std::numbers::pi;
  const double n = std::max(speed_radps, 0.0) * kRevolutionsPerRadian;  // rev/s
  const double v = std::max(axial_airspeed_mps, 0.0);
  const double d = p.diameter_m;
  C172PropellerOutput out;
  // A propeller at rest in a flow has an infinite advance ratio; the charts hold their
  // last value beyond J = 3, so any large J gives the same result.
  constexpr double kLargeAdvanceRatio = 1e3;
  out.advance_ratio = n * d > v / kLargeAdvanceRatio ? v / (n * d) : kLargeAdvanceRatio;
  const double tip_speed = std::numbers::pi * n * d;
  out.tip_mach = std::sqrt(tip_speed * tip_speed + v * v) / speed_of_sound;
  // Below the Mach tables' first breakpoint (0.85, reached only in an overspeeding dive)
  // their factors are their first values: no look-up.
  const double ct_mach = out.tip_mach <= tables.ct_mach.axis.x.front()
                             ? tables.ct_mach.y.front()
                             : tables.ct_mach.At(out.tip_mach);
  const double cp_mach = out.tip_mach <= tables.cp_mach.axis.x.front()
                             ? tables.cp_mach.y.front()
                             : tables.cp_mach.At(out.tip_mach);
  const double ct = p.ct.At(out.advance_ratio) * ct_mach;
  const double cp = p.cp.At(out.advance_ratio) * cp_mach;
  const double n2d4 = n * n * d * d * d * d;
  out.thrust_n = ct * density * n2d4;
  out.power_w = cp * density * n2d4 * n * d;
  // Q = P / (2 pi n) = CP rho n^2 D^5 / (2 pi): no division, so a stopped propeller has none.
  out.torque_nm = cp * density * n2d4 * d * kRevolutionsPerRadian;
  // Momentum theory: T = 2 rho A v_i (V + v_i). A windmilling propeller (T < 0) slows
  // its wake; where the formula has no real root the wake is taken as stopped.
  const double disc = v * v + 2.0 * out.thrust_n * p.inverse_disc_area_per_m2 / density;
  out.induced_velocity_mps = 0.5 * (std::sqrt(std::max(disc, 0.0)) - v);
  return out;
}

}  // namespace sortie::aircraft

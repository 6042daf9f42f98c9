#include "shared/aircraft/f16/f16_model.h"

#include <cmath>
#include <string>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {

std::expected<F16Model, Error> MakeF16Model(const F16Data& data, const F16Options& options) {
  if (!std::isfinite(options.xcg) || options.xcg < kF16MinXcg || options.xcg > kF16MaxXcg)
    return std::unexpected(Error{"xcg must be within [" + std::to_string(kF16MinXcg) + ", " +
                                 std::to_string(kF16MaxXcg) + "] (fraction of cbar), got " +
                                 std::to_string(options.xcg)});
  using namespace sortie::units;
  const F16MassData& m = data.mass;
  F16Model model;
  model.data = data;
  model.constants = options.constants;
  model.xcg = options.xcg;
  const F16AeroTables& aero = data.aero;
  model.packed.by_alpha_elevator = tables::Pack(aero.cx, aero.cm);
  model.packed.by_alpha_abs_beta = tables::Pack(aero.cl, aero.cn);
  model.packed.by_alpha_beta = tables::Pack(aero.dlda, aero.dldr, aero.dnda, aero.dndr);

  model.gravity_mps2 = FeetToMetres(m.g_ft_s2);
  model.wing_area_m2 = m.wing_area_ft2 * kMetresPerFoot * kMetresPerFoot;
  model.span_m = FeetToMetres(m.span_ft);
  model.chord_m = FeetToMetres(m.chord_ft);
  model.elevator_max_rad = DegToRad(data.limits.elevator_max_deg);
  model.aileron_max_rad = DegToRad(data.limits.aileron_max_deg);
  model.rudder_max_rad = DegToRad(data.limits.rudder_max_deg);

  dynamics::MassProperties& mass = model.mass;
  // The exact mass is W/g; the file's "mass" is that value printed to ten figures.
  mass.mass_kg = m.weight_lbf / m.g_ft_s2 * kKilogramsPerSlug;
  mass.inertia_kg_m2 << m.ixx, 0.0, -m.ixz,  //
      0.0, m.iyy, 0.0,                       //
      -m.ixz, 0.0, m.izz;
  mass.inertia_kg_m2 *= kKgM2PerSlugFt2;
  mass.rotor_momentum_body = math::Vec3(m.engine_momentum_slug_ft2_s * kKgM2PerSlugFt2, 0.0, 0.0);

  if (options.constants == F16Constants::kTextbook) {
    mass.inverse_mass_per_kg = m.inverse_mass_book_per_slug / kKilogramsPerSlug;
    // c1, c2, c5, c6, c8 are dimensionless; the others are per slug ft^2.
    const double per_inertia = 1.0 / kKgM2PerSlugFt2;
    mass.constants = {m.c[0], m.c[1], m.c[2] * per_inertia, m.c[3] * per_inertia, m.c[4],
                      m.c[5], m.c[6] * per_inertia, m.c[7], m.c[8] * per_inertia};
    model.deg_per_rad_air_angles = data.rad_to_deg_reference;
  } else {
    mass.inverse_mass_per_kg = 1.0 / mass.mass_kg;
    mass.constants = dynamics::InertiaConstantsFromInertia(
        mass.inertia_kg_m2(0, 0), mass.inertia_kg_m2(1, 1), mass.inertia_kg_m2(2, 2),
        -mass.inertia_kg_m2(0, 2));
    model.deg_per_rad_air_angles = kDegreesPerRadian;
  }

  model.stick_shaping = F16StickShaping();
  model.rate_loop = control::MakeRateLoop(F16RateLoopGains(), dynamics::kStepSeconds);
  const F16ActuatorData& act = data.actuators;
  const double rates_deg_s[3] = {act.elevator_rate_max_deg_s, act.aileron_rate_max_deg_s, act.rudder_rate_max_deg_s};
  const double limits_rad[3] = {model.elevator_max_rad, model.aileron_max_rad, model.rudder_max_rad};
  for (int i = 0; i < 3; ++i)
    model.actuators[i] = control::MakeActuatorStep(
        {act.time_constant_s, DegToRad(rates_deg_s[i]), limits_rad[i]}, dynamics::kStepSeconds);
  return model;
}

std::expected<F16Model, Error> MakeEmbeddedF16Model(const F16Options& options) {
  auto data = LoadEmbeddedF16Data();
  if (!data) return std::unexpected(data.error());
  return MakeF16Model(*data, options);
}

}  // namespace sortie::aircraft

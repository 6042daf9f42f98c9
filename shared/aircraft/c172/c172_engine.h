// The C172's powerplant: the 160 hp Lycoming O-320 (manifold pressure from throttle
// and rpm, brake torque from manifold pressure, rpm and air temperature, mixture full
// rich) and the 75-inch fixed-pitch propeller (thrust and absorbed torque from the
// CT(J), CP(J) tables with their helical-tip Mach corrections, and the induced velocity
// of its slipstream). Pure functions; any thread may call them.
//
// The engine model (its constants are in C172EngineModel):
//   MAP  = MAP_closed + throttle (MAP_full - MAP_closed),  MAP_* = p_amb k_* / (k_* + x)
//   Q    = (P_rated / w_rated) [(1 + f) eta - f x],  eta = (MAP / MAP_rated) (T_std / T)
// with x = rpm / rated rpm. Indicated torque is proportional to the charge per cycle
// (the manifold air's density); friction and pumping torque grow with rpm. At full
// throttle and rated rpm at sea level eta = 1 and x = 1, so the engine gives exactly
// its rated power there (the calibration the data README asks for); at full throttle
// and constant rpm the full-throttle MAP scales with the ambient pressure, so eta = sigma
// and the power falls with altitude as P/P0 = 1.132 sigma - 0.132 (Gagg and Ferrar).
// Mixture full rich is the model's only mixture: its power is the best-power figure.
#pragma once

#include "shared/aircraft/c172/c172_model.h"

namespace sortie::aircraft {

inline constexpr double kPascalsPerInchOfMercury = 3386.389;  // at 0 deg C, the gauge's unit

struct C172EngineOutput {
  double manifold_pressure_pa = 0.0;
  double torque_nm = 0.0;  // brake torque on the crankshaft (negative when the propeller drives it)
  double power_w = 0.0;    // torque x speed
};

// The engine at `throttle` (0..1), crankshaft speed `speed_radps` (>= 0) in air of the
// given static pressure and temperature. Pre: throttle within 0..1.
C172EngineOutput C172Engine(const C172EngineModel& engine, double throttle, double speed_radps,
                            double ambient_pressure_pa, double ambient_temperature_k);

struct C172PropellerOutput {
  double thrust_n = 0.0;              // along +body x
  double torque_nm = 0.0;             // absorbed from the shaft
  double power_w = 0.0;               // absorbed from the shaft
  double advance_ratio = 0.0;         // J = V / (n D)
  double tip_mach = 0.0;              // helical tip Mach number
  double induced_velocity_mps = 0.0;  // at the disc (momentum theory); the far wake has twice it
};

// The propeller at `speed_radps` (>= 0) with axial inflow `axial_airspeed_mps` (the
// air-relative velocity along body x; negative inflow is taken as zero) in air of the
// given density and speed of sound.
C172PropellerOutput C172Propeller(const C172Model& model, double speed_radps,
                                  double axial_airspeed_mps, double density_kg_m3,
                                  double speed_of_sound_mps);

}  // namespace sortie::aircraft

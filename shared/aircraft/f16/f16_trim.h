// Trim of the F-16: the controls and attitude that hold a steady flight condition, as
// the reference defines them (Stevens, Lewis & Johnson, Aircraft Control and
// Simulation, 3rd ed., section 3.6). Load-time computation (not for the step); pure,
// any thread may call it.
//
//  * straight flight: wings level, zero sideslip, given airspeed, altitude and
//    flight-path angle (0 = straight and level); solves alpha, elevator, throttle.
//  * coordinated turn: given turn (heading) rate and flight-path angle. As the
//    reference solves it (F16TrimSideslip::kFree, the default): sideslip is a trim
//    variable, the bank follows from the reference's turn-coordination constraint
//    (tan phi in closed form from the turn rate, gamma, alpha and beta) and the pitch
//    from its rate-of-climb constraint; solves alpha, beta, elevator, aileron, rudder,
//    throttle. With kZero the sideslip is held at zero and the bank is solved instead.
//  * pull-up: wings level at the bottom of a steady pull-up (gamma = 0), given pitch
//    rate. As the reference (kFree): sideslip, aileron and rudder are trim variables
//    too, so the engine's gyroscopic yawing moment q hx is balanced and all six
//    residuals vanish. With kZero only the longitudinal axes are balanced (alpha,
//    elevator, throttle) and q hx is left in the p' and r' residuals.
// At the solution the engine power equals the commanded power (tgear(throttle)).
//
// Everything is relative to the air: a uniform steady wind does not change the
// air-relative equations of motion, so the trim is the calm-air one, and the wind only
// adds to the state's (inertial) body velocity (see F16TrimRequest::wind_ned_mps).
#pragma once

#include <array>
#include <expected>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/common/error.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

enum class F16TrimKind { kStraight, kCoordinatedTurn, kPullUp };

// How a coordinated turn or a pull-up treats sideslip (straight flight is symmetric:
// its sideslip, aileron and rudder are zero either way).
enum class F16TrimSideslip {
  kFree,  // a trim variable, as the reference solves it (the default)
  kZero,  // held at zero: the turn solves its bank instead; the pull-up balances the
          // longitudinal axes only
};

struct F16TrimRequest {
  F16TrimKind kind = F16TrimKind::kStraight;
  double airspeed_mps = 0.0;           // true airspeed, relative to the air
  double altitude_m = 0.0;             // above sea level
  double heading_rad = 0.0;            // yaw angle of the resulting state
  double flight_path_angle_rad = 0.0;  // climb angle relative to the air: straight flight and
                                       // coordinated turn; a pull-up needs 0 (its bottom)
  double turn_rate_radps = 0.0;        // coordinated turn: heading rate, positive right
  double pitch_rate_radps = 0.0;       // pull-up: positive nose up
  F16TrimSideslip sideslip = F16TrimSideslip::kFree;  // turn and pull-up only
  // The reference's trim does not bound the throttle: its 0.3 rad/s pull-up at
  // 502 ft/s needs 1.023. With this set such a trim is returned (thrust and power
  // extrapolate linearly, as the reference's do); StepF16 rejects a throttle above 1,
  // so it can be evaluated but not flown. Off: a throttle beyond 0..1 fails the trim.
  bool unbounded_throttle = false;
  // A uniform steady wind (velocity of the air, NED, m/s). The returned state's body
  // velocity is the air-relative one plus the wind, so it flies the same trim through
  // TickF16/StepF16 with this wind and drifts with it.
  math::Vec3 wind_ned_mps = math::Vec3::Zero();
};

struct F16Trim {
  F16State state;        // at the origin, north and east 0
  F16Controls controls;
  double alpha_rad = 0.0, beta_rad = 0.0, roll_rad = 0.0, pitch_rad = 0.0;  // air-relative alpha, beta
  // Residual derivatives of the air-relative motion at the solution: VT' (m/s^2),
  // alpha', beta' (rad/s), p', q', r' (rad/s^2). Zero to the solver's tolerance (but
  // the kZero pull-up's p' and r', see above).
  std::array<double, 6> residuals{};
  double power_rate_percent_per_s = 0.0;  // zero by construction
  int iterations = 0;
};

// Solves the trim. Fails with a message saying why: no equilibrium within the control
// limits (e.g. an airspeed below the stall or beyond the available thrust), or an input
// outside its range (airspeed 20..600 m/s, altitude -500..20000 m, |gamma| <= 30 deg,
// finite rates and wind).
std::expected<F16Trim, Error> TrimF16(const F16Model& model, const F16TrimRequest& request);

// The reference's closed-form constraints of a steady flight condition (section 3.6),
// exposed for tests and tools. All angles in radians; g in the model's units.
//
// Rate of climb: the pitch angle at which the velocity, at angle of attack alpha and
// sideslip beta with bank phi, climbs at flight-path angle gamma:
//   a = cos(alpha) cos(beta), b = sin(phi) sin(beta) + cos(phi) sin(alpha) cos(beta)
//   tan(theta) = (a b + sin(gamma) sqrt(a^2 - sin^2(gamma) + b^2)) / (a^2 - sin^2(gamma))
double F16RateOfClimbPitch(double alpha_rad, double beta_rad, double roll_rad, double gamma_rad);

// Turn coordination: the bank of a coordinated turn at heading rate psi_dot, airspeed
// V and gravity g (G = psi_dot V / g):
//   a = 1 - G tan(alpha) sin(beta), b = sin(gamma) / cos(beta), c = 1 + G^2 cos^2(beta)
//   tan(phi) = G cos(beta) / cos(alpha)
//              * ((a - b^2) + b tan(alpha) sqrt(c (1 - b^2) + G^2 sin^2(beta)))
//              / (a^2 - b^2 (1 + c tan^2(alpha)))
// which for gamma = 0 is tan(phi) = G cos(beta) / (cos(alpha) - G sin(alpha) sin(beta)).
double F16CoordinatedTurnRoll(double turn_rate_radps, double airspeed_mps, double gravity_mps2,
                              double alpha_rad, double beta_rad, double gamma_rad);

}  // namespace sortie::aircraft

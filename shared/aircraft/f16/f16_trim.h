// Trim of the F-16: the controls and attitude that hold a steady flight condition.
// Load-time computation (not for the step); pure, any thread may call it.
//
//  * straight flight: wings level, zero sideslip, given airspeed, altitude and
//    flight-path angle (0 = straight and level); solves alpha, elevator, throttle.
//  * coordinated turn: level, zero sideslip, given turn rate; solves alpha, bank,
//    elevator, aileron, rudder, throttle.
//  * pull-up: wings level at the bottom of a steady pull-up (gamma = 0), given pitch
//    rate; solves alpha, elevator, throttle. Like the reference's, it balances the
//    longitudinal axes only: the engine's gyroscopic yawing moment q hx is left in the
//    p' and r' residuals (about 1e-4 rad/s^2 at 5 deg/s).
// At the solution the engine power equals the commanded power (tgear(throttle)).
#pragma once

#include <array>
#include <expected>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/common/error.h"

namespace sortie::aircraft {

enum class F16TrimKind { kStraight, kCoordinatedTurn, kPullUp };

struct F16TrimRequest {
  F16TrimKind kind = F16TrimKind::kStraight;
  double airspeed_mps = 0.0;
  double altitude_m = 0.0;             // above sea level
  double heading_rad = 0.0;            // of the resulting state
  double flight_path_angle_rad = 0.0;  // straight flight only
  double turn_rate_radps = 0.0;        // coordinated turn: heading rate, positive right
  double pitch_rate_radps = 0.0;       // pull-up: positive nose up
};

struct F16Trim {
  F16State state;        // at the origin, north and east 0
  F16Controls controls;
  double alpha_rad = 0.0, beta_rad = 0.0, roll_rad = 0.0, pitch_rad = 0.0;
  // Residual derivatives at the solution: VT' (m/s^2), alpha', beta' (rad/s),
  // p', q', r' (rad/s^2). Zero to the solver's tolerance.
  std::array<double, 6> residuals{};
  double power_rate_percent_per_s = 0.0;  // zero by construction
  int iterations = 0;
};

// Solves the trim. Fails with a message saying why: no equilibrium within the control
// limits (e.g. an airspeed below the stall or beyond the available thrust), or an input
// outside its range.
std::expected<F16Trim, Error> TrimF16(const F16Model& model, const F16TrimRequest& request);

}  // namespace sortie::aircraft

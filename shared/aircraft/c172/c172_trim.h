// Trim of the C172: the controls, attitude and engine speed that hold a steady
// condition, and the state and demand that fly it. Load-time computation (not for the
// step); pure, any thread may call it.
//
//  * straight flight: zero sideslip at a given true airspeed, altitude, flight-path
//    angle and flap detent; solves alpha, bank (the few tenths of a degree that
//    balance the rudder's side force), elevator, aileron and rudder (the engine's
//    torque reaction), throttle and the propeller speed at which engine and propeller
//    torques balance.
//  * steady climb: straight flight at a given true airspeed and throttle (full for the
//    best climb); solves the flight-path angle as well.
//  * level power: level flight at a given throttle or fraction of rated power; solves
//    the airspeed as well, on the front side of the power curve (the faster solution).
//  * ground start: at rest on the terrain at a point and heading, engine idling,
//    brakes on; solves the height and attitude at which the gear's springs carry the
//    weight (the static deflections).
// Still air: the trim's airspeeds are the air-relative ones.
#pragma once

#include <array>
#include <cstdint>
#include <expected>

#include "shared/aircraft/c172/c172_flight_control.h"
#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_state.h"
#include "shared/common/error.h"
#include "shared/environment/terrain.h"

namespace sortie::aircraft {

enum class C172TrimKind { kStraight, kSteadyClimb, kLevelPower, kGroundStart };

struct C172TrimRequest {
  C172TrimKind kind = C172TrimKind::kStraight;
  double north_m = 0.0, east_m = 0.0;  // where the state is placed (ground start: the spot)
  double heading_rad = 0.0;
  double altitude_m = 0.0;             // above sea level (not used by a ground start)
  std::uint32_t flap_detent = 0;       // 0..3: 0, 10, 20, 30 deg
  double airspeed_mps = 0.0;           // straight, steady climb: true airspeed
  double flight_path_angle_rad = 0.0;  // straight: climb angle (0 level)
  // Steady climb: the throttle. Level power: exactly one of these in 0..1, the other
  // negative.
  double throttle = -1.0;
  double power_fraction = -1.0;  // of the rated 160 hp
  // Level power by power fraction only: let the throttle pass full (a manifold pressure
  // above what the air gives, the engine formula extrapolated) so that a power the
  // engine cannot make at this altitude can still be trimmed. An airframe-and-propeller
  // check (the airspeed a given shaft power buys), not a flight condition.
  bool allow_beyond_full_throttle = false;
};

struct C172Trim {
  C172State state;    // ready for TickC172 in the normal mode with `demand` held
  C172Demand demand;  // stick (roll and pedals for the lateral trim, pitch centred on the trim),
                      // throttle, brakes
  C172Controls controls;
  double airspeed_mps = 0.0;  // true
  double calibrated_airspeed_mps = 0.0;
  double alpha_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
  double flight_path_angle_rad = 0.0;
  double engine_power_w = 0.0;
  double propeller_speed_radps = 0.0;
  // Residual derivatives at the solution: V' (m/s^2), alpha', beta' (rad/s), p', q', r'
  // (rad/s^2), propeller speed' (rad/s^2); for a ground start the vertical acceleration
  // (m/s^2), p' and q' in the first three places.
  std::array<double, 7> residuals{};
  int iterations = 0;
};

// Solves the trim over `terrain` (ground effect near it; the ground start stands on
// it). Fails with a message naming why: below the stall speed, beyond the available
// power, a descent too steep for idle power, beyond the elevator's travel, a throttle
// or power that holds no level flight, a spot in water, or an input outside its range.
std::expected<C172Trim, Error> TrimC172(const C172Model& model, const C172TrimRequest& request,
                                        const environment::Terrain& terrain);

}  // namespace sortie::aircraft

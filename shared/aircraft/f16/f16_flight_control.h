// The F-16's flight control: pilot stick to rate command, the angular-rate loop
// (reference model, feed-forward, PI, dynamic inversion), control allocation, and
// actuators with rate and position limits, then the airframe's RK4 step. One call of
// TickF16 is one 1 ms tick of one aircraft. Free functions over (model, input, state);
// call them from the thread that owns the state.
#pragma once

#include <cstdint>
#include <expected>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/common/fault.h"
#include "shared/control/actuator.h"
#include "shared/control/rate_loop.h"
#include "shared/control/stick_shaping.h"
#include "shared/environment/environment.h"

namespace sortie::aircraft {

enum F16ControlFlag : std::uint64_t {
  kElevatorSaturated = 1u << 0,  // the pitching moment required is beyond the elevator (at a stop, or at
                                 // the +12 deg kink where Cm0 bottoms out at high alpha)
  kAileronSaturated = 1u << 1,   // ... +-21.5 deg
  kRudderSaturated = 1u << 2,    // ... +-30 deg
  kElevatorRateLimited = 1u << 3,  // the actuator moved at its rate limit
  kAileronRateLimited = 1u << 4,
  kRudderRateLimited = 1u << 5,
  kRollIntegratorFrozen = 1u << 6,  // anti-windup held the axis's integral
  kPitchIntegratorFrozen = 1u << 7,
  kYawIntegratorFrozen = 1u << 8,
};

// What the pilot (or a manoeuvre script) demands in one tick.
struct F16Demand {
  math::Vec3 rate_command_radps = math::Vec3::Zero();  // (p, q, r)
  double throttle = 0.0;                               // 0..1
  // Coordinate turns as a fighter's flight control does for a pilot without pedals: roll
  // about the velocity vector instead of the body axis, and add the yaw rate of a
  // coordinated turn at the present bank, g sin(phi) cos(theta) / V. Banking and pulling
  // then turns without sideslip. Stick demands set it; the paper's manoeuvres, which
  // command body rates as such, do not.
  bool coordinate_turns = false;
};

// The F-16's stick shaping. Roll 180 deg/s: the paper's roll-rate command, and within
// the model's capability (steady roll at full aileron is about 250 deg/s at 500 ft/s).
// Pitch 30 deg/s: what the airframe holds at its 9 g limit at corner speed
// (q = (n - 1) g / V = 8 * 9.81 / 155 m/s = 0.51 rad/s); above it the command would ask
// for more than the structure takes. Yaw 3 deg/s: the largest pure yaw rate the rudder
// holds (the paper's yaw test, and ours, saturates the rudder at that command).
// Dead zone 3 % and expo 0.3: a centred stick is quiet, small inputs are fine.
control::StickShaping F16StickShaping();

// Rate-loop gains per axis: Kp = 2 zeta wn, Ki = wn^2 with zeta = 0.9, and wn chosen
// below the actuators' 20.2 rad/s (roll 8, pitch 5, yaw 3 rad/s); the reference model
// time constants (roll 0.15 s, pitch 0.12 s, yaw 0.3 s) keep the command's
// acceleration within what the rate-limited surfaces deliver. docs/FLIGHT_CONTROL.md
// derives them and the stability margin with the actuator lag.
control::RateLoopGains F16RateLoopGains();

// Converts a stick input into a demand with the F-16's shaping and turn coordination.
// Fails naming the field for NaN, infinity or values beyond the clamp margin (see
// control::ValidateStick).
std::expected<F16Demand, Fault> F16DemandFromStick(const F16Model& model, const control::StickInput& stick);

// Moves the actuators one step towards `surface_command_rad` (elevator, aileron, rudder)
// and records the result in state.surface_rad; returns rate/position-limit flags.
std::uint64_t StepF16Actuators(const F16Model& model, const math::Vec3& surface_command_rad, F16State& state);

// One closed-loop tick in calm air: rate loop at the current state, allocation,
// anti-windup, airframe RK4 step (1 ms) with the present surface positions, then the
// actuators and the loop's memory advance to the next tick. A rejected demand or state,
// or a non-finite result, leaves the state untouched and returns the fault.
std::expected<void, Fault> TickF16(const F16Model& model, const F16Demand& demand, F16State& state);

// The same tick in the environment's wind: the flight control's air data (airspeed,
// alpha, beta, dynamic pressure) and the airframe's aerodynamics are relative to the
// air, the airframe integrates the inertial velocity (see f16_step.h). The wind is
// constant through the tick. A zero wind gives exactly the calm-air tick; a non-finite
// wind is rejected ("environment.wind_ned_mps"). env.terrain is not used (may be null).
std::expected<void, Fault> TickF16(const F16Model& model, const F16Demand& demand, const environment::Environment& env,
                                   F16State& state);

// Sets the flight-control fields of a trimmed state so that a closed-loop tick starts in
// equilibrium: surfaces at the trim positions, reference at the body rates, integral
// holding the moment the inversion's model cannot see (zero for a true trim).
void InitialiseF16FlightControl(const F16Model& model, const F16Controls& trim_controls, F16State& state);

}  // namespace sortie::aircraft

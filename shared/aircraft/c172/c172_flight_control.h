// The C172's controls: the mechanical linkage from the pilot's stick and pedals to the
// surfaces and the nose wheel, the electric elevator trim, the flap lever and its
// motor, and an optional rate-command mode for beginners (the stick demands body
// rates; the shared rate loop finds the moment and the surfaces deliver it). One call
// of TickC172 is one 1 ms tick of one aircraft. Free functions over (model, input,
// state); call them from the thread that owns the state.
#pragma once

#include <cstdint>
#include <expected>

#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_state.h"
#include "shared/common/fault.h"
#include "shared/control/pilot_controls.h"
#include "shared/control/rate_loop.h"
#include "shared/control/stick_shaping.h"
#include "shared/environment/environment.h"

namespace sortie::aircraft {

// The trim moves the elevator's neutral at 0.1 of the stick's half travel per second
// held: 20 s from stop to stop, as light-aircraft electric trim runs (15-25 s), and
// about 3 s for the usual change between cruise and approach.
inline constexpr double kC172TrimRatePerS = 0.1;

enum C172ControlFlag : std::uint64_t {
  kC172AssistedEngaged = 1u << 0,    // the rate loop flew this tick (assisted mode, airborne)
  kC172ElevatorSaturated = 1u << 1,  // the moment the loop needed is beyond the surface's travel
  kC172AileronSaturated = 1u << 2,
  kC172RudderSaturated = 1u << 3,
  kC172RollIntegratorFrozen = 1u << 4,  // anti-windup held the axis's integral
  kC172PitchIntegratorFrozen = 1u << 5,
  kC172YawIntegratorFrozen = 1u << 6,
};

// What the pilot demands in one tick, validated (see C172DemandFromControls).
struct C172Demand {
  control::StickInput stick;  // roll, pitch (+ pull), yaw (+ right pedal) -1..1; throttle 0..1
  double brake_left = 0.0, brake_right = 0.0;  // 0..1
  std::uint32_t buttons = 0;                   // control::Button bits
  control::ControlMode mode = control::ControlMode::kNormal;
};

// The beginner's stick shaping: 30 deg/s of roll (a comfortable rate, half of what full
// aileron gives at cruise), 10 deg/s of pitch (about 2 g at 60 m/s, within the normal
// category's 3.8 g) and 5 deg/s of yaw, with the F-16's 3 % dead zone and 0.3 expo.
control::StickShaping C172AssistedShaping();

// Rate-loop gains: Kp = 2 zeta wn, Ki = wn^2 with zeta = 0.9 and wn of 4 (roll), 3
// (pitch) and 2 rad/s (yaw), below the airframe's own modes so the surfaces' travel,
// not the loop, bounds the response; reference time constants 0.3, 0.4, 0.5 s.
control::RateLoopGains C172RateLoopGains();

// Validates a station's controls into a demand. The stick goes through
// control::ValidateStick (NaN and values beyond the clamp margin rejected, values just
// outside clamped); the brakes likewise within 0..1. Fails naming the field
// ("stick.pitch", "controls.brake_left", ...).
std::expected<C172Demand, Fault> C172DemandFromControls(const C172Model& model,
                                                        const control::PilotControls& controls,
                                                        control::ControlMode mode);

// The mechanical linkage: stick pitch plus trim (clamped to the stick's travel) to the
// elevator (full pull 28 deg trailing edge up, full push 23 deg down), roll to the left
// aileron (15 deg down at full right, 20 deg up at full left: the data's differential),
// pedals to the rudder (+-16 deg) and the nose wheel (+-10 deg).
C172Controls C172MechanicalControls(const C172Model& model, const C172Demand& demand,
                                    double pitch_trim);

// The pitch trim that puts the elevator at `elevator_rad` with the stick centred.
double C172TrimForElevator(const C172Model& model, double elevator_rad);

// Resets the controls' memory where the aircraft is (a freeze or a release by the
// instructor): the rate loop's reference to the present body rates, its integral and
// the rate command to zero. Surfaces, trim, flaps and engine are left as they are.
void HoldC172(const C172Model& model, C172State& state);

// The flap position one step of `dt_s` later, the motor running towards the lever's
// detent at each 10 deg segment's traverse rate.
double C172AdvanceFlaps(const C172Model& model, double flap_rad, std::uint32_t detent, double dt_s);

// One closed-loop tick: buttons (trim, flap lever), the controls stage (mechanical, or
// in assisted mode while airborne the rate loop and its allocation to the surfaces,
// with anti-windup), the airframe's RK4 step (1 ms) in `environment`, then the flap
// motor, the trim and the loop's memory advance to the next tick. A rejected demand,
// state or environment, or a non-finite result, leaves the state untouched and
// returns the fault.
std::expected<void, Fault> TickC172(const C172Model& model, const C172Demand& demand,
                                    const environment::Environment& environment, C172State& state);

}  // namespace sortie::aircraft

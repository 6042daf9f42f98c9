// The quadrotor's flight control, in the F-16's shape: the stick shaped into a body-rate
// demand, the shared angular-rate loop (control::RateLoop: reference model, PI, dynamic
// inversion) whose required moment the rotor allocation (the X mixer, with a stated
// saturation priority) turns into rotor-speed commands, then the motors. Two modes, as
// the session's control mode chooses:
//  * kNormal, acro: the stick commands body rates, the throttle the collective thrust
//    (throttle 1 = all four rotors at their speed limit).
//  * kAssisted, angle mode (beginners, bots): the stick commands roll and pitch angles
//    and a yaw rate; the throttle a climb rate, zero at the hover throttle.
// One call of TickQuadrotor is one 1 ms tick of one vehicle. Free functions over
// (model, demand, state); call them from the thread that owns the state.
#pragma once

#include <array>
#include <cstdint>
#include <expected>

#include "shared/aircraft/quadrotor/quadrotor_model.h"
#include "shared/aircraft/quadrotor/quadrotor_state.h"
#include "shared/common/error.h"
#include "shared/common/fault.h"
#include "shared/control/pilot_controls.h"
#include "shared/control/rate_loop.h"
#include "shared/control/stick_shaping.h"
#include "shared/environment/environment.h"
#include "shared/environment/terrain.h"

namespace sortie::aircraft {

enum QuadrotorControlFlag : std::uint64_t {
  kQuadrotorRollPitchSaturated = 1u
                                 << 0,    // the roll/pitch moment was scaled down to fit the rotors
  kQuadrotorYawSaturated = 1u << 1,       // yaw gave way to roll and pitch
  kQuadrotorCollectiveShifted = 1u << 2,  // the collective gave way to the moments
  kQuadrotorRollIntegratorFrozen = 1u << 3,  // anti-windup held the axis's integral
  kQuadrotorPitchIntegratorFrozen = 1u << 4,
  kQuadrotorYawIntegratorFrozen = 1u << 5,
  kQuadrotorClimbIntegratorFrozen = 1u << 6,
  kQuadrotorOnGround = 1u << 7,  // a skid touched at the tick's start: integrators held at zero
  kQuadrotorAngleMode = 1u << 8,
};

// What the pilot demands in one tick, validated (see QuadrotorDemandFromControls).
struct QuadrotorDemand {
  control::StickInput stick;  // roll, pitch (+ pull), yaw (+ right pedal) -1..1; throttle 0..1
  control::ControlMode mode = control::ControlMode::kNormal;
};

// Acro shaping: 220 deg/s of roll and pitch, 120 deg/s of yaw (the README's 200-400
// deg/s for small quads, at its low end for a 1.5 kg trainer; less for yaw, whose
// authority is a fifth of roll's), the F-16's 3 % dead zone and 0.3 expo.
control::StickShaping QuadrotorAcroShaping();
// Angle mode: 35 deg of roll and pitch at full stick (PX4's MPC_MAN_TILT_MAX default)
// in max_rate_radps.x/y, read as angles; 90 deg/s of yaw rate in z.
control::StickShaping QuadrotorAngleShaping();

// Rate-loop gains: Kp = 2 zeta wn, Ki = wn^2, zeta 0.9, wn 12 rad/s in roll and pitch
// and 6 in yaw. The motor's lag (12.5 ms up, 25 ms down) is the unmodelled dynamics:
// with L(s) = (Kp s + Ki) / (s^2 (tau s + 1)) the crossover is near 22 rad/s and the
// phase margin 44 deg with the slow 25 ms (58 deg with 12.5 ms). Reference time
// constants 50 ms (roll, pitch) and 100 ms (yaw): a full-stick roll command's
// feed-forward acceleration (3.8 / 0.05 = 77 rad/s^2) stays within the roll authority
// at hover (about 95 rad/s^2).
control::RateLoopGains QuadrotorRateLoopGains();

// Validates a station's controls into a demand (control::ValidateStick: NaN and values
// beyond the clamp margin rejected, values just outside clamped). Brakes and buttons
// mean nothing to a quadrotor. Fails naming the field ("stick.pitch", "mode").
std::expected<QuadrotorDemand, Fault> QuadrotorDemandFromControls(
    const QuadrotorModel& model, const control::PilotControls& controls, control::ControlMode mode);

// The allocation: the wrench wanted (collective thrust T, moments L, M, N about the
// c.g.) into four rotor thrusts within 0..kF w_max^2, with this priority when they do
// not fit: roll and pitch first (scaled together, keeping the moment's direction, only
// if they alone exceed the rotors' range), then yaw (scaled down until it fits), then
// the collective (shifted up or down so the moments fit). On the ground
// (`collective_may_rise` false) the collective is not raised for the moments: they are
// scaled down instead, so an idle quadrotor does not lift itself to level.
struct QuadrotorAllocation {
  std::array<double, kRotorCount> thrust_n{};
  math::Vec4 achieved = math::Vec4::Zero();  // (T, L, M, N) of those thrusts
  std::uint64_t flags = 0;                   // QuadrotorControlFlag saturation bits
};
QuadrotorAllocation AllocateQuadrotor(const QuadrotorModel& model, const math::Vec4& wanted,
                                      bool collective_may_rise);

// Resets the controls' memory where the vehicle is (a freeze or a release): the rate
// loop's reference to the present body rates, its integral and the climb integral to
// zero.
void HoldQuadrotor(const QuadrotorModel& model, QuadrotorState& state);

// One closed-loop tick: the stick to a body-rate demand (acro, or angle mode's attitude
// loop), the rate loop and the allocation with anti-windup, the airframe's RK4 step
// (1 ms) in `environment`, then the loops' memory advances. A rejected demand, state or
// environment, or a non-finite result, leaves the state untouched and returns the fault.
std::expected<void, Fault> TickQuadrotor(const QuadrotorModel& model, const QuadrotorDemand& demand,
                                         const environment::Environment& environment,
                                         QuadrotorState& state);

// A steady condition to start in.
struct QuadrotorTrimRequest {
  bool on_ground = false;  // at rest on its skids at (north, east), rotors stopped
  double north_m = 0.0, east_m = 0.0;
  double altitude_m = 0.0;  // in the air: of the c.g. above sea level
  double heading_rad = 0.0;
  double airspeed_mps = 0.0;  // in the air: level flight (0: hover)
  double flight_path_angle_rad = 0.0;
  math::Vec3 wind_ned_mps = math::Vec3::Zero();  // the state moves with the air
};
struct QuadrotorTrim {
  QuadrotorState state;
  double throttle =
      0.0;  // the acro throttle that holds it (angle mode: within its dead band up to cruise)
};
// In the air: wings-level flight at the airspeed, the pitch that balances the rotors'
// drag, the collective and the rotor speeds that hold it (hover at airspeed 0). Fails
// for an airspeed outside 0..max, a flight path beyond +-30 deg, non-finite values, a
// trim beyond the rotors, or skids below the terrain.
std::expected<QuadrotorTrim, Error> TrimQuadrotor(const QuadrotorModel& model,
                                                  const QuadrotorTrimRequest& request,
                                                  const environment::Terrain& terrain);

// The highest airspeed a trim is asked for (m/s): the pitch it needs (about 30 deg)
// stays within angle mode's 35 deg.
inline constexpr double kQuadrotorMaxTrimAirspeedMps = 16.0;

}  // namespace sortie::aircraft

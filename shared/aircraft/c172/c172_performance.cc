#include "shared/aircraft/c172/c172_performance.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "shared/aircraft/c172/c172_flight_control.h"
#include "shared/aircraft/c172/c172_gear.h"
#include "shared/aircraft/c172/c172_step.h"
#include "shared/aircraft/c172/c172_trim.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/rk4.h"
#include "shared/environment/environment.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

using units::kMetresPerSecondPerKnot;

constexpr double kDt = dynamics::kStepSeconds;

// The true airspeed at which the airspeed indicator (no position error) reads `cas`.
double TrueFromCalibrated(double altitude_m, double cas) {
  const atmosphere::AirData air = atmosphere::UsStandard1976(altitude_m, 0.0);
  double lo = 0.5 * cas, hi = 2.0 * cas + 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (C172CalibratedAirspeed(air, mid) < cas ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Clamp(double x, double lo, double hi) { return std::clamp(x, lo, hi); }

// Air-relative airspeed, height rate and pitch rate of a state in still air.
struct Flight {
  double airspeed = 0.0;
  double altitude = 0.0;
  double climb_rate = 0.0;
};
Flight FlightOf(const C172State& s) {
  const math::Vec3 v_ned = dynamics::NedFromBody(s.body) * s.body.velocity_body_mps;
  return {s.body.velocity_body_mps.norm(), -s.body.position_ned_m.z(), -v_ned.z()};
}

}  // namespace

std::expected<C172StallResult, Error> C172StallSpeed(const C172Model& model,
                                                     std::uint32_t flap_detent, double altitude_m) {
  // The ground well below, so neither ground effect nor the gear can act.
  const auto terrain = environment::Terrain::Flat(std::min(altitude_m, 0.0) - 400.0);
  if (!terrain) return std::unexpected(terrain.error());
  const environment::Environment env{&*terrain, math::Vec3::Zero()};
  // Entry: level at 1.25 times the 1 g stall estimate of the attached lift's peak.
  const C172AeroTables& t = model.data.tables;
  double peak = 0.0;
  for (const auto& row : t.cl_wbh.values) peak = std::max(peak, row[0]);
  const double lift = peak + t.cl_flap.At(10.0 * flap_detent);
  const atmosphere::AirData air = atmosphere::UsStandard1976(altitude_m, 0.0);
  const double stall_estimate =
      std::sqrt(2.0 * model.weight_n / (air.density_kg_m3 * model.wing_area_m2 * lift));
  C172TrimRequest request;
  request.altitude_m = altitude_m;
  request.flap_detent = flap_detent;
  request.airspeed_mps = 1.25 * stall_estimate;
  const auto trim = TrimC172(model, request, *terrain);
  if (!trim) return std::unexpected(trim.error().WithContext("stall entry"));

  // The pilot: elevator on altitude (PID with pitch damping, in stick units per metre
  // and per m/s), throttle on an airspeed falling at 1 kt/s (PI). Both gains were
  // chosen so altitude stays within a metre or two until the wing stops lifting.
  constexpr double kDeceleration = 1.0 * kMetresPerSecondPerKnot;  // per second
  constexpr double kAltitudeP = 0.02, kAltitudeI = 0.01, kClimbRateD = 0.06, kPitchRateD = 0.3;
  constexpr double kSpeedP = 0.15, kSpeedI = 0.05;
  C172State state = trim->state;
  C172Demand demand = trim->demand;
  const double v0 = trim->airspeed_mps, h0 = altitude_m;
  double elevator_integral = 0.0, throttle_integral = 0.0;
  C172StallResult result;
  result.calibrated_airspeed_mps = 1e9;
  std::optional<C172State> at_minimum;
  constexpr int kMaxTicks = 120000;
  for (int k = 0; k < kMaxTicks; ++k) {
    const double time = k * kDt;
    const Flight f = FlightOf(state);
    const double speed_error = (v0 - kDeceleration * time) - f.airspeed;
    const double throttle = trim->controls.throttle + kSpeedP * speed_error + throttle_integral;
    if (throttle > 0.0 && throttle < 1.0) throttle_integral += kSpeedI * speed_error * kDt;
    demand.stick.throttle = Clamp(throttle, 0.0, 1.0);
    const double altitude_error = h0 - f.altitude;
    const double pitch = kAltitudeP * altitude_error - kClimbRateD * f.climb_rate -
                         kPitchRateD * state.body.omega_body_radps.y() + elevator_integral;
    if (pitch > -1.0 && pitch < 1.0) elevator_integral += kAltitudeI * altitude_error * kDt;
    demand.stick.pitch = Clamp(pitch, -1.0, 1.0);
    if (auto ticked = TickC172(model, demand, env, state); !ticked)
      return std::unexpected(Error{"stall run faulted: " + Describe(ticked.error())});
    const double cas = C172CalibratedAirspeed(
        atmosphere::UsStandard1976(-state.body.position_ned_m.z(), 0.0), FlightOf(state).airspeed);
    if (cas < result.calibrated_airspeed_mps) {
      result.calibrated_airspeed_mps = cas;
      result.seconds = (k + 1) * kDt;
      at_minimum = state;
    }
    if (state.stall_branch == 1.0) {
      result.broke = true;
      break;
    }
    if (FlightOf(state).altitude < h0 - 150.0) break;  // a spin or a dive: the minimum is past
  }
  if (!at_minimum) return std::unexpected(Error{"stall run: no minimum speed"});
  const C172Evaluation e = EvaluateC172(model, *at_minimum, env);
  result.true_airspeed_mps = e.air.airspeed_mps;
  result.alpha_rad = e.air.alpha_rad;
  result.elevator_rad = at_minimum->surface_rad.x();
  result.thrust_n = e.propeller.thrust_n;
  result.altitude_loss_m = h0 - FlightOf(*at_minimum).altitude;
  return result;
}

std::expected<C172ClimbResult, Error> C172BestRateOfClimb(const C172Model& model, double altitude_m,
                                                          std::uint32_t flap_detent) {
  const auto terrain = environment::Terrain::Flat(std::min(altitude_m, 0.0) - 400.0);
  if (!terrain) return std::unexpected(terrain.error());
  struct Sample {
    double rate = -1e9, tas = 0.0, rpm = 0.0;
  };
  const auto climb = [&](double cas) -> Sample {
    C172TrimRequest request;
    request.kind = C172TrimKind::kSteadyClimb;
    request.altitude_m = altitude_m;
    request.flap_detent = flap_detent;
    request.throttle = 1.0;
    request.airspeed_mps = TrueFromCalibrated(altitude_m, cas);
    const auto trim = TrimC172(model, request, *terrain);
    if (!trim) return {};
    return {trim->airspeed_mps * std::sin(trim->flight_path_angle_rad), trim->airspeed_mps,
            trim->propeller_speed_radps};
  };
  double best_cas = 0.0;
  Sample best;
  for (double kt = 55.0; kt <= 110.0; kt += 1.0) {
    const Sample s = climb(kt * kMetresPerSecondPerKnot);
    if (s.rate > best.rate) {
      best = s;
      best_cas = kt * kMetresPerSecondPerKnot;
    }
  }
  if (best.rate < -1e8)
    return std::unexpected(Error{"no climb trim at full throttle between 55 and 110 kt"});
  // Golden-section search within a knot either side of the best sample.
  double lo = best_cas - kMetresPerSecondPerKnot, hi = best_cas + kMetresPerSecondPerKnot;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  Sample fa = climb(a), fb = climb(b);
  for (int i = 0; i < 30; ++i) {
    if (fa.rate > fb.rate) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - ratio * (hi - lo);
      fa = climb(a);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + ratio * (hi - lo);
      fb = climb(b);
    }
  }
  const double cas = 0.5 * (lo + hi);
  const Sample s = climb(cas);
  C172ClimbResult r;
  r.best_rate_calibrated_airspeed_mps = cas;
  r.best_rate_true_airspeed_mps = s.tas;
  r.rate_of_climb_mps = s.rate;
  r.propeller_speed_radps = s.rpm;
  return r;
}

std::expected<C172CruiseResult, Error> C172CruiseSpeed(const C172Model& model,
                                                       double power_fraction, double altitude_m) {
  const auto terrain = environment::Terrain::Flat(std::min(altitude_m, 0.0) - 400.0);
  if (!terrain) return std::unexpected(terrain.error());
  C172TrimRequest request;
  request.kind = C172TrimKind::kLevelPower;
  request.altitude_m = altitude_m;
  request.power_fraction = power_fraction;
  request.allow_beyond_full_throttle = true;
  const auto at_power = TrimC172(model, request, *terrain);
  if (!at_power) return std::unexpected(at_power.error());
  C172TrimRequest full = request;
  full.power_fraction = -1.0;
  full.throttle = 1.0;
  full.allow_beyond_full_throttle = false;
  const auto at_full = TrimC172(model, full, *terrain);
  if (!at_full) return std::unexpected(at_full.error());
  C172CruiseResult r;
  r.true_airspeed_mps = at_power->airspeed_mps;
  r.throttle = at_power->controls.throttle;
  r.propeller_speed_radps = at_power->propeller_speed_radps;
  r.beyond_full_throttle = r.throttle > 1.0;
  r.full_throttle_true_airspeed_mps = at_full->airspeed_mps;
  r.full_throttle_power_fraction = at_full->engine_power_w / model.engine.rated_power_w;
  return r;
}

std::expected<C172TakeoffResult, Error> C172TakeoffRoll(const C172Model& model,
                                                        std::uint32_t flap_detent,
                                                        double elevation_m, double rotation_cas) {
  environment::Runway runway{"36", 0.0, 0.0, elevation_m, 0.0, 3000.0, 30.0};
  const auto terrain = environment::Terrain::Flat(elevation_m, {runway});
  if (!terrain) return std::unexpected(terrain.error());
  const environment::Environment env{&*terrain, math::Vec3::Zero()};
  C172TrimRequest request;
  request.kind = C172TrimKind::kGroundStart;
  request.north_m = 20.0;
  request.flap_detent = flap_detent;
  const auto start = TrimC172(model, request, *terrain);
  if (!start) return std::unexpected(start.error());
  C172State state = start->state;
  C172Demand demand = start->demand;
  demand.stick.throttle = 1.0;

  // Full throttle against the brakes until the engine stops gaining rpm (100 ms apart).
  constexpr int kMaxSpoolTicks = 10000;
  double previous_rpm = state.propeller_speed_radps;
  for (int k = 1; k <= kMaxSpoolTicks; ++k) {
    if (auto ticked = TickC172(model, demand, env, state); !ticked)
      return std::unexpected(Error{"take-off run faulted: " + Describe(ticked.error())});
    if (k % 100 == 0) {
      if (std::fabs(state.propeller_speed_radps - previous_rpm) < 0.01) break;
      previous_rpm = state.propeller_speed_radps;
    }
  }

  // The run: pedals on heading, wings held level with the ailerons, elevator neutral
  // until the rotation speed, then a pitch-attitude hold (PI with rate damping) at
  // 10 deg: "slightly tail low", 3 deg short of the tail meeting the runway.
  constexpr double kHeadingP = 3.0, kYawRateD = 1.0;  // pedal per rad, per rad/s
  constexpr double kRollP = 2.0, kRollRateD = 0.5;    // stick per rad, per rad/s
  constexpr double kPitchP = 6.0, kPitchI = 4.0,
                   kPitchRateD = 1.0;  // stick per rad, per rad s, per rad/s
  const double rotation_pitch = units::DegToRad(10.0);
  double pitch_integral = 0.0;
  demand.brake_left = demand.brake_right = 0.0;
  const math::Vec3 released_at = state.body.position_ned_m;
  bool rotating = false;
  C172TakeoffResult result;
  constexpr int kMaxRunTicks = 90000;
  for (int k = 1; k <= kMaxRunTicks; ++k) {
    const math::EulerZyx euler = math::EulerFromQuat(state.body.q_ned_from_body);
    const math::Vec3& w = state.body.omega_body_radps;
    demand.stick.yaw = Clamp(kHeadingP * -euler.yaw_rad - kYawRateD * w.z(), -1.0, 1.0);
    demand.stick.roll = Clamp(-kRollP * euler.roll_rad - kRollRateD * w.x(), -1.0, 1.0);
    const double cas =
        C172CalibratedAirspeed(atmosphere::UsStandard1976(-state.body.position_ned_m.z(), 0.0),
                               state.body.velocity_body_mps.norm());
    if (cas >= rotation_cas) rotating = true;
    if (rotating) {
      const double error = rotation_pitch - euler.pitch_rad;
      const double pitch = kPitchP * error + pitch_integral - kPitchRateD * w.y();
      if (pitch > -1.0 && pitch < 1.0) pitch_integral += kPitchI * error * kDt;
      demand.stick.pitch = Clamp(pitch, -1.0, 1.0);
    }
    if (auto ticked = TickC172(model, demand, env, state); !ticked)
      return std::unexpected(Error{"take-off run faulted: " + Describe(ticked.error())});
    if (const auto crash = CheckC172Crash(model, state, env))
      return std::unexpected(
          Error{std::string("take-off run crashed: ") + ToString(crash->reason)});
    if (state.gear_compression_m.maxCoeff() == 0.0) {
      const math::Vec3 d = state.body.position_ned_m - released_at;
      result.ground_roll_m = std::hypot(d.x(), d.y());
      result.lateral_deviation_m = d.y();
      result.seconds = k * kDt;
      result.lift_off_calibrated_airspeed_mps =
          C172CalibratedAirspeed(atmosphere::UsStandard1976(-state.body.position_ned_m.z(), 0.0),
                                 state.body.velocity_body_mps.norm());
      return result;
    }
  }
  return std::unexpected(Error{"take-off run: no lift-off within 90 s"});
}

}  // namespace sortie::aircraft

#include "shared/aircraft/c172/c172_trim.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "shared/aircraft/c172/c172_engine.h"
#include "shared/aircraft/c172/c172_step.h"
#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/flight_path.h"
#include "shared/math/bisect.h"
#include "shared/math/newton.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

using units::DegToRad;
using units::RadToDeg;
using Vec8 = Eigen::Matrix<double, 8, 1>;
using Vec3x = Eigen::Matrix<double, 3, 1>;

// The free variables of a flight trim; each kind fixes one of the last three.
struct Point {
  double alpha = 0.0, roll = 0.0;
  double elevator = 0.0, aileron = 0.0, rudder = 0.0;
  double throttle = 0.0, propeller = 0.0;
  double airspeed = 0.0, gamma = 0.0;  // one of them is free, the other fixed
};

struct Problem {
  const C172Model& model;
  const C172TrimRequest& request;
  C172Ground ground;
  bool gamma_free = false;  // the eighth unknown: the flight-path angle, else the airspeed
};

Vec8 ToVector(const Problem& pr, const Point& p) {
  Vec8 v;
  v << p.alpha, p.roll, p.elevator, p.aileron, p.rudder, p.throttle, p.propeller,
      pr.gamma_free ? p.gamma : p.airspeed;
  return v;
}
Point FromVector(const Problem& pr, const Vec8& v, Point fixed) {
  fixed.alpha = v[0];
  fixed.roll = v[1];
  fixed.elevator = v[2];
  fixed.aileron = v[3];
  fixed.rudder = v[4];
  fixed.throttle = v[5];
  fixed.propeller = v[6];
  (pr.gamma_free ? fixed.gamma : fixed.airspeed) = v[7];
  return fixed;
}

C172Controls ControlsAt(const Point& p) {
  C172Controls u;
  u.throttle = p.throttle;
  u.elevator_rad = p.elevator;
  u.aileron_rad = p.aileron;
  u.rudder_rad = p.rudder;
  return u;
}

// Pitch for straight flight at zero sideslip: sin(gamma) = cos(alpha) sin(theta) -
// cos(phi) sin(alpha) cos(theta), solved for theta.
double PitchFor(double alpha, double roll, double gamma) {
  const double a = std::cos(alpha), b = std::cos(roll) * std::sin(alpha);
  return std::atan2(b, a) + std::asin(std::clamp(std::sin(gamma) / std::hypot(a, b), -1.0, 1.0));
}

C172State Compose(const Problem& pr, const Point& p) {
  const C172Model& model = pr.model;
  C172State s;
  s.body.position_ned_m = math::Vec3(pr.request.north_m, pr.request.east_m, -pr.request.altitude_m);
  s.body.velocity_body_mps = p.airspeed * math::Vec3(std::cos(p.alpha), 0.0, std::sin(p.alpha));
  s.body.q_ned_from_body =
      math::QuatFromEuler({p.roll, PitchFor(p.alpha, p.roll, p.gamma), pr.request.heading_rad});
  s.propeller_speed_radps = p.propeller;
  s.alpha_lag_rad = p.alpha;  // no alpha-dot
  s.flap_detent = pr.request.flap_detent;
  s.flap_rad = pr.request.flap_detent * model.flap_detent_rad;
  s.pitch_trim = C172TrimForElevator(model, p.elevator);
  return s;
}

C172Evaluation Evaluate(const Problem& pr, const C172State& s, const C172Controls& u) {
  const C172StepInputs in = PrepareC172Step(pr.model, u, s, pr.ground, math::Vec3::Zero());
  return EvaluateC172(pr.model, C172AirframeState{s.body, s.propeller_speed_radps, s.alpha_lag_rad},
                      in);
}

// [V', alpha', beta', p', q', r', propeller'] at a point.
std::array<double, 7> Residuals(const Problem& pr, const Point& p) {
  const C172State s = Compose(pr, p);
  const C172Evaluation e = Evaluate(pr, s, ControlsAt(p));
  const dynamics::AirAngleRates r =
      dynamics::AirAngleRatesOf(s.body.velocity_body_mps, e.rate.body.velocity_body_mps2);
  const math::Vec3& w = e.rate.body.omega_body_radps2;
  return {r.airspeed_mps2,
          r.alpha_radps,
          r.beta_radps,
          w.x(),
          w.y(),
          w.z(),
          e.rate.propeller_acceleration_radps2};
}

// The propeller speed at which engine and propeller torques balance.
double BalancedPropeller(const C172Model& model, double throttle, double axial_mps,
                         const atmosphere::AirData& air) {
  double lo = 1.0, hi = 3.0 * model.engine.rated_speed_radps;
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double net =
        C172Engine(model.engine, throttle, mid, air.static_pressure_pa, air.temperature_k)
            .torque_nm -
        C172Propeller(model, mid, axial_mps, air.density_kg_m3, air.speed_of_sound_mps).torque_nm;
    (net > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::optional<double> Bisect(const auto& f, double lo, double hi) {
  return math::Bisect(f, lo, hi, 80, 1e-13);
}

std::string Describe(const C172Model& model, const C172TrimRequest& req, double airspeed) {
  char text[200];
  std::snprintf(text, sizeof text, "at %.1f kt true (%.2f m/s), %.0f m, flaps %u deg",
                airspeed / units::kMetresPerSecondPerKnot, airspeed, req.altitude_m,
                static_cast<unsigned>(RadToDeg(req.flap_detent * model.flap_detent_rad) + 0.5));
  return text;
}

std::unexpected<Error> Fail(const C172Model& model, const C172TrimRequest& req, double airspeed,
                            const std::string& why) {
  return std::unexpected(Error{"no trim " + Describe(model, req, airspeed) + ": " + why});
}

// The attached lift coefficient's peak with the flaps (and ground effect) of the request.
double MaxLift(const Problem& pr, double height_over_span) {
  const C172AeroTables& t = pr.model.data.tables;
  double peak = t.cl_wbh.values[0][0];
  for (const auto& row : t.cl_wbh.values) peak = std::max(peak, row[0]);
  const double flap_deg = pr.request.flap_detent * 10.0;
  return t.k_cl_ground.At(height_over_span) * (peak + t.cl_flap.At(flap_deg));
}

// A first guess for straight flight at one airspeed: alpha from the lift the weight
// needs (the attached branch inverted), then the elevator that balances the pitching
// moment and the throttle that holds the airspeed, twice over since each moves the
// other. Fails naming why there is no equilibrium.
std::expected<Point, Error> StraightGuess(const Problem& pr, double airspeed, double gamma) {
  const C172Model& model = pr.model;
  const C172TrimRequest& req = pr.request;
  const atmosphere::AirData air = atmosphere::UsStandard1976(req.altitude_m, airspeed);
  const C172AeroTables& t = model.data.tables;
  // Ground effect at the trim's height (the wing's, at the level attitude).
  double height_over_span = 10.0;
  if (pr.ground.near)
    height_over_span =
        std::max(req.altitude_m - model.aero_ref_body_m.z() - pr.ground.wing_terrain_height_m,
                 0.0) /
        model.span_m;
  const double lift_needed =
      model.weight_n * std::cos(gamma) / (air.dynamic_pressure_pa * model.wing_area_m2);
  const double max_lift = MaxLift(pr, height_over_span);
  if (lift_needed > max_lift) {
    const double stall = airspeed * std::sqrt(lift_needed / max_lift);
    char why[120];
    std::snprintf(
        why, sizeof why,
        "below the stall speed (needs CL %.3f, the wing gives %.3f: stall near %.1f kt true)",
        lift_needed, max_lift, stall / units::kMetresPerSecondPerKnot);
    return Fail(model, req, airspeed, why);
  }
  const double wing_lift =
      lift_needed / t.k_cl_ground.At(height_over_span) - t.cl_flap.At(req.flap_detent * 10.0);
  // Invert the attached branch up to its peak.
  double alpha = t.cl_wbh.rows.x.front();
  for (int i = 0; i + 1 < static_cast<int>(t.cl_wbh.rows.x.size()); ++i) {
    const double y0 = t.cl_wbh.values[i][0], y1 = t.cl_wbh.values[i + 1][0];
    if (y1 <= y0) break;  // past the peak
    alpha = t.cl_wbh.rows.x[i + 1];
    if (wing_lift <= y1) {
      alpha = t.cl_wbh.rows.x[i] +
              (wing_lift - y0) / (y1 - y0) * (t.cl_wbh.rows.x[i + 1] - t.cl_wbh.rows.x[i]);
      break;
    }
  }
  Point p;
  p.alpha = alpha;
  p.airspeed = airspeed;
  p.gamma = gamma;
  p.throttle = 0.5;
  const double axial = airspeed * std::cos(alpha);
  for (int round = 0; round < 2; ++round) {
    p.propeller = BalancedPropeller(model, p.throttle, axial, air);
    const auto pitch = [&](double elevator) {
      Point q = p;
      q.elevator = elevator;
      return Residuals(pr, q)[4];
    };
    const auto elevator = Bisect(pitch, model.elevator_min_rad, model.elevator_max_rad);
    if (!elevator)
      return Fail(model, req, airspeed,
                  "beyond the elevator's travel (no elevator balances the pitching moment)");
    p.elevator = *elevator;
    const auto speed_rate = [&](double throttle) {
      Point q = p;
      q.throttle = throttle;
      q.propeller = BalancedPropeller(model, throttle, axial, air);
      return Residuals(pr, q)[0];
    };
    const double at_full = speed_rate(1.0), at_idle = speed_rate(0.0);
    if (at_full < 0.0)
      return Fail(model, req, airspeed,
                  "beyond the available power (full throttle cannot hold the airspeed)");
    if (at_idle > 0.0)
      return Fail(model, req, airspeed,
                  "a descent too steep for idle power (the aircraft accelerates even at idle)");
    p.throttle = *Bisect(speed_rate, 0.0, 1.0);
    p.propeller = BalancedPropeller(model, p.throttle, axial, air);
  }
  return p;
}

enum class Constraint { kAirspeed, kThrottle, kPower };

// The full trim from a guess: 8 unknowns, the 7 derivatives and one constraint.
std::expected<Point, Error> Solve(const Problem& pr, Point guess, Constraint constraint,
                                  double target, int& iterations) {
  const C172Model& model = pr.model;
  const auto f = [&](const Vec8& x) {
    const Point p = FromVector(pr, x, guess);
    const auto r = Residuals(pr, p);
    double c = 0.0;
    switch (constraint) {
      case Constraint::kAirspeed:
        c = p.airspeed - target;
        break;
      case Constraint::kThrottle:
        c = p.throttle - target;
        break;
      case Constraint::kPower: {
        const atmosphere::AirData air =
            atmosphere::UsStandard1976(pr.request.altitude_m, p.airspeed);
        const double power = C172Engine(model.engine, p.throttle, p.propeller,
                                        air.static_pressure_pa, air.temperature_k)
                                 .power_w;
        c = power / model.engine.rated_power_w - target;
        break;
      }
    }
    Vec8 out;
    out << r[0], r[1], r[2], r[3], r[4], r[5], r[6], c;
    return out;
  };
  math::NewtonOptions options;
  options.tolerance = 1e-10;
  const auto solved = math::SolveNewton<8>(f, ToVector(pr, guess), options);
  iterations += solved.iterations;
  if (!solved.converged)
    return Fail(model, pr.request, guess.airspeed, "the solution did not converge");
  return FromVector(pr, solved.x, guess);
}

std::expected<void, Error> CheckSolution(const Problem& pr, const Point& p) {
  const C172Model& model = pr.model;
  if (p.throttle > 1.0 && !pr.request.allow_beyond_full_throttle)
    return Fail(model, pr.request, p.airspeed,
                "beyond the available power (needs throttle " + std::to_string(p.throttle) + ")");
  if (p.throttle < 0.0)
    return Fail(model, pr.request, p.airspeed, "a descent too steep for idle power");
  if (p.elevator < model.elevator_min_rad || p.elevator > model.elevator_max_rad)
    return Fail(
        model, pr.request, p.airspeed,
        "beyond the elevator's travel (needs " + std::to_string(RadToDeg(p.elevator)) + " deg)");
  if (p.aileron < model.aileron_min_rad || p.aileron > model.aileron_max_rad ||
      std::fabs(p.rudder) > model.rudder_max_rad)
    return Fail(model, pr.request, p.airspeed, "beyond the aileron's or rudder's travel");
  // The front side of the lift curve only: past its peak the "trim" would be stalled.
  const C172AeroTables& t = model.data.tables;
  int peak = 0;
  for (int i = 0; i < static_cast<int>(t.cl_wbh.values.size()); ++i)
    if (t.cl_wbh.values[i][0] > t.cl_wbh.values[peak][0]) peak = i;
  if (p.alpha > t.cl_wbh.rows.x[peak])
    return Fail(model, pr.request, p.airspeed,
                "below the stall speed (alpha beyond the lift peak)");
  return {};
}

C172Trim Finish(const Problem& pr, const Point& p, int iterations) {
  const C172Model& model = pr.model;
  C172Trim trim;
  trim.controls = ControlsAt(p);
  trim.state = Compose(pr, p);
  C172State& s = trim.state;
  const C172Evaluation e = Evaluate(pr, s, trim.controls);
  s.surface_rad = math::Vec3(p.elevator, p.aileron, p.rudder);
  s.throttle = p.throttle;
  trim.demand.stick.throttle = p.throttle;
  trim.demand.stick.pitch = 0.0;  // the trim holds the elevator
  trim.demand.stick.roll =
      p.aileron > 0.0 ? p.aileron / model.aileron_max_rad : p.aileron / -model.aileron_min_rad;
  trim.demand.stick.yaw = -p.rudder / model.rudder_max_rad;
  s.nose_steer_rad = trim.demand.stick.yaw * model.nose_steer_max_rad;
  trim.controls.nose_steer_rad = s.nose_steer_rad;
  trim.airspeed_mps = p.airspeed;
  trim.calibrated_airspeed_mps = C172CalibratedAirspeed(e.air_data, p.airspeed);
  trim.alpha_rad = p.alpha;
  trim.roll_rad = p.roll;
  trim.pitch_rad = PitchFor(p.alpha, p.roll, p.gamma);
  trim.flight_path_angle_rad = p.gamma;
  trim.engine_power_w = e.engine.power_w;
  trim.propeller_speed_radps = p.propeller;
  trim.residuals = Residuals(pr, p);
  trim.iterations = iterations;
  return trim;
}

std::expected<C172Trim, Error> TrimStraight(const Problem& pr) {
  int iterations = 0;
  auto guess = StraightGuess(pr, pr.request.airspeed_mps, pr.request.flight_path_angle_rad);
  if (!guess) return std::unexpected(guess.error());
  auto point = Solve(pr, *guess, Constraint::kAirspeed, pr.request.airspeed_mps, iterations);
  if (!point) return std::unexpected(point.error());
  if (auto ok = CheckSolution(pr, *point); !ok) return std::unexpected(ok.error());
  return Finish(pr, *point, iterations);
}

// Straight flight at a given airspeed and throttle: from the level trim at that
// airspeed, free the flight-path angle and fix the throttle.
std::expected<C172Trim, Error> TrimSteadyClimb(const Problem& pr) {
  const C172Model& model = pr.model;
  int iterations = 0;
  // The level trim may itself need more than the throttle gives (then the aircraft
  // descends); its guess is still the place to start, so only a stall ends here.
  Point start;
  for (double gamma : {0.0, units::DegToRad(-3.0), units::DegToRad(3.0)}) {
    auto guess = StraightGuess(pr, pr.request.airspeed_mps, gamma);
    if (guess) {
      start = *guess;
      break;
    }
    if (guess.error().message.find("below the stall") != std::string::npos)
      return std::unexpected(guess.error());
    if (gamma > 0.0) return std::unexpected(guess.error());
  }
  start.throttle = pr.request.throttle;
  auto point = Solve(pr, start, Constraint::kThrottle, pr.request.throttle, iterations);
  if (!point) return std::unexpected(point.error());
  // The constraint holds the throttle to within rounding; a closed throttle (a glide)
  // must not read as "below idle" for a -1e-17.
  point->throttle = pr.request.throttle;
  if (std::fabs(point->gamma) > units::DegToRad(20.0))
    return Fail(model, pr.request, point->airspeed, "the flight-path angle is beyond +-20 deg");
  if (auto ok = CheckSolution(pr, *point); !ok) return std::unexpected(ok.error());
  return Finish(pr, *point, iterations);
}

std::expected<C172Trim, Error> TrimLevelPower(const Problem& pr) {
  const C172Model& model = pr.model;
  const C172TrimRequest& req = pr.request;
  const bool by_throttle = req.throttle >= 0.0;
  const double target = by_throttle ? req.throttle : req.power_fraction;
  // Scan down from beyond the C172's top speed for the fastest airspeed at which level
  // flight needs no more than the given throttle (power): the front side's solution.
  constexpr double kTopKnots = 160.0, kStepKnots = 4.0;
  int iterations = 0;
  // The throttle, or the fraction of the rated power, that a trimmed point needs.
  const auto needed_at = [&](const Point& p) {
    if (by_throttle) return p.throttle;
    const atmosphere::AirData air = atmosphere::UsStandard1976(req.altitude_m, p.airspeed);
    return C172Engine(model.engine, p.throttle, p.propeller, air.static_pressure_pa,
                      air.temperature_k)
               .power_w /
           model.engine.rated_power_w;
  };
  std::optional<Point> faster;  // the last scanned point that needed more than the target
  for (double kt = kTopKnots; kt >= 30.0; kt -= kStepKnots) {
    const double v = kt * units::kMetresPerSecondPerKnot;
    auto guess = StraightGuess(pr, v, 0.0);
    if (!guess) {
      // Beyond the available power: keep slowing down. Below the stall: no solution.
      if (guess.error().message.find("below the stall") != std::string::npos) break;
      continue;
    }
    auto point = Solve(pr, *guess, Constraint::kAirspeed, v, iterations);
    if (!point) continue;
    if (needed_at(*point) <= target) {
      if (!faster && kt == kTopKnots)
        return Fail(model, req, v,
                    "the throttle (power) holds level flight faster than the model's 160 kt range");
      auto solved = Solve(pr, *point, by_throttle ? Constraint::kThrottle : Constraint::kPower,
                          target, iterations);
      if (!solved) {
        // Newton on the throttle (power) can cycle where a kink lies at the solution: the
        // propeller's tip-Mach factors start at a breakpoint (0.85), which a cruise near
        // the red line at altitude reaches. Bisection on the airspeed up to the next
        // scanned speed, each an airspeed trim, does not mind a kink; a speed with no
        // airspeed trim (beyond the available power) counts as needing more.
        Point slow = *point;
        double fast_speed = faster ? faster->airspeed : v + kStepKnots * units::kMetresPerSecondPerKnot;
        for (int i = 0; i < 60 && fast_speed - slow.airspeed > 1e-9; ++i) {
          const double mid = 0.5 * (slow.airspeed + fast_speed);
          auto at_mid = Solve(pr, slow, Constraint::kAirspeed, mid, iterations);
          if (at_mid && needed_at(*at_mid) <= target)
            slow = *at_mid;
          else
            fast_speed = mid;
        }
        if (std::fabs(needed_at(slow) - target) < 1e-6) solved = slow;
      }
      if (!solved) return std::unexpected(solved.error());
      if (auto ok = CheckSolution(pr, *solved); !ok) return std::unexpected(ok.error());
      return Finish(pr, *solved, iterations);
    }
    faster = *point;
  }
  return std::unexpected(Error{
      std::string("no level flight at ") + (by_throttle ? "throttle " : "power fraction ") +
      std::to_string(target) + " above the stall speed at " + std::to_string(req.altitude_m) +
      " m: " + (faster ? "the power is too low to hold altitude" : "no straight trim exists")});
}

// --- Ground start.

std::expected<C172Trim, Error> TrimGroundStart(const C172Model& model, const C172TrimRequest& req,
                                               const environment::Terrain& terrain) {
  const environment::TerrainPoint spot = terrain.At(req.north_m, req.east_m);
  if (spot.surface == environment::Surface::kWater)
    return std::unexpected(Error{"no ground start at north " + std::to_string(req.north_m) +
                                 " m, east " + std::to_string(req.east_m) +
                                 " m: the spot is in water"});
  // The attitude that lays the aircraft on the local slope, as a first guess.
  // Body z (down) along the terrain's downward normal: in heading axes body z is
  // (cos(phi) sin(theta), -sin(phi), cos(phi) cos(theta)).
  const math::Mat3 heading = math::RotationFromEuler({0.0, 0.0, req.heading_rad});
  const math::Vec3 down = heading.transpose() * (-spot.normal_ned);
  const double pitch0 = std::atan2(down.x(), down.z());
  const double roll0 = std::asin(std::clamp(-down.y(), -1.0, 1.0));
  const double wheel_depth = model.wheel_body_m[kLeftMainWheel].z();
  const double height0 = spot.height_m + wheel_depth - 0.05;

  C172State base;
  base.flap_detent = req.flap_detent;
  base.flap_rad = req.flap_detent * model.flap_detent_rad;
  const atmosphere::AirData air = atmosphere::UsStandard1976(spot.height_m, 0.0);
  base.propeller_speed_radps = BalancedPropeller(model, 0.0, 0.0, air);
  C172Controls controls;
  controls.brake_left = controls.brake_right = 1.0;
  const auto compose = [&](const Vec3x& x) {
    C172State s = base;
    s.body.position_ned_m = math::Vec3(req.north_m, req.east_m, -x[0]);
    s.body.q_ned_from_body = math::QuatFromEuler({x[2], x[1], req.heading_rad});
    return s;
  };
  Vec3x x0(height0, pitch0, roll0);
  const C172Ground ground = SampleC172Ground(model, compose(x0).body, terrain);
  if (!ground.near)
    return std::unexpected(Error{"ground start: the terrain was not sampled (internal)"});
  for (const C172GroundPatch& patch : ground.wheels)
    if (patch.surface == environment::Surface::kWater)
      return std::unexpected(Error{"no ground start: a wheel would stand in water"});
  const auto residual = [&](const Vec3x& x) {
    const C172State s = compose(x);
    const C172StepInputs in = PrepareC172Step(model, controls, s, ground, math::Vec3::Zero());
    const C172Evaluation e = EvaluateC172(
        model, C172AirframeState{s.body, s.propeller_speed_radps, s.alpha_lag_rad}, in);
    const math::Vec3 accel_ned = dynamics::NedFromBody(s.body) * e.rate.body.velocity_body_mps2;
    return Vec3x(accel_ned.z(), e.rate.body.omega_body_radps2.x(),
                 e.rate.body.omega_body_radps2.y());
  };
  math::NewtonOptions options;
  options.tolerance = 1e-10;
  const auto solved = math::SolveNewton<3>(residual, x0, options);
  if (!solved.converged)
    return std::unexpected(Error{"no ground start: the static equilibrium did not converge"});

  C172Trim trim;
  trim.state = compose(solved.x);
  C172State& s = trim.state;
  s.throttle = 0.0;
  s.brake_left = s.brake_right = 1.0;
  const math::Mat3 r = dynamics::NedFromBody(s.body);
  for (int i = 0; i < kWheelCount; ++i) {
    const math::Vec3 at = s.body.position_ned_m + r * model.wheel_body_m[i];
    s.gear_compression_m[i] =
        std::max(0.0, -(at - ground.wheels[i].point_ned_m).dot(ground.wheels[i].normal_ned));
  }
  trim.controls = controls;
  trim.demand.brake_left = trim.demand.brake_right = 1.0;
  trim.pitch_rad = solved.x[1];
  trim.roll_rad = solved.x[2];
  trim.propeller_speed_radps = s.propeller_speed_radps;
  trim.engine_power_w = C172Engine(model.engine, 0.0, s.propeller_speed_radps,
                                   air.static_pressure_pa, air.temperature_k)
                            .power_w;
  trim.residuals = {solved.residual[0], solved.residual[1], solved.residual[2], 0.0, 0.0, 0.0, 0.0};
  trim.iterations = solved.iterations;
  return trim;
}

}  // namespace

std::expected<C172Trim, Error> TrimC172(const C172Model& model, const C172TrimRequest& req,
                                        const environment::Terrain& terrain) {
  if (!std::isfinite(req.north_m) || !std::isfinite(req.east_m) || !std::isfinite(req.heading_rad))
    return std::unexpected(Error{"trim position and heading must be finite"});
  if (req.flap_detent > 3)
    return std::unexpected(Error{"trim flap detent must be 0..3 (0, 10, 20, 30 deg)"});
  if (req.kind == C172TrimKind::kGroundStart) return TrimGroundStart(model, req, terrain);

  if (!std::isfinite(req.altitude_m) || req.altitude_m < -500.0 || req.altitude_m > 8000.0)
    return std::unexpected(Error{"trim altitude must be within -500..8000 m"});
  Problem pr{model, req, {}, false};
  // The ground under the trim point, for ground effect; the gear must be clear of it.
  C172State probe;
  probe.body.position_ned_m = math::Vec3(req.north_m, req.east_m, -req.altitude_m);
  probe.body.q_ned_from_body = math::QuatFromEuler({0.0, 0.0, req.heading_rad});
  pr.ground = SampleC172Ground(model, probe.body, terrain);
  if (pr.ground.near && req.altitude_m - pr.ground.cg_terrain_height_m < model.reach_m)
    return std::unexpected(Error{"trim altitude " + std::to_string(req.altitude_m) +
                                 " m is within " + std::to_string(model.reach_m) +
                                 " m of the terrain: the airframe would touch it"});

  if (req.kind == C172TrimKind::kStraight) {
    if (!std::isfinite(req.airspeed_mps) || req.airspeed_mps < 10.0 || req.airspeed_mps > 90.0)
      return std::unexpected(Error{"trim airspeed must be within 10..90 m/s"});
    if (!std::isfinite(req.flight_path_angle_rad) ||
        std::fabs(req.flight_path_angle_rad) > DegToRad(20.0))
      return std::unexpected(Error{"trim flight-path angle must be within +-20 deg"});
    return TrimStraight(pr);
  }
  if (req.kind == C172TrimKind::kSteadyClimb) {
    if (!std::isfinite(req.airspeed_mps) || req.airspeed_mps < 10.0 || req.airspeed_mps > 90.0)
      return std::unexpected(Error{"trim airspeed must be within 10..90 m/s"});
    if (!std::isfinite(req.throttle) || req.throttle < 0.0 || req.throttle > 1.0)
      return std::unexpected(Error{"a steady climb trim needs a throttle within 0..1"});
    pr.gamma_free = true;
    return TrimSteadyClimb(pr);
  }
  const bool throttle_given = req.throttle >= 0.0, power_given = req.power_fraction >= 0.0;
  if (throttle_given == power_given || !std::isfinite(req.throttle) ||
      !std::isfinite(req.power_fraction) || req.throttle > 1.0 || req.power_fraction > 1.0)
    return std::unexpected(
        Error{"a level power trim needs exactly one of throttle or power fraction, within 0..1"});
  return TrimLevelPower(pr);
}

}  // namespace sortie::aircraft

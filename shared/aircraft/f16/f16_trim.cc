#include "shared/aircraft/f16/f16_trim.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "shared/aircraft/f16/f16_engine.h"
#include "shared/aircraft/f16/f16_step.h"
#include "shared/math/bisect.h"
#include "shared/math/newton.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {

double F16RateOfClimbPitch(double alpha, double beta, double roll, double gamma) {
  const double a = std::cos(alpha) * std::cos(beta);
  const double b = std::sin(roll) * std::sin(beta) + std::cos(roll) * std::sin(alpha) * std::cos(beta);
  const double sg = std::sin(gamma);
  // atan2 keeps the quadrant where a^2 - sin^2(gamma) is not positive (never in a trim
  // of the accepted range, |gamma| <= 30 deg and |alpha| well below 60 deg).
  return std::atan2(a * b + sg * std::sqrt(a * a - sg * sg + b * b), a * a - sg * sg);
}

double F16CoordinatedTurnRoll(double turn_rate, double airspeed, double gravity, double alpha, double beta,
                              double gamma) {
  const double g = turn_rate * airspeed / gravity;
  const double ta = std::tan(alpha);
  const double sb = std::sin(beta), cb = std::cos(beta);
  const double a = 1.0 - g * ta * sb;
  const double b = std::sin(gamma) / cb;
  const double c = 1.0 + g * g * cb * cb;
  const double numerator = (a - b * b) + b * ta * std::sqrt(c * (1.0 - b * b) + g * g * sb * sb);
  const double denominator = a * a - b * b * (1.0 + c * ta * ta);
  return std::atan(g * cb / std::cos(alpha) * numerator / denominator);
}

namespace {

// The free variables of every trim kind; each kind solves a subset and fixes the rest
// (beta and the surfaces of the lateral axes stay zero where they are not solved).
struct TrimPoint {
  double alpha = 0.0, beta = 0.0, roll = 0.0;
  double elevator = 0.0, aileron = 0.0, rudder = 0.0, throttle = 0.0;
};

struct Composed {
  F16State state;
  F16Controls controls;
  double roll = 0.0, pitch = 0.0;
};

bool RollIsSolved(const F16TrimRequest& req) {
  return req.kind == F16TrimKind::kCoordinatedTurn && req.sideslip == F16TrimSideslip::kZero;
}

// The state and controls of a trim point, with the kind's kinematic constraints: the
// attitude and body rates follow from alpha, beta (and the bank where it is solved).
// Air-relative: no wind (it is added to the finished trim).
Composed Compose(const F16Model& model, const F16TrimRequest& req, const TrimPoint& p) {
  Composed c;
  const double v = req.airspeed_mps;
  c.state.body.velocity_body_mps =
      v * math::Vec3(std::cos(p.alpha) * std::cos(p.beta), std::sin(p.beta), std::sin(p.alpha) * std::cos(p.beta));
  math::Vec3 omega = math::Vec3::Zero();
  switch (req.kind) {
    case F16TrimKind::kStraight:
      // Wings level, zero sideslip: the rate-of-climb constraint is theta = alpha + gamma.
      c.pitch = p.alpha + req.flight_path_angle_rad;
      break;
    case F16TrimKind::kPullUp:
      // Wings level at gamma = 0: the rate-of-climb constraint gives theta = alpha for
      // any sideslip (tan(theta) = sin(alpha) cos(beta) / (cos(alpha) cos(beta))).
      c.pitch = p.alpha;
      omega.y() = req.pitch_rate_radps;
      break;
    case F16TrimKind::kCoordinatedTurn: {
      const double psi_dot = req.turn_rate_radps;
      c.roll = RollIsSolved(req) ? p.roll
                                 : F16CoordinatedTurnRoll(psi_dot, v, model.gravity_mps2, p.alpha, p.beta,
                                                          req.flight_path_angle_rad);
      c.pitch = F16RateOfClimbPitch(p.alpha, p.beta, c.roll, req.flight_path_angle_rad);
      // A steady turn: constant bank and pitch, heading rate psi_dot.
      omega = psi_dot * math::Vec3(-std::sin(c.pitch), std::sin(c.roll) * std::cos(c.pitch),
                                   std::cos(c.roll) * std::cos(c.pitch));
      break;
    }
  }
  c.state.body.q_ned_from_body = math::QuatFromEuler({c.roll, c.pitch, req.heading_rad});
  c.state.body.omega_body_radps = omega;
  c.state.body.position_ned_m = math::Vec3(0.0, 0.0, -req.altitude_m);
  c.state.power_percent = F16PowerCommandPercent(model.data.engine, p.throttle);
  c.controls = {p.throttle, p.elevator, p.aileron, p.rudder};
  return c;
}

// [VT', alpha', beta', p', q', r'] at a composed point.
std::array<double, 6> Residuals(const F16Model& model, const Composed& c) {
  const F16Evaluation e = EvaluateF16(model, c.state, c.controls);
  const dynamics::AirAngleRates r =
      dynamics::AirAngleRatesOf(c.state.body.velocity_body_mps, e.rate.body.velocity_body_mps2);
  const math::Vec3& w = e.rate.body.omega_body_radps2;
  return {r.airspeed_mps2, r.alpha_radps, r.beta_radps, w.x(), w.y(), w.z()};
}

// Bisection for the root of a function with f(lo) and f(hi) of opposite signs.
std::optional<double> Bisect(const auto& f, double lo, double hi) {
  return math::Bisect(f, lo, hi, 100, 1e-15);
}

double ThrottleCeiling(const F16Model& model, const F16TrimRequest& req) {
  // Unbounded: twice the travel is far beyond any trim the tables extrapolate to.
  return req.unbounded_throttle ? 2.0 * model.data.limits.throttle_max : model.data.limits.throttle_max;
}

// For straight flight at angle of attack alpha: the elevator that balances the
// pitching moment and the throttle that holds the airspeed, if both exist within limits.
std::optional<TrimPoint> BalanceAt(const F16Model& model, const F16TrimRequest& req, double alpha) {
  TrimPoint p;
  p.alpha = alpha;
  p.throttle = 0.5;
  // q' does not depend on the throttle (thrust acts through the c.g.).
  const auto pitch_acceleration = [&](double elevator) {
    TrimPoint t = p;
    t.elevator = elevator;
    return Residuals(model, Compose(model, req, t))[4];
  };
  const auto elevator = Bisect(pitch_acceleration, -model.elevator_max_rad, model.elevator_max_rad);
  if (!elevator) return std::nullopt;
  p.elevator = *elevator;
  const auto airspeed_rate = [&](double throttle) {
    TrimPoint t = p;
    t.throttle = throttle;
    return Residuals(model, Compose(model, req, t))[0];
  };
  const auto throttle = Bisect(airspeed_rate, model.data.limits.throttle_min, ThrottleCeiling(model, req));
  if (!throttle) return std::nullopt;
  p.throttle = *throttle;
  return p;
}

// The scan for the first guess of straight flight. It runs past the tables' 45 deg:
// like the reference, the model extrapolates there, and the reference's own slowest
// level trim (130 ft/s) lies at 45.6 deg. Beyond about 46 deg no elevator balances the
// pitching moment (Cm0 extrapolated), so the bound only has to be clear of that.
constexpr double kScanMinAlphaDeg = -10.0;
constexpr double kScanMaxAlphaDeg = 60.0;
constexpr double kScanStepDeg = 0.5;
// Where the balance ceases between two scan points the step is halved down to this,
// so a crossing just before the edge of the balanced region is not stepped over (at
// 130 ft/s the equilibrium is 0.1 deg from the edge, where the elevator reaches 25 deg).
constexpr double kScanMinStepDeg = 1e-4;

// A bracketed first guess for straight flight: scan alpha upward for the first sign
// change of alpha' among balanced points, then bisect. The first crossing is the
// front-side equilibrium; a second one at high alpha would be beyond the stall.
std::optional<TrimPoint> StraightGuess(const F16Model& model, const F16TrimRequest& req) {
  const auto alpha_rate = [&](double alpha) -> std::optional<double> {
    auto p = BalanceAt(model, req, alpha);
    if (!p) return std::nullopt;
    return Residuals(model, Compose(model, req, *p))[1];
  };
  const double hi = units::DegToRad(kScanMaxAlphaDeg);
  double step = units::DegToRad(kScanStepDeg);
  std::optional<double> previous_alpha, previous_rate;
  for (double alpha = units::DegToRad(kScanMinAlphaDeg); alpha <= hi + 1e-12;) {
    const auto rate = alpha_rate(alpha);
    if (!rate && previous_rate && step > units::DegToRad(kScanMinStepDeg)) {
      // The balance ends between the last balanced point and this one: look closer.
      step *= 0.5;
      alpha = *previous_alpha + step;
      continue;
    }
    if (rate && previous_rate && (*rate < 0.0) != (*previous_rate < 0.0)) {
      const auto root = Bisect([&](double a) { return alpha_rate(a).value_or(NAN); }, *previous_alpha, alpha);
      if (root) return BalanceAt(model, req, *root);
    }
    if (!rate) step = units::DegToRad(kScanStepDeg);  // past an edge: scan on at the full step
    previous_alpha = rate ? std::optional<double>(alpha) : std::nullopt;
    previous_rate = rate;
    alpha += step;
  }
  return std::nullopt;
}

std::string Describe(const F16TrimRequest& req) {
  char text[160];
  std::snprintf(text, sizeof text, "at %.1f m/s (%.1f ft/s), altitude %.0f m", req.airspeed_mps,
                units::MetresToFeet(req.airspeed_mps), req.altitude_m);
  return text;
}

F16Trim Finish(const F16Model& model, const F16TrimRequest& req, const TrimPoint& p, int iterations) {
  const Composed c = Compose(model, req, p);
  F16Trim trim;
  trim.state = c.state;
  trim.controls = c.controls;
  trim.alpha_rad = p.alpha;
  trim.beta_rad = p.beta;
  trim.roll_rad = c.roll;
  trim.pitch_rad = c.pitch;
  trim.residuals = Residuals(model, c);
  trim.power_rate_percent_per_s =
      F16PowerRatePercentPerS(model.data.engine, c.state.power_percent,
                              F16PowerCommandPercent(model.data.engine, p.throttle));
  trim.iterations = iterations;
  // A uniform wind moves the air, not the air-relative trim: the inertial velocity is
  // the air-relative one plus the wind.
  if (!req.wind_ned_mps.isZero(0.0))
    trim.state.body.velocity_body_mps +=
        dynamics::NedFromBody(trim.state.body).transpose() * req.wind_ned_mps;
  return trim;
}

std::expected<void, Error> CheckLimits(const F16Model& model, const F16TrimRequest& req,
                                       const TrimPoint& p) {
  const auto fail = [&](const std::string& what) {
    return std::unexpected(Error{"no trim " + Describe(req) + ": " + what});
  };
  const F16Limits& l = model.data.limits;
  if (!req.unbounded_throttle && (p.throttle < l.throttle_min || p.throttle > l.throttle_max))
    return fail("needs throttle " + std::to_string(p.throttle) + ", beyond 0..1");
  if (std::fabs(p.elevator) > model.elevator_max_rad)
    return fail("needs elevator " + std::to_string(units::RadToDeg(p.elevator)) + " deg");
  if (std::fabs(p.aileron) > model.aileron_max_rad)
    return fail("needs aileron " + std::to_string(units::RadToDeg(p.aileron)) + " deg");
  if (std::fabs(p.rudder) > model.rudder_max_rad)
    return fail("needs rudder " + std::to_string(units::RadToDeg(p.rudder)) + " deg");
  return {};
}

using Vec3x = Eigen::Matrix<double, 3, 1>;
using Vec6x = Eigen::Matrix<double, 6, 1>;

// Newton on the longitudinal axes (VT', alpha', q') over alpha, elevator, throttle.
std::optional<TrimPoint> SolveLongitudinal(const F16Model& model, const F16TrimRequest& r, TrimPoint start,
                                           int& iterations) {
  const auto f = [&](const Vec3x& x) {
    TrimPoint p = start;
    p.alpha = x[0];
    p.elevator = x[1];
    p.throttle = x[2];
    const auto res = Residuals(model, Compose(model, r, p));
    return Vec3x(res[0], res[1], res[4]);
  };
  const auto solved = math::SolveNewton<3>(f, Vec3x(start.alpha, start.elevator, start.throttle));
  iterations += solved.iterations;
  if (!solved.converged) return std::nullopt;
  start.alpha = solved.x[0];
  start.elevator = solved.x[1];
  start.throttle = solved.x[2];
  return start;
}

// Newton on all six axes over alpha, beta (or the bank, where that is solved instead),
// elevator, aileron, rudder, throttle.
std::optional<TrimPoint> SolveAllAxes(const F16Model& model, const F16TrimRequest& r, TrimPoint start,
                                      int& iterations) {
  const bool roll_solved = RollIsSolved(r);
  const auto point = [&](const Vec6x& x) {
    TrimPoint p = start;
    p.alpha = x[0];
    (roll_solved ? p.roll : p.beta) = x[1];
    p.elevator = x[2];
    p.aileron = x[3];
    p.rudder = x[4];
    p.throttle = x[5];
    return p;
  };
  const auto f = [&](const Vec6x& x) {
    const auto res = Residuals(model, Compose(model, r, point(x)));
    return Vec6x(res[0], res[1], res[2], res[3], res[4], res[5]);
  };
  Vec6x x0;
  x0 << start.alpha, roll_solved ? start.roll : start.beta, start.elevator, start.aileron, start.rudder,
      start.throttle;
  const auto solved = math::SolveNewton<6>(f, x0);
  iterations += solved.iterations;
  if (!solved.converged) return std::nullopt;
  return point(solved.x);
}

}  // namespace

std::expected<F16Trim, Error> TrimF16(const F16Model& model, const F16TrimRequest& req) {
  if (!std::isfinite(req.airspeed_mps) || req.airspeed_mps < 20.0 || req.airspeed_mps > 600.0)
    return std::unexpected(Error{"trim airspeed must be within 20..600 m/s"});
  if (!std::isfinite(req.altitude_m) || req.altitude_m < -500.0 || req.altitude_m > 20000.0)
    return std::unexpected(Error{"trim altitude must be within -500..20000 m"});
  if (!std::isfinite(req.heading_rad) || !std::isfinite(req.flight_path_angle_rad) ||
      std::fabs(req.flight_path_angle_rad) > units::DegToRad(30.0) ||
      !std::isfinite(req.turn_rate_radps) || !std::isfinite(req.pitch_rate_radps))
    return std::unexpected(Error{"trim heading, flight-path angle (|gamma| <= 30 deg) and rates must be finite"});
  if (req.kind == F16TrimKind::kPullUp && req.flight_path_angle_rad != 0.0)
    return std::unexpected(Error{"a pull-up is trimmed at its bottom: its flight-path angle must be 0"});
  if (!req.wind_ned_mps.allFinite()) return std::unexpected(Error{"trim wind must be finite"});

  // Straight flight first: it is the kind's answer, or the start of the continuation
  // (a turn climbs at its own flight-path angle; a pull-up is level).
  F16TrimRequest straight = req;
  straight.kind = F16TrimKind::kStraight;
  const auto guess = StraightGuess(model, straight);
  if (!guess)
    return std::unexpected(Error{"no straight-flight trim " + Describe(straight) +
                                 " within the control limits (below the stall speed or beyond "
                                 "the available thrust)"});

  int iterations = 0;
  auto point = SolveLongitudinal(model, straight, *guess, iterations);
  if (!point) return std::unexpected(Error{"trim " + Describe(straight) + " did not converge"});

  // Other kinds: continuation from straight flight in a few increments of the rate, so
  // every Newton solve starts close to its root.
  constexpr int kContinuationSteps = 8;
  if (req.kind == F16TrimKind::kPullUp) {
    for (int k = 1; k <= kContinuationSteps && point; ++k) {
      F16TrimRequest r = req;
      r.pitch_rate_radps = req.pitch_rate_radps * k / kContinuationSteps;
      point = req.sideslip == F16TrimSideslip::kZero ? SolveLongitudinal(model, r, *point, iterations)
                                                     : SolveAllAxes(model, r, *point, iterations);
    }
  } else if (req.kind == F16TrimKind::kCoordinatedTurn) {
    // The bank of the first increment, where it is solved: the point-mass value.
    if (RollIsSolved(req))
      point->roll = std::atan(req.turn_rate_radps * req.airspeed_mps / model.gravity_mps2) / kContinuationSteps;
    for (int k = 1; k <= kContinuationSteps && point; ++k) {
      F16TrimRequest r = req;
      r.turn_rate_radps = req.turn_rate_radps * k / kContinuationSteps;
      point = SolveAllAxes(model, r, *point, iterations);
    }
  }
  if (!point) return std::unexpected(Error{"trim " + Describe(req) + " did not converge"});
  if (auto limits = CheckLimits(model, req, *point); !limits) return std::unexpected(limits.error());
  return Finish(model, req, *point, iterations);
}

}  // namespace sortie::aircraft

#include "shared/aircraft/f16/f16_trim.h"

#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "shared/aircraft/f16/f16_engine.h"
#include "shared/aircraft/f16/f16_step.h"
#include "shared/math/newton.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

// The free variables of every trim kind; each kind solves a subset and fixes the rest.
struct TrimPoint {
  double alpha = 0.0, roll = 0.0;
  double elevator = 0.0, aileron = 0.0, rudder = 0.0, throttle = 0.0;
};

struct Composed {
  F16State state;
  F16Controls controls;
  double pitch = 0.0;
};

Composed Compose(const F16Model& model, const F16TrimRequest& req, const TrimPoint& p) {
  Composed c;
  const double v = req.airspeed_mps;
  // Zero sideslip in every kind.
  c.state.body.velocity_body_mps = v * math::Vec3(std::cos(p.alpha), 0.0, std::sin(p.alpha));
  double roll = 0.0;
  math::Vec3 omega = math::Vec3::Zero();
  switch (req.kind) {
    case F16TrimKind::kStraight:
      c.pitch = p.alpha + req.flight_path_angle_rad;
      break;
    case F16TrimKind::kPullUp:
      c.pitch = p.alpha;
      omega.y() = req.pitch_rate_radps;
      break;
    case F16TrimKind::kCoordinatedTurn: {
      roll = p.roll;
      // Level flight with zero sideslip: sin(gamma) = 0 gives tan(theta) = cos(phi) tan(alpha).
      c.pitch = std::atan(std::cos(roll) * std::tan(p.alpha));
      const double psi_dot = req.turn_rate_radps;
      omega = psi_dot * math::Vec3(-std::sin(c.pitch), std::sin(roll) * std::cos(c.pitch),
                                   std::cos(roll) * std::cos(c.pitch));
      break;
    }
  }
  c.state.body.q_ned_from_body = math::QuatFromEuler({roll, c.pitch, req.heading_rad});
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
template <class F>
std::optional<double> Bisect(F&& f, double lo, double hi) {
  double f_lo = f(lo);
  const double f_hi = f(hi);
  if (!(f_lo * f_hi <= 0.0)) return std::nullopt;
  for (int i = 0; i < 100 && hi - lo > 1e-15 * std::fmax(1.0, std::fabs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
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
  const auto throttle = Bisect(airspeed_rate, model.data.limits.throttle_min, model.data.limits.throttle_max);
  if (!throttle) return std::nullopt;
  p.throttle = *throttle;
  return p;
}

// A bracketed first guess for straight flight: scan alpha upward for the first sign
// change of alpha' among balanced points, then bisect. The first crossing is the
// front-side equilibrium; a second one at high alpha would be beyond the stall.
std::optional<TrimPoint> StraightGuess(const F16Model& model, const F16TrimRequest& req) {
  const auto alpha_rate = [&](double alpha) -> std::optional<double> {
    auto p = BalanceAt(model, req, alpha);
    if (!p) return std::nullopt;
    return Residuals(model, Compose(model, req, *p))[1];
  };
  constexpr double kScanStepRad = 0.5 * units::kRadiansPerDegree;
  const double lo = units::DegToRad(-10.0), hi = units::DegToRad(45.0);
  std::optional<double> previous_alpha, previous_rate;
  for (double alpha = lo; alpha <= hi + 1e-12; alpha += kScanStepRad) {
    const auto rate = alpha_rate(alpha);
    if (rate && previous_rate && (*rate < 0.0) != (*previous_rate < 0.0)) {
      const auto root = Bisect([&](double a) { return alpha_rate(a).value_or(NAN); }, *previous_alpha, alpha);
      if (root) return BalanceAt(model, req, *root);
    }
    previous_alpha = rate ? std::optional<double>(alpha) : std::nullopt;
    previous_rate = rate;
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
  trim.roll_rad = req.kind == F16TrimKind::kCoordinatedTurn ? p.roll : 0.0;
  trim.pitch_rad = c.pitch;
  trim.residuals = Residuals(model, c);
  trim.power_rate_percent_per_s =
      F16PowerRatePercentPerS(model.data.engine, c.state.power_percent,
                              F16PowerCommandPercent(model.data.engine, p.throttle));
  trim.iterations = iterations;
  return trim;
}

std::expected<void, Error> CheckLimits(const F16Model& model, const F16TrimRequest& req,
                                       const TrimPoint& p) {
  const auto fail = [&](const std::string& what) {
    return std::unexpected(Error{"no trim " + Describe(req) + ": " + what});
  };
  const F16Limits& l = model.data.limits;
  if (p.throttle < l.throttle_min || p.throttle > l.throttle_max)
    return fail("needs throttle " + std::to_string(p.throttle) + ", beyond 0..1");
  if (std::fabs(p.elevator) > model.elevator_max_rad)
    return fail("needs elevator " + std::to_string(units::RadToDeg(p.elevator)) + " deg");
  if (std::fabs(p.aileron) > model.aileron_max_rad)
    return fail("needs aileron " + std::to_string(units::RadToDeg(p.aileron)) + " deg");
  if (std::fabs(p.rudder) > model.rudder_max_rad)
    return fail("needs rudder " + std::to_string(units::RadToDeg(p.rudder)) + " deg");
  return {};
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

  // Straight flight first: it is the kind's answer, or the start of the continuation.
  F16TrimRequest straight = req;
  straight.kind = F16TrimKind::kStraight;
  if (req.kind != F16TrimKind::kStraight) straight.flight_path_angle_rad = 0.0;
  const auto guess = StraightGuess(model, straight);
  if (!guess)
    return std::unexpected(Error{"no straight-flight trim " + Describe(straight) +
                                 " within the control limits (below the stall speed or beyond "
                                 "the available thrust)"});

  using Vec3x = Eigen::Matrix<double, 3, 1>;
  using Vec6x = Eigen::Matrix<double, 6, 1>;
  const auto solve_longitudinal = [&](const F16TrimRequest& r, TrimPoint start, int& iterations)
      -> std::optional<TrimPoint> {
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
  };

  int iterations = 0;
  auto point = solve_longitudinal(straight, *guess, iterations);
  if (!point) return std::unexpected(Error{"trim " + Describe(straight) + " did not converge"});

  // Other kinds: continuation from straight flight in a few increments of the rate, so
  // every Newton solve starts close to its root.
  constexpr int kContinuationSteps = 8;
  if (req.kind == F16TrimKind::kPullUp) {
    for (int k = 1; k <= kContinuationSteps && point; ++k) {
      F16TrimRequest r = req;
      r.pitch_rate_radps = req.pitch_rate_radps * k / kContinuationSteps;
      point = solve_longitudinal(r, *point, iterations);
    }
  } else if (req.kind == F16TrimKind::kCoordinatedTurn) {
    point->roll = std::atan(req.turn_rate_radps * req.airspeed_mps / model.gravity_mps2) / kContinuationSteps;
    for (int k = 1; k <= kContinuationSteps && point; ++k) {
      F16TrimRequest r = req;
      r.turn_rate_radps = req.turn_rate_radps * k / kContinuationSteps;
      const TrimPoint start = *point;
      const auto f = [&](const Vec6x& x) {
        const TrimPoint p{x[0], x[1], x[2], x[3], x[4], x[5]};
        const auto res = Residuals(model, Compose(model, r, p));
        return Vec6x(res[0], res[1], res[2], res[3], res[4], res[5]);
      };
      Vec6x x0;
      x0 << start.alpha, start.roll, start.elevator, start.aileron, start.rudder, start.throttle;
      const auto solved = math::SolveNewton<6>(f, x0);
      iterations += solved.iterations;
      if (!solved.converged) {
        point.reset();
        break;
      }
      point = TrimPoint{solved.x[0], solved.x[1], solved.x[2], solved.x[3], solved.x[4], solved.x[5]};
    }
  }
  if (!point) return std::unexpected(Error{"trim " + Describe(req) + " did not converge"});
  if (auto limits = CheckLimits(model, req, *point); !limits) return std::unexpected(limits.error());
  return Finish(model, req, *point, iterations);
}

}  // namespace sortie::aircraft

// Trims against the published tables (Stevens, Lewis & Johnson, 3rd ed., Tables 3.6-2
// and 3.6-3, and the printed seven-figure turn of section 3.6; values and tolerances in
// tests/support/published.h), the reference's closed-form constraints, and the other
// trim kinds and options for consistency.
#include "shared/aircraft/f16/f16_trim.h"

#include <cmath>

#include <gtest/gtest.h>

#include "shared/aircraft/f16/f16_step.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "tests/support/published.h"

namespace sortie::aircraft {
namespace {

using testing::HalfUnitInLastPlace;
using testing::ParsePrinted;
using units::DegToRad;
using units::FeetToMetres;
using units::RadToDeg;

F16Model Model(F16Constants constants, double xcg = 0.35) {
  auto model = MakeEmbeddedF16Model({xcg, constants});
  EXPECT_TRUE(model.has_value()) << model.error().message;
  return *model;
}

F16Trim Straight(const F16Model& model, double airspeed_fps, double altitude_ft = 0.0) {
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(airspeed_fps);
  request.altitude_m = FeetToMetres(altitude_ft);
  auto trim = TrimF16(model, request);
  EXPECT_TRUE(trim.has_value()) << trim.error().message;
  return trim.value_or(F16Trim{});
}

// |actual - printed| within half a unit of the last printed digit, plus `band`.
::testing::AssertionResult MatchesPrinted(double actual, std::string_view printed, double band = 0.0) {
  const double tolerance = HalfUnitInLastPlace(printed) + band;
  const double error = actual - ParsePrinted(printed);
  if (std::fabs(error) <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " vs printed " << printed << ": off by " << error
                                       << ", tolerance " << tolerance;
}

// --- Table 3.6-2: steady level flight, sea level, xcg 0.35, every published airspeed.

class PublishedLevelFlight : public ::testing::TestWithParam<testing::SljLevelTrim> {};

TEST_P(PublishedLevelFlight, MatchesTheBookToItsPrintedFigures) {
  const testing::SljLevelTrim& published = GetParam();
  const F16Trim trim = Straight(Model(F16Constants::kTextbook), published.airspeed_fps);
  // Tolerance: half a unit in the last printed figure of the table.
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim.alpha_rad), published.alpha_deg));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim.controls.elevator_rad), published.elevator_deg));
  EXPECT_TRUE(MatchesPrinted(trim.controls.throttle, published.throttle));
  for (double r : trim.residuals) EXPECT_LT(std::fabs(r), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Table362, PublishedLevelFlight, ::testing::ValuesIn(testing::kSljTable362),
                         [](const auto& info) { return std::to_string(static_cast<int>(info.param.airspeed_fps)) + "fps"; });

TEST(F16Trim, TheSlowestPublishedLevelTrimLiesJustBeyondTheTables) {
  // 130 ft/s: alpha 45.6 deg, past the tables' 45 deg (the model extrapolates, like the
  // reference, and says so), 0.1 deg short of where no elevator balances the pitching
  // moment any more. The trim used to be missed: the first-guess scan stopped at 45 deg
  // and stepped 0.5 deg over the narrow balanced band.
  const F16Model model = Model(F16Constants::kTextbook);
  const F16Trim trim = Straight(model, 130.0);
  EXPECT_GT(RadToDeg(trim.alpha_rad), 45.0);
  EXPECT_NE(EvaluateF16(model, trim.state, trim.controls).envelope_flags & kAlphaAboveTables, 0u);
  F16TrimRequest slower;
  slower.airspeed_mps = FeetToMetres(125.0);
  EXPECT_FALSE(TrimF16(model, slower).has_value());
}

TEST(F16Trim, ReportsAnAirspeedBelowTheStall) {
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(100.0);
  const auto trim = TrimF16(Model(F16Constants::kExact), request);
  ASSERT_FALSE(trim.has_value());
  EXPECT_NE(trim.error().message.find("no straight-flight trim"), std::string::npos) << trim.error().message;
}

// --- Table 3.6-3: 502 ft/s, sea level: level at three c.g. positions, coordinated turn
// and pull-up at 0.3 rad/s.

class PublishedTrimmedConditions : public ::testing::TestWithParam<testing::SljTrimColumn> {};

TEST_P(PublishedTrimmedConditions, MatchTheBook) {
  const testing::SljTrimColumn& published = GetParam();
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(testing::kSljTable363AirspeedFps);
  switch (published.condition) {
    case testing::SljTrimCondition::kLevel:
      break;
    case testing::SljTrimCondition::kCoordinatedTurn:
      request.kind = F16TrimKind::kCoordinatedTurn;
      request.turn_rate_radps = published.rate_radps;
      break;
    case testing::SljTrimCondition::kPullUp:
      request.kind = F16TrimKind::kPullUp;
      request.pitch_rate_radps = published.rate_radps;
      request.unbounded_throttle = true;  // the book's pull-up needs 1.023
      break;
  }
  const auto trim = TrimF16(Model(F16Constants::kTextbook, published.xcg), request);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  for (double r : trim->residuals) EXPECT_LT(std::fabs(r), 1e-9);
  // Longitudinal: the printed precision. Lateral: the printed precision plus the band
  // of the book's solver convergence (published.h says why).
  EXPECT_TRUE(MatchesPrinted(trim->alpha_rad, published.alpha_rad));
  EXPECT_TRUE(MatchesPrinted(trim->controls.throttle, published.throttle));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim->controls.elevator_rad), published.elevator_deg));
  EXPECT_TRUE(MatchesPrinted(trim->beta_rad, published.beta_rad, testing::kSljSideslipBandRad));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim->controls.aileron_rad), published.aileron_deg,
                             testing::kSljLateralSurfaceBandDeg));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim->controls.rudder_rad), published.rudder_deg,
                             testing::kSljLateralSurfaceBandDeg));
}

INSTANTIATE_TEST_SUITE_P(Table363, PublishedTrimmedConditions, ::testing::ValuesIn(testing::kSljTable363),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(F16Trim, CoordinatedTurnMatchesTheBooksSevenFigurePrintout) {
  // The full trimmed state of the 0.3 rad/s turn at xcg 0.35: bank and pitch from the
  // reference's turn-coordination and rate-of-climb constraints, the body rates from the
  // turn rate. Figures independent of the sideslip to the printed precision or four
  // single-precision ulps (the book's program computed in float; published.h); the
  // lateral variables within the band of the book's solver convergence; and what the
  // sideslip feeds: the pitch through the rate-of-climb constraint (d theta / d beta =
  // sin(phi) / cos(alpha) ~ 1 here, so the sideslip band), p = -psi' sin(theta) (psi'
  // times that), and the elevator through the inertial coupling (band in published.h).
  const F16Model model = Model(F16Constants::kTextbook, 0.35);
  F16TrimRequest request;
  request.kind = F16TrimKind::kCoordinatedTurn;
  request.airspeed_mps = FeetToMetres(502.0);
  request.turn_rate_radps = 0.3;
  const auto trim = TrimF16(model, request);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  const testing::SljPrintedTurn& book = testing::kSljPrintedTurnXcg035;
  const auto printed = [](double value, std::string_view p) {
    const double tolerance = testing::PrintedBySinglePrecisionProgram(p, value);
    return ::testing::AssertionResult(std::fabs(value - ParsePrinted(p)) <= tolerance)
           << value << " vs printed " << p << ", tolerance " << tolerance;
  };
  const math::Vec3& w = trim->state.body.omega_body_radps;
  EXPECT_TRUE(printed(trim->alpha_rad, book.alpha_rad));
  EXPECT_TRUE(printed(trim->roll_rad, book.roll_rad));
  EXPECT_TRUE(printed(w.y(), book.q_radps));
  EXPECT_TRUE(printed(w.z(), book.r_radps));
  EXPECT_TRUE(printed(trim->state.power_percent, book.power_percent));
  EXPECT_TRUE(printed(trim->controls.throttle, book.throttle));
  EXPECT_TRUE(MatchesPrinted(trim->pitch_rad, book.pitch_rad, testing::kSljSideslipBandRad));
  EXPECT_TRUE(MatchesPrinted(w.x(), book.p_radps, request.turn_rate_radps * testing::kSljSideslipBandRad));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim->controls.elevator_rad), book.elevator_deg,
                             testing::kSljCoupledElevatorBandDeg));
  EXPECT_TRUE(MatchesPrinted(trim->beta_rad, book.beta_rad, testing::kSljSideslipBandRad));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim->controls.aileron_rad), book.aileron_deg,
                             testing::kSljLateralSurfaceBandDeg));
  EXPECT_TRUE(MatchesPrinted(RadToDeg(trim->controls.rudder_rad), book.rudder_deg,
                             testing::kSljLateralSurfaceBandDeg));
}

TEST(F16Trim, TheBooksPrintedTurnIsATrimOfThisModel) {
  // The evidence behind the lateral band: at the book's own printed point the model's
  // derivatives are small (below 2.1e-7 rad/s^2 and rad/s, measured), although that
  // point lies 1.4e-5 deg of rudder from the exact root.
  const F16Model model = Model(F16Constants::kTextbook, 0.35);
  const testing::SljPrintedTurn& book = testing::kSljPrintedTurnXcg035;
  const double alpha = ParsePrinted(book.alpha_rad), beta = ParsePrinted(book.beta_rad);
  F16State state;
  state.body.velocity_body_mps = FeetToMetres(502.0) * math::Vec3(std::cos(alpha) * std::cos(beta), std::sin(beta),
                                                                   std::sin(alpha) * std::cos(beta));
  state.body.q_ned_from_body = math::QuatFromEuler({ParsePrinted(book.roll_rad), ParsePrinted(book.pitch_rad), 0.0});
  state.body.omega_body_radps =
      math::Vec3(ParsePrinted(book.p_radps), ParsePrinted(book.q_radps), ParsePrinted(book.r_radps));
  state.power_percent = ParsePrinted(book.power_percent);
  const F16Controls controls{ParsePrinted(book.throttle), DegToRad(ParsePrinted(book.elevator_deg)),
                             DegToRad(ParsePrinted(book.aileron_deg)), DegToRad(ParsePrinted(book.rudder_deg))};
  const F16Evaluation e = EvaluateF16(model, state, controls);
  const dynamics::AirAngleRates r = dynamics::AirAngleRatesOf(state.body.velocity_body_mps, e.rate.body.velocity_body_mps2);
  // Bounds: twice the measured values (printed figures rounded to seven places).
  EXPECT_LT(std::fabs(r.alpha_radps), 1e-7);
  EXPECT_LT(std::fabs(r.beta_radps), 1e-7);
  EXPECT_LT(e.rate.body.omega_body_radps2.cwiseAbs().maxCoeff(), 5e-7);
}

// --- The reference's closed-form constraints.

TEST(F16Trim, TurnCoordinationReducesToItsLevelFormAndThePointMassBank) {
  const double g = 9.805416, v = 150.0, w = 0.2, alpha = 0.1, beta = 0.01;
  const double big_g = w * v / g;
  // gamma = 0: tan(phi) = G cos(beta) / (cos(alpha) - G sin(alpha) sin(beta)).
  EXPECT_NEAR(std::tan(F16CoordinatedTurnRoll(w, v, g, alpha, beta, 0.0)),
              big_g * std::cos(beta) / (std::cos(alpha) - big_g * std::sin(alpha) * std::sin(beta)), 1e-12);
  // alpha = beta = gamma = 0: the point-mass bank, tan(phi) = w V / g.
  EXPECT_NEAR(std::tan(F16CoordinatedTurnRoll(w, v, g, 0.0, 0.0, 0.0)), big_g, 1e-12);
}

TEST(F16Trim, RateOfClimbConstraintGivesTheFlightPathAngle) {
  // For any attitude it returns, the velocity climbs at gamma: check through the
  // rotation of the body velocity into NED.
  for (double gamma : {-0.3, 0.0, 0.2})
    for (double roll : {0.0, 0.7, -1.2}) {
      const double alpha = 0.15, beta = -0.03;
      const double pitch = F16RateOfClimbPitch(alpha, beta, roll, gamma);
      const math::Vec3 v_body(std::cos(alpha) * std::cos(beta), std::sin(beta), std::sin(alpha) * std::cos(beta));
      const math::Vec3 v_ned = math::RotationFromEuler({roll, pitch, 0.3}) * v_body;
      EXPECT_NEAR(-v_ned.z(), std::sin(gamma), 1e-12) << gamma << " " << roll;
    }
}

// --- Turns and pull-ups, both sideslip treatments.

F16TrimRequest Turn(double rate_degps, F16TrimSideslip sideslip, double gamma_deg = 0.0) {
  F16TrimRequest request;
  request.kind = F16TrimKind::kCoordinatedTurn;
  request.airspeed_mps = FeetToMetres(502.0);
  request.altitude_m = FeetToMetres(10000.0);
  request.turn_rate_radps = DegToRad(rate_degps);
  request.flight_path_angle_rad = DegToRad(gamma_deg);
  request.sideslip = sideslip;
  return request;
}

TEST(F16Trim, CoordinatedTurnBalancesEveryAxis) {
  for (F16TrimSideslip sideslip : {F16TrimSideslip::kFree, F16TrimSideslip::kZero}) {
    const F16TrimRequest request = Turn(10.0, sideslip);
    const auto trim = TrimF16(Model(F16Constants::kExact), request);
    ASSERT_TRUE(trim.has_value()) << trim.error().message;
    for (double r : trim->residuals) EXPECT_LT(std::fabs(r), 1e-9);
    // A level turn at rate w needs tan(bank) close to w V / g (exact for a point mass).
    const double point_mass_bank = std::atan(request.turn_rate_radps * request.airspeed_mps / 9.805416);
    EXPECT_NEAR(trim->roll_rad, point_mass_bank, DegToRad(2.0));
    // The heading rate of the trimmed state is the requested one, bank and pitch steady.
    const math::Vec3 euler_rates = math::EulerRatesFromBodyRates(math::EulerFromQuat(trim->state.body.q_ned_from_body),
                                                                 trim->state.body.omega_body_radps);
    EXPECT_NEAR(euler_rates.z(), request.turn_rate_radps, 1e-12);
    EXPECT_NEAR(euler_rates.x(), 0.0, 1e-12);
    EXPECT_NEAR(euler_rates.y(), 0.0, 1e-12);
    if (sideslip == F16TrimSideslip::kZero) {
      EXPECT_EQ(trim->beta_rad, 0.0);
      EXPECT_NEAR(dynamics::AirAnglesOf(trim->state.body.velocity_body_mps).beta_rad, 0.0, 1e-15);
    } else {
      EXPECT_NE(trim->beta_rad, 0.0);
      // The bank is the reference's coordination constraint at the solved alpha, beta.
      EXPECT_NEAR(trim->roll_rad,
                  F16CoordinatedTurnRoll(request.turn_rate_radps, request.airspeed_mps, 9.805416, trim->alpha_rad,
                                         trim->beta_rad, 0.0),
                  1e-12);
    }
  }
}

TEST(F16Trim, ZeroSideslipTurnMovesTheLateralControlsAgainstTheReference) {
  // Holding beta at zero is a different trim: at the book's 0.3 rad/s turn the aileron
  // and rudder move by 20-30 % (which is why the reference's definition is the default).
  const F16Model model = Model(F16Constants::kTextbook, 0.30);
  F16TrimRequest request;
  request.kind = F16TrimKind::kCoordinatedTurn;
  request.airspeed_mps = FeetToMetres(502.0);
  request.turn_rate_radps = 0.3;
  const auto reference = TrimF16(model, request);
  request.sideslip = F16TrimSideslip::kZero;
  const auto zero = TrimF16(model, request);
  ASSERT_TRUE(reference && zero);
  EXPECT_GT(zero->controls.aileron_rad / reference->controls.aileron_rad, 1.2);
  EXPECT_GT(zero->controls.rudder_rad / reference->controls.rudder_rad, 1.15);
  EXPECT_NEAR(zero->controls.throttle, reference->controls.throttle, 1e-4);
}

TEST(F16Trim, ClimbingTurnHoldsItsFlightPathAngle) {
  const auto trim = TrimF16(Model(F16Constants::kExact), Turn(5.0, F16TrimSideslip::kFree, 5.0));
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  for (double r : trim->residuals) EXPECT_LT(std::fabs(r), 1e-9);
  EXPECT_NEAR(dynamics::FlightPathOf(trim->state.body).flight_path_angle_rad, DegToRad(5.0), 1e-12);
}

TEST(F16Trim, PullUpBalancesEveryAxisAsTheReferenceDoes) {
  F16TrimRequest request;
  request.kind = F16TrimKind::kPullUp;
  request.airspeed_mps = FeetToMetres(502.0);
  request.pitch_rate_radps = DegToRad(5.0);
  const F16Model model = Model(F16Constants::kExact);
  const auto trim = TrimF16(model, request);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  for (double r : trim->residuals) EXPECT_LT(std::fabs(r), 1e-9);
  // The engine's gyroscopic yawing moment q hx is held by a little rudder and sideslip.
  EXPECT_NE(trim->controls.rudder_rad, 0.0);
  EXPECT_NE(trim->beta_rad, 0.0);
  // Load factor of a pull-up at the bottom: 1 + q V / g, along the normal to the flight
  // path; thrust and drag tilt the body-axis reading by alpha, hence the projection and
  // a tolerance of 1 % of the expected value.
  const F16Evaluation e = EvaluateF16(model, trim->state, trim->controls);
  const double expected_nz = 1.0 + request.pitch_rate_radps * request.airspeed_mps / model.gravity_mps2;
  const double path_normal_g = e.load_factor_g.z() * std::cos(trim->alpha_rad) +
                               e.load_factor_g.x() * std::sin(trim->alpha_rad);
  EXPECT_NEAR(path_normal_g, expected_nz, 0.01 * expected_nz);
}

TEST(F16Trim, ZeroSideslipPullUpBalancesTheLongitudinalAxesOnly) {
  F16TrimRequest request;
  request.kind = F16TrimKind::kPullUp;
  request.airspeed_mps = FeetToMetres(502.0);
  request.pitch_rate_radps = DegToRad(5.0);
  request.sideslip = F16TrimSideslip::kZero;
  const F16Model model = Model(F16Constants::kExact);
  const auto trim = TrimF16(model, request);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  // Longitudinal balance is what this trim solves: VT', alpha', q'.
  for (int i : {0, 1, 4}) EXPECT_LT(std::fabs(trim->residuals[i]), 1e-9) << i;
  // What remains is the engine's gyroscopic moment N = q hx: p' = c4 q hx, r' = c9 q hx.
  const double q_hx = request.pitch_rate_radps * model.mass.rotor_momentum_body.x();
  EXPECT_NEAR(trim->residuals[3], model.mass.constants.c4 * q_hx, 1e-12);
  EXPECT_NEAR(trim->residuals[5], model.mass.constants.c9 * q_hx, 1e-12);
  EXPECT_EQ(trim->beta_rad, 0.0);
  EXPECT_EQ(trim->controls.rudder_rad, 0.0);
}

TEST(F16Trim, ThrottleBeyondItsTravelFailsUnlessUnbounded) {
  F16TrimRequest request;
  request.kind = F16TrimKind::kPullUp;
  request.airspeed_mps = FeetToMetres(502.0);
  request.pitch_rate_radps = 0.3;
  const F16Model model = Model(F16Constants::kTextbook, 0.30);
  const auto bounded = TrimF16(model, request);
  ASSERT_FALSE(bounded.has_value());
  EXPECT_NE(bounded.error().message.find("needs throttle 1.02"), std::string::npos) << bounded.error().message;
  request.unbounded_throttle = true;
  EXPECT_TRUE(TrimF16(model, request).has_value());
}

TEST(F16Trim, BadRequestsAreRejected) {
  const F16Model model = Model(F16Constants::kExact);
  F16TrimRequest pull_up;
  pull_up.kind = F16TrimKind::kPullUp;
  pull_up.airspeed_mps = 150.0;
  pull_up.pitch_rate_radps = 0.1;
  pull_up.flight_path_angle_rad = 0.1;
  EXPECT_FALSE(TrimF16(model, pull_up).has_value());
  F16TrimRequest windy;
  windy.airspeed_mps = 150.0;
  windy.wind_ned_mps.x() = std::nan("");
  EXPECT_FALSE(TrimF16(model, windy).has_value());
}

TEST(F16Trim, WindAddsToTheInertialVelocityOnly) {
  const F16Model model = Model(F16Constants::kExact);
  F16TrimRequest request = Turn(3.0, F16TrimSideslip::kFree);
  const auto calm = TrimF16(model, request);
  request.wind_ned_mps = math::Vec3(-12.0, 7.0, 0.5);
  const auto windy = TrimF16(model, request);
  ASSERT_TRUE(calm && windy);
  EXPECT_EQ(windy->controls.elevator_rad, calm->controls.elevator_rad);
  EXPECT_EQ(windy->alpha_rad, calm->alpha_rad);
  EXPECT_EQ(windy->residuals, calm->residuals);
  const math::Mat3 r = dynamics::NedFromBody(windy->state.body);
  EXPECT_LT((r * windy->state.body.velocity_body_mps - r * calm->state.body.velocity_body_mps - request.wind_ned_mps)
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace sortie::aircraft

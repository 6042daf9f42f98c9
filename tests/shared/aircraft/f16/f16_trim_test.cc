// Straight-and-level trims against the published table (Stevens, Lewis & Johnson,
// 3rd ed., Table 3.6-2: sea level, xcg 0.35), and the other trim kinds for consistency.
#include "shared/aircraft/f16/f16_trim.h"

#include <gtest/gtest.h>

#include "shared/aircraft/f16/f16_step.h"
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

struct PublishedTrim {
  double airspeed_fps;
  std::string_view alpha_deg, elevator_deg, throttle;
};

class PublishedStraightAndLevel : public ::testing::TestWithParam<PublishedTrim> {};

TEST_P(PublishedStraightAndLevel, MatchesTheBookToItsThreePrintedFigures) {
  const PublishedTrim& published = GetParam();
  const F16Trim trim = Straight(Model(F16Constants::kTextbook), published.airspeed_fps);
  // Tolerance: half a unit in the last printed figure of the table.
  EXPECT_NEAR(RadToDeg(trim.alpha_rad), ParsePrinted(published.alpha_deg), HalfUnitInLastPlace(published.alpha_deg));
  EXPECT_NEAR(RadToDeg(trim.controls.elevator_rad), ParsePrinted(published.elevator_deg),
              HalfUnitInLastPlace(published.elevator_deg));
  EXPECT_NEAR(trim.controls.throttle, ParsePrinted(published.throttle), HalfUnitInLastPlace(published.throttle));
  for (double r : trim.residuals) EXPECT_LT(std::fabs(r), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Table362, PublishedStraightAndLevel,
                         ::testing::Values(PublishedTrim{500, "2.14", "-0.756", "0.137"},
                                           PublishedTrim{300, "8.49", "-0.591", "0.122"},
                                           PublishedTrim{150, "34.6", "0.173", "0.619"}));

TEST(F16Trim, ReportsAnAirspeedBelowTheStall) {
  F16TrimRequest request;
  request.airspeed_mps = FeetToMetres(100.0);
  const auto trim = TrimF16(Model(F16Constants::kExact), request);
  ASSERT_FALSE(trim.has_value());
  EXPECT_NE(trim.error().message.find("no straight-flight trim"), std::string::npos) << trim.error().message;
}

TEST(F16Trim, CoordinatedTurnBalancesEveryAxis) {
  F16TrimRequest request;
  request.kind = F16TrimKind::kCoordinatedTurn;
  request.airspeed_mps = FeetToMetres(502.0);
  request.altitude_m = FeetToMetres(10000.0);
  request.turn_rate_radps = DegToRad(10.0);
  const auto trim = TrimF16(Model(F16Constants::kExact), request);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  for (double r : trim->residuals) EXPECT_LT(std::fabs(r), 1e-9);
  // A level turn at rate w needs tan(bank) close to w V / g (exact for a point mass).
  const double point_mass_bank = std::atan(request.turn_rate_radps * request.airspeed_mps / 9.805416);
  EXPECT_NEAR(trim->roll_rad, point_mass_bank, DegToRad(2.0));
}

TEST(F16Trim, PullUpHoldsItsPitchRate) {
  F16TrimRequest request;
  request.kind = F16TrimKind::kPullUp;
  request.airspeed_mps = FeetToMetres(502.0);
  request.pitch_rate_radps = DegToRad(5.0);
  const F16Model model = Model(F16Constants::kExact);
  const auto trim = TrimF16(model, request);
  ASSERT_TRUE(trim.has_value()) << trim.error().message;
  // Longitudinal balance is what this trim solves: VT', alpha', q'.
  for (int i : {0, 1, 4}) EXPECT_LT(std::fabs(trim->residuals[i]), 1e-9) << i;
  // What remains is the engine's gyroscopic moment N = q hx, left unbalanced on purpose
  // (as in the reference's pull-up): p' = c4 q hx, r' = c9 q hx.
  const double q_hx = request.pitch_rate_radps * model.mass.rotor_momentum_body.x();
  EXPECT_NEAR(trim->residuals[3], model.mass.constants.c4 * q_hx, 1e-12);
  EXPECT_NEAR(trim->residuals[5], model.mass.constants.c9 * q_hx, 1e-12);
  // Load factor of a pull-up at the bottom: 1 + q V / g.
  const F16Evaluation e = EvaluateF16(model, trim->state, trim->controls);
  // Along the normal to the flight path; thrust and drag tilt the body-axis reading by
  // alpha, hence the projection and a tolerance of 1 % of the expected value.
  const double expected_nz = 1.0 + request.pitch_rate_radps * request.airspeed_mps / model.gravity_mps2;
  const double path_normal_g = e.load_factor_g.z() * std::cos(trim->alpha_rad) +
                               e.load_factor_g.x() * std::sin(trim->alpha_rad);
  EXPECT_NEAR(path_normal_g, expected_nz, 0.01 * expected_nz);
}

}  // namespace
}  // namespace sortie::aircraft

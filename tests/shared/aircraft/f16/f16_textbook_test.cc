// The published derivative check of the F-16 model (Stevens, Lewis & Johnson, 3rd ed.,
// Table 3.5-2), through the project's own state form and back.
#include "shared/aircraft/f16/f16_textbook.h"

#include <gtest/gtest.h>

#include "shared/aircraft/f16/f16_step.h"
#include "tests/support/published.h"

namespace sortie::aircraft {
namespace {

using testing::PrintedBySinglePrecisionProgram;
using testing::ParsePrinted;

// The check case: state, controls, xcg 0.4, and the 13 derivatives as printed.
constexpr TextbookVector kCheckState = {500, 0.5, -0.2, -1, 1, -1, 0.7, -0.8, 0.9, 1000, 900, 10000, 90};
constexpr TextbookControls kCheckControls = {0.9, 20, -15, -20};
constexpr std::string_view kPublishedDerivatives[13] = {
    "-75.23724", "-0.8813491", "-0.4759990", "2.505734", "0.3250820", "2.145926", "12.62679",
    "0.9649671", "0.5809759",  "342.4439",   "-266.7707", "248.1241", "-58.68999"};

F16Model Model(F16Constants constants, double xcg) {
  auto model = MakeEmbeddedF16Model({xcg, constants});
  EXPECT_TRUE(model.has_value()) << model.error().message;
  return *model;
}

TEST(F16Textbook, DerivativeCheckCaseMatchesPublishedDigitForDigit) {
  const F16Model model = Model(F16Constants::kTextbook, 0.4);
  const F16State state = StateFromTextbook(kCheckState);
  const F16Controls controls = ControlsFromTextbook(kCheckControls);
  ASSERT_TRUE(ValidateF16State(state));
  ASSERT_TRUE(ValidateF16Controls(model, controls));
  const TextbookVector xd = TextbookDerivatives(model, state, controls);
  for (int i = 0; i < 13; ++i) {
    // Tolerance: the printed precision, widened only by the single-precision rounding
    // of the program that printed it (see tests/support/published.h).
    const double published = ParsePrinted(kPublishedDerivatives[i]);
    EXPECT_NEAR(xd[i], published, PrintedBySinglePrecisionProgram(kPublishedDerivatives[i], published))
        << kTextbookStateNames[i];
  }
}

TEST(F16Textbook, ExactConstantsDifferOnlyInTheFourthFigure) {
  // The exact mass properties change the published numbers in the 4th significant
  // figure (data README); more than 0.5 % would mean a different model, not rounding.
  const F16Model model = Model(F16Constants::kExact, 0.4);
  const TextbookVector xd =
      TextbookDerivatives(model, StateFromTextbook(kCheckState), ControlsFromTextbook(kCheckControls));
  for (int i = 0; i < 13; ++i) {
    const double published = ParsePrinted(kPublishedDerivatives[i]);
    EXPECT_NEAR(xd[i], published, 5e-3 * std::fabs(published)) << kTextbookStateNames[i];
  }
}

TEST(F16Textbook, StateConversionRoundTrips) {
  const TextbookVector back = TextbookFromState(StateFromTextbook(kCheckState));
  for (int i = 0; i < 13; ++i) EXPECT_NEAR(back[i], kCheckState[i], 1e-12 * (1 + std::fabs(kCheckState[i])));
}

}  // namespace
}  // namespace sortie::aircraft

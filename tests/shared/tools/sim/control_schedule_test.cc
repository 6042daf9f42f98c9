// The open-loop input file of `sortie-sim fly`.
#include "shared/tools/sim/control_schedule.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "shared/math/units.h"

namespace sortie::tools {
namespace {

using ::testing::HasSubstr;
using units::DegToRad;

const aircraft::F16Model& Model() {
  static const aircraft::F16Model model = *aircraft::MakeEmbeddedF16Model({});
  return model;
}

constexpr std::string_view kHeader = "time_s,throttle,elevator_deg,aileron_deg,rudder_deg\n";

std::string ParseError(const std::string& body) {
  const auto parsed = ControlSchedule::Parse("in.csv", std::string(kHeader) + body, Model());
  EXPECT_FALSE(parsed.has_value());
  return parsed ? std::string() : parsed.error().message;
}

TEST(ControlSchedule, RowsApplyFromTheirTimeAndEmptyCellsMeanTrim) {
  const auto schedule = ControlSchedule::Parse(
      "in.csv", std::string(kHeader) + "0.5,,-3,,\n1.000,0.8,,2,\n2,,,,-4\n", Model());
  ASSERT_TRUE(schedule.has_value()) << schedule.error().message;
  const aircraft::F16Controls trim{0.14, DegToRad(-0.75), 0.0, 0.0};
  // Before the first row: trim.
  EXPECT_EQ(schedule->At(0, trim).elevator_rad, trim.elevator_rad);
  EXPECT_EQ(schedule->At(499, trim).elevator_rad, trim.elevator_rad);
  // From tick 500 (0.5 s) the first row, its empty cells the trim values.
  EXPECT_DOUBLE_EQ(schedule->At(500, trim).elevator_rad, DegToRad(-3.0));
  EXPECT_EQ(schedule->At(500, trim).throttle, trim.throttle);
  EXPECT_DOUBLE_EQ(schedule->At(999, trim).elevator_rad, DegToRad(-3.0));
  // Each row stands alone: at 1 s the elevator returns to trim.
  EXPECT_EQ(schedule->At(1000, trim).elevator_rad, trim.elevator_rad);
  EXPECT_EQ(schedule->At(1000, trim).throttle, 0.8);
  EXPECT_DOUBLE_EQ(schedule->At(1000, trim).aileron_rad, DegToRad(2.0));
  EXPECT_DOUBLE_EQ(schedule->At(5000, trim).rudder_rad, DegToRad(-4.0));
  EXPECT_EQ(schedule->At(5000, trim).aileron_rad, 0.0);
}

TEST(ControlSchedule, BadFilesAreRejectedWithLineAndReason) {
  EXPECT_THAT(ParseError("0.0005,,,,\n"), HasSubstr("in.csv:2: time_s 0.0005 is not on a 1 ms step boundary"));
  EXPECT_THAT(ParseError("1,,,,\n1,,,,\n"), HasSubstr("in.csv:3: time_s must increase"));
  EXPECT_THAT(ParseError("-1,,,,\n"), HasSubstr("in.csv:2: time_s must not be negative"));
  EXPECT_THAT(ParseError("1,,30,,\n"), HasSubstr("in.csv:2: elevator_deg 30 is outside"));
  EXPECT_THAT(ParseError("1,1.5,,,\n"), HasSubstr("in.csv:2: throttle 1.5 is outside"));
  EXPECT_THAT(ParseError("1,,,nan,\n"), HasSubstr("in.csv:2: aileron_deg: expected a finite number, found 'nan'"));
  EXPECT_THAT(ParseError("1,,,\n"), HasSubstr("in.csv:2: expected 5 fields, found 4"));
  const auto wrong_header = ControlSchedule::Parse("in.csv", "t,throttle,elevator_deg,aileron_deg,rudder_deg\n", Model());
  ASSERT_FALSE(wrong_header.has_value());
  EXPECT_THAT(wrong_header.error().message, HasSubstr("in.csv:1: expected the header"));
}

}  // namespace
}  // namespace sortie::tools

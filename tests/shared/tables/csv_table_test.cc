// Parsing of table files: a good file parses, and every malformed one fails with the
// file, the line and what was expected there.
#include "shared/tables/csv_table.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

namespace sortie::tables {
namespace {

// A small 2-D layout: alpha -5..10 step 5 (rows), Mach 0..0.6 step 0.2 (columns, whose
// printed breakpoints "0.6" differ from 3 * 0.2 in the last bit).
GridLayout TwoDimensional() {
  return GridLayout{"alpha_deg", UniformAxis{5.0, -1, 2}, "mach", UniformAxis{0.2, 0, 3}, {}};
}

// A 1-D layout with two named value columns on the same alpha axis.
GridLayout OneDimensional() {
  return GridLayout{"alpha_deg", UniformAxis{5.0, -1, 2}, {}, {}, {"cz0", "cm0"}};
}

constexpr std::string_view kGood2D =
    "alpha_deg|mach,0,0.2,0.4,0.6\n"
    "-5,1,2,3,4\n"
    "0,5,6,7,8\n"
    "5,9,10,11,12.5\n"
    "10,-1e-3,+2,3.25,-4\n";

constexpr std::string_view kGood1D =
    "alpha_deg,cz0,cm0\n"
    "-5,0.1,-0.2\n"
    "0,0.3,-0.4\n"
    "5,0.5,-0.6\n"
    "10,0.7,-0.8\n";

const std::vector<double> kGood2DValues = {1, 2,  3,  4,    5,     6, 7,    8,
                                           9, 10, 11, 12.5, -1e-3, 2, 3.25, -4};

std::string Replace(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture does not contain " << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// Parses `text` as t.csv, expects failure, and returns the message.
std::string ErrorOf(std::string_view text, const GridLayout& layout) {
  const auto parsed = ParseGrid("t.csv", text, layout);
  EXPECT_FALSE(parsed.has_value()) << "parsed a malformed file:\n" << text;
  return parsed ? std::string() : parsed.error().message;
}

// The message starts with "t.csv:<line>: " and contains each expected piece.
void ExpectError(std::string_view text, const GridLayout& layout, int line,
                 std::vector<std::string> pieces) {
  const std::string message = ErrorOf(text, layout);
  const std::string where = "t.csv:" + std::to_string(line) + ": ";
  EXPECT_EQ(message.substr(0, where.size()), where) << message;
  for (const std::string& piece : pieces)
    EXPECT_NE(message.find(piece), std::string::npos) << message;
}

// --- Files that parse --------------------------------------------------------------------

TEST(CsvTable, GoodTwoDimensionalFileParses) {
  const auto parsed = ParseGrid("t.csv", kGood2D, TwoDimensional());
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(*parsed, kGood2DValues);
}

TEST(CsvTable, GoodOneDimensionalFileParses) {
  const auto parsed = ParseGrid("t.csv", kGood1D, OneDimensional());
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(*parsed, (std::vector<double>{0.1, -0.2, 0.3, -0.4, 0.5, -0.6, 0.7, -0.8}));
}

TEST(CsvTable, AcceptsCrlfLineEndingsBlankLinesAndPadding) {
  std::string crlf;
  for (const char c : kGood2D) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const auto parsed = ParseGrid("t.csv", crlf, TwoDimensional());
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(*parsed, kGood2DValues);

  const std::string padded =
      "\n alpha_deg|mach , 0 ,0.2,\t0.4,0.6 \r\n\r\n-5,1,2,3,4\n  \n0,5,6,7,8\n5,9,10,11,12.5\n"
      "10,-1e-3,+2,3.25,-4";  // and no newline at the end
  const auto padded_parsed = ParseGrid("t.csv", padded, TwoDimensional());
  ASSERT_TRUE(padded_parsed.has_value()) << padded_parsed.error().message;
  EXPECT_EQ(*padded_parsed, kGood2DValues);
}

TEST(CsvTable, ParseTableIntoFillsTheTableAndItsAxes) {
  Table2D<4, 4> t2;
  ASSERT_TRUE(ParseTableInto("t.csv", kGood2D, TwoDimensional(), t2).has_value());
  EXPECT_EQ(t2.row_axis.Count(), 4);
  EXPECT_EQ(t2.column_axis.step, 0.2);
  EXPECT_EQ(t2.values[2][3], 12.5);
  EXPECT_EQ(t2.values[3][0], -1e-3);
  EXPECT_DOUBLE_EQ(t2.At(5.0, 0.6), 12.5);  // 0.6 / 0.2 is 3 only to rounding

  Table1D<4, 2> t1;
  ASSERT_TRUE(ParseTableInto("t.csv", kGood1D, OneDimensional(), t1).has_value());
  EXPECT_EQ(t1.axis.first_index, -1);
  EXPECT_EQ(t1.values[1][1], -0.4);

  // A failure leaves the error, not a half-filled table, to the caller.
  const auto failed =
      ParseTableInto("t.csv", Replace(kGood2D, "0,5,6", "0,5,x"), TwoDimensional(), t2);
  ASSERT_FALSE(failed.has_value());
  EXPECT_NE(failed.error().message.find("t.csv:3:"), std::string::npos) << failed.error().message;
}

// --- Malformed files ---------------------------------------------------------------------

TEST(CsvTable, EmptyFile) {
  ExpectError("", TwoDimensional(), 1, {"expected a header line", "empty file"});
  ExpectError("\n  \r\n\n", TwoDimensional(), 1, {"expected a header line", "empty file"});
}

TEST(CsvTable, WrongHeaderCell) {
  ExpectError(Replace(kGood2D, "alpha_deg|mach", "alpha|mach"), TwoDimensional(), 1,
              {"expected header cell 'alpha_deg|mach'", "found 'alpha|mach'"});
  ExpectError(Replace(kGood2D, "alpha_deg|mach", "alpha_deg"), TwoDimensional(), 1,
              {"expected header cell 'alpha_deg|mach'", "found 'alpha_deg'"});
  ExpectError(Replace(kGood1D, "alpha_deg,", "beta_deg,"), OneDimensional(), 1,
              {"expected header cell 'alpha_deg'", "found 'beta_deg'"});
}

TEST(CsvTable, WrongNumberOfHeaderFields) {
  ExpectError(Replace(kGood2D, ",0.6\n", "\n"), TwoDimensional(), 1,
              {"expected 5 header fields", "found 4"});
  ExpectError(Replace(kGood2D, ",0.6\n", ",0.6,0.8\n"), TwoDimensional(), 1,
              {"expected 5 header fields", "found 6"});
  ExpectError(Replace(kGood1D, ",cm0", ""), OneDimensional(), 1,
              {"expected 3 header fields", "found 2"});
}

TEST(CsvTable, WrongColumnBreakpointOrName) {
  ExpectError(
      Replace(kGood2D, ",0.4,", ",0.45,"), TwoDimensional(), 1,
      {"expected column breakpoint 0.4", "mach", "4 breakpoints 0..0.6 step 0.2", "found '0.45'"});
  ExpectError(Replace(kGood2D, ",0.4,", ",abc,"), TwoDimensional(), 1,
              {"expected column breakpoint", "found 'abc'"});
  ExpectError(Replace(kGood1D, "cm0", "cn0"), OneDimensional(), 1,
              {"expected column 'cm0'", "found 'cn0'"});
}

TEST(CsvTable, MissingDataRow) {
  // Truncated after the third data line: the missing one would have been line 5.
  ExpectError(Replace(kGood2D, "10,-1e-3,+2,3.25,-4\n", ""), TwoDimensional(), 5,
              {"expected 4 data lines", "alpha_deg", "4 breakpoints -5..10 step 5", "found 3"});
  ExpectError("alpha_deg|mach,0,0.2,0.4,0.6\n", TwoDimensional(), 2,
              {"expected 4 data lines", "found 0"});
}

TEST(CsvTable, ExtraRow) {
  ExpectError(std::string(kGood2D) + "15,1,2,3,4\n", TwoDimensional(), 6,
              {"expected 4 data lines", "found 5"});
}

TEST(CsvTable, RowWithTooFewOrTooManyFields) {
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,6,7"), TwoDimensional(), 3,
              {"expected 5 fields (breakpoint and 4 values)", "found 4"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,6,7,8,9"), TwoDimensional(), 3,
              {"expected 5 fields (breakpoint and 4 values)", "found 6"});
  ExpectError(Replace(kGood1D, "5,0.5,-0.6", "5,0.5"), OneDimensional(), 4,
              {"expected 3 fields (breakpoint and 2 values)", "found 2"});
}

TEST(CsvTable, NonNumericCell) {
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,six,7,8"), TwoDimensional(), 3,
              {"expected a finite number in column 3", "found 'six'"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,6,7,8x"), TwoDimensional(), 3,
              {"expected a finite number in column 5", "found '8x'"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,,7,8"), TwoDimensional(), 3,
              {"expected a finite number in column 3", "found an empty field"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,6 7,7,8"), TwoDimensional(), 3, {"found '6 7'"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,0x10,7,8"), TwoDimensional(), 3, {"found '0x10'"});
  // A sign is a sign: "+-6" and "++6" are not numbers.
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,+-6,7,8"), TwoDimensional(), 3, {"found '+-6'"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,++6,7,8"), TwoDimensional(), 3, {"found '++6'"});
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "0,5,+,7,8"), TwoDimensional(), 3, {"found '+'"});
}

TEST(CsvTable, NonFiniteCell) {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e999"}) {
    ExpectError(Replace(kGood2D, "5,9,10,", std::string("5,9,") + bad + ","), TwoDimensional(), 4,
                {"expected a finite number in column 3", std::string("found '") + bad + "'"});
  }
}

TEST(CsvTable, WrongRowBreakpoint) {
  ExpectError(Replace(kGood2D, "0,5,6,7,8", "1,5,6,7,8"), TwoDimensional(), 3,
              {"expected row breakpoint 0", "alpha_deg", "found '1'"});
  // Rows out of order.
  ExpectError(Replace(Replace(kGood2D, "-5,1,2,3,4", "0,1,2,3,4"), "0,5,6,7,8", "-5,5,6,7,8"),
              TwoDimensional(), 2, {"expected row breakpoint -5", "found '0'"});
  ExpectError(Replace(kGood1D, "10,0.7", "ten,0.7"), OneDimensional(), 5,
              {"expected row breakpoint 10", "found 'ten'"});
}

TEST(CsvTable, LineNumbersCountBlankLines) {
  // Line numbers are the editor's: blank lines still count.
  ExpectError(Replace(kGood2D, "0,5,6,7,8\n", "\n\n0,5,bad,7,8\n"), TwoDimensional(), 5,
              {"found 'bad'"});
}

// --- The helpers -------------------------------------------------------------------------

TEST(CsvTable, SplitCsvTrimsFieldsAndNumbersLines) {
  const std::vector<CsvLine> lines = SplitCsv(" a , b\t,c\r\n\n  \t\nd,,\n e");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].line_number, 1);
  EXPECT_EQ(lines[0].fields, (std::vector<std::string_view>{"a", "b", "c"}));
  EXPECT_EQ(lines[1].line_number, 4);
  EXPECT_EQ(lines[1].fields, (std::vector<std::string_view>{"d", "", ""}));
  EXPECT_EQ(lines[2].line_number, 5);
  EXPECT_EQ(lines[2].fields, (std::vector<std::string_view>{"e"}));
  EXPECT_TRUE(SplitCsv("").empty());
}

TEST(CsvTable, ParseNumberAcceptsOnlyWholeFiniteNumbers) {
  EXPECT_EQ(ParseNumber("0.703e-5"), 0.703e-5);
  EXPECT_EQ(ParseNumber("-24"), -24.0);
  EXPECT_EQ(ParseNumber("+2.5"), 2.5);
  EXPECT_EQ(ParseNumber(".5"), 0.5);
  for (const char* bad :
       {"", "+", "-", "+-1", "--1", "1.2.3", "1e", "nan", "inf", "1e400", "0x1p3", " 1"})
    EXPECT_FALSE(ParseNumber(bad).has_value()) << "'" << bad << "'";
}

}  // namespace
}  // namespace sortie::tables

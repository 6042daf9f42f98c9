// Published reference values and the tolerances the validation tests hold them to, in
// one place. Each tolerance says why it is what it is.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>

namespace sortie::testing {

// The tolerance implied by how a number was printed: half a unit in its last printed
// digit ("-75.23724" -> 5e-6, "2.14" -> 5e-3). Matching "to the printed precision"
// means agreeing to within this.
inline double HalfUnitInLastPlace(std::string_view printed) {
  const size_t point = printed.find('.');
  int decimals = 0;
  if (point != std::string_view::npos) {
    size_t end = printed.find_first_of("eE", point);
    if (end == std::string_view::npos) end = printed.size();
    decimals = static_cast<int>(end - point - 1);
  }
  int exponent = 0;
  if (const size_t e = printed.find_first_of("eE"); e != std::string_view::npos)
    exponent = std::atoi(std::string(printed.substr(e + 1)).c_str());
  return 0.5 * std::pow(10.0, exponent - decimals);
}

// The book's program computed in single precision (Fortran REAL, 24-bit mantissa), so
// its seventh significant digit carries that arithmetic's rounding: its power rate for
// the check case prints as -58.68999 where the exact value is -58.69, which is what the
// same formula gives in float. A published value is therefore matched when it agrees to
// within half a unit in its last printed digit or four single-precision ulps of its
// magnitude (4 * 2^-23 relative), whichever is larger.
inline double PrintedBySinglePrecisionProgram(std::string_view printed, double value) {
  constexpr double kFourFloatUlps = 4.0 * 1.1920928955078125e-07;  // 4 * FLT_EPSILON
  return std::fmax(HalfUnitInLastPlace(printed), kFourFloatUlps * std::fabs(value));
}

inline double ParsePrinted(std::string_view printed) { return std::strtod(std::string(printed).c_str(), nullptr); }

}  // namespace sortie::testing

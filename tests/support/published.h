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

// ---------------------------------------------------------------------------------------
// F-16 trims of Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed. (Wiley,
// 2016), section 3.6, computed by the book's own program (its rounded "textbook"
// constants, F16Constants::kTextbook), sea level. Values are kept as printed strings so
// each is held to its printed precision (HalfUnitInLastPlace) unless stated otherwise.

// Table 3.6-2 (p. 193): steady level flight over airspeed, xcg 0.35. The table prints
// three significant figures; where a value shows fewer ("0.16", "-0.09") it is copied as
// it is transcribed and held to the digits shown.
struct SljLevelTrim {
  double airspeed_fps;
  std::string_view throttle, alpha_deg, elevator_deg;
};
inline constexpr SljLevelTrim kSljTable362[] = {
    {130, "0.816", "45.6", "20.1"},   {140, "0.736", "40.3", "-1.36"},   {150, "0.619", "34.6", "0.173"},
    {170, "0.464", "27.2", "0.621"},  {200, "0.287", "19.7", "0.723"},   {260, "0.148", "11.6", "-0.09"},
    {300, "0.122", "8.49", "-0.591"}, {350, "0.107", "5.87", "-0.539"},  {400, "0.108", "4.16", "-0.591"},
    {440, "0.113", "3.19", "-0.671"}, {500, "0.137", "2.14", "-0.756"},  {540, "0.16", "1.63", "-0.798"},
    {600, "0.2", "1.04", "-0.846"},   {640, "0.23", "0.742", "-0.871"},  {700, "0.282", "0.382", "-0.9"},
    {800, "0.378", "-0.045", "-0.943"},
};

// Table 3.6-3: trimmed flight conditions at 502 ft/s, sea level: level flight at three
// c.g. positions, a coordinated turn at 0.3 rad/s and a pull-up at 0.3 rad/s (both at
// xcg 0.30). Angles of attack and sideslip in rad, surfaces in deg. The pull-up's
// throttle is beyond the 0..1 travel: the book's trim does not bound it.
enum class SljTrimCondition { kLevel, kCoordinatedTurn, kPullUp };
struct SljTrimColumn {
  std::string_view name;
  SljTrimCondition condition;
  double xcg;
  double rate_radps;  // turn rate (turn) or pitch rate (pull-up)
  std::string_view alpha_rad, beta_rad, throttle, elevator_deg, aileron_deg, rudder_deg;
};
inline constexpr double kSljTable363AirspeedFps = 502.0;
inline constexpr SljTrimColumn kSljTable363[] = {
    {"level_xcg035", SljTrimCondition::kLevel, 0.35, 0.0, "0.03691", "-4e-9", "0.1385", "-0.7588", "-1.2e-7", "-6.2e-7"},
    {"level_xcg030", SljTrimCondition::kLevel, 0.30, 0.0, "0.03936", "4.1e-9", "0.1485", "-1.931", "-7e-8", "-8.3e-7"},
    {"level_xcg038", SljTrimCondition::kLevel, 0.38, 0.0, "0.03544", "3.1e-8", "0.1325", "-0.0559", "-5.1e-7", "4.3e-6"},
    {"turn_0p3", SljTrimCondition::kCoordinatedTurn, 0.30, 0.3, "0.2485", "4.8e-4", "0.8499", "-6.256", "0.09891",
     "-0.4218"},
    {"pull_up_0p3", SljTrimCondition::kPullUp, 0.30, 0.3, "0.3006", "4.1e-5", "1.023", "-7.082", "-6.2e-4", "0.01655"},
};

// The same program's printed trim of a 0.3 rad/s coordinated turn at 502 ft/s, sea
// level, xcg 0.35 (section 3.6; seven figures, the full state): VT, alpha, beta, phi,
// theta, p, q, r (ft/s, rad, rad/s), power (percent), throttle, elevator, aileron,
// rudder (deg). Figures as reproduced in the PineTreeLabs "archimedes" F-16 tutorial's
// tests; page not checked against the book.
struct SljPrintedTurn {
  std::string_view alpha_rad, beta_rad, roll_rad, pitch_rad, p_radps, q_radps, r_radps, power_percent, throttle,
      elevator_deg, aileron_deg, rudder_deg;
};
inline constexpr SljPrintedTurn kSljPrintedTurnXcg035 = {
    "2.392628e-1", "5.061803e-4", "1.366289e0",  "5.000808e-2", "-1.499617e-2", "2.933811e-1",
    "6.084932e-2", "6.412363e1",  "8.349601e-1", "-1.481766e0", "9.553108e-2",  "-4.118124e-1"};

// How closely the lateral trim variables (sideslip, aileron, rudder) of the book's trims
// can be matched beyond their printed precision. The book solves a trim by minimising a
// weighted sum of the squared derivatives (a simplex search) and stops once that is
// small, not at the exact root; the lateral axes are ill-conditioned, so what is left
// shows in the last printed figures of beta, aileron and rudder. Evidence: at the
// printed seven-figure turn above, this model's derivatives are all below 2.1e-7
// (rad/s^2, rad/s; VT' 4.7e-6 ft/s^2), i.e. the book's point is a trim to that level,
// yet it lies 1.4e-5 deg of rudder, 3.8e-6 deg of aileron and 9e-8 rad of sideslip from
// this model's exact root (whose residuals are 1e-15). The level-flight columns show the
// same noise where the exact values are zero (rudder 4.3e-6 deg, sideslip 3.1e-8 rad).
// The bands below are about twice the largest of these; they are added to half a unit
// in the last printed digit. Longitudinal variables are held to their printed precision.
// The book's single-precision arithmetic sets that floor too: derivatives summed from
// terms of order 1 rad/s^2 in float carry about 1e-7 of rounding, as the residuals at
// its printed point do.
inline constexpr double kSljLateralSurfaceBandDeg = 3e-5;
inline constexpr double kSljSideslipBandRad = 3e-7;
// What the lateral solution feeds back into the elevator through the inertial coupling
// (p r and p^2 - r^2 terms of q'): at the seven-figure turn the printed elevator lies
// 1.1e-6 deg from this model's root, two units of its last figure.
inline constexpr double kSljCoupledElevatorBandDeg = 3e-6;

}  // namespace sortie::testing

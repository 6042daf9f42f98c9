#include "shared/tools/sim/quantity.h"

#include <array>
#include <charconv>
#include <cmath>

#include "shared/math/units.h"

namespace sortie::tools {
namespace {

struct Unit {
  Dimension dimension;
  std::string_view suffix;
  double to_si;
};

constexpr std::array<Unit, 16> kUnits = {{
    {Dimension::kLength, "m", 1.0},
    {Dimension::kLength, "ft", units::kMetresPerFoot},
    {Dimension::kLength, "km", 1000.0},
    {Dimension::kLength, "nmi", units::kMetresPerNauticalMile},
    {Dimension::kSpeed, "m/s", 1.0},
    {Dimension::kSpeed, "ft/s", units::kMetresPerFoot},
    {Dimension::kSpeed, "kt", units::kMetresPerSecondPerKnot},
    {Dimension::kSpeed, "km/h", 1.0 / 3.6},
    {Dimension::kAngle, "deg", units::kRadiansPerDegree},
    {Dimension::kAngle, "rad", 1.0},
    {Dimension::kAngularRate, "deg/s", units::kRadiansPerDegree},
    {Dimension::kAngularRate, "rad/s", 1.0},
    {Dimension::kTime, "s", 1.0},
    {Dimension::kTime, "ms", 1e-3},
    {Dimension::kMass, "kg", 1.0},
    {Dimension::kMass, "lb", 0.45359237},  // the pound of mass: a weight in lb as a handbook gives it
}};

}  // namespace

std::string_view UnitsOf(Dimension dimension) {
  switch (dimension) {
    case Dimension::kLength: return "m, ft, km, nmi";
    case Dimension::kSpeed: return "m/s, ft/s, kt, km/h";
    case Dimension::kAngle: return "deg, rad";
    case Dimension::kAngularRate: return "deg/s, rad/s";
    case Dimension::kTime: return "s, ms";
    case Dimension::kDimensionless: return "no unit";
    case Dimension::kMass: return "kg, lb";
  }
  return "";
}

std::expected<double, std::string> ParseQuantity(std::string_view text, Dimension dimension) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  double number = 0.0;
  const auto [number_end, ec] = std::from_chars(begin, end, number);
  if (ec != std::errc() || number_end == begin)
    return std::unexpected("'" + std::string(text) + "' is not a number");
  if (!std::isfinite(number)) return std::unexpected("'" + std::string(text) + "' is not finite");
  const std::string_view suffix(number_end, static_cast<size_t>(end - number_end));
  if (dimension == Dimension::kDimensionless) {
    if (!suffix.empty())
      return std::unexpected("'" + std::string(text) + "' takes no unit");
    return number;
  }
  if (suffix.empty())
    return std::unexpected("'" + std::string(text) + "' needs a unit (" + std::string(UnitsOf(dimension)) + ")");
  for (const Unit& unit : kUnits)
    if (unit.dimension == dimension && unit.suffix == suffix) return number * unit.to_si;
  return std::unexpected("'" + std::string(text) + "': unknown unit '" + std::string(suffix) + "' (use " +
                         std::string(UnitsOf(dimension)) + ")");
}

}  // namespace sortie::tools

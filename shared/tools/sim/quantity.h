// Values with unit suffixes as typed on a command line ("502ft/s", "1000ft", "20deg"),
// converted to SI. Pure functions; any thread may call them.
#pragma once

#include <expected>
#include <string>
#include <string_view>

namespace sortie::tools {

enum class Dimension { kLength, kSpeed, kAngle, kAngularRate, kTime, kDimensionless, kMass };

// The units accepted for a dimension, for help and error texts ("m, ft, km, nmi").
std::string_view UnitsOf(Dimension dimension);

// Parses "<number><unit>" into SI (m, m/s, rad, rad/s, s, kg). A dimensional value needs a
// unit; a dimensionless one must not have one. The error says what was wrong and which
// units would be accepted; the caller prefixes the option's name.
std::expected<double, std::string> ParseQuantity(std::string_view text, Dimension dimension);

}  // namespace sortie::tools

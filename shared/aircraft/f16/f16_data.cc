#include "shared/aircraft/f16/f16_data.h"

#include <array>
#include <map>
#include <string>
#include <vector>

#include "shared/tables/csv_table.h"

namespace sortie::aircraft {
namespace {

using tables::GridLayout;

constexpr std::array<std::string_view, 15> kFileNames = {
    "cx.csv",          "cz.csv",          "cm.csv",         "cl.csv",
    "cn.csv",          "dlda.csv",        "dldr.csv",       "dnda.csv",
    "dndr.csv",        "damping.csv",     "thrust_idle.csv", "thrust_mil.csv",
    "thrust_max.csv",  "mass_properties.csv", "model_constants.csv"};

GridLayout AlphaBy(std::string_view column_variable, const tables::UniformAxis& column_axis) {
  return GridLayout{"alpha_deg", kAlphaAxisDeg, column_variable, column_axis, {}};
}

GridLayout ThrustLayout() {
  return GridLayout{"mach", kMachAxis, "altitude_ft", kAltitudeAxisFt, {}};
}

// A constant the loader expects in a key-value file: where it goes and in which unit.
struct ConstantSlot {
  double* destination;
  std::string_view unit;
  bool seen = false;
};

// Reads "[group,]name,value,unit,description" records into the given slots, keyed by
// "group.name" (or "name" when the file has no group column). Every slot must be filled
// exactly once and every record must name a slot.
std::expected<void, Error> ReadConstants(std::string_view file, std::string_view text,
                                         bool has_group,
                                         std::map<std::string, ConstantSlot, std::less<>>& slots) {
  const auto at = [&](int line, const std::string& what) {
    return std::unexpected(Error{std::string(file) + ":" + std::to_string(line) + ": " + what});
  };
  const std::vector<tables::CsvLine> lines = tables::SplitCsv(text);
  const std::vector<std::string_view> header =
      has_group ? std::vector<std::string_view>{"group", "name", "value", "unit", "description"}
                : std::vector<std::string_view>{"name", "value", "unit", "description"};
  if (lines.empty()) return at(1, "expected a header line, found an empty file");
  const auto& first = lines.front().fields;
  if (first.size() < header.size() ||
      !std::equal(header.begin(), header.end(), first.begin()))
    return at(lines.front().line_number, "expected header '" +
                                             std::string(has_group ? "group," : "") +
                                             "name,value,unit,description'");
  const size_t key_fields = has_group ? 2 : 1;
  for (size_t i = 1; i < lines.size(); ++i) {
    const tables::CsvLine& line = lines[i];
    // The description may itself contain commas: it is everything after the unit.
    if (line.fields.size() < key_fields + 2)
      return at(line.line_number, "expected at least " + std::to_string(key_fields + 2) +
                                      " fields (" + (has_group ? "group, " : "") +
                                      "name, value, unit), found " +
                                      std::to_string(line.fields.size()));
    const std::string key = has_group ? std::string(line.fields[0]) + "." + std::string(line.fields[1])
                                      : std::string(line.fields[0]);
    const auto slot = slots.find(key);
    if (slot == slots.end()) return at(line.line_number, "unknown constant '" + key + "'");
    if (slot->second.seen) return at(line.line_number, "constant '" + key + "' given twice");
    auto value = tables::ParseNumber(line.fields[key_fields]);
    if (!value)
      return at(line.line_number,
                "expected a finite number for '" + key + "', found " + value.error());
    const std::string_view unit = line.fields[key_fields + 1];
    if (unit != slot->second.unit)
      return at(line.line_number, "expected unit '" + std::string(slot->second.unit) + "' for '" +
                                      key + "', found '" + std::string(unit) + "'");
    *slot->second.destination = *value;
    slot->second.seen = true;
  }
  for (const auto& [key, slot] : slots)
    if (!slot.seen)
      return at(lines.back().line_number + 1, "missing constant '" + key + "'");
  return {};
}

std::expected<void, Error> ReadMassProperties(std::string_view file, std::string_view text,
                                              F16MassData& m) {
  std::map<std::string, ConstantSlot, std::less<>> slots = {
      {"weight", {&m.weight_lbf, "lbf"}},
      {"g", {&m.g_ft_s2, "ft/s^2"}},
      {"mass", {&m.mass_slug, "slug"}},
      {"Ixx", {&m.ixx, "slug*ft^2"}},
      {"Iyy", {&m.iyy, "slug*ft^2"}},
      {"Izz", {&m.izz, "slug*ft^2"}},
      {"Ixz", {&m.ixz, "slug*ft^2"}},
      {"Ixy", {&m.ixy, "slug*ft^2"}},
      {"Iyz", {&m.iyz, "slug*ft^2"}},
      {"S", {&m.wing_area_ft2, "ft^2"}},
      {"b", {&m.span_ft, "ft"}},
      {"cbar", {&m.chord_ft, "ft"}},
      {"xcg_ref", {&m.xcg_ref, "fraction of cbar"}},
      {"xcg_nominal", {&m.xcg_nominal, "fraction of cbar"}},
      {"hx_engine", {&m.engine_momentum_slug_ft2_s, "slug*ft^2/s"}},
      {"inv_mass_book", {&m.inverse_mass_book_per_slug, "1/slug"}},
      {"c1", {&m.c[0], "-"}},
      {"c2", {&m.c[1], "-"}},
      {"c3", {&m.c[2], "1/(slug*ft^2)"}},
      {"c4", {&m.c[3], "1/(slug*ft^2)"}},
      {"c5", {&m.c[4], "-"}},
      {"c6", {&m.c[5], "-"}},
      {"c7", {&m.c[6], "1/(slug*ft^2)"}},
      {"c8", {&m.c[7], "-"}},
      {"c9", {&m.c[8], "1/(slug*ft^2)"}},
  };
  return ReadConstants(file, text, /*has_group=*/false, slots);
}

std::expected<void, Error> ReadModelConstants(std::string_view file, std::string_view text,
                                              F16Data& d) {
  auto& a = d.atmosphere;
  auto& ac = d.aero_constants;
  auto& e = d.engine;
  auto& l = d.limits;
  auto& act = d.actuators;
  std::map<std::string, ConstantSlot, std::less<>> slots = {
      {"atmosphere.rho0", {&a.sea_level_density_slug_ft3, "slug/ft^3"}},
      {"atmosphere.k_temp", {&a.temperature_slope_per_ft, "1/ft"}},
      {"atmosphere.T0", {&a.sea_level_temperature_r, "deg R"}},
      {"atmosphere.T_strat", {&a.stratosphere_temperature_r, "deg R"}},
      {"atmosphere.h_strat", {&a.stratosphere_altitude_ft, "ft"}},
      {"atmosphere.density_exponent", {&a.density_exponent, "-"}},
      {"atmosphere.gamma_air", {&a.gamma, "-"}},
      {"atmosphere.R_air", {&a.gas_constant_ft_lbf_slug_r, "ft*lbf/(slug*deg R)"}},
      {"atmosphere.R_static_pressure", {&a.static_pressure_constant, "ft*lbf/(slug*deg R)"}},
      {"units.rad_to_deg", {&d.rad_to_deg_reference, "deg/rad"}},
      {"aero.cy_beta", {&ac.cy_beta_per_deg, "1/deg"}},
      {"aero.cy_ail", {&ac.cy_aileron, "-"}},
      {"aero.cy_rdr", {&ac.cy_rudder, "-"}},
      {"aero.cz_beta_scale", {&ac.cz_beta_scale_deg, "deg"}},
      {"aero.cz_el", {&ac.cz_elevator, "-"}},
      {"aero.aileron_norm", {&ac.aileron_norm_deg, "deg"}},
      {"aero.rudder_norm", {&ac.rudder_norm_deg, "deg"}},
      {"engine.tgear_break", {&e.tgear_break, "-"}},
      {"engine.tgear_slope_low", {&e.tgear_slope_low, "percent"}},
      {"engine.tgear_slope_high", {&e.tgear_slope_high, "percent"}},
      {"engine.tgear_offset_high", {&e.tgear_offset_high, "percent"}},
      {"engine.power_mil", {&e.power_mil, "percent"}},
      {"engine.rtau_low", {&e.rtau_low, "1/s"}},
      {"engine.rtau_high", {&e.rtau_high, "1/s"}},
      {"engine.rtau_a", {&e.rtau_a, "1/s"}},
      {"engine.rtau_b", {&e.rtau_b, "1/(s*percent)"}},
      {"engine.rate_afterburner", {&e.rate_afterburner, "1/s"}},
      {"engine.crossover_target_up", {&e.crossover_target_up, "percent"}},
      {"engine.crossover_target_down", {&e.crossover_target_down, "percent"}},
      {"limits.throttle_min", {&l.throttle_min, "-"}},
      {"limits.throttle_max", {&l.throttle_max, "-"}},
      {"limits.elevator_max", {&l.elevator_max_deg, "deg"}},
      {"limits.aileron_max", {&l.aileron_max_deg, "deg"}},
      {"limits.rudder_max", {&l.rudder_max_deg, "deg"}},
      {"actuator.time_constant", {&act.time_constant_s, "s"}},
      {"actuator.elevator_rate_max", {&act.elevator_rate_max_deg_s, "deg/s"}},
      {"actuator.aileron_rate_max", {&act.aileron_rate_max_deg_s, "deg/s"}},
      {"actuator.rudder_rate_max", {&act.rudder_rate_max_deg_s, "deg/s"}},
  };
  return ReadConstants(file, text, /*has_group=*/true, slots);
}

// Physical sanity of values that parsed: a table of the right shape can still hold a
// wrong number, but not a negative mass or an inverted limit.
std::expected<void, Error> CheckPlausible(const F16Data& d) {
  const auto fail = [](const std::string& what) {
    return std::unexpected(Error{"mass_properties.csv/model_constants.csv: " + what});
  };
  const F16MassData& m = d.mass;
  if (m.weight_lbf <= 0 || m.g_ft_s2 <= 0 || m.mass_slug <= 0)
    return fail("weight, g and mass must be positive");
  if (m.ixx <= 0 || m.iyy <= 0 || m.izz <= 0 || m.ixx * m.izz <= m.ixz * m.ixz)
    return fail("inertias must be positive and Ixx Izz > Ixz^2");
  if (m.ixy != 0 || m.iyz != 0)
    return fail("the model assumes a plane of symmetry: Ixy and Iyz must be zero");
  if (m.wing_area_ft2 <= 0 || m.span_ft <= 0 || m.chord_ft <= 0)
    return fail("S, b and cbar must be positive");
  if (m.inverse_mass_book_per_slug <= 0) return fail("inv_mass_book must be positive");
  if (d.limits.throttle_min >= d.limits.throttle_max || d.limits.elevator_max_deg <= 0 ||
      d.limits.aileron_max_deg <= 0 || d.limits.rudder_max_deg <= 0)
    return fail("control limits must be positive and throttle_min < throttle_max");
  if (d.actuators.time_constant_s <= 0 || d.actuators.elevator_rate_max_deg_s <= 0 ||
      d.actuators.aileron_rate_max_deg_s <= 0 || d.actuators.rudder_rate_max_deg_s <= 0)
    return fail("actuator time constant and rate limits must be positive");
  if (d.atmosphere.sea_level_density_slug_ft3 <= 0 || d.atmosphere.sea_level_temperature_r <= 0 ||
      d.atmosphere.stratosphere_temperature_r <= 0 || d.atmosphere.gamma <= 1)
    return fail("atmosphere constants out of range");
  if (d.aero_constants.aileron_norm_deg <= 0 || d.aero_constants.rudder_norm_deg <= 0 ||
      d.aero_constants.cz_beta_scale_deg <= 0 || d.rad_to_deg_reference <= 0)
    return fail("normalisation constants must be positive");
  return {};
}

}  // namespace

std::span<const std::string_view> F16DataFileNames() { return kFileNames; }

std::expected<F16Data, Error> LoadF16Data(const TextSource& source) {
  F16Data d;
  // Each reader parses one file's text into its part of d.
  using Reader = std::function<std::expected<void, Error>(std::string_view, std::string_view)>;
  const auto table = [](auto& destination, GridLayout layout) -> Reader {
    return [&destination, layout](std::string_view name, std::string_view text) {
      return tables::ParseTableInto(name, text, layout, destination);
    };
  };
  auto& a = d.aero;
  auto& e = d.engine;
  const std::array<Reader, kFileNames.size()> readers = {
      table(a.cx, AlphaBy("elevator_deg", kElevatorAxisDeg)),
      table(a.cz, GridLayout{"alpha_deg", kAlphaAxisDeg, {}, {}, {"cz0"}}),
      table(a.cm, AlphaBy("elevator_deg", kElevatorAxisDeg)),
      table(a.cl, AlphaBy("abs_beta_deg", kAbsBetaAxisDeg)),
      table(a.cn, AlphaBy("abs_beta_deg", kAbsBetaAxisDeg)),
      table(a.dlda, AlphaBy("beta_deg", kBetaAxisDeg)),
      table(a.dldr, AlphaBy("beta_deg", kBetaAxisDeg)),
      table(a.dnda, AlphaBy("beta_deg", kBetaAxisDeg)),
      table(a.dndr, AlphaBy("beta_deg", kBetaAxisDeg)),
      table(a.damping, GridLayout{"alpha_deg", kAlphaAxisDeg, {}, {},
                                    {"CXq", "CYr", "CYp", "CZq", "Clr", "Clp", "Cmq", "Cnr", "Cnp"}}),
      table(e.thrust_idle_lbf, ThrustLayout()),
      table(e.thrust_mil_lbf, ThrustLayout()),
      table(e.thrust_max_lbf, ThrustLayout()),
      [&d](std::string_view name, std::string_view text) { return ReadMassProperties(name, text, d.mass); },
      [&d](std::string_view name, std::string_view text) { return ReadModelConstants(name, text, d); },
  };
  for (size_t i = 0; i < kFileNames.size(); ++i) {
    auto text = source(kFileNames[i]);
    if (!text) return std::unexpected(text.error().WithContext(std::string(kFileNames[i])));
    if (auto read = readers[i](kFileNames[i], *text); !read) return std::unexpected(read.error());
  }
  if (auto plausible = CheckPlausible(d); !plausible) return std::unexpected(plausible.error());
  return d;
}

std::expected<F16Data, Error> LoadEmbeddedF16Data() {
  return LoadF16Data(EmbeddedTextSource(EmbeddedF16DataFiles()));
}

}  // namespace sortie::aircraft

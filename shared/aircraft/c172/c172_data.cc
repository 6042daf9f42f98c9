#include "shared/aircraft/c172/c172_data.h"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "shared/tables/csv_table.h"

namespace sortie::aircraft {
namespace {

constexpr std::array<std::string_view, 19> kFileNames = {
    "coefficients.csv",        "structure_points.csv",
    "c172p_CLwbh.csv",         "c172p_CLDf.csv",
    "c172p_CDwbh.csv",         "c172p_CDDf.csv",
    "c172p_CYb.csv",           "c172p_CYp.csv",
    "c172p_CYr.csv",           "c172p_Clb.csv",
    "c172p_Clr.csv",           "c172p_Cmdf.csv",
    "c172p_Cnb.csv",           "c172p_kCLge.csv",
    "c172p_kCDge.csv",         "naca640_2blade_C_THRUST.csv",
    "naca640_2blade_C_POWER.csv", "prop_75in2f_CT_MACH.csv",
    "prop_75in2f_CP_MACH.csv"};

std::unexpected<Error> At(std::string_view file, int line, const std::string& what) {
  return std::unexpected(Error{std::string(file) + ":" + std::to_string(line) + ": " + what});
}

// --- coefficients.csv: "name,value,unit,source", the source being the rest of the line.

using Slot = tables::NamedValue;

// Names in coefficients.csv the model does not read, each for a stated reason. A name
// that is neither used nor listed here fails the load (a misspelt name must not be
// silently ignored). Rows starting "xcheck." are cross-checks from other sources, kept
// for comparison only (data README), and are skipped.
constexpr std::array<std::pair<std::string_view, std::string_view>, 48> kUnusedNames = {{
    // SI conversions and derived values of names the model reads (it converts itself).
    {"wing_area_m2", "m2"},
    {"wing_span_m", "m"},
    {"mac_m", "m"},
    {"aspect_ratio", "-"},
    {"Ixx_kgm2", "kg*m2"},
    {"Iyy_kgm2", "kg*m2"},
    {"Izz_kgm2", "kg*m2"},
    {"engine_max_power_kW", "kW"},
    // Tail geometry: the tail structure point in structure_points.csv is derived from it.
    {"htail_area_ft2", "ft2"},
    {"htail_arm_ft", "ft"},
    {"vtail_area_ft2", "ft2"},
    // Loading: the model's mass is an option placed at the data's c.g.; no point masses.
    {"eyepoint_x_in", "in"},
    {"eyepoint_y_in", "in"},
    {"eyepoint_z_in", "in"},
    {"pilot_seat_x_in", "in"},
    {"pilot_seat_y_in", "in"},
    {"pilot_seat_z_in", "in"},
    {"empty_weight_lb", "lbf"},
    {"pilot_weight_lb", "lbf"},
    {"fuel_tank_capacity_lb", "lbf"},
    {"fuel_tank_default_lb", "lbf"},
    {"max_gross_weight_172R_lb", "lbf"},
    // Summaries of tables the model interpolates itself.
    {"CL0", "-"},
    {"CLalpha", "1/rad"},
    {"CLmax_clean", "-"},
    {"alpha_CLmax_rad", "rad"},
    {"alpha_limit_min_rad", "rad"},
    {"alpha_limit_max_rad", "rad"},
    {"CD_at_alpha0_clean", "-"},
    {"CD_K_effective", "-"},
    {"CYbeta", "1/rad"},
    {"CYp", "1/rad"},
    {"CYr", "1/rad"},
    {"Clbeta", "1/rad"},
    {"Clr", "1/rad"},
    {"Cnbeta", "1/rad"},
    // Engine and propeller details the model does not represent (fuel flow, the 180 hp
    // alternative, blade count inside the CT/CP tables, p-factor left out); the JSBSim
    // propeller's 22 deg pitch belongs to its tables, which the NACA charts replace (the
    // model's blade angle is c172_model.h's kC172BladeAngleDeg).
    {"engine_displacement_in3", "in3"},
    {"engine_bsfc", "lb/(hp*h)"},
    {"engine_180hp_alt_max_power_hp", "hp"},
    {"prop_blades", "-"},
    {"prop_pitch_deg", "deg"},
    {"prop_p_factor", "-"},
    // Check values and speeds of other models, for the validation text only.
    {"stall_speed_clean_kt_check", "kt"},
    {"stall_speed_flaps30_kt_check", "kt"},
    {"Vne_172R_kias", "kt"},
    {"Vno_172R_kias", "kt"},
    {"Vfe_172R_kias", "kt"},
    {"Va_172R_kias", "kt"},
}};

std::expected<void, Error> ReadCoefficients(std::string_view file, std::string_view text,
                                            C172Data& d) {
  auto& g = d.geometry;
  auto& m = d.mass;
  auto& l = d.limits;
  auto& a = d.aero;
  auto& e = d.engine;
  auto& p = d.propeller;
  auto& gear = d.gear;
  tables::NamedValues slots = {
      {"wing_area_ft2", {&g.wing_area_ft2, "ft2"}},
      {"wing_span_ft", {&g.wing_span_ft, "ft"}},
      {"mac_ft", {&g.chord_ft, "ft"}},
      {"cg_x_in", {&g.cg.x, "in"}},
      {"cg_y_in", {&g.cg.y, "in"}},
      {"cg_z_in", {&g.cg.z, "in"}},
      {"aero_ref_x_in", {&g.aero_ref.x, "in"}},
      {"aero_ref_z_in", {&g.aero_ref.z, "in"}},
      {"thrust_x_in", {&g.thrust.x, "in"}},
      {"thrust_z_in", {&g.thrust.z, "in"}},
      {"max_gross_weight_lb", {&m.max_gross_weight_lbf, "lbf"}},
      {"Ixx_slugft2", {&m.ixx, "slug*ft2"}},
      {"Iyy_slugft2", {&m.iyy, "slug*ft2"}},
      {"Izz_slugft2", {&m.izz, "slug*ft2"}},
      {"Ixz_slugft2", {&m.ixz, "slug*ft2"}},
      {"elevator_min_deg", {&l.elevator_min_deg, "deg"}},
      {"elevator_max_deg", {&l.elevator_max_deg, "deg"}},
      {"aileron_min_deg", {&l.aileron_min_deg, "deg"}},
      {"aileron_max_deg", {&l.aileron_max_deg, "deg"}},
      {"rudder_max_deg", {&l.rudder_max_deg, "deg"}},
      {"flap_max_deg", {&l.flap_max_deg, "deg"}},
      {"flap_time_0_to_10_s", {&l.flap_segment_time_s[0], "s"}},
      {"flap_time_10_to_20_s", {&l.flap_segment_time_s[1], "s"}},
      {"flap_time_20_to_30_s", {&l.flap_segment_time_s[2], "s"}},
      {"nose_steer_max_deg", {&l.nose_steer_max_deg, "deg"}},
      {"alpha_stall_hyst_min_rad", {&a.alpha_stall_clear_rad, "rad"}},
      {"alpha_stall_hyst_max_rad", {&a.alpha_stall_set_rad, "rad"}},
      {"CLde", {&a.cl_elevator, "1/rad"}},
      {"CLadot", {&a.cl_alpha_dot, "1/rad"}},
      {"CLq", {&a.cl_q, "1/rad"}},
      {"CD0", {&a.cd0, "-"}},
      {"CDde", {&a.cd_elevator, "1/rad"}},
      {"CDbeta", {&a.cd_beta, "1/rad"}},
      // Two cross-check rows the model uses: the UIUC polar (c172_model.h, C172DragPolar).
      {"xcheck.uiuc.CD0", {&a.cd0_polar, "-"}},
      {"xcheck.uiuc.K_induced", {&a.k_induced, "-"}},
      {"CYda", {&a.cy_aileron, "1/rad"}},
      {"CYdr", {&a.cy_rudder, "1/rad"}},
      {"Clp", {&a.cl_roll_p, "1/rad"}},
      {"Clda", {&a.cl_roll_aileron, "1/rad"}},
      {"Cldr", {&a.cl_roll_rudder, "1/rad"}},
      {"Cm0", {&a.cm0, "-"}},
      {"Cmalpha", {&a.cm_alpha, "1/rad"}},
      {"Cmq", {&a.cm_q, "1/rad"}},
      {"Cmadot", {&a.cm_alpha_dot, "1/rad"}},
      {"Cmde", {&a.cm_elevator, "1/rad"}},
      {"Cnp", {&a.cn_p, "1/rad"}},
      {"Cnr", {&a.cn_r, "1/rad"}},
      {"Cnda", {&a.cn_aileron, "1/rad"}},
      {"Cndr", {&a.cn_rudder, "1/rad"}},
      {"engine_max_power_hp", {&e.max_power_hp, "hp"}},
      {"engine_max_rpm", {&e.max_rpm, "rpm"}},
      {"engine_idle_rpm", {&e.idle_rpm, "rpm"}},
      {"engine_min_manifold_inHg", {&e.min_manifold_inhg, "inHg"}},
      {"engine_max_manifold_inHg", {&e.max_manifold_inhg, "inHg"}},
      {"prop_diameter_in", {&p.diameter_in, "in"}},
      {"prop_Ixx_slugft2", {&p.ixx_slug_ft2, "slug*ft2"}},
      {"gear_nose_x_in", {&gear.nose.x, "in"}},
      {"gear_nose_z_in", {&gear.nose.z, "in"}},
      {"gear_main_x_in", {&gear.main.x, "in"}},
      {"gear_main_y_in", {&gear.main.y, "in"}},
      {"gear_main_z_in", {&gear.main.z, "in"}},
      {"gear_nose_spring_lbft", {&gear.nose_spring_lbf_ft, "lbf/ft"}},
      {"gear_nose_damping_lbfts", {&gear.nose_damping_lbf_s_ft, "lbf*s/ft"}},
      {"gear_main_spring_lbft", {&gear.main_spring_lbf_ft, "lbf/ft"}},
      {"gear_main_damping_lbfts", {&gear.main_damping_lbf_s_ft, "lbf*s/ft"}},
      {"gear_static_friction", {&gear.static_friction, "-"}},
      {"gear_dynamic_friction", {&gear.dynamic_friction, "-"}},
      {"gear_rolling_friction", {&gear.rolling_friction, "-"}},
  };
  for (const auto& [name, unit] : kUnusedNames)
    slots.emplace(std::string(name), Slot{nullptr, unit});

  // Cross-check rows ("xcheck.*": other variants' figures, kept for comparison) are not
  // the model's.
  return tables::ReadNamedValues(file, text, slots, 3, "xcheck.");
}

// --- structure_points.csv: "name,x_in,y_in,z_in,source".

constexpr std::array<std::string_view, kStructurePointCount> kStructureNames = {
    "left_wing_tip", "right_wing_tip", "propeller_tip", "tail", "belly"};

std::expected<void, Error> ReadStructure(std::string_view file, std::string_view text,
                                         C172Data& d) {
  const std::vector<tables::CsvLine> lines = tables::SplitCsv(text);
  if (lines.empty()) return At(file, 1, "expected a header line, found an empty file");
  const auto& header = lines.front().fields;
  if (header.size() != 5 || header[0] != "name" || header[1] != "x_in" || header[2] != "y_in" ||
      header[3] != "z_in" || header[4] != "source")
    return At(file, lines.front().line_number, "expected header 'name,x_in,y_in,z_in,source'");
  std::array<bool, kStructurePointCount> seen{};
  for (size_t i = 1; i < lines.size(); ++i) {
    const tables::CsvLine& line = lines[i];
    if (line.fields.size() < 4)
      return At(file, line.line_number,
                "expected name, x_in, y_in, z_in, found " + std::to_string(line.fields.size()) +
                    " fields");
    const auto known = std::find(kStructureNames.begin(), kStructureNames.end(), line.fields[0]);
    if (known == kStructureNames.end())
      return At(file, line.line_number,
                "unknown structure point '" + std::string(line.fields[0]) + "'");
    const auto index = static_cast<size_t>(known - kStructureNames.begin());
    if (seen[index])
      return At(file, line.line_number, "'" + std::string(line.fields[0]) + "' given twice");
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      const auto v = tables::ParseNumber(line.fields[1 + k]);
      if (!v) return At(file, line.line_number, "expected a finite number, found " + v.error());
      xyz[k] = *v;
    }
    d.structure[index] = {xyz[0], xyz[1], xyz[2]};
    seen[index] = true;
  }
  for (size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      return At(file, lines.back().line_number + 1,
                "missing '" + std::string(kStructureNames[i]) + "'");
  return {};
}

// --- Tables.

// Reads one breakpoint cell; an axis must be strictly increasing.
template <int kCount>
std::expected<void, Error> CheckIncreasing(std::string_view file, int line,
                                           const BreakpointAxis<kCount>& axis, int filled) {
  if (filled > 0 && !(axis.x[filled] > axis.x[filled - 1]))
    return At(file, line,
              "breakpoints must increase strictly, found " + std::to_string(axis.x[filled]) +
                  " after " + std::to_string(axis.x[filled - 1]));
  return {};
}

template <int kCount>
std::expected<void, Error> ParseTable1D(std::string_view file, std::string_view text,
                                        std::string_view row_variable, std::string_view value_name,
                                        BreakpointTable1D<kCount>& out) {
  const std::vector<tables::CsvLine> lines = tables::SplitCsv(text);
  if (lines.empty()) return At(file, 1, "expected a header line, found an empty file");
  const auto& header = lines.front().fields;
  if (header.size() != 2 || header[0] != row_variable || header[1] != value_name)
    return At(
        file, lines.front().line_number,
        "expected header '" + std::string(row_variable) + "," + std::string(value_name) + "'");
  if (static_cast<int>(lines.size()) - 1 != kCount)
    return At(
        file, lines.back().line_number,
        "expected " + std::to_string(kCount) + " rows, found " + std::to_string(lines.size() - 1));
  for (int r = 0; r < kCount; ++r) {
    const tables::CsvLine& line = lines[static_cast<size_t>(r) + 1];
    if (line.fields.size() != 2)
      return At(file, line.line_number,
                "expected 2 fields, found " + std::to_string(line.fields.size()));
    const auto x = tables::ParseNumber(line.fields[0]);
    const auto y = tables::ParseNumber(line.fields[1]);
    if (!x) return At(file, line.line_number, "expected a number, found " + x.error());
    if (!y) return At(file, line.line_number, "expected a number, found " + y.error());
    out.axis.x[r] = *x;
    out.y[r] = *y;
    if (auto ok = CheckIncreasing(file, line.line_number, out.axis, r); !ok) return ok;
  }
  out.axis.Finish();
  return {};
}

template <int kRows, int kColumns>
std::expected<void, Error> ParseTable2D(std::string_view file, std::string_view text,
                                        std::string_view row_variable,
                                        std::string_view column_variable,
                                        BreakpointTable2D<kRows, kColumns>& out) {
  const std::vector<tables::CsvLine> lines = tables::SplitCsv(text);
  if (lines.empty()) return At(file, 1, "expected a header line, found an empty file");
  const std::string corner = std::string(row_variable) + "|" + std::string(column_variable);
  const auto& header = lines.front().fields;
  if (header.empty() || header[0] != corner)
    return At(file, lines.front().line_number,
              "expected the header to start with '" + corner + "'");
  if (static_cast<int>(header.size()) - 1 != kColumns)
    return At(file, lines.front().line_number,
              "expected " + std::to_string(kColumns) + " column breakpoints, found " +
                  std::to_string(header.size() - 1));
  for (int c = 0; c < kColumns; ++c) {
    const auto x = tables::ParseNumber(header[static_cast<size_t>(c) + 1]);
    if (!x) return At(file, lines.front().line_number, "expected a number, found " + x.error());
    out.columns.x[c] = *x;
    if (auto ok = CheckIncreasing(file, lines.front().line_number, out.columns, c); !ok) return ok;
  }
  if (static_cast<int>(lines.size()) - 1 != kRows)
    return At(
        file, lines.back().line_number,
        "expected " + std::to_string(kRows) + " rows, found " + std::to_string(lines.size() - 1));
  for (int r = 0; r < kRows; ++r) {
    const tables::CsvLine& line = lines[static_cast<size_t>(r) + 1];
    if (static_cast<int>(line.fields.size()) != kColumns + 1)
      return At(file, line.line_number,
                "expected " + std::to_string(kColumns + 1) + " fields, found " +
                    std::to_string(line.fields.size()));
    const auto x = tables::ParseNumber(line.fields[0]);
    if (!x) return At(file, line.line_number, "expected a number, found " + x.error());
    out.rows.x[r] = *x;
    if (auto ok = CheckIncreasing(file, line.line_number, out.rows, r); !ok) return ok;
    for (int c = 0; c < kColumns; ++c) {
      const auto v = tables::ParseNumber(line.fields[static_cast<size_t>(c) + 1]);
      if (!v) return At(file, line.line_number, "expected a number, found " + v.error());
      out.values[r][c] = *v;
    }
  }
  out.rows.Finish();
  out.columns.Finish();
  return {};
}

// Physical sanity of values that parsed: a file of the right shape can still hold a
// wrong number, but not a negative mass or an inverted limit.
std::expected<void, Error> CheckPlausible(const C172Data& d) {
  const auto fail = [](const std::string& what) {
    return std::unexpected(Error{"coefficients.csv: " + what});
  };
  const auto& g = d.geometry;
  if (!(g.wing_area_ft2 > 0 && g.wing_span_ft > 0 && g.chord_ft > 0))
    return fail("wing area, span and chord must be positive");
  if (!(d.mass.max_gross_weight_lbf > 0)) return fail("max_gross_weight_lb must be positive");
  const auto& m = d.mass;
  if (!(m.ixx > 0 && m.iyy > 0 && m.izz > 0 && m.ixx * m.izz > m.ixz * m.ixz))
    return fail("inertias must be positive and Ixx Izz > Ixz^2");
  const auto& l = d.limits;
  if (!(l.elevator_min_deg < 0 && l.elevator_max_deg > 0 && l.aileron_min_deg < 0 &&
        l.aileron_max_deg > 0 && l.rudder_max_deg > 0 && l.nose_steer_max_deg > 0))
    return fail("control limits must bracket zero");
  // The flap lever has detents 0/10/20/30 deg, one traverse time per 10 deg segment.
  if (l.flap_max_deg != 30.0) return fail("flap_max_deg must be 30 (detents 0/10/20/30)");
  for (double t : l.flap_segment_time_s)
    if (!(t > 0)) return fail("flap traverse times must be positive");
  if (!(d.aero.alpha_stall_clear_rad < d.aero.alpha_stall_set_rad))
    return fail("alpha_stall_hyst_min_rad must be below alpha_stall_hyst_max_rad");
  const auto& e = d.engine;
  if (!(e.max_power_hp > 0 && e.max_rpm > e.idle_rpm && e.idle_rpm > 0 && e.min_manifold_inhg > 0 &&
        e.max_manifold_inhg > e.min_manifold_inhg))
    return fail("engine power, rpm and manifold pressures must be positive and ordered");
  if (!(d.propeller.diameter_in > 0 && d.propeller.ixx_slug_ft2 > 0))
    return fail("propeller diameter and inertia must be positive");
  if (!(d.aero.cd0_polar > 0 && d.aero.k_induced > 0))
    return fail("xcheck.uiuc.CD0 and xcheck.uiuc.K_induced must be positive");
  const auto& gear = d.gear;
  if (!(gear.nose_spring_lbf_ft > 0 && gear.main_spring_lbf_ft > 0 &&
        gear.nose_damping_lbf_s_ft >= 0 && gear.main_damping_lbf_s_ft >= 0))
    return fail("gear springs must be positive and damping non-negative");
  if (!(gear.rolling_friction >= 0 && gear.rolling_friction <= gear.dynamic_friction &&
        gear.dynamic_friction <= gear.static_friction && gear.static_friction <= 2.0))
    return fail("gear friction must satisfy 0 <= rolling <= dynamic <= static <= 2");
  if (!(gear.main.y > 0))
    return fail("gear_main_y_in must be positive (the right main; the left mirrors it)");
  // The aerodynamics locates alpha once for CYp, CYr and Clr.
  const auto& t = d.tables;
  if (t.cy_p.rows.x != t.cy_r.rows.x || t.cy_p.rows.x != t.cl_roll_r.rows.x)
    return std::unexpected(
        Error{"c172p_CYp.csv, c172p_CYr.csv and c172p_Clr.csv must share their alpha breakpoints"});
  // ... Clb and Cnb the beta breakpoints of CYb, and the two ground-effect tables theirs.
  if (t.cy_beta.rows.x != t.cl_roll_beta.axis.x || t.cy_beta.rows.x != t.cn_beta.axis.x)
    return std::unexpected(
        Error{"c172p_CYb.csv, c172p_Clb.csv and c172p_Cnb.csv must share their beta breakpoints"});
  if (t.cl_wbh.columns.x[0] != 0.0 || t.cl_wbh.columns.x[1] != 1.0)
    return std::unexpected(Error{"c172p_CLwbh.csv: the stall_hyst_norm columns must be 0 and 1"});
  if (d.propeller.ct.rows.x != d.propeller.cp.rows.x ||
      d.propeller.ct.columns.x != d.propeller.cp.columns.x)
    return std::unexpected(Error{
        "naca640_2blade_C_THRUST.csv and naca640_2blade_C_POWER.csv must share their breakpoints"});
  if (t.k_cl_ground.axis.x != t.k_cd_ground.axis.x)
    return std::unexpected(
        Error{"c172p_kCLge.csv and c172p_kCDge.csv must share their h/b breakpoints"});
  return {};
}

}  // namespace

const char* ToString(C172StructurePoint point) {
  switch (point) {
    case kLeftWingTip:
      return "left wing tip";
    case kRightWingTip:
      return "right wing tip";
    case kPropellerTip:
      return "propeller tip";
    case kTail:
      return "tail";
    case kBelly:
      return "belly";
    case kStructurePointCount:
      break;
  }
  return "unknown";
}

std::span<const std::string_view> C172DataFileNames() { return kFileNames; }

std::expected<C172Data, Error> LoadC172Data(const TextSource& source) {
  C172Data d;
  auto& t = d.tables;
  auto& p = d.propeller;
  using Reader = std::function<std::expected<void, Error>(std::string_view, std::string_view)>;
  const auto one = [](auto& table, std::string_view row, std::string_view value) -> Reader {
    return [&table, row, value](std::string_view name, std::string_view text) {
      return ParseTable1D(name, text, row, value, table);
    };
  };
  const auto two = [](auto& table, std::string_view row, std::string_view column) -> Reader {
    return [&table, row, column](std::string_view name, std::string_view text) {
      return ParseTable2D(name, text, row, column, table);
    };
  };
  const std::array<Reader, kFileNames.size()> readers = {
      [&d](std::string_view name, std::string_view text) {
        return ReadCoefficients(name, text, d);
      },
      [&d](std::string_view name, std::string_view text) { return ReadStructure(name, text, d); },
      two(t.cl_wbh, "alpha_rad", "stall_hyst_norm"),
      one(t.cl_flap, "flap_deg", "value"),
      two(t.cd_wbh, "alpha_rad", "flap_deg"),
      one(t.cd_flap, "flap_deg", "value"),
      two(t.cy_beta, "beta_rad", "flap_deg"),
      two(t.cy_p, "alpha_rad", "flap_deg"),
      two(t.cy_r, "alpha_rad", "flap_deg"),
      one(t.cl_roll_beta, "beta_rad", "value"),
      two(t.cl_roll_r, "alpha_rad", "flap_deg"),
      one(t.cm_flap, "flap_deg", "value"),
      one(t.cn_beta, "beta_rad", "value"),
      one(t.k_cl_ground, "h_over_b", "value"),
      one(t.k_cd_ground, "h_over_b", "value"),
      two(p.ct, "J", "blade_angle_deg"),
      two(p.cp, "J", "blade_angle_deg"),
      one(p.ct_mach, "helical_tip_mach", "CT_factor"),
      one(p.cp_mach, "helical_tip_mach", "CP_factor"),
  };
  for (size_t i = 0; i < kFileNames.size(); ++i) {
    auto text = source(kFileNames[i]);
    if (!text) return std::unexpected(text.error().WithContext(std::string(kFileNames[i])));
    if (auto read = readers[i](kFileNames[i], *text); !read) return std::unexpected(read.error());
  }
  if (auto plausible = CheckPlausible(d); !plausible) return std::unexpected(plausible.error());
  return d;
}

std::expected<C172Data, Error> LoadEmbeddedC172Data() {
  return LoadC172Data(EmbeddedTextSource(EmbeddedC172DataFiles()));
}

}  // namespace sortie::aircraft

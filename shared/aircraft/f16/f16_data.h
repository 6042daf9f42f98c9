// The F-16 data set (Stevens & Lewis tables from NASA TP-1538) as loaded from its files:
// aerodynamic tables, analytic aero terms, engine, mass properties, limits, actuators and
// the air-data constants. Loading happens once, before any simulation; the result is an
// immutable value that any thread may read. Units are the reference's own (ft, lbf,
// slug, deg); shared/aircraft/f16/f16_model.h turns them into the SI model.
#pragma once

#include <expected>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "shared/atmosphere/tp1538.h"
#include "shared/common/embedded_file.h"
#include "shared/common/error.h"
#include "shared/tables/lookup.h"

namespace sortie::aircraft {

// Alpha -10..45 deg step 5 (12 rows); elevator -24..24 step 12; abs(beta) 0..30 step 5;
// beta -30..30 step 10; Mach 0..1 step 0.2; altitude 0..50000 ft step 10000.
inline constexpr tables::UniformAxis kAlphaAxisDeg{5.0, -2, 9};
inline constexpr tables::UniformAxis kElevatorAxisDeg{12.0, -2, 2};
inline constexpr tables::UniformAxis kAbsBetaAxisDeg{5.0, 0, 6};
inline constexpr tables::UniformAxis kBetaAxisDeg{10.0, -3, 3};
inline constexpr tables::UniformAxis kMachAxis{0.2, 0, 5};
inline constexpr tables::UniformAxis kAltitudeAxisFt{10000.0, 0, 5};

// Columns of the damping table, in file order.
enum DampingColumn { kCXq, kCYr, kCYp, kCZq, kClr, kClp, kCmq, kCnr, kCnp, kDampingColumns };

struct F16AeroTables {
  tables::Table2D<12, 5> cx;    // CX0(alpha, elevator)
  tables::Table1D<12> cz;       // CZ0(alpha)
  tables::Table2D<12, 5> cm;    // Cm0(alpha, elevator), about 0.35 cbar
  tables::Table2D<12, 7> cl;    // Cl0(alpha, |beta|), odd in beta
  tables::Table2D<12, 7> cn;    // Cn0(alpha, |beta|), odd in beta
  tables::Table2D<12, 7> dlda;  // per aileron/20 deg
  tables::Table2D<12, 7> dldr;  // per rudder/30 deg
  tables::Table2D<12, 7> dnda;
  tables::Table2D<12, 7> dndr;
  tables::Table1D<12, kDampingColumns> damping;  // per radian of non-dimensional rate
};

// The analytic terms of the coefficient build-up.
struct F16AeroConstants {
  double cy_beta_per_deg = 0.0;   // CY per degree of sideslip
  double cy_aileron = 0.0;        // CY at aileron = aileron_norm
  double cy_rudder = 0.0;         // CY at rudder = rudder_norm
  double cz_beta_scale_deg = 0.0; // CZ0 (1 - (beta/scale)^2)
  double cz_elevator = 0.0;       // CZ at elevator = 25 deg
  double aileron_norm_deg = 0.0;
  double rudder_norm_deg = 0.0;
};

struct F16EngineData {
  tables::Table2D<6, 6> thrust_idle_lbf;  // power 0 %, rows Mach, columns altitude
  tables::Table2D<6, 6> thrust_mil_lbf;   // power 50 %
  tables::Table2D<6, 6> thrust_max_lbf;   // power 100 %
  double tgear_break = 0.0;               // throttle where the gearing changes slope
  double tgear_slope_low = 0.0;           // percent per unit throttle below the break
  double tgear_slope_high = 0.0;
  double tgear_offset_high = 0.0;         // percent
  double power_mil = 0.0;                 // percent at military power
  double rtau_low = 0.0;                  // 1/s for power error <= 25 %
  double rtau_high = 0.0;                 // 1/s for power error >= 50 %
  double rtau_a = 0.0;                    // rtau = a + b dp in between
  double rtau_b = 0.0;
  double rate_afterburner = 0.0;          // 1/s whenever actual power >= 50 %
  double crossover_target_up = 0.0;       // percent
  double crossover_target_down = 0.0;     // percent
};

// Mass properties and geometry in the reference's units, plus the rounded constants
// the book's program used to produce its published numbers.
struct F16MassData {
  double weight_lbf = 0.0, g_ft_s2 = 0.0, mass_slug = 0.0;
  double ixx = 0.0, iyy = 0.0, izz = 0.0, ixz = 0.0, ixy = 0.0, iyz = 0.0;  // slug ft^2
  double wing_area_ft2 = 0.0, span_ft = 0.0, chord_ft = 0.0;
  double xcg_ref = 0.0, xcg_nominal = 0.0;  // fractions of cbar, positive aft
  double engine_momentum_slug_ft2_s = 0.0;  // along +body x
  double inverse_mass_book_per_slug = 0.0;
  double c[9] = {};                          // rounded c1..c9 of the book's program
};

struct F16Limits {
  double throttle_min = 0.0, throttle_max = 0.0;
  double elevator_max_deg = 0.0, aileron_max_deg = 0.0, rudder_max_deg = 0.0;
};

struct F16ActuatorData {
  double time_constant_s = 0.0;
  double elevator_rate_max_deg_s = 0.0, aileron_rate_max_deg_s = 0.0, rudder_rate_max_deg_s = 0.0;
};

struct F16Data {
  F16AeroTables aero;
  F16AeroConstants aero_constants;
  F16EngineData engine;
  F16MassData mass;
  F16Limits limits;
  F16ActuatorData actuators;
  atmosphere::Tp1538Constants atmosphere;
  double rad_to_deg_reference = 0.0;  // the reference program's 57.29578
};

// The loader reads its files through a TextSource (shared/common/embedded_file.h).

// The data files the loader reads, in the order it reads them.
std::span<const std::string_view> F16DataFileNames();

// Loads and validates every file. Fails with "<file>:<line>: ..." on the first problem:
// a missing file, a wrong header, a missing or extra row, a non-numeric cell, an
// unknown, duplicated or missing constant, or a constant in the wrong unit.
std::expected<F16Data, Error> LoadF16Data(const TextSource& source);

// The data files compiled into the binary (generated at build time).
std::span<const EmbeddedFile> EmbeddedF16DataFiles();

// LoadF16Data over the embedded files.
std::expected<F16Data, Error> LoadEmbeddedF16Data();

}  // namespace sortie::aircraft

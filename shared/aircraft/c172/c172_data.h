// The Cessna 172 data set (the JSBSim c172p build-up, its 160 hp engine, the NACA
// Report 640 propeller charts for its 75-inch fixed-pitch propeller, and the
// airframe's structure points) as loaded from its files.
// Loading happens once, before any simulation; the result is an immutable value that
// any thread may read. Units are the files' own (ft, in, lbf, slug ft^2, deg, rad);
// shared/aircraft/c172/c172_model.h turns them into the SI model.
#pragma once

#include <array>
#include <expected>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "shared/aircraft/c172/c172_table.h"
#include "shared/common/embedded_file.h"
#include "shared/common/error.h"

namespace sortie::aircraft {

// A location in JSBSim's structural frame: x aft, y right, z up, inches, from an
// origin near the firewall (the data README's convention).
struct C172StationIn {
  double x = 0.0, y = 0.0, z = 0.0;
};

struct C172GeometryData {
  double wing_area_ft2 = 0.0, wing_span_ft = 0.0, chord_ft = 0.0;
  C172StationIn cg;        // the mass-balance c.g.
  C172StationIn aero_ref;  // AERORP: the aerodynamic moments are about it, the forces act at it
  C172StationIn thrust;    // the propeller hub
};

struct C172MassData {
  double max_gross_weight_lbf =
      0.0;  // the inertias below are taken as the aircraft's at this weight
  double ixx = 0.0, iyy = 0.0, izz = 0.0, ixz = 0.0;  // slug ft^2
};

struct C172LimitsData {
  double elevator_min_deg = 0.0, elevator_max_deg = 0.0;  // negative = trailing edge up
  double aileron_min_deg = 0.0, aileron_max_deg = 0.0;    // the left aileron; the right mirrors it
  double rudder_max_deg = 0.0;                            // +-
  double flap_max_deg = 0.0;                              // detents every 10 deg up to this
  std::array<double, 3> flap_segment_time_s{};            // 0->10, 10->20, 20->30 deg
  double nose_steer_max_deg = 0.0;                        // +-
};

// The scalar terms of the build-up (see the data README and c172_aero.h), per radian.
struct C172AeroDerivatives {
  double cl_elevator = 0.0, cl_alpha_dot = 0.0, cl_q = 0.0;
  double cd0 = 0.0, cd_elevator = 0.0, cd_beta = 0.0;
  // The UIUC/LaRCsim parabolic polar, CD = cd0_polar + k_induced CL^2 (the rows
  // xcheck.uiuc.CD0 and xcheck.uiuc.K_induced): the cross-check drag polar
  // (c172_model.h, C172DragPolar, says why it is not the default).
  double cd0_polar = 0.0, k_induced = 0.0;
  double cy_aileron = 0.0, cy_rudder = 0.0;
  double cl_roll_p = 0.0, cl_roll_aileron = 0.0, cl_roll_rudder = 0.0;
  double cm0 = 0.0, cm_alpha = 0.0, cm_q = 0.0, cm_alpha_dot = 0.0, cm_elevator = 0.0;
  double cn_p = 0.0, cn_r = 0.0, cn_aileron = 0.0, cn_rudder = 0.0;
  double alpha_stall_clear_rad = 0.0;  // hysteresis: the stalled branch is left below this
  double alpha_stall_set_rad = 0.0;    // ... and taken above this
};

struct C172AeroTables {
  BreakpointTable1D<4> cd_flap;       // CDDf(flap_deg)
  BreakpointTable2D<26, 4> cd_wbh;    // CDwbh(alpha_rad, flap_deg)
  BreakpointTable1D<4> cl_flap;       // CLDf(flap_deg)
  BreakpointTable2D<17, 2> cl_wbh;    // CLwbh(alpha_rad, stall_hyst_norm)
  BreakpointTable2D<3, 2> cy_beta;    // CYb(beta_rad, flap_deg)
  BreakpointTable2D<2, 2> cy_p;       // CYp(alpha_rad, flap_deg)
  BreakpointTable2D<2, 2> cy_r;       // CYr(alpha_rad, flap_deg)
  BreakpointTable1D<3> cl_roll_beta;  // Clb(beta_rad)
  BreakpointTable2D<2, 2> cl_roll_r;  // Clr(alpha_rad, flap_deg)
  BreakpointTable1D<4> cm_flap;       // Cmdf(flap_deg)
  BreakpointTable1D<3> cn_beta;       // Cnb(beta_rad)
  BreakpointTable1D<13> k_cd_ground;  // kCDge(h/b)
  BreakpointTable1D<13> k_cl_ground;  // kCLge(h/b)
};

struct C172EngineData {
  double max_power_hp = 0.0, max_rpm = 0.0, idle_rpm = 0.0;
  double min_manifold_inhg = 0.0, max_manifold_inhg = 0.0;
};

struct C172PropellerData {
  double diameter_in = 0.0;
  double ixx_slug_ft2 = 0.0;
  // NACA Report 640's two-blade propeller: CT and CP over advance ratio J (rows) and
  // the blade angle at 0.75 of the radius in deg (columns 15, 20, 25, 30).
  BreakpointTable2D<19, 4> ct;
  BreakpointTable2D<19, 4> cp;
  BreakpointTable1D<2> ct_mach;  // CT factor(helical tip Mach)
  BreakpointTable1D<3> cp_mach;  // CP factor(helical tip Mach)
};

struct C172GearData {
  C172StationIn nose;  // contact point
  C172StationIn main;  // the right main; the left is at -y
  double nose_spring_lbf_ft = 0.0, nose_damping_lbf_s_ft = 0.0;
  double main_spring_lbf_ft = 0.0, main_damping_lbf_s_ft = 0.0;
  double static_friction = 0.0, dynamic_friction = 0.0, rolling_friction = 0.0;
};

// Points of the airframe other than the wheels that must never meet the ground.
enum C172StructurePoint {
  kLeftWingTip,
  kRightWingTip,
  kPropellerTip,
  kTail,
  kBelly,
  kStructurePointCount
};
const char* ToString(C172StructurePoint point);  // "left wing tip", ...

struct C172Data {
  C172GeometryData geometry;
  C172MassData mass;
  C172LimitsData limits;
  C172AeroDerivatives aero;
  C172AeroTables tables;
  C172EngineData engine;
  C172PropellerData propeller;
  C172GearData gear;
  std::array<C172StationIn, kStructurePointCount> structure{};
};

// The loader reads its files through a TextSource (shared/common/embedded_file.h).

// The data files the loader reads, in the order it reads them.
std::span<const std::string_view> C172DataFileNames();

// Loads and validates every file. Fails with "<file>:<line>: ..." on the first problem:
// a missing file, a wrong header, a wrong number of rows or columns, breakpoints not
// strictly increasing, a non-numeric cell, an unknown, duplicated or missing name, or a
// value in the wrong unit; then the physical sanity of what parsed (positive mass and
// springs, ordered limits).
std::expected<C172Data, Error> LoadC172Data(const TextSource& source);

// The data files compiled into the binary (generated at build time).
std::span<const EmbeddedFile> EmbeddedC172DataFiles();

// LoadC172Data over the embedded files.
std::expected<C172Data, Error> LoadEmbeddedC172Data();

}  // namespace sortie::aircraft

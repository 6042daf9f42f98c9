// The F-16 model: the loaded data set plus the choices that turn it into SI equations
// of motion (constant convention, c.g. position). Built once, then immutable; any number
// of aircraft and threads may share one model by const reference.
#pragma once

#include <expected>

#include <array>

#include "shared/aircraft/f16/f16_data.h"
#include "shared/common/error.h"
#include "shared/control/actuator.h"
#include "shared/control/rate_loop.h"
#include "shared/control/stick_shaping.h"
#include "shared/dynamics/rigid_body.h"

namespace sortie::aircraft {

// Which constants drive the equations of motion.
enum class F16Constants {
  // The exact mass properties of Appendix A (W = 20500 lbf, the tabulated inertias) and
  // 180/pi for angles: the physically consistent model, the default for flight.
  kExact,
  // The rounded constants of the book's program (1/m = 1.57e-3 1/slug, c1..c9 to four
  // figures, 57.29578 deg/rad): reproduces the published check numbers digit for digit.
  kTextbook,
};

struct F16Options {
  double xcg = 0.35;  // c.g. position, fraction of cbar, positive aft (book: 0.30..0.40)
  F16Constants constants = F16Constants::kExact;
};

// Accepted c.g. range: well beyond the book's 0.30..0.40 but short of positions where the
// c.g. transfer of the tables would be meaningless.
inline constexpr double kF16MinXcg = 0.10;
inline constexpr double kF16MaxXcg = 0.60;

// The aerodynamic tables regrouped for the step: tables on the same axes interleaved,
// so one look-up reads them all (see tables::PackedTable2D). Built from F16Data.
struct F16PackedAero {
  enum ElevatorChannel { kCx, kCm };
  enum AbsBetaChannel { kCl, kCn };
  enum BetaChannel { kDlda, kDldr, kDnda, kDndr };
  tables::PackedTable2D<12, 5, 2> by_alpha_elevator;  // CX0, Cm0
  tables::PackedTable2D<12, 7, 2> by_alpha_abs_beta;  // Cl0, Cn0
  tables::PackedTable2D<12, 7, 4> by_alpha_beta;      // DLDA, DLDR, DNDA, DNDR
};

struct F16Model {
  F16Data data;  // tables and constants as loaded (reference units)
  F16PackedAero packed;  // the same aerodynamic tables, regrouped for the step
  F16Constants constants = F16Constants::kExact;
  double xcg = 0.35;

  // Derived once from `data` and the options, SI:
  dynamics::MassProperties mass;  // incl. engine angular momentum along +x
  double gravity_mps2 = 0.0;
  double wing_area_m2 = 0.0;
  double span_m = 0.0;
  double chord_m = 0.0;
  double deg_per_rad_air_angles = 0.0;  // alpha and beta into the tables
  // Control limits in radians (throttle is 0..1).
  double elevator_max_rad = 0.0;
  double aileron_max_rad = 0.0;
  double rudder_max_rad = 0.0;

  // Flight control, prepared for the 1 ms step (see f16_flight_control.h).
  control::StickShaping stick_shaping;
  control::RateLoop rate_loop;
  std::array<control::ActuatorStep, 3> actuators{};  // elevator, aileron, rudder
};

// Builds a model from loaded data. Fails if xcg is outside [kF16MinXcg, kF16MaxXcg] or
// not finite.
std::expected<F16Model, Error> MakeF16Model(const F16Data& data, const F16Options& options);

// MakeF16Model over the data compiled into the binary.
std::expected<F16Model, Error> MakeEmbeddedF16Model(const F16Options& options);

}  // namespace sortie::aircraft

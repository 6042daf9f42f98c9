// The C172's handbook figures computed from the model itself, for validation against
// the Pilot's Operating Handbook (docs/VALIDATION.md, "Cessna 172"): stall speed by a
// slow deceleration, best rate of climb by trims over airspeed, cruise speed by a power
// trim, take-off ground roll by flying the run. Each flies or trims the real model
// (TickC172, TrimC172) with a scripted pilot; no figure is looked up. Load-time or tool
// computations (tens of milliseconds to a second): pure, any thread may call them.
#pragma once

#include <cstdint>
#include <expected>

#include "shared/aircraft/c172/c172_model.h"
#include "shared/common/error.h"

namespace sortie::aircraft {

struct C172StallResult {
  double calibrated_airspeed_mps = 0.0;  // the minimum reached before the break (the FAA's V_S)
  double true_airspeed_mps = 0.0;
  double alpha_rad = 0.0;  // at that minimum
  double elevator_rad = 0.0;
  double thrust_n = 0.0;         // the pilot's power holding 1 kt/s (see the .cc)
  double altitude_loss_m = 0.0;  // from the entry to the minimum speed
  bool broke = false;            // the stall flag set (alpha beyond 0.36 rad)
  double seconds = 0.0;          // simulated, entry to break
};

// Enters from a level trim at 1.25 times the 1 g stall estimate at `altitude_m`
// (flaps at `flap_detent`) and decelerates at 1 kt/s holding altitude with the
// elevator, the throttle keeping the deceleration, until the stall breaks.
std::expected<C172StallResult, Error> C172StallSpeed(const C172Model& model,
                                                     std::uint32_t flap_detent, double altitude_m);

struct C172ClimbResult {
  double best_rate_calibrated_airspeed_mps = 0.0;  // V_Y
  double best_rate_true_airspeed_mps = 0.0;
  double rate_of_climb_mps = 0.0;  // at V_Y, full throttle
  double propeller_speed_radps = 0.0;
};

// Full-throttle steady-climb trims over calibrated airspeed (55..110 kt in 1 kt steps,
// then a golden-section refinement) at `altitude_m` with the flaps at `flap_detent`.
std::expected<C172ClimbResult, Error> C172BestRateOfClimb(const C172Model& model, double altitude_m,
                                                          std::uint32_t flap_detent);

struct C172CruiseResult {
  double true_airspeed_mps = 0.0;  // level at the requested power
  double throttle = 0.0;           // above 1 when the engine cannot make that power here
  double propeller_speed_radps = 0.0;
  bool beyond_full_throttle = false;
  // Full throttle, level, at the same altitude: what the engine can make there.
  double full_throttle_true_airspeed_mps = 0.0;
  double full_throttle_power_fraction = 0.0;
};

// Level flight at `power_fraction` of the rated power at `altitude_m`, flaps up (the
// airspeed that shaft power buys, whether or not full throttle reaches it there), and
// full-throttle level flight for comparison.
std::expected<C172CruiseResult, Error> C172CruiseSpeed(const C172Model& model,
                                                       double power_fraction, double altitude_m);

struct C172TakeoffResult {
  double ground_roll_m = 0.0;  // brake release to the last wheel leaving the runway
  double lift_off_calibrated_airspeed_mps = 0.0;
  double seconds = 0.0;              // brake release to lift-off
  double lateral_deviation_m = 0.0;  // from the centreline at lift-off
};

// A take-off run on a flat, paved runway at `elevation_m`, no wind: from a ground
// start, full throttle against the brakes until the rpm settles, brakes released,
// elevator neutral and the pedals holding the heading, rotation towards 10 deg of pitch
// at `rotation_calibrated_airspeed_mps`, until all three wheels are off. A crash on the
// way (the tail striking) fails the run.
std::expected<C172TakeoffResult, Error> C172TakeoffRoll(const C172Model& model,
                                                        std::uint32_t flap_detent,
                                                        double elevation_m,
                                                        double rotation_calibrated_airspeed_mps);

}  // namespace sortie::aircraft

// A rejected input or a numerical fault found by the simulation step. It carries no
// owned strings (the step must not allocate): field and problem point to static text.
// Plain value; any thread may copy it.
#pragma once

#include <string>
#include <string_view>

namespace sortie {

struct Fault {
  std::string_view field;    // e.g. "controls.elevator_rad", "state.velocity_body_mps"
  std::string_view problem;  // e.g. "is not finite", "is outside its limits"
  double value = 0.0;        // the offending value, where there is one
};

// "controls.elevator_rad is outside its limits (value 0.61)".
std::string Describe(const Fault& fault);

}  // namespace sortie

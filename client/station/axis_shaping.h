// How a raw device axis becomes a pilot's control: a dead zone around the centre (a
// worn stick never rests at exactly zero), an exponential curve (fine control near the
// centre, full travel kept), and inversion. Pure functions, and the mapping of a
// station's axes and buttons read from a TOML file, with defaults that suit a game
// controller and a HOTAS.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>

#include "shared/common/error.h"

namespace sortie::station {

struct AxisShape {
  int axis = -1;            // the device's axis index (-1: not mapped)
  double dead_zone = 0.05;  // fraction of half travel that reads 0
  double expo = 0.0;        // 0 linear .. 1 cubic
  bool invert = false;
  bool unipolar = false;    // a throttle or brake lever: -1..1 travel read as 0..1
};

// `raw` in -1..1 (clamped; NaN reads 0) shaped: outside the dead zone rescaled so that
// the output is continuous and reaches +-1, then out = (1-expo) x + expo x^3; unipolar
// axes map -1..1 to 0..1 after inversion.
double ShapeAxis(const AxisShape& shape, double raw);

enum class Control { kRoll, kPitch, kYaw, kThrottle, kBrakeLeft, kBrakeRight };
inline constexpr std::size_t kControlCount = 6;
const char* ToString(Control control);

struct InputMapping {
  std::array<AxisShape, kControlCount> axes;
  int trigger_button = 0;
  int view_button = 3;
  int trim_up_button = -1, trim_down_button = -1;
  int flaps_down_button = -1, flaps_up_button = -1;
};

// A game controller's standard layout (SDL's database): left stick roll and pitch,
// right stick yaw, right trigger throttle, left trigger brakes, A the gun, Y the view.
InputMapping GameControllerMapping();
// A joystick or HOTAS as enumerated: axis 0 roll, 1 pitch, 2 throttle (forward is
// full), 3 rudder pedals; button 0 the gun.
InputMapping JoystickMapping();

// Reads a mapping file over `defaults`: tables [roll], [pitch], [yaw], [throttle],
// [brake_left], [brake_right] with axis, dead_zone (0..0.5), expo (0..1), invert,
// unipolar; table [buttons] with trigger, view, trim_up, trim_down, flaps_down,
// flaps_up. Fails naming the file, the key and what is wrong (an unknown key, a value
// out of range).
std::expected<InputMapping, Error> LoadInputMapping(const std::filesystem::path& file, InputMapping defaults);

}  // namespace sortie::station

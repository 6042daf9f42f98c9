// Everything a pilot's station sends to fly an aircraft, beyond the stick: wheel brakes
// and the buttons every type may give a meaning (trim, flaps). Normalised values, as
// the wire carries them; each vehicle type interprets them (an F-16 in the air ignores
// the brakes, a C172 steers its nose wheel with the pedals). Plain values.
#pragma once

#include <cstdint>
#include <expected>

#include "shared/common/fault.h"
#include "shared/control/stick_shaping.h"

namespace sortie::control {

// Button bits (the protocol's PilotInput.buttons). A held trim button moves the trim at
// the type's trim rate; a flap button moves the flap lever one detent when pressed
// (on the press, not while held).
enum Button : std::uint32_t {
  kButtonTrimNoseUp = 1u << 0,
  kButtonTrimNoseDown = 1u << 1,
  kButtonFlapsDown = 1u << 2,
  kButtonFlapsUp = 1u << 3,
};

// How a type turns the stick into control: kNormal is the type's own (the F-16's
// rate-command fly-by-wire, the C172's mechanical controls); kAssisted is a beginner's
// mode where the type has one (the C172's optional rate command). Chosen per session.
enum class ControlMode : std::uint8_t { kNormal, kAssisted };

struct PilotControls {
  StickInput stick;
  double brake_left = 0.0;   // 0 (released) .. 1 (full)
  double brake_right = 0.0;  // 0 .. 1
  std::uint32_t buttons = 0; // Button bits
};

// Checks and clamps the controls like ValidateStick (which it applies to the stick):
// brakes must be finite and within 0..1 give or take kStickClampMargin (then clamped).
// Fails naming the field ("stick.roll", "brake_left", ...).
std::expected<PilotControls, Fault> ValidatePilotControls(const PilotControls& controls);

}  // namespace sortie::control

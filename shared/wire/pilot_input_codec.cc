#include "shared/wire/pilot_input_codec.h"

namespace sortie::wire {

void EncodePilotControls(const control::PilotControls& c, bool trigger, v1::PilotInput& out) {
  out.set_stick_roll(static_cast<float>(c.stick.roll));
  out.set_stick_pitch(static_cast<float>(c.stick.pitch));
  out.set_stick_yaw(static_cast<float>(c.stick.yaw));
  out.set_throttle(static_cast<float>(c.stick.throttle));
  out.set_trigger(trigger);
  out.set_buttons(c.buttons);
  out.set_brake_left(static_cast<float>(c.brake_left));
  out.set_brake_right(static_cast<float>(c.brake_right));
}

control::PilotControls DecodePilotControls(const v1::PilotInput& in) {
  control::PilotControls c;
  c.stick = {in.stick_roll(), in.stick_pitch(), in.stick_yaw(), in.throttle()};
  c.brake_left = in.brake_left();
  c.brake_right = in.brake_right();
  c.buttons = in.buttons();
  return c;
}

namespace {

// A double as the wire's float carries it. Out of line on purpose: g++ 12.2 at -O2
// vectorises a pair of these conversions (SLP) into nothing and keeps the unrounded
// doubles, both here field by field and through a local PilotInput (the test of this
// file catches it); a call it cannot merge is left alone.
[[gnu::noinline]] double RoundedToWireFloat(double v) { return static_cast<double>(static_cast<float>(v)); }

}  // namespace

control::PilotControls AsSent(const control::PilotControls& controls) {
  control::PilotControls c = controls;
  c.stick = {RoundedToWireFloat(controls.stick.roll), RoundedToWireFloat(controls.stick.pitch),
             RoundedToWireFloat(controls.stick.yaw), RoundedToWireFloat(controls.stick.throttle)};
  c.brake_left = RoundedToWireFloat(controls.brake_left);
  c.brake_right = RoundedToWireFloat(controls.brake_right);
  return c;
}

}  // namespace sortie::wire

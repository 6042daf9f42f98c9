#include "client/station/station_input.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace sortie::station {
namespace {

// A held key moves its control this fast (full deflection in a third of a second) and
// a released one returns twice as fast; the throttle moves at a fifth a second.
constexpr double kKeyRate = 3.0, kKeyReturn = 6.0, kThrottleRate = 0.2;

double Ramp(double value, int direction, double dt) {
  if (direction != 0) return std::clamp(value + direction * kKeyRate * dt, -1.0, 1.0);
  const double step = kKeyReturn * dt;
  return std::fabs(value) <= step ? 0.0 : value - std::copysign(step, value);
}

}  // namespace

StationInput::StationInput(std::optional<InputMapping> mapping) : override_(std::move(mapping)) {
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) != 0)
    spdlog::warn("input: no joystick support ({}): flying with the keyboard", SDL_GetError());
  OpenFirstDevice();
}

StationInput::~StationInput() {
  Close();
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER);
}

void StationInput::Close() {
  if (controller_) SDL_GameControllerClose(controller_);
  else if (joystick_) SDL_JoystickClose(joystick_);
  controller_ = nullptr;
  joystick_ = nullptr;
  instance_ = -1;
}

void StationInput::OpenFirstDevice() {
  Close();
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    if (SDL_IsGameController(i)) {
      controller_ = SDL_GameControllerOpen(i);
      if (controller_) joystick_ = SDL_GameControllerGetJoystick(controller_);
      mapping_ = override_.value_or(GameControllerMapping());
    } else {
      joystick_ = SDL_JoystickOpen(i);
      mapping_ = override_.value_or(JoystickMapping());
    }
    if (joystick_) {
      instance_ = SDL_JoystickInstanceID(joystick_);
      spdlog::info("input: {}", DeviceDescription());
      return;
    }
  }
  spdlog::warn("input: no joystick or game controller found: flying with the keyboard");
}

std::string StationInput::DeviceDescription() const {
  if (!joystick_) return "keyboard (no joystick found)";
  const char* name = controller_ ? SDL_GameControllerName(controller_) : SDL_JoystickName(joystick_);
  return std::string(name ? name : "joystick") + (controller_ ? " (game controller)" : " (joystick)");
}

void StationInput::HandleEvent(const SDL_Event& e) {
  switch (e.type) {
    case SDL_JOYDEVICEADDED:
      if (!joystick_) OpenFirstDevice();
      break;
    case SDL_JOYDEVICEREMOVED:
      if (e.jdevice.which == instance_) {
        spdlog::warn("input: {} removed", DeviceDescription());
        OpenFirstDevice();
      }
      break;
    case SDL_KEYDOWN:
      if (e.key.keysym.sym == SDLK_v && e.key.repeat == 0) next_view_ = true;
      if (e.key.keysym.sym == SDLK_c && e.key.repeat == 0) mouse_yaw_ = mouse_pitch_ = 0.0;  // look ahead again
      break;
    case SDL_MOUSEMOTION:
      if (e.motion.state & SDL_BUTTON_RMASK) {
        constexpr double kRadPerPixel = 0.004;
        mouse_yaw_ = std::clamp(mouse_yaw_ + e.motion.xrel * kRadPerPixel, -2.6, 2.6);
        mouse_pitch_ = std::clamp(mouse_pitch_ - e.motion.yrel * kRadPerPixel, -0.6, 1.4);
      }
      break;
    default:
      break;
  }
}

PilotCommand StationInput::Sample(double dt) {
  PilotCommand c;
  const Uint8* keys = SDL_GetKeyboardState(nullptr);
  const auto held = [&](SDL_Scancode k) { return keys && keys[k] != 0; };
  const bool shift = held(SDL_SCANCODE_LSHIFT) || held(SDL_SCANCODE_RSHIFT);
  key_roll_ = Ramp(key_roll_, held(SDL_SCANCODE_RIGHT) - held(SDL_SCANCODE_LEFT), dt);
  key_pitch_ = Ramp(key_pitch_, held(SDL_SCANCODE_DOWN) - held(SDL_SCANCODE_UP), dt);  // down arrow pulls
  key_yaw_ = Ramp(key_yaw_, held(SDL_SCANCODE_X) - held(SDL_SCANCODE_Z), dt);
  key_throttle_ = std::clamp(key_throttle_ + (held(SDL_SCANCODE_PAGEUP) - held(SDL_SCANCODE_PAGEDOWN)) * kThrottleRate * dt,
                             0.0, 1.0);
  std::uint32_t buttons = 0;
  if (held(SDL_SCANCODE_T)) buttons |= control::kButtonTrimNoseUp;
  if (held(SDL_SCANCODE_G)) buttons |= control::kButtonTrimNoseDown;
  if (held(SDL_SCANCODE_F)) buttons |= shift ? control::kButtonFlapsUp : control::kButtonFlapsDown;
  c.trigger = held(SDL_SCANCODE_SPACE);
  const double key_brakes = held(SDL_SCANCODE_B) ? 1.0 : 0.0;
  double brake_left = key_brakes, brake_right = key_brakes;
  c.controls.stick = {key_roll_, key_pitch_, key_yaw_, key_throttle_};

  if (joystick_) {
    const auto axis = [&](Control control) -> std::optional<double> {
      const AxisShape& s = mapping_.axes[static_cast<int>(control)];
      if (s.axis < 0) return std::nullopt;
      const Sint16 raw = controller_ ? SDL_GameControllerGetAxis(controller_, static_cast<SDL_GameControllerAxis>(s.axis))
                                     : SDL_JoystickGetAxis(joystick_, s.axis);
      // Game-controller triggers read 0..32767 at rest..full: already a lever's 0..1.
      const bool trigger_axis = controller_ && (s.axis == SDL_CONTROLLER_AXIS_TRIGGERLEFT || s.axis == SDL_CONTROLLER_AXIS_TRIGGERRIGHT);
      const double x = raw / 32767.0;
      return trigger_axis && s.unipolar ? ShapeAxis({s.axis, 0.0, 0.0, false, false}, x) : ShapeAxis(s, x);
    };
    const auto button = [&](int index) {
      if (index < 0) return false;
      return (controller_ ? SDL_GameControllerGetButton(controller_, static_cast<SDL_GameControllerButton>(index))
                          : SDL_JoystickGetButton(joystick_, index)) != 0;
    };
    if (auto v = axis(Control::kRoll)) c.controls.stick.roll = *v;
    if (auto v = axis(Control::kPitch)) c.controls.stick.pitch = *v;
    if (auto v = axis(Control::kYaw)) c.controls.stick.yaw = *v;
    if (auto v = axis(Control::kThrottle)) c.controls.stick.throttle = *v;
    if (auto v = axis(Control::kBrakeLeft)) brake_left = std::max(brake_left, *v);
    if (auto v = axis(Control::kBrakeRight)) brake_right = std::max(brake_right, *v);
    c.trigger = c.trigger || button(mapping_.trigger_button);
    if (button(mapping_.trim_up_button)) buttons |= control::kButtonTrimNoseUp;
    if (button(mapping_.trim_down_button)) buttons |= control::kButtonTrimNoseDown;
    if (button(mapping_.flaps_down_button)) buttons |= control::kButtonFlapsDown;
    if (button(mapping_.flaps_up_button)) buttons |= control::kButtonFlapsUp;
    // The hat: 60 degrees to a side, 45 up, while held.
    if (SDL_JoystickNumHats(joystick_) > 0) {
      const Uint8 hat = SDL_JoystickGetHat(joystick_, 0);
      if (hat != SDL_HAT_CENTERED) {
        c.look_yaw_rad = ((hat & SDL_HAT_RIGHT) ? 1.05 : 0.0) - ((hat & SDL_HAT_LEFT) ? 1.05 : 0.0);
        c.look_pitch_rad = ((hat & SDL_HAT_UP) ? 0.79 : 0.0) - ((hat & SDL_HAT_DOWN) ? 0.3 : 0.0);
      }
    }
    const bool view_down = button(mapping_.view_button);
    if (view_down && !view_button_was_down_) next_view_ = true;
    view_button_was_down_ = view_down;
  }
  c.controls.brake_left = brake_left;
  c.controls.brake_right = brake_right;
  c.controls.buttons = buttons;
  if (c.look_yaw_rad == 0.0 && c.look_pitch_rad == 0.0) {
    c.look_yaw_rad = mouse_yaw_;
    c.look_pitch_rad = mouse_pitch_;
  }
  c.next_view = next_view_;
  next_view_ = false;
  return c;
}

}  // namespace sortie::station

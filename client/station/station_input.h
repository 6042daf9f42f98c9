// The pilot's hands: a joystick, HOTAS or game controller through SDL2 (the first one
// found, re-opened when one is plugged in), shaped by an InputMapping; the keyboard when
// there is none (arrows roll and pitch, Z and X the rudder, Page Up/Down the throttle,
// space the gun, B the brakes, F and Shift+F the flaps, T and G the trim, V the view;
// the hat, or the mouse with its right button held, looks around, C looks ahead again).
// Keyboard deflections ramp while a key is held and return when released, as a stick
// would. Render thread only (SDL's input is).
#pragma once

#include <SDL2/SDL.h>

#include <optional>
#include <string>

#include "client/station/axis_shaping.h"
#include "shared/control/pilot_controls.h"

namespace sortie::station {

struct PilotCommand {
  control::PilotControls controls;
  bool trigger = false;
  bool next_view = false;  // pressed since the last sample
  // Free look in the cockpit: the hat turns the head while held (centred on release),
  // the mouse dragged with its right button holds it where it is left.
  double look_yaw_rad = 0.0;
  double look_pitch_rad = 0.0;
};

class StationInput {
 public:
  // `mapping` replaces the device's default mapping when given. Needs SDL's joystick
  // and game-controller subsystems (it starts them).
  explicit StationInput(std::optional<InputMapping> mapping = std::nullopt);
  ~StationInput();
  StationInput(const StationInput&) = delete;
  StationInput& operator=(const StationInput&) = delete;

  // Device arrivals and removals, keys.
  void HandleEvent(const SDL_Event& event);
  // The controls now; `dt_s` since the last call (for the keyboard's ramps).
  PilotCommand Sample(double dt_s);

  bool HasDevice() const { return joystick_ != nullptr; }
  // "Thrustmaster T.16000M" or "keyboard (no joystick found)".
  std::string DeviceDescription() const;

 private:
  void OpenFirstDevice();
  void Close();

  std::optional<InputMapping> override_;
  InputMapping mapping_;
  SDL_Joystick* joystick_ = nullptr;
  SDL_GameController* controller_ = nullptr;
  SDL_JoystickID instance_ = -1;
  // Keyboard flying.
  double key_roll_ = 0.0, key_pitch_ = 0.0, key_yaw_ = 0.0, key_throttle_ = 0.7;
  bool next_view_ = false;
  bool view_button_was_down_ = false;
  double mouse_yaw_ = 0.0, mouse_pitch_ = 0.0;
};

}  // namespace sortie::station

#include "client/station/axis_shaping.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace sortie::station {

double ShapeAxis(const AxisShape& s, double raw) {
  if (!std::isfinite(raw)) raw = 0.0;
  double x = std::clamp(raw, -1.0, 1.0);
  if (s.invert) x = -x;
  if (s.unipolar) return 0.5 * (x + 1.0);  // levers have no centre: no dead zone, no curve
  const double dead = std::clamp(s.dead_zone, 0.0, 0.5);
  const double magnitude = std::fabs(x);
  if (magnitude <= dead) return 0.0;
  const double outside = (magnitude - dead) / (1.0 - dead);
  const double expo = std::clamp(s.expo, 0.0, 1.0);
  const double curved = (1.0 - expo) * outside + expo * outside * outside * outside;
  return std::copysign(curved, x);
}

const char* ToString(Control control) {
  switch (control) {
    case Control::kRoll: return "roll";
    case Control::kPitch: return "pitch";
    case Control::kYaw: return "yaw";
    case Control::kThrottle: return "throttle";
    case Control::kBrakeLeft: return "brake_left";
    case Control::kBrakeRight: return "brake_right";
  }
  return "roll";
}

InputMapping GameControllerMapping() {
  // SDL_CONTROLLER_AXIS_LEFTX 0, LEFTY 1, RIGHTX 2, RIGHTY 3, TRIGGERLEFT 4, TRIGGERRIGHT 5.
  InputMapping m;
  m.axes[static_cast<int>(Control::kRoll)] = {0, 0.08, 0.3, false, false};
  m.axes[static_cast<int>(Control::kPitch)] = {1, 0.08, 0.3, false, false};  // pulled back reads positive: pull
  m.axes[static_cast<int>(Control::kYaw)] = {2, 0.10, 0.2, false, false};
  m.axes[static_cast<int>(Control::kThrottle)] = {5, 0.0, 0.0, false, true};
  m.axes[static_cast<int>(Control::kBrakeLeft)] = {4, 0.0, 0.0, false, true};
  m.axes[static_cast<int>(Control::kBrakeRight)] = {4, 0.0, 0.0, false, true};
  m.trigger_button = 0;  // A
  m.view_button = 3;     // Y
  return m;
}

InputMapping JoystickMapping() {
  InputMapping m;
  m.axes[static_cast<int>(Control::kRoll)] = {0, 0.03, 0.2, false, false};
  m.axes[static_cast<int>(Control::kPitch)] = {1, 0.03, 0.2, false, false};
  m.axes[static_cast<int>(Control::kThrottle)] = {2, 0.0, 0.0, true, true};  // forward (-1) is full power
  m.axes[static_cast<int>(Control::kYaw)] = {3, 0.05, 0.0, false, false};
  m.axes[static_cast<int>(Control::kBrakeLeft)] = {-1, 0.0, 0.0, false, true};
  m.axes[static_cast<int>(Control::kBrakeRight)] = {-1, 0.0, 0.0, false, true};
  m.trigger_button = 0;
  m.view_button = 1;
  return m;
}

std::expected<InputMapping, Error> LoadInputMapping(const std::filesystem::path& file, InputMapping m) {
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    return std::unexpected(Error{file.string() + ": " + std::string(e.description())});
  }
  const auto fail = [&](const std::string& what) { return std::unexpected(Error{file.string() + ": " + what}); };
  for (const auto& [key, node] : root) {
    const std::string_view name = key.str();
    const toml::table* t = node.as_table();
    if (!t) return fail(std::string(name) + " must be a table");
    if (name == "buttons") {
      for (const auto& [button, value] : *t) {
        const auto index = value.value<int64_t>();
        if (!index || *index < -1 || *index > 63) return fail("buttons." + std::string(button.str()) + " must be -1..63");
        const int i = static_cast<int>(*index);
        const std::string_view b = button.str();
        if (b == "trigger") m.trigger_button = i;
        else if (b == "view") m.view_button = i;
        else if (b == "trim_up") m.trim_up_button = i;
        else if (b == "trim_down") m.trim_down_button = i;
        else if (b == "flaps_down") m.flaps_down_button = i;
        else if (b == "flaps_up") m.flaps_up_button = i;
        else return fail("buttons." + std::string(b) + " is not a button (trigger, view, trim_up, trim_down, flaps_down, flaps_up)");
      }
      continue;
    }
    std::size_t control = kControlCount;
    for (std::size_t c = 0; c < kControlCount; ++c)
      if (name == ToString(static_cast<Control>(c))) control = c;
    if (control == kControlCount)
      return fail(std::string(name) + " is not a control (roll, pitch, yaw, throttle, brake_left, brake_right, buttons)");
    AxisShape& a = m.axes[control];
    for (const auto& [field, value] : *t) {
      const std::string where = std::string(name) + "." + std::string(field.str());
      const std::string_view f = field.str();
      if (f == "axis") {
        const auto v = value.value<int64_t>();
        if (!v || *v < -1 || *v > 31) return fail(where + " must be -1..31");
        a.axis = static_cast<int>(*v);
      } else if (f == "dead_zone" || f == "expo") {
        const auto v = value.value<double>();
        const double hi = f == "expo" ? 1.0 : 0.5;
        if (!v || !(*v >= 0.0 && *v <= hi)) return fail(where + " must be a number within 0.." + (f == "expo" ? "1" : "0.5"));
        (f == "expo" ? a.expo : a.dead_zone) = *v;
      } else if (f == "invert" || f == "unipolar") {
        const auto v = value.value<bool>();
        if (!v) return fail(where + " must be true or false");
        (f == "invert" ? a.invert : a.unipolar) = *v;
      } else {
        return fail(where + " is not known (axis, dead_zone, expo, invert, unipolar)");
      }
    }
  }
  return m;
}

}  // namespace sortie::station

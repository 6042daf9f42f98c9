#include "shared/control/pilot_controls.h"

#include <algorithm>
#include <cmath>

namespace sortie::control {

std::expected<PilotControls, Fault> ValidatePilotControls(const PilotControls& controls) {
  PilotControls out = controls;
  auto stick = ValidateStick(controls.stick);
  if (!stick) return std::unexpected(stick.error());
  out.stick = *stick;
  const auto brake = [](double value, std::string_view field, double& into) -> std::expected<void, Fault> {
    if (!std::isfinite(value)) return std::unexpected(Fault{field, "is not finite", value});
    if (value < -kStickClampMargin || value > 1.0 + kStickClampMargin)
      return std::unexpected(Fault{field, "is outside 0..1", value});
    into = std::clamp(value, 0.0, 1.0);
    return {};
  };
  if (auto ok = brake(controls.brake_left, "brake_left", out.brake_left); !ok) return std::unexpected(ok.error());
  if (auto ok = brake(controls.brake_right, "brake_right", out.brake_right); !ok) return std::unexpected(ok.error());
  return out;
}

}  // namespace sortie::control

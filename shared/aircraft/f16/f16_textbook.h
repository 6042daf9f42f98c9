// The Stevens & Lewis 13-element state form of the F-16 model, for checking the model
// number by number against the published values:
//   x = [VT ft/s, alpha rad, beta rad, phi rad, theta rad, psi rad, p rad/s, q rad/s,
//        r rad/s, north ft, east ft, altitude ft, power percent]
//   u = [throttle 0..1, elevator deg, aileron deg, rudder deg]
// Sortie integrates body velocity and a quaternion; these conversions are exact. Pure
// functions; any thread may call them.
#pragma once

#include <array>
#include <string_view>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"

namespace sortie::aircraft {

using TextbookVector = std::array<double, 13>;

inline constexpr std::array<std::string_view, 13> kTextbookStateNames = {
    "VT", "alpha", "beta", "phi", "theta", "psi", "p", "q", "r", "north", "east", "alt", "power"};
inline constexpr std::array<std::string_view, 13> kTextbookStateUnits = {
    "ft/s", "rad", "rad", "rad", "rad", "rad", "rad/s", "rad/s", "rad/s", "ft", "ft", "ft", "percent"};
inline constexpr std::array<std::string_view, 13> kTextbookRateUnits = {
    "ft/s^2", "rad/s", "rad/s", "rad/s", "rad/s", "rad/s", "rad/s^2", "rad/s^2", "rad/s^2",
    "ft/s", "ft/s", "ft/s", "percent/s"};

struct TextbookControls {
  double throttle = 0.0;
  double elevator_deg = 0.0;
  double aileron_deg = 0.0;
  double rudder_deg = 0.0;
};

F16State StateFromTextbook(const TextbookVector& x);
TextbookVector TextbookFromState(const F16State& state);

F16Controls ControlsFromTextbook(const TextbookControls& u);
TextbookControls TextbookFromControls(const F16Controls& u);

// The 13 state derivatives in the textbook's order and units, from the model's own
// derivative: VT', alpha', beta' from the body accelerations, Euler angle rates from the
// body rates, position rates in ft/s with altitude rate positive up.
// Pre: state and controls are valid; VT > 0 and |theta| < 90 deg.
TextbookVector TextbookDerivatives(const F16Model& model, const F16State& state,
                                   const F16Controls& controls);

}  // namespace sortie::aircraft

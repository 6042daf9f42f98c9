// The F-16 engine of the reference model: throttle gearing, first-order power lag with
// a variable time constant, and thrust interpolated between idle, military and maximum
// afterburner tables. Pure functions over immutable data; any thread may call them.
#pragma once

#include "shared/aircraft/f16/f16_data.h"

namespace sortie::aircraft {

// Commanded power (percent, 0..100) for throttle 0..1 (the reference's TGEAR).
double F16PowerCommandPercent(const F16EngineData& engine, double throttle);

// Rate of the power state (percent/s) towards the command (the reference's PDOT).
double F16PowerRatePercentPerS(const F16EngineData& engine, double power_percent,
                               double command_percent);

// Thrust (lbf) at power (percent), altitude (ft) and Mach (the reference's THRUST).
double F16ThrustLbf(const F16EngineData& engine, double power_percent, double altitude_ft,
                    double mach);

// Throttle that commands the given power: the inverse of the gearing, for trim.
double F16ThrottleForPower(const F16EngineData& engine, double power_percent);

}  // namespace sortie::aircraft

#include "shared/aircraft/f16/f16_engine.h"

namespace sortie::aircraft {
namespace {

// Reciprocal time constant (1/s) for a power error dp (percent).
double Rtau(const F16EngineData& e, double dp) {
  if (dp <= 25.0) return e.rtau_low;
  if (dp >= 50.0) return e.rtau_high;
  return e.rtau_a + e.rtau_b * dp;
}

}  // namespace

double F16PowerCommandPercent(const F16EngineData& e, double throttle) {
  if (throttle <= e.tgear_break) return e.tgear_slope_low * throttle;
  return e.tgear_slope_high * throttle + e.tgear_offset_high;
}

double F16ThrottleForPower(const F16EngineData& e, double power) {
  const double power_at_break = e.tgear_slope_low * e.tgear_break;
  if (power <= power_at_break) return power / e.tgear_slope_low;
  return (power - e.tgear_offset_high) / e.tgear_slope_high;
}

double F16PowerRatePercentPerS(const F16EngineData& e, double power, double command) {
  // Crossing military power takes an intermediate target: the core spools slowly
  // towards 60 % before the afterburner lights, and back to 40 % when it drops out.
  double target, rate;
  if (command >= e.power_mil) {
    if (power >= e.power_mil) {
      target = command;
      rate = e.rate_afterburner;
    } else {
      target = e.crossover_target_up;
      rate = Rtau(e, target - power);
    }
  } else {
    if (power >= e.power_mil) {
      target = e.crossover_target_down;
      rate = e.rate_afterburner;
    } else {
      target = command;
      rate = Rtau(e, target - power);
    }
  }
  return rate * (target - power);
}

double F16ThrustLbf(const F16EngineData& e, double power, double altitude_ft, double mach) {
  const tables::AxisPosition at_mach = tables::Locate(e.thrust_mil_lbf.row_axis, mach);
  const tables::AxisPosition at_altitude = tables::Locate(e.thrust_mil_lbf.column_axis, altitude_ft);
  const double mil = e.thrust_mil_lbf.At(at_mach, at_altitude);
  // The reference scales power by 0.02 (= 1/50) in both ranges.
  if (power < e.power_mil) {
    const double idle = e.thrust_idle_lbf.At(at_mach, at_altitude);
    return idle + (mil - idle) * power * 0.02;
  }
  const double max = e.thrust_max_lbf.At(at_mach, at_altitude);
  return mil + (max - mil) * (power - e.power_mil) * 0.02;
}

}  // namespace sortie::aircraft

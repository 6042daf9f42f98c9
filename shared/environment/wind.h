// The instructor's weather for a session, as the velocity of the air at each vehicle:
// a steady wind with the MIL-F-8785C log-law profile near the ground, plus Dryden
// turbulence in the MIL-F-8785C forms (MIL-HDBK-1797 gives the same spectra with its
// lateral and vertical scale lengths defined as half of these), advanced once per 1 ms
// tick. A WindModel is built once from a validated WeatherConfig and is immutable: any
// thread may read it, and the server swaps a new one in between ticks when the
// instructor changes the weather (with turbulence on it holds a 160 KB table of filter
// steps that takes about 0.3 ms to build: build it off the simulation thread). Each vehicle owns a
// TurbulenceState (a plain 72-byte value, no allocation) that only the thread stepping that vehicle
// touches.
//
// Replay: the state's random stream is seeded from the session's seed and the entity id
// (no global generator, no clock), so the same session replays bit for bit; the state
// is normalised (unit-variance filters, scaled by the intensities at the output), so a
// new severity takes effect without a transient and snapshots stay valid across it.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <string_view>
#include <vector>

#include "shared/common/error.h"
#include "shared/common/fault.h"
#include "shared/math/types.h"

namespace sortie::environment {

// MIL-F-8785C's qualitative levels: light, moderate and severe are the 10^-2, 10^-3 and
// 10^-5 probabilities of exceedance of its Figure 7 (medium/high altitude) and the wind
// at 20 ft of 15, 30 and 45 kt (low altitude).
enum class TurbulenceSeverity : std::uint8_t { kNone, kLight, kModerate, kSevere };
const char* ToString(TurbulenceSeverity severity);  // "none", "light", "moderate", "severe"
// "none", "light", "moderate" or "severe"; anything else fails naming it.
std::expected<TurbulenceSeverity, Error> ParseTurbulenceSeverity(std::string_view name);

// The weather the instructor sets. The limits (checked by WindModel::Make) and why:
//  * wind_speed_mps: 0..kMaxWindSpeedMps (100 kt). Hurricane force starts at 64 kt; no
//    range trains in more, and a larger number is a units slip (km/h or m/s for kt).
//  * wind_from_rad: 0..2 pi (0..360 deg, true, the direction the wind blows from).
//  * reference_height_m: 1..300 m above the terrain, and at least 10 roughness lengths:
//    the log law describes the surface layer, whose top is of the order of 100 m.
//  * roughness_length_m: 0.0001..2 m, from open sea to city centres (Davenport's
//    classification as WMO No. 8 gives it); MIL-F-8785C uses 0.15 ft for terminal flight
//    phases (Category C) and 2.0 ft otherwise.
//  * turbulence: one of the four enumerators.
//  * clouds: see CloudLayer.
//
// One cloud layer, as a METAR reports a layer: how much of the sky it covers in oktas
// (eighths: 0 clear, FEW 1-2, SCT 3-4, BKN 5-7, OVC 8), its base and its tops. The
// limits (checked by WindModel::Make, and only when coverage_oktas > 0; a clear sky's
// base and tops are ignored, but must be finite) and why:
//  * coverage_oktas: 0..8, a METAR's eighths (9, "sky obscured", is a fog: not a layer).
//  * base_m: -500..18,000 m above mean sea level: the Dead Sea shore is at -430 m, and
//    no cloud a range trains under has its base above the tropical cirrus's 18 km.
//  * tops_m: at least kMinCloudThicknessM above the base and at most 20,000 m (the
//    tropopause's highest; a thinner layer is a haze line, not a layer to fly through).
// A base at or below the ground is a fog on it.
struct CloudLayer {
  int coverage_oktas = 0;  // 0 (clear) .. 8 (overcast)
  double base_m = 1500.0;  // above mean sea level
  double tops_m = 2500.0;  // above mean sea level
};
inline constexpr double kMinCloudThicknessM = 30.0;
inline constexpr double kMinCloudBaseM = -500.0, kMaxCloudBaseM = 18000.0, kMaxCloudTopsM = 20000.0;
// METAR's word for a coverage: "SKC" (0), "FEW", "SCT", "BKN", "OVC"; "?" out of 0..8.
const char* CloudCoverName(int coverage_oktas);

struct WeatherConfig {
  double wind_speed_mps = 0.0;       // steady wind at reference_height_m above the terrain
  double wind_from_rad = 0.0;        // true direction the wind blows from (0 north, pi/2 east)
  double reference_height_m = 10.0;  // 10 m: the surface wind a METAR reports (MIL-F-8785C: 20 ft)
  double roughness_length_m = 0.04572;  // z0: MIL-F-8785C's 0.15 ft (Category C: take-off, landing)
  TurbulenceSeverity turbulence = TurbulenceSeverity::kNone;
  CloudLayer clouds;  // not part of the wind: carried with it, drawn by the stations
};

inline constexpr double kMaxWindSpeedMps = 100.0 * 1852.0 / 3600.0;  // 100 kt

struct WindInput;
struct TurbulenceState;

// The Dryden form's parameters at one height, in SI; the turbulence filters use them.
struct DrydenParameters {
  double sigma_u_mps = 0.0;  // intensities (standard deviations) of the three components
  double sigma_v_mps = 0.0;
  double sigma_w_mps = 0.0;
  double length_u_m = 0.0;  // scale lengths, MIL-F-8785C's definition
  double length_v_m = 0.0;
  double length_w_m = 0.0;
  // Axes of (u, v, w): 0 along the mean wind (u downwind, w down; below 1000 ft),
  // 1 body axes (above 2000 ft), between: the transition, blended.
  double body_axes_fraction = 0.0;
};

class WindModel {
 public:
  // One tick of a two-stage Dryden filter (wind.cc): transition e^-x [[1, 0], [x, 1]]
  // and the Cholesky factor of its noise's covariance.
  struct FilterStep {
    double e = 1.0, x = 0.0;
    double l11 = 0.0, l21 = 0.0, l22 = 0.0;
  };

  // Validates the config (the limits above); errors name the field and the value.
  static std::expected<WindModel, Error> Make(const WeatherConfig& config);
  // Calm air, no turbulence.
  static WindModel Calm();

  const WeatherConfig& Config() const { return config_; }
  bool TurbulenceOn() const { return config_.turbulence != TurbulenceSeverity::kNone; }

  // The steady wind (NED, m/s) at a height above the terrain: MIL-F-8785C's profile
  // u(h) = u_ref ln(h / z0) / ln(h_ref / z0), the height clamped to 3..1000 ft (the
  // profile's stated range; never below z0): the wind at 1000 ft holds above it.
  // Pre: height_agl_m is not NaN.
  math::Vec3 SteadyWindNed(double height_agl_m) const;
  // The Dryden parameters at a height above the terrain (clamped to at least 10 ft,
  // where the low-altitude scale length is still 3 m). Below 1000 ft: MIL-F-8785C's
  // low-altitude model, L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (ft),
  // sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4. Above
  // 2000 ft: L = 1750 ft and sigma from Figure 7 at this severity's probability of
  // exceedance, linear between its altitudes (held above 80,000 ft). Between: linear
  // from one to the other, as the specification says. Zero intensities when off. The
  // low-altitude power is tabulated at 1 ft and interpolated (within 1.4e-6 relative;
  // 4e-6 in the scale length).
  // Pre: height_agl_m is not NaN.
  DrydenParameters Dryden(double height_agl_m) const;

 private:
  friend std::expected<math::Vec3, Fault> StepWind(const WindModel&, const WindInput&,
                                                   TurbulenceState&);
  friend FilterStep TickFilterStepForTest(const WindModel& model, double x);
  WindModel() = default;

  double LowAltitudeRatio(double h_ft) const;   // Pre: 10 <= h_ft <= 1000
  double HighAltitudeSigma(double h_ft) const;  // Pre: h_ft >= 2000

  WeatherConfig config_;
  double downwind_north_ = 1.0, downwind_east_ = 0.0;  // unit vector the wind blows towards
  double inverse_log_reference_ = 0.0;                 // 1 / ln(h_ref / z0)
  double profile_floor_m_ = 0.0;                       // max(3 ft, z0)
  double log_roughness_ = 0.0;                         // ln z0
  double sigma_low_mps_ = 0.0;                         // 0.1 W20 of the severity
  double speed_at_top_mps_ = 0.0;                      // the profile's speed at 1000 ft
  // Figure 7 at the severity every 250 ft from 2000 to 80,000 ft (m/s).
  std::array<double, 313> high_sigma_mps_ = {};
  // (0.177 + 0.000823 h)^-0.4 at h = 10, 11, ..., 1000 ft (the low-altitude model's
  // intensity ratio; its cube gives the scale length), so a tick needs no pow.
  std::array<double, 991> low_ratio_ = {};
  // The filter steps on a grid of x = V dt / L (wind.cc: 256 per octave, 2^-17..2^-1).
  std::vector<FilterStep> filter_steps_;
  math::Quat q_ned_from_wind_axes_ = math::Quat::Identity();
};

// One vehicle's turbulence: the random stream and the three Dryden filters, normalised
// to unit variance. Every field is needed to reproduce the future (see
// VisitTurbulenceState); none is derived.
struct TurbulenceState {
  std::uint64_t random[4] = {};  // xoshiro256++ state
  double u = 0.0;                // longitudinal: first-order filter
  double v1 = 0.0, v2 = 0.0;     // lateral: the second-order filter's two states
  double w1 = 0.0, w2 = 0.0;     // vertical: the same form
};

// Calls visit(name, field) for every field of the state, in declaration order (state
// may be const or not, so one list serves reading and writing).
template <class State, class Visit>
void VisitTurbulenceState(State& s, Visit&& visit) {
  visit(std::string_view("random"), s.random);
  visit(std::string_view("u"), s.u);
  visit(std::string_view("v1"), s.v1);
  visit(std::string_view("v2"), s.v2);
  visit(std::string_view("w1"), s.w1);
  visit(std::string_view("w2"), s.w2);
}

// A vehicle's state at the start of its life in the session: the stream seeded from
// (session_seed, entity_id) through SplitMix64, the filters drawn from their stationary
// distribution (the first tick is already a sample of the Dryden process). Different
// entities get unrelated streams; the same pair always the same one.
TurbulenceState MakeTurbulenceState(std::uint64_t session_seed, std::uint64_t entity_id);

// What the forms need of the vehicle, from the previous tick.
struct WindInput {
  double height_agl_m = 0.0;  // above the terrain under the vehicle (see HeightAboveTerrain)
  double airspeed_mps = 0.0;  // true airspeed: how fast the vehicle flies through the frozen field
  math::Quat q_ned_from_body = math::Quat::Identity();  // attitude (unit); used above 1000 ft
};

// One 1 ms tick of the air at one vehicle: advances the turbulence filters (when
// turbulence is on) and returns the air's velocity, steady wind plus gust, NED, m/s.
// The filters are the Dryden forms discretised exactly for the tick (zero-order hold of
// the speed and scale lengths over it): u is first order, H_u = sigma_u sqrt(2 L_u /
// (pi V)) / (1 + (L_u / V) s); v and w are H = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L / V)
// s) / (1 + (L / V) s)^2, realised as two first-order stages whose covariance the exact
// discretisation keeps at its stationary value at every tick, whatever V and h do. The
// filter steps come from a table in the model, exact for a speed within 0.2 % of V (a
// grid of 256 per octave of V dt / L), computed without libm so every machine has the
// same bits. The
// driving noise is unit-variance white noise, each sample the sum of two uniform 16-bit
// lanes of a 64-bit draw (three draws a tick): a linear filter's output spectrum depends
// only on its input's variance, so the spectra are Dryden's exactly, and the filters'
// memory (at least 5 ticks, usually hundreds) makes the output Gaussian to within a few
// hundredths of kurtosis (the triangular input's 2.4 averaged away). At 0 airspeed the
// field is frozen (the gust holds). Airspeed is clamped to 1500 m/s. Allocation-free;
// its cost is in docs/PERFORMANCE.md (tests/bench/environment_bench.cc).
// Fails (state untouched) if a height, airspeed or attitude component is not finite,
// or the airspeed is negative.
std::expected<math::Vec3, Fault> StepWind(const WindModel& model, const WindInput& input,
                                          TurbulenceState& state);

// Test hooks: the filter step computed exactly for x = V dt / L (0 < x <= 0.5), and the
// one a tick uses for that x (the table's bucket, or the exact one off the table).
// Pre: the model has turbulence on.
WindModel::FilterStep ExactFilterStepForTest(double x);
WindModel::FilterStep TickFilterStepForTest(const WindModel& model, double x);

}  // namespace sortie::environment

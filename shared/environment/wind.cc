#include "shared/environment/wind.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::environment {
namespace {

using units::kMetresPerFoot;
using units::kMetresPerSecondPerKnot;

// MIL-F-8785C, Figure 7: turbulence intensity (ft/s) against altitude (ft) for the
// probabilities of exceedance 10^-2 (light), 10^-3 (moderate) and 10^-5 (severe), read
// off the figure at these altitudes (the digitisation JSBSim's FGWinds also uses).
constexpr double kFigure7Altitude_ft[12] = {500.0,   1750.0,  3750.0,  7500.0,  15000.0, 25000.0,
                                            35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0};
constexpr double kFigure7Light_fps[12] = {6.6, 6.9, 7.4, 6.7, 4.6, 2.7,
                                          0.4, 0.0, 0.0, 0.0, 0.0, 0.0};
constexpr double kFigure7Moderate_fps[12] = {8.6, 9.6, 10.6, 10.1, 8.0, 6.6,
                                             5.0, 4.2, 2.7,  0.0,  0.0, 0.0};
constexpr double kFigure7Severe_fps[12] = {15.6, 17.6, 23.0, 23.6, 22.1, 20.0,
                                           16.0, 15.1, 12.1, 7.9,  6.2,  5.1};

// MIL-F-8785C 3.7.3.4: the wind at 20 ft that sets the low-altitude intensity.
constexpr double kW20Light_kt = 15.0, kW20Moderate_kt = 30.0, kW20Severe_kt = 45.0;

constexpr double kLowAltitudeTop_ft = 1000.0;    // low-altitude model below this
constexpr double kHighAltitudeBase_ft = 2000.0;  // medium/high-altitude model above this
constexpr double kHighAltitudeScale_ft = 1750.0;
constexpr double kTurbulenceFloor_ft = 10.0;
constexpr double kProfileFloor_ft = 3.0;  // the log law's stated range: 3..1000 ft
constexpr double kProfileTop_ft = 1000.0;
constexpr double kMaxAirspeedMps = 1500.0;
constexpr double kFeetPerMetre = 1.0 / kMetresPerFoot;
constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kInverseSqrt2 = 0.70710678118654752;

// SplitMix64's output function: seeds the stream from (seed, entity).
std::uint64_t SplitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// xoshiro256++ (Blackman and Vigna): one 64-bit draw.
inline std::uint64_t NextRandom(std::uint64_t (&s)[4]) {
  const std::uint64_t result = Rotl(s[0] + s[3], 23) + s[0];
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = Rotl(s[3], 45);
  return result;
}

// Two zero-mean, unit-variance noise samples from one draw: each the sum of two of its
// 16-bit lanes, (k + 1/2) / 2^16 - 1/2 apiece, variance (1 - 2^-32) / 6 (Irwin-Hall of
// two: triangular, kurtosis 2.4, bounded at 2.45 sigma). Integer sums, then one scale:
// exact and the same on every machine.
struct NoisePair {
  double a = 0.0, b = 0.0;
};

inline NoisePair Noise(std::uint64_t (&s)[4]) {
  const std::uint64_t r = NextRandom(s);
  // Signed: a single conversion instruction (the sums are below 2^17).
  const auto a = static_cast<std::int64_t>((r & 0xffff) + ((r >> 16) & 0xffff));
  const auto b = static_cast<std::int64_t>(((r >> 32) & 0xffff) + (r >> 48));
  constexpr double kScale = 2.4494897430683364;  // sqrt(6 / (1 - 2^-32)), rounded to double
  constexpr double kOffset = 1.0 - 1.0 / 65536.0;
  return {(static_cast<double>(a) * (1.0 / 65536.0) - kOffset) * kScale,
          (static_cast<double>(b) * (1.0 / 65536.0) - kOffset) * kScale};
}

// Linear interpolation in Figure 7, held beyond its ends.
double Figure7(const double (&sigma)[12], double altitude_ft) {
  if (altitude_ft <= kFigure7Altitude_ft[0]) return sigma[0];
  for (int i = 1; i < 12; ++i)
    if (altitude_ft < kFigure7Altitude_ft[i]) {
      const double f = (altitude_ft - kFigure7Altitude_ft[i - 1]) /
                       (kFigure7Altitude_ft[i] - kFigure7Altitude_ft[i - 1]);
      return sigma[i - 1] + (sigma[i] - sigma[i - 1]) * f;
    }
  return sigma[11];
}

// One tick of the two-stage filter s1' = (-s1 + sqrt(2 T) n) / T, s2' = (s1 - s2) / T,
// with x = dt / T, whose output sqrt(3) s1 + (1 - sqrt(3)) s2 has the Dryden lateral
// form (1 + sqrt(3) T s) / (1 + T s)^2 and variance 2. Transition e^-x [[1, 0], [x, 1]];
// the noise's covariance is P - Phi P Phi' for the stationary P = [[1, 1/2], [1/2, 1/2]],
// which keeps P exactly. Its Cholesky factor in closed forms free of cancellation: with
// S = sinh x - x, l11^2 = 1 - e^-2x, l21 = e^-x (S + x (1 - e^-x)) / l11, l22^2 = e^-x S
// (sinh x + x) / (2 sinh x). The first stage alone is the longitudinal form 1 / (1 + T s),
// whose exact step is s1 e^-x + sqrt(1 - e^-2x) z: the same e and l11.
//
// No libm: 1 - e^-x = x g(x) and S = x^3 h(x^2) are power series, exact to rounding for
// x <= 0.5 (x <= 1500 m/s * 1 ms / 3.048 m = 0.49), and the square root is IEEE's: the
// coefficients are the same bits on every machine, whatever exp its libm would pick.

// g(x) = (1 - e^-x) / x = sum (-x)^k / (k + 1)!, k = 0..14 (the next term is below 2^-53
// at x = 0.5), by Estrin's scheme.
constexpr double kG[15] = {1.0,
                           -1.0 / 2,
                           1.0 / 6,
                           -1.0 / 24,
                           1.0 / 120,
                           -1.0 / 720,
                           1.0 / 5040,
                           -1.0 / 40320,
                           1.0 / 362880,
                           -1.0 / 3628800,
                           1.0 / 39916800,
                           -1.0 / 479001600,
                           1.0 / 6227020800,
                           -1.0 / 87178291200,
                           1.0 / 1307674368000};
// h(y) = (sinh x - x) / x^3 = sum y^k / (2k + 3)!, y = x^2, k = 0..6.
constexpr double kH[7] = {1.0 / 6,        1.0 / 120,        1.0 / 5040,         1.0 / 362880,
                          1.0 / 39916800, 1.0 / 6227020800, 1.0 / 1307674368000};

// Pre: x in (0, 0.5].
WindModel::FilterStep ExactFilterStep(double x) {
  const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
  const double g = ((kG[0] + kG[1] * x) + (kG[2] + kG[3] * x) * x2) +
                   ((kG[4] + kG[5] * x) + (kG[6] + kG[7] * x) * x2) * x4 +
                   (((kG[8] + kG[9] * x) + (kG[10] + kG[11] * x) * x2) +
                    ((kG[12] + kG[13] * x) + kG[14] * x2) * x4) *
                       x8;
  const double h =
      ((kH[0] + kH[1] * x2) + (kH[2] + kH[3] * x2) * x4) + ((kH[4] + kH[5] * x2) + kH[6] * x4) * x8;
  const double one_minus = x * g;  // 1 - e^-x, without cancellation
  const double e = 1.0 - one_minus;
  const double s = x * x2 * h;  // sinh x - x
  const double sh = x + s;
  const double q11 = one_minus * (1.0 + e);
  const double l11 = std::sqrt(q11);
  WindModel::FilterStep k;
  k.e = e;
  k.x = x;
  k.l11 = l11;
  k.l21 = e * (s + x * one_minus) * l11 / q11;
  k.l22 = std::sqrt(e * s * (sh + x) / (2.0 * sh));
  return k;
}

// The filter steps for x = V dt / L are tabulated on a grid of 256 per octave of x over
// 2^-17..2^-1 (7.6e-6..0.5: from 4 m/s through a 533 m scale length up to the largest
// x), each computed exactly for the centre of its bucket. A tick looks up its bucket
// from x's exponent and leading mantissa bits: the filters are then the exact Dryden
// discretisation for a speed within 0.2 % of the vehicle's, which nobody can tell from
// it, at the cost of a load instead of a chain of square roots and divisions. Outside
// the grid (slower than 4 m/s at altitude) the step is computed directly.
constexpr int kFilterMinExponent = -17;
constexpr int kFilterMaxExponent = -2;
constexpr int kFilterStepsPerOctave = 256;

inline WindModel::FilterStep FilterStepFor(const std::vector<WindModel::FilterStep>& table,
                                           double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int exponent = static_cast<int>(bits >> 52) - 1023;  // x > 0 and finite
  if (exponent < kFilterMinExponent || exponent > kFilterMaxExponent) return ExactFilterStep(x);
  const std::size_t i =
      static_cast<std::size_t>(exponent - kFilterMinExponent) * kFilterStepsPerOctave +
      static_cast<std::size_t>((bits >> 44) & 0xff);
  return table[i];
}

// q * v for a unit quaternion, written out (Eigen's is not inlined here): with
// t = 2 (q x v), v + w t + q x t.
inline math::Vec3 Rotate(const math::Quat& q, const math::Vec3& v) {
  const double qx = q.x(), qy = q.y(), qz = q.z(), qw = q.w();
  const double tx = 2.0 * (qy * v.z() - qz * v.y());
  const double ty = 2.0 * (qz * v.x() - qx * v.z());
  const double tz = 2.0 * (qx * v.y() - qy * v.x());
  return {v.x() + qw * tx + (qy * tz - qz * ty), v.y() + qw * ty + (qz * tx - qx * tz),
          v.z() + qw * tz + (qx * ty - qy * tx)};
}

std::string Number(double v) { return std::to_string(v); }

}  // namespace

const char* ToString(TurbulenceSeverity severity) {
  switch (severity) {
    case TurbulenceSeverity::kNone:
      return "none";
    case TurbulenceSeverity::kLight:
      return "light";
    case TurbulenceSeverity::kModerate:
      return "moderate";
    case TurbulenceSeverity::kSevere:
      return "severe";
  }
  return "unknown";
}

std::expected<TurbulenceSeverity, Error> ParseTurbulenceSeverity(std::string_view name) {
  for (const TurbulenceSeverity s : {TurbulenceSeverity::kNone, TurbulenceSeverity::kLight,
                                     TurbulenceSeverity::kModerate, TurbulenceSeverity::kSevere})
    if (name == ToString(s)) return s;
  return std::unexpected(
      Error{"turbulence '" + std::string(name) + "' is not one of none, light, moderate, severe"});
}

const char* CloudCoverName(int oktas) {
  if (oktas == 0) return "SKC";
  if (oktas >= 1 && oktas <= 2) return "FEW";
  if (oktas >= 3 && oktas <= 4) return "SCT";
  if (oktas >= 5 && oktas <= 7) return "BKN";
  if (oktas == 8) return "OVC";
  return "?";
}

WindModel WindModel::Calm() {
  auto calm = Make(WeatherConfig{});
  return *calm;  // the default config is valid
}

std::expected<WindModel, Error> WindModel::Make(const WeatherConfig& c) {
  const auto bad = [](const char* field, double value, const std::string& expected) {
    return std::unexpected(
        Error{std::string("weather: ") + field + " " + Number(value) + " " + expected});
  };
  if (!std::isfinite(c.wind_speed_mps) || c.wind_speed_mps < 0.0 ||
      c.wind_speed_mps > kMaxWindSpeedMps)
    return bad(
        "wind_speed_mps", c.wind_speed_mps,
        "is outside 0.." + Number(kMaxWindSpeedMps) + " m/s (100 kt; above that is a units slip)");
  if (!std::isfinite(c.wind_from_rad) || c.wind_from_rad < 0.0 ||
      c.wind_from_rad > 2.0 * std::numbers::pi)
    return bad("wind_from_rad", c.wind_from_rad, "is outside 0..2 pi (0..360 deg)");
  if (!std::isfinite(c.roughness_length_m) || c.roughness_length_m < 1e-4 ||
      c.roughness_length_m > 2.0)
    return bad("roughness_length_m", c.roughness_length_m, "is outside 0.0001..2 m");
  if (!std::isfinite(c.reference_height_m) || c.reference_height_m < 1.0 ||
      c.reference_height_m > 300.0)
    return bad("reference_height_m", c.reference_height_m, "is outside 1..300 m");
  if (c.reference_height_m < 10.0 * c.roughness_length_m)
    return bad("reference_height_m", c.reference_height_m,
               "is below 10 roughness lengths (" + Number(10.0 * c.roughness_length_m) + " m)");
  const CloudLayer& cl = c.clouds;
  if (cl.coverage_oktas < 0 || cl.coverage_oktas > 8)
    return std::unexpected(
        Error{"weather: clouds.coverage_oktas " + std::to_string(cl.coverage_oktas) +
              " is outside 0..8 oktas (eighths of the sky: FEW 1-2, SCT 3-4, BKN 5-7, OVC 8)"});
  if (!std::isfinite(cl.base_m))
    return bad("clouds.base_m", cl.base_m, "is not a finite height (m)");
  if (!std::isfinite(cl.tops_m))
    return bad("clouds.tops_m", cl.tops_m, "is not a finite height (m)");
  if (cl.coverage_oktas > 0) {
    if (cl.base_m < kMinCloudBaseM || cl.base_m > kMaxCloudBaseM)
      return bad("clouds.base_m", cl.base_m,
                 "is outside " + Number(kMinCloudBaseM) + ".." + Number(kMaxCloudBaseM) +
                     " m above mean sea level");
    if (cl.tops_m < cl.base_m + kMinCloudThicknessM || cl.tops_m > kMaxCloudTopsM)
      return bad("clouds.tops_m", cl.tops_m,
                 "is outside base + " + Number(kMinCloudThicknessM) + " m (" +
                     Number(cl.base_m + kMinCloudThicknessM) + ").." + Number(kMaxCloudTopsM) +
                     " m above mean sea level");
  }
  double w20_kt = 0.0;
  const double(*figure7)[12] = nullptr;
  switch (c.turbulence) {
    case TurbulenceSeverity::kNone:
      break;
    case TurbulenceSeverity::kLight:
      w20_kt = kW20Light_kt;
      figure7 = &kFigure7Light_fps;
      break;
    case TurbulenceSeverity::kModerate:
      w20_kt = kW20Moderate_kt;
      figure7 = &kFigure7Moderate_fps;
      break;
    case TurbulenceSeverity::kSevere:
      w20_kt = kW20Severe_kt;
      figure7 = &kFigure7Severe_fps;
      break;
    default:
      return std::unexpected(Error{"weather: turbulence severity " +
                                   std::to_string(static_cast<int>(c.turbulence)) +
                                   " is not a known level"});
  }

  WindModel m;
  m.config_ = c;
  m.downwind_north_ = -std::cos(c.wind_from_rad);
  m.downwind_east_ = -std::sin(c.wind_from_rad);
  m.inverse_log_reference_ = 1.0 / std::log(c.reference_height_m / c.roughness_length_m);
  m.profile_floor_m_ = std::max(kProfileFloor_ft * kMetresPerFoot, c.roughness_length_m);
  m.log_roughness_ = std::log(c.roughness_length_m);
  m.speed_at_top_mps_ = c.wind_speed_mps *
                        std::log(kProfileTop_ft * kMetresPerFoot / c.roughness_length_m) *
                        m.inverse_log_reference_;
  m.sigma_low_mps_ = 0.1 * w20_kt * kMetresPerSecondPerKnot;
  // Figure 7 resampled every 250 ft from 2000 ft: its altitudes are multiples of 250 ft,
  // so linear interpolation in the resampled table is the figure's own, without a search.
  for (std::size_t i = 0; i < m.high_sigma_mps_.size(); ++i)
    m.high_sigma_mps_[i] =
        figure7 ? Figure7(*figure7, kHighAltitudeBase_ft + 250.0 * static_cast<double>(i)) *
                      kMetresPerFoot
                : 0.0;
  // The filter steps, for turbulence only (about 160 KB, 0.3 ms to compute).
  if (c.turbulence != TurbulenceSeverity::kNone) {
    m.filter_steps_.resize(static_cast<std::size_t>(kFilterMaxExponent - kFilterMinExponent + 1) *
                           kFilterStepsPerOctave);
    for (int octave = kFilterMinExponent; octave <= kFilterMaxExponent; ++octave)
      for (int k = 0; k < kFilterStepsPerOctave; ++k)
        m.filter_steps_[static_cast<std::size_t>(octave - kFilterMinExponent) *
                            kFilterStepsPerOctave +
                        k] =
            ExactFilterStep(std::ldexp(1.0 + (k + 0.5) / kFilterStepsPerOctave, octave));
  }
  for (std::size_t i = 0; i < m.low_ratio_.size(); ++i)
    m.low_ratio_[i] =
        std::pow(0.177 + 0.000823 * (kTurbulenceFloor_ft + static_cast<double>(i)), -0.4);
  // Mean-wind axes: u downwind, v to its right, w down; a rotation about down by the
  // downwind direction.
  const double downwind_rad = std::atan2(m.downwind_east_, m.downwind_north_);
  m.q_ned_from_wind_axes_ =
      math::Quat(std::cos(0.5 * downwind_rad), 0.0, 0.0, std::sin(0.5 * downwind_rad));
  return m;
}

math::Vec3 WindModel::SteadyWindNed(double height_agl_m) const {
  if (config_.wind_speed_mps == 0.0) return math::Vec3::Zero();
  // Above the profile's top (most flying) the speed is a constant: no logarithm.
  const double speed =
      height_agl_m >= kProfileTop_ft * kMetresPerFoot
          ? speed_at_top_mps_
          : config_.wind_speed_mps *
                (std::log(std::max(height_agl_m, profile_floor_m_)) - log_roughness_) *
                inverse_log_reference_;
  return {speed * downwind_north_, speed * downwind_east_, 0.0};
}

double WindModel::LowAltitudeRatio(double h_ft) const {
  // Linear in the 1 ft table: off by at most (1/8) max|f''| = 2.7e-6 (at 10 ft), where
  // f = 1.96: 1.4e-6 relative, 4e-6 in the scale length (f cubed).
  const double f = h_ft - kTurbulenceFloor_ft;
  const std::size_t i = std::min(static_cast<std::size_t>(f), low_ratio_.size() - 2);
  const double t = f - static_cast<double>(i);
  return low_ratio_[i] + (low_ratio_[i + 1] - low_ratio_[i]) * t;
}

double WindModel::HighAltitudeSigma(double h_ft) const {
  const double f =
      std::min((h_ft - kHighAltitudeBase_ft) * (1.0 / 250.0), high_sigma_mps_.size() - 1.0);
  const std::size_t i = std::min(static_cast<std::size_t>(f), high_sigma_mps_.size() - 2);
  const double t = f - static_cast<double>(i);
  return high_sigma_mps_[i] + (high_sigma_mps_[i + 1] - high_sigma_mps_[i]) * t;
}

DrydenParameters WindModel::Dryden(double height_agl_m) const {
  DrydenParameters p;
  const double h_ft = std::max(height_agl_m * kFeetPerMetre, kTurbulenceFloor_ft);
  if (h_ft <= kLowAltitudeTop_ft) {
    // (0.177 + 0.000823 h)^-0.4, and its cube for the -1.2 of the scale length.
    const double ratio = LowAltitudeRatio(h_ft);
    p.length_w_m = h_ft * kMetresPerFoot;
    p.length_u_m = p.length_v_m = p.length_w_m * ratio * ratio * ratio;
    p.sigma_w_mps = sigma_low_mps_;
    p.sigma_u_mps = p.sigma_v_mps = sigma_low_mps_ * ratio;
    return p;
  }
  if (h_ft >= kHighAltitudeBase_ft) {
    p.length_u_m = p.length_v_m = p.length_w_m = kHighAltitudeScale_ft * kMetresPerFoot;
    p.sigma_u_mps = p.sigma_v_mps = p.sigma_w_mps = HighAltitudeSigma(h_ft);
    p.body_axes_fraction = 1.0;
    return p;
  }
  // The transition: at 1000 ft the low-altitude model is isotropic (L = 1000 ft,
  // sigma = 0.1 W20), so one value per quantity is interpolated.
  const double f =
      (h_ft - kLowAltitudeTop_ft) * (1.0 / (kHighAltitudeBase_ft - kLowAltitudeTop_ft));
  const double length_ft = kLowAltitudeTop_ft + (kHighAltitudeScale_ft - kLowAltitudeTop_ft) * f;
  p.length_u_m = p.length_v_m = p.length_w_m = length_ft * kMetresPerFoot;
  const double sigma_high = high_sigma_mps_[0];
  p.sigma_u_mps = p.sigma_v_mps = p.sigma_w_mps =
      sigma_low_mps_ + (sigma_high - sigma_low_mps_) * f;
  p.body_axes_fraction = f;
  return p;
}

WindModel::FilterStep ExactFilterStepForTest(double x) { return ExactFilterStep(x); }

WindModel::FilterStep TickFilterStepForTest(const WindModel& model, double x) {
  assert(!model.filter_steps_.empty());
  return FilterStepFor(model.filter_steps_, x);
}

TurbulenceState MakeTurbulenceState(std::uint64_t session_seed, std::uint64_t entity_id) {
  // Two SplitMix64 rounds: the session's seed, then the entity within it, so that no
  // (seed, entity) pair is a simple shift of another's.
  std::uint64_t key = session_seed;
  std::uint64_t mixed = SplitMix64(key) ^ entity_id;
  TurbulenceState s;
  for (std::uint64_t& word : s.random) word = SplitMix64(mixed);
  // The stationary distribution: u ~ (0, 1); (s1, s2) with covariance [[1, 1/2], [1/2, 1/2]].
  const NoisePair n1 = Noise(s.random), n2 = Noise(s.random), n3 = Noise(s.random);
  s.u = n1.a;
  s.v1 = n1.b;
  s.v2 = 0.5 * (n1.b + n2.a);
  s.w1 = n2.b;
  s.w2 = 0.5 * (n2.b + n3.a);
  return s;
}

std::expected<math::Vec3, Fault> StepWind(const WindModel& model, const WindInput& in,
                                          TurbulenceState& state) {
  if (!std::isfinite(in.height_agl_m))
    return std::unexpected(Fault{"wind.height_agl_m", "is not finite", in.height_agl_m});
  if (!(in.airspeed_mps >= 0.0) || !std::isfinite(in.airspeed_mps))
    return std::unexpected(
        Fault{"wind.airspeed_mps", "is not a finite, non-negative speed", in.airspeed_mps});
  if (!in.q_ned_from_body.coeffs().allFinite())
    return std::unexpected(Fault{"wind.q_ned_from_body", "is not finite", 0.0});
  const math::Vec3 steady = model.SteadyWindNed(in.height_agl_m);
  if (!model.TurbulenceOn()) return steady;

  const DrydenParameters p = model.Dryden(in.height_agl_m);
  const double travel_m = std::min(in.airspeed_mps, kMaxAirspeedMps) * dynamics::kStepSeconds;
  // Below a micrometre per tick the field is frozen: the filters hold (and the gust).
  if (travel_m > 1e-9) {
    // u shares v's first stage (L_u = L_v at every height); w has its own below 1000 ft.
    const WindModel::FilterStep kv = FilterStepFor(model.filter_steps_, travel_m / p.length_v_m);
    const WindModel::FilterStep kw =
        p.length_w_m == p.length_v_m ? kv
                                     : FilterStepFor(model.filter_steps_, travel_m / p.length_w_m);
    // Five samples from three draws (the sixth is not used).
    const NoisePair n1 = Noise(state.random), n2 = Noise(state.random), n3 = Noise(state.random);
    state.u = kv.e * state.u + kv.l11 * n1.a;
    const double v1 = state.v1, w1 = state.w1;
    state.v1 = kv.e * v1 + kv.l11 * n1.b;
    state.v2 = kv.e * (kv.x * v1 + state.v2) + kv.l21 * n1.b + kv.l22 * n2.a;
    state.w1 = kw.e * w1 + kw.l11 * n2.b;
    state.w2 = kw.e * (kw.x * w1 + state.w2) + kw.l21 * n2.b + kw.l22 * n3.a;
  }

  // The two-stage output has variance 2: scale by sigma / sqrt(2).
  const math::Vec3 gust(
      p.sigma_u_mps * state.u,
      p.sigma_v_mps * kInverseSqrt2 * (kSqrt3 * state.v1 + (1.0 - kSqrt3) * state.v2),
      p.sigma_w_mps * kInverseSqrt2 * (kSqrt3 * state.w1 + (1.0 - kSqrt3) * state.w2));
  if (p.body_axes_fraction == 0.0) {
    // Mean-wind axes: a turn about down.
    const double c = model.downwind_north_, s = model.downwind_east_;
    return steady + math::Vec3(c * gust.x() - s * gust.y(), s * gust.x() + c * gust.y(), gust.z());
  }
  if (p.body_axes_fraction == 1.0) return steady + Rotate(in.q_ned_from_body, gust);
  // The transition: the axes turn from the mean wind's to the body's along the shorter
  // way (normalised linear blend of the quaternions: continuous, keeps the gust's size).
  const math::Quat& qw = model.q_ned_from_wind_axes_;
  const math::Quat& qb = in.q_ned_from_body;
  const double f = p.body_axes_fraction;
  const double sign = qw.coeffs().dot(qb.coeffs()) < 0.0 ? -1.0 : 1.0;
  math::Quat q;
  q.coeffs() = (1.0 - f) * qw.coeffs() + (f * sign) * qb.coeffs();
  q.normalize();
  return steady + Rotate(q, gust);
}

}  // namespace sortie::environment

#include "shared/motion/motion_effects.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shared/motion/washout.h"

namespace sortie::motion {
namespace {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Finite(double x) { return std::isfinite(x) ? x : 0.0; }

}  // namespace

double MotionEffects::Noise::Sample(double t_s) const {
  // Each sinusoid of amplitude sqrt(2/3) has mean square 1/3; incommensurate
  // frequencies add their powers: RMS 1.
  constexpr double kAmplitude = 0.816496580927726;  // sqrt(2/3)
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += std::sin(omega_radps[i] * t_s + phase_rad[i]);
  return kAmplitude * sum;
}

MotionEffects::Noise MotionEffects::MakeNoise(double hz) {
  Noise noise;
  constexpr std::array<double, 3> kSpread = {0.8, 1.0, 1.2};
  for (int i = 0; i < 3; ++i) {
    // A little jitter on each frequency so two effects at one frequency never lock.
    const double jitter =
        1.0 + 0.05 * (static_cast<double>(SplitMix64(random_) >> 11) * 0x1.0p-53 - 0.5);
    noise.omega_radps[i] = 2.0 * std::numbers::pi * hz * kSpread[i] * jitter;
    noise.phase_rad[i] =
        2.0 * std::numbers::pi * static_cast<double>(SplitMix64(random_) >> 11) * 0x1.0p-53;
  }
  return noise;
}

MotionEffects::MotionEffects(const EffectsParams& params, std::uint64_t seed)
    : params_(params), random_(seed) {
  buffet_heave_ = MakeNoise(params.buffet_hz);
  buffet_roll_ = MakeNoise(params.buffet_hz);
  gun_surge_ = MakeNoise(params.gun_hz);
  gun_heave_ = MakeNoise(params.gun_hz);
  rumble_ = MakeNoise(params.rumble_hz);
  turbulence_heave_ = MakeNoise(params.turbulence_hz);
  turbulence_roll_ = MakeNoise(params.turbulence_hz);
}

void MotionEffects::Reset() {
  step_ = 0;
  seen_ = false;
  was_on_ground_ = true;
  touchdown_peak_m_ = 0.0;
}

PlatformPose MotionEffects::Step(const EffectsInput& in) {
  const EffectsParams& p = params_;
  const double t = static_cast<double>(step_) * kWashoutStepS;
  PlatformPose offset;
  double& surge = offset.position_m.x();
  double& heave = offset.position_m.z();

  const double intensity = std::clamp(Finite(in.buffet_intensity), 0.0, 1.0);
  if (p.buffet && intensity > 0.0) {
    heave += intensity * p.buffet_heave_m * buffet_heave_.Sample(t);
    offset.roll_rad += intensity * p.buffet_roll_rad * buffet_roll_.Sample(t);
  }
  if (p.gun && in.firing) {
    surge += p.gun_surge_m * gun_surge_.Sample(t);
    heave += p.gun_heave_m * gun_heave_.Sample(t);
  }
  if (p.rumble && in.on_ground) {
    const double speed = std::clamp(Finite(in.ground_speed_mps), 0.0, p.rumble_full_speed_mps);
    heave += p.rumble_heave_m * (speed / p.rumble_full_speed_mps) * rumble_.Sample(t);
  }
  if (p.touchdown) {
    if (seen_ && in.on_ground && !was_on_ground_) {
      touchdown_peak_m_ =
          std::clamp(p.touchdown_m_per_mps * Finite(in.sink_rate_mps), 0.0, p.touchdown_max_m);
      touchdown_step_ = step_;
    }
    if (touchdown_peak_m_ > 0.0) {
      // A damped oscillation down first (positive heave is down): the seat drops as the
      // gear compresses, then rebounds.
      const double since = static_cast<double>(step_ - touchdown_step_) * kWashoutStepS;
      const double decay = std::exp(-since / p.touchdown_decay_s);
      heave +=
          touchdown_peak_m_ * decay * std::sin(2.0 * std::numbers::pi * p.touchdown_hz * since);
      if (decay < 1e-3) touchdown_peak_m_ = 0.0;
    }
  }
  const double sigma = std::clamp(Finite(in.turbulence_sigma_mps), 0.0, 20.0);
  if (p.turbulence && sigma > 0.0) {
    heave += std::min(p.turbulence_heave_m_per_mps * sigma, p.turbulence_max_m) *
             turbulence_heave_.Sample(t);
    offset.roll_rad += p.turbulence_roll_rad_per_mps * sigma * turbulence_roll_.Sample(t);
  }
  was_on_ground_ = in.on_ground;
  seen_ = true;
  ++step_;
  return offset;
}

}  // namespace sortie::motion

// The special effects a motion platform adds after the washout (shared reference notes
// on motion cueing, 1c step 6): stall buffet, gun vibration, runway rumble, touchdown
// bump and turbulence shake, each switchable, small in amplitude and at 5-20 Hz, inside
// a servo or ball-screw platform's bandwidth. They are pose offsets summed with the
// washout's pose before the workspace limits, so they can never push an actuator past
// its limits either.
//
// Why a turbulence shake when the aircraft's response to gusts is already in its
// specific force: the rigid-body model's response is what the washout passes (the
// sustained part is washed out), while the airframe's structural shake in the 5-15 Hz
// band, which pilots feel most of turbulence as, is not in the model at all; its
// amplitude follows the Dryden vertical intensity sigma_w the caller passes in.
//
// Noise is a sum of three sinusoids around each effect's frequency with phases from a
// seeded generator (no global generator, no clock): unit RMS by construction, the same
// run for the same seed. Steps at kWashoutStepS; allocation-free; one thread at a time.
#pragma once

#include <array>
#include <cstdint>

#include "shared/motion/platform_pose.h"

namespace sortie::motion {

// Amplitudes are RMS (noise) or peak (bump) pose offsets. Defaults: a few millimetres and
// tenths of a degree, felt on a hobby platform but far inside its stroke.
struct EffectsParams {
  bool buffet = true;
  double buffet_hz = 12.0;
  double buffet_heave_m = 0.004;  // at full intensity
  double buffet_roll_rad = 0.004;
  bool gun = true;
  double gun_hz = 18.0;
  double gun_surge_m = 0.002;
  double gun_heave_m = 0.0015;
  bool rumble = true;
  double rumble_hz = 10.0;
  double rumble_heave_m = 0.003;  // at rumble_full_speed_mps and above
  double rumble_full_speed_mps = 30.0;
  bool touchdown = true;
  double touchdown_hz = 5.0;
  double touchdown_decay_s = 0.12;
  double touchdown_m_per_mps = 0.008;  // peak heave per m/s of sink rate at touchdown
  double touchdown_max_m = 0.03;
  bool turbulence = true;
  double turbulence_hz = 8.0;
  double turbulence_heave_m_per_mps = 0.002;  // RMS heave per m/s of sigma_w
  double turbulence_roll_rad_per_mps = 0.002;
  double turbulence_max_m = 0.01;
};

struct EffectsInput {
  double buffet_intensity = 0.0;  // 0 (none) .. 1 (stalled)
  bool firing = false;
  bool on_ground = false;
  double ground_speed_mps = 0.0;
  double sink_rate_mps = 0.0;         // down positive; read at the step the wheels touch
  double turbulence_sigma_mps = 0.0;  // Dryden sigma_w at the aircraft (0: calm)
};

class MotionEffects {
 public:
  MotionEffects(const EffectsParams& params, std::uint64_t seed);

  // One kWashoutStepS step: the offsets to add to the washout's pose. Non-finite inputs
  // count as none.
  PlatformPose Step(const EffectsInput& input);
  void Reset();

  const EffectsParams& Params() const { return params_; }

 private:
  // Three sinusoids within +-20 % of a frequency: unit RMS.
  struct Noise {
    std::array<double, 3> omega_radps{};
    std::array<double, 3> phase_rad{};
    double Sample(double t_s) const;
  };
  Noise MakeNoise(double hz);

  EffectsParams params_;
  std::uint64_t random_;  // SplitMix64 state
  std::uint64_t step_ = 0;
  Noise buffet_heave_, buffet_roll_, gun_surge_, gun_heave_, rumble_, turbulence_heave_,
      turbulence_roll_;
  bool was_on_ground_ = true;  // a session that starts on the ground has no touchdown
  bool seen_ = false;
  double touchdown_peak_m_ = 0.0;
  std::uint64_t touchdown_step_ = 0;
};

}  // namespace sortie::motion

// The classical washout (Conrad & Schmidt 1970; Reid & Nahon 1985): what a motion
// platform should do to give the pilot the onset of what the aircraft feels while
// staying inside a workspace of centimetres and degrees. Specific force at the pilot's
// eye and body rates in; the platform's pose (shared/motion/platform_pose.h) out.
//
//  * Translational (onset) channel: the specific force turned into the cab's frame with
//    gravity removed, scaled and soft-limited, then the third-order high-pass integrated
//    twice, s / ((s^2 + 2 zeta wn s + wn^2)(s + wb)): a sustained acceleration moves the
//    platform and brings it back to neutral (the final-value theorem gives 0).
//  * Tilt coordination (sustained) channel: the low-passed surge and sway specific
//    force as a tilt whose gravity component stands in for it, theta = asin(fx / g),
//    phi = -asin(fy / g), limited in angle and in rate below the canals' threshold.
//  * Rotational channel: the body rates as Euler-angle rates, high-passed (second
//    order) and integrated, s / (s^2 + 2 zeta wn s + wn^2): a rate step washes out.
//
// The filters run at a fixed 1 ms step (kWashoutStepS) so the result does not depend on
// how often the caller asks; the motion loop steps it as many times as the time that
// passed. Deterministic, allocation-free; one thread at a time.
#pragma once

#include <array>
#include <numbers>

#include "shared/math/types.h"
#include "shared/motion/linear_filter.h"
#include "shared/motion/platform_pose.h"

namespace sortie::motion {

inline constexpr double kWashoutStepS = 0.001;
inline constexpr double kStandardGravityMps2 = 9.80665;


// The parameters of one platform's washout. Defaults: the middle of the ranges the
// literature quotes for the classical algorithm (shared reference notes on motion
// cueing, "typical values": surge/sway high-pass wn 1.5-3 rad/s, zeta 0.7-1, wb
// 0.1-0.5 rad/s; heave wn 3-6 rad/s; tilt low-pass 2-5 rad/s with zeta 1 and a 3 deg/s
// rate limit; rotational break 0.3-1 rad/s; gains 0.4-0.8), tuned upward in break
// frequency for the small platforms Sortie's stations carry, as the notes advise.
struct WashoutParams {
  // Translational channel (x, y, z in the cab's axes).
  math::Vec3 translation_gain = math::Vec3(0.6, 0.6, 0.6);
  math::Vec3 translation_limit_mps2 = math::Vec3(4.0, 4.0, 4.0);  // soft limit after the gain
  math::Vec3 translation_wn_radps = math::Vec3(2.5, 2.5, 4.0);
  math::Vec3 translation_zeta = math::Vec3(1.0, 1.0, 1.0);
  math::Vec3 translation_wb_radps = math::Vec3(0.25, 0.25, 0.25);
  // Tilt coordination.
  double tilt_gain = 0.6;
  double tilt_limit_mps2 = 4.0;  // soft limit of the scaled surge/sway force
  double tilt_wn_radps = 2.5;
  double tilt_zeta = 1.0;
  double tilt_rate_limit_radps = 3.0 * std::numbers::pi / 180.0;  // below the canals' threshold
  double tilt_max_rad = 15.0 * std::numbers::pi / 180.0;
  // Rotational channel (roll, pitch, yaw).
  math::Vec3 rotation_gain = math::Vec3(0.6, 0.6, 0.6);
  math::Vec3 rotation_limit_radps = math::Vec3(0.5, 0.5, 0.5);  // soft limit after the gain
  math::Vec3 rotation_wn_radps = math::Vec3(1.0, 1.0, 1.0);
  math::Vec3 rotation_zeta = math::Vec3(1.0, 1.0, 1.0);
  // The platform's degrees of freedom: cues it cannot give are not computed (a 3-DOF
  // platform gives surge and sway only by tilt).
  DofSet dofs = kAllDofs;
};

// What the washout needs of the aircraft at one instant.
struct WashoutInput {
  math::Vec3 specific_force_body_mps2 = math::Vec3(0.0, 0.0, -kStandardGravityMps2);  // at the eye
  math::Vec3 omega_body_radps = math::Vec3::Zero();
};

// One step's result, with its parts (for plots and tests).
struct WashoutOutput {
  PlatformPose pose;                                 // the sum: what the platform is asked
  math::Vec3 translation_m = math::Vec3::Zero();     // the onset channel's position
  double tilt_roll_rad = 0.0, tilt_pitch_rad = 0.0;  // the sustained channel
  math::Vec3 rotation_rad = math::Vec3::Zero();      // the rotational channel's angles
};

// The specific force at a point `r_body_m` from the c.g. of a rigid body: an
// accelerometer there reads f_cg + alpha x r + omega x (omega x r).
math::Vec3 SpecificForceAtPoint(const math::Vec3& f_cg_body, const math::Vec3& omega_body,
                                const math::Vec3& alpha_body, const math::Vec3& r_body_m);

// y = limit tanh(x / limit): small cues pass 1:1, large ones are compressed below the
// limit. A non-positive limit passes x unchanged; a NaN gives 0.
double SoftLimit(double x, double limit);

class Washout {
 public:
  explicit Washout(const WashoutParams& params);

  // One kWashoutStepS step. Non-finite inputs count as the neutral input (1 g, no rates)
  // for the step, so a bad sample cannot poison the filters' state.
  const WashoutOutput& Step(const WashoutInput& input);
  // Back to rest at neutral (e.g. after the platform parked).
  void Reset();

  const WashoutOutput& Output() const { return out_; }
  const WashoutParams& Params() const { return params_; }

 private:
  using Filter3 = LinearFilter<3>;
  using Filter2 = LinearFilter<2>;

  WashoutParams params_;
  std::array<Filter3, 3> translation_;   // acceleration to position
  std::array<Filter2, 2> tilt_lowpass_;  // surge, sway force
  std::array<Filter2, 3> rotation_;      // Euler rate to angle
  WashoutOutput out_;
};

}  // namespace sortie::motion

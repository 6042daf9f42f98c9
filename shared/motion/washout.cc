#include "shared/motion/washout.h"

#include <algorithm>
#include <cmath>

namespace sortie::motion {
namespace {

// s / ((s^2 + 2 zeta wn s + wn^2)(s + wb)): the third-order high-pass integrated twice.
LinearFilter<3> TranslationFilter(double wn, double zeta, double wb) {
  const double a = 2.0 * zeta * wn, b = wn * wn;
  return LinearFilter<3>({0.0, 0.0, 1.0, 0.0}, {1.0, a + wb, b + a * wb, b * wb}, kWashoutStepS);
}

// wn^2 / (s^2 + 2 zeta wn s + wn^2).
LinearFilter<2> LowPass(double wn, double zeta) {
  return LinearFilter<2>({0.0, 0.0, wn * wn}, {1.0, 2.0 * zeta * wn, wn * wn}, kWashoutStepS);
}

// s / (s^2 + 2 zeta wn s + wn^2): the second-order high-pass integrated once.
LinearFilter<2> RotationFilter(double wn, double zeta) {
  return LinearFilter<2>({0.0, 1.0, 0.0}, {1.0, 2.0 * zeta * wn, wn * wn}, kWashoutStepS);
}

}  // namespace

math::Vec3 SpecificForceAtPoint(const math::Vec3& f_cg_body, const math::Vec3& omega_body,
                                const math::Vec3& alpha_body, const math::Vec3& r_body_m) {
  return f_cg_body + alpha_body.cross(r_body_m) + omega_body.cross(omega_body.cross(r_body_m));
}

double SoftLimit(double x, double limit) {
  if (std::isnan(x)) return 0.0;
  if (!(limit > 0.0)) return x;
  return limit * std::tanh(x / limit);
}

Washout::Washout(const WashoutParams& params)
    : params_(params),
      translation_{TranslationFilter(params.translation_wn_radps.x(), params.translation_zeta.x(),
                                     params.translation_wb_radps.x()),
                   TranslationFilter(params.translation_wn_radps.y(), params.translation_zeta.y(),
                                     params.translation_wb_radps.y()),
                   TranslationFilter(params.translation_wn_radps.z(), params.translation_zeta.z(),
                                     params.translation_wb_radps.z())},
      tilt_lowpass_{LowPass(params.tilt_wn_radps, params.tilt_zeta),
                    LowPass(params.tilt_wn_radps, params.tilt_zeta)},
      rotation_{RotationFilter(params.rotation_wn_radps.x(), params.rotation_zeta.x()),
                RotationFilter(params.rotation_wn_radps.y(), params.rotation_zeta.y()),
                RotationFilter(params.rotation_wn_radps.z(), params.rotation_zeta.z())} {}

void Washout::Reset() {
  for (auto& f : translation_) f.Reset();
  for (auto& f : tilt_lowpass_) f.Reset();
  for (auto& f : rotation_) f.Reset();
  out_ = WashoutOutput{};
}

const WashoutOutput& Washout::Step(const WashoutInput& raw) {
  const WashoutParams& p = params_;
  WashoutInput input = raw;
  if (!input.specific_force_body_mps2.allFinite() || !input.omega_body_radps.allFinite())
    input = WashoutInput{};
  const math::Vec3& f = input.specific_force_body_mps2;
  const DofSet dof = p.dofs;

  // Translational: the force in the cab's frame as it stands now, gravity added back, so
  // a level cab at 1 g asks nothing.
  const math::Mat3 cab_from_body = RotationOf(out_.pose);
  const math::Vec3 accel = cab_from_body * f + math::Vec3(0.0, 0.0, kStandardGravityMps2);
  for (int axis = 0; axis < 3; ++axis) {
    if (!dof.Has(static_cast<Dof>(axis))) continue;
    const double scaled =
        SoftLimit(p.translation_gain[axis] * accel[axis], p.translation_limit_mps2[axis]);
    out_.translation_m[axis] = translation_[axis].Step(scaled);
  }

  // Tilt coordination, rate- and angle-limited.
  const double fx = tilt_lowpass_[0].Step(SoftLimit(p.tilt_gain * f.x(), p.tilt_limit_mps2));
  const double fy = tilt_lowpass_[1].Step(SoftLimit(p.tilt_gain * f.y(), p.tilt_limit_mps2));
  auto toward = [&](double current, double wanted) {
    wanted = std::clamp(wanted, -p.tilt_max_rad, p.tilt_max_rad);
    const double step = p.tilt_rate_limit_radps * kWashoutStepS;
    return current + std::clamp(wanted - current, -step, step);
  };
  auto tilt_angle = [](double force) {
    return std::asin(std::clamp(force / kStandardGravityMps2, -1.0, 1.0));
  };
  if (dof.Has(Dof::kPitch)) out_.tilt_pitch_rad = toward(out_.tilt_pitch_rad, tilt_angle(fx));
  if (dof.Has(Dof::kRoll)) out_.tilt_roll_rad = toward(out_.tilt_roll_rad, -tilt_angle(fy));

  // Rotational: scaled body rates as Euler-angle rates at the cab's attitude.
  math::Vec3 w;
  for (int axis = 0; axis < 3; ++axis)
    w[axis] = SoftLimit(p.rotation_gain[axis] * input.omega_body_radps[axis],
                        p.rotation_limit_radps[axis]);
  const double phi = out_.pose.roll_rad, theta = out_.pose.pitch_rad;
  const double sphi = std::sin(phi), cphi = std::cos(phi), ctheta = std::max(std::cos(theta), 0.1);
  const double q_r = w.y() * sphi + w.z() * cphi;
  const math::Vec3 euler_rates(w.x() + q_r * std::tan(theta), w.y() * cphi - w.z() * sphi,
                               q_r / ctheta);
  for (int axis = 0; axis < 3; ++axis)
    if (dof.Has(static_cast<Dof>(static_cast<int>(Dof::kRoll) + axis))) out_.rotation_rad[axis] = rotation_[axis].Step(euler_rates[axis]);

  out_.pose.position_m = out_.translation_m;
  out_.pose.roll_rad = out_.rotation_rad.x() + out_.tilt_roll_rad;
  out_.pose.pitch_rad = out_.rotation_rad.y() + out_.tilt_pitch_rad;
  out_.pose.yaw_rad = out_.rotation_rad.z();
  return out_;
}

}  // namespace sortie::motion

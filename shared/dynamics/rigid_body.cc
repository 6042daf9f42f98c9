#include "shared/dynamics/rigid_body.h"

#include "shared/math/rotation.h"

namespace sortie::dynamics {

InertiaConstants InertiaConstantsFromInertia(double ixx, double iyy, double izz, double ixz) {
  const double gamma = ixx * izz - ixz * ixz;
  InertiaConstants c;
  c.c1 = ((iyy - izz) * izz - ixz * ixz) / gamma;
  c.c2 = (ixx - iyy + izz) * ixz / gamma;
  c.c3 = izz / gamma;
  c.c4 = ixz / gamma;
  c.c5 = (izz - ixx) / iyy;
  c.c6 = ixz / iyy;
  c.c7 = 1.0 / iyy;
  c.c8 = (ixx * (ixx - iyy) + ixz * ixz) / gamma;
  c.c9 = ixx / gamma;
  return c;
}

RigidBodyRate operator+(const RigidBodyRate& a, const RigidBodyRate& b) {
  return {a.position_ned_mps + b.position_ned_mps, a.velocity_body_mps2 + b.velocity_body_mps2,
          a.attitude_per_s + b.attitude_per_s, a.omega_body_radps2 + b.omega_body_radps2};
}

RigidBodyRate operator*(double s, const RigidBodyRate& a) {
  return {s * a.position_ned_mps, s * a.velocity_body_mps2, s * a.attitude_per_s,
          s * a.omega_body_radps2};
}

RigidBodyState Advanced(const RigidBodyState& x, const RigidBodyRate& rate, double h) {
  RigidBodyState out;
  out.position_ned_m = x.position_ned_m + h * rate.position_ned_mps;
  out.velocity_body_mps = x.velocity_body_mps + h * rate.velocity_body_mps2;
  out.q_ned_from_body.coeffs() = x.q_ned_from_body.coeffs() + h * rate.attitude_per_s;
  out.omega_body_radps = x.omega_body_radps + h * rate.omega_body_radps2;
  return out;
}

void NormaliseAttitude(RigidBodyState& x) { x.q_ned_from_body.normalize(); }

math::Mat3 NedFromBody(const RigidBodyState& x) {
  return x.q_ned_from_body.toRotationMatrix();
}

RigidBodyRate RigidBodyDerivative(const MassProperties& mass, const RigidBodyState& x,
                                  const math::Mat3& r_ned_from_body, const math::Vec3& force,
                                  const math::Vec3& moment, double gravity) {
  const math::Vec3& v = x.velocity_body_mps;
  const math::Vec3& w = x.omega_body_radps;
  RigidBodyRate rate;

  // Gravity in body axes is g times the last row of R_ned_from_body.
  const math::Vec3 gravity_body = gravity * r_ned_from_body.row(2).transpose();
  rate.velocity_body_mps2 = mass.inverse_mass_per_kg * force + gravity_body - w.cross(v);

  // Rotor gyroscopics enter as an extra moment -omega x h.
  const math::Vec3 m = moment - w.cross(mass.rotor_momentum_body);
  const InertiaConstants& c = mass.constants;
  const double p = w.x(), q = w.y(), r = w.z();
  rate.omega_body_radps2.x() = (c.c1 * r + c.c2 * p) * q + c.c3 * m.x() + c.c4 * m.z();
  rate.omega_body_radps2.y() = c.c5 * p * r - c.c6 * (p * p - r * r) + c.c7 * m.y();
  rate.omega_body_radps2.z() = (c.c8 * p - c.c2 * r) * q + c.c4 * m.x() + c.c9 * m.z();

  rate.attitude_per_s = math::QuatRate(x.q_ned_from_body, w);
  rate.position_ned_mps = r_ned_from_body * v;
  return rate;
}

}  // namespace sortie::dynamics

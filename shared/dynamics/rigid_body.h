// Six-degree-of-freedom rigid-body equations of motion over a flat, non-rotating earth,
// shared by every vehicle type. Pure functions; any thread may call them.
//
// Flat earth is adequate at range scale: over a 100 km range the neglected earth rate
// (7.3e-5 rad/s) and curvature change accelerations by less than 0.1 % of g, far below
// the uncertainty of the aerodynamic data. Positions are range coordinates (see
// shared/geodesy/range_origin.h): north and east of the range origin, down from mean
// sea level (down = -altitude).
#pragma once

#include "shared/math/types.h"

namespace sortie::dynamics {

// The nine inertia combinations of the moment equations (Stevens & Lewis, Table 1.4-1)
// for a body with a plane of symmetry (Ixy = Iyz = 0):
//   p' = (c1 r + c2 p) q + c3 L + c4 N
//   q' = c5 p r - c6 (p^2 - r^2) + c7 M
//   r' = (c8 p - c2 r) q + c4 L + c9 N
// c1, c2, c5, c6, c8 are dimensionless; c3, c4, c7, c9 are in 1/(kg m^2).
struct InertiaConstants {
  double c1 = 0, c2 = 0, c3 = 0, c4 = 0, c5 = 0, c6 = 0, c7 = 0, c8 = 0, c9 = 0;
};

// Computes c1..c9 from the principal moments and the product Ixz (kg m^2), with the
// tensor J = [[Ixx 0 -Ixz] [0 Iyy 0] [-Ixz 0 Izz]].
InertiaConstants InertiaConstantsFromInertia(double ixx, double iyy, double izz, double ixz);

// What the equations of motion need to know about a vehicle's mass.
struct MassProperties {
  double mass_kg = 0.0;
  // 1/mass used in the force equations. Normally 1 / mass_kg; the F-16's "textbook"
  // constants use the reference program's rounded value instead.
  double inverse_mass_per_kg = 0.0;
  math::Mat3 inertia_kg_m2 = math::Mat3::Zero();  // J about the c.g., body axes
  InertiaConstants constants;                     // c1..c9 used in the moment equations
  // Angular momentum of spinning rotors (engine spool, propeller), body axes, kg m^2/s.
  math::Vec3 rotor_momentum_body = math::Vec3::Zero();
};

// The integrated state every vehicle shares.
struct RigidBodyState {
  math::Vec3 position_ned_m = math::Vec3::Zero();     // c.g. in range coordinates, m
  math::Vec3 velocity_body_mps = math::Vec3::Zero();  // c.g. velocity (u, v, w), body axes, m/s
  math::Quat q_ned_from_body = math::Quat::Identity();  // attitude; unit after every step
  math::Vec3 omega_body_radps = math::Vec3::Zero();   // (p, q, r), body rates w.r.t. NED, rad/s
};

// Time derivative of a RigidBodyState.
struct RigidBodyRate {
  math::Vec3 position_ned_mps = math::Vec3::Zero();
  math::Vec3 velocity_body_mps2 = math::Vec3::Zero();
  math::Vec4 attitude_per_s = math::Vec4::Zero();  // quaternion coefficients (x, y, z, w) per s
  math::Vec3 omega_body_radps2 = math::Vec3::Zero();
};

RigidBodyRate operator+(const RigidBodyRate& a, const RigidBodyRate& b);
RigidBodyRate operator*(double s, const RigidBodyRate& a);

// x + h * rate, component-wise (the quaternion is not renormalised here).
RigidBodyState Advanced(const RigidBodyState& x, const RigidBodyRate& rate, double h);

// Renormalises the attitude quaternion to unit length (done once after every step).
void NormaliseAttitude(RigidBodyState& x);

// R_ned_from_body of the state's attitude. The quaternion is used as it is: a step
// starts from a unit quaternion, and within an RK4 step its norm departs from one only
// at sixth order in |omega| dt (about 1e-17 at 1 ms), so no normalisation is needed
// per stage. Pre: |q| = 1 to rounding.
math::Mat3 NedFromBody(const RigidBodyState& x);

// The equations of motion:
//   v' = F/m + R_body_from_ned (0, 0, g) - omega x v
//   J omega' = M - omega x (J omega + h_rotor)          (via c1..c9)
//   q' = 1/2 q (x) (0, omega),   position' = R_ned_from_body v
// `force_body_n` and `moment_body_nm` are the external force and moment about the c.g.
// without gravity; `r_ned_from_body` is NedFromBody(x), passed in because callers
// already need it for air data.
RigidBodyRate RigidBodyDerivative(const MassProperties& mass, const RigidBodyState& x,
                                  const math::Mat3& r_ned_from_body, const math::Vec3& force_body_n,
                                  const math::Vec3& moment_body_nm, double gravity_mps2);

}  // namespace sortie::dynamics

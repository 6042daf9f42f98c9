// Attitude representations and frame rotations: quaternion, z-y-x Euler angles and
// rotation matrices, plus the wind-from-body rotation of flight mechanics. Pure
// functions; any thread may call them.
//
// Naming: a rotation is named target_from_source, so v_ned = q_ned_from_body * v_body.
// Euler angles (roll phi, pitch theta, yaw psi) follow the aerospace z-y-x sequence:
// R_ned_from_body = Rz(psi) * Ry(theta) * Rx(phi).
#pragma once

#include "shared/math/types.h"

namespace sortie::math {

struct EulerZyx {
  double roll_rad = 0.0;   // phi, about body x, right wing down positive
  double pitch_rad = 0.0;  // theta, about the intermediate y, nose up positive
  double yaw_rad = 0.0;    // psi, about NED z (down), clockwise from north seen from above
};

// q_ned_from_body of the attitude given by z-y-x Euler angles. Unit length.
Quat QuatFromEuler(const EulerZyx& euler);

// R_ned_from_body of the attitude given by z-y-x Euler angles.
Mat3 RotationFromEuler(const EulerZyx& euler);

// Euler angles of R_ned_from_body. Roll and yaw are in (-pi, pi], pitch in [-pi/2, pi/2].
// At pitch = +-pi/2 (gimbal lock) the split between roll and yaw is arbitrary; this
// returns roll = 0 there and puts the whole heading into yaw.
EulerZyx EulerFromRotation(const Mat3& r_ned_from_body);

// Euler angles of q_ned_from_body. Pre: q is unit length (within rounding).
EulerZyx EulerFromQuat(const Quat& q_ned_from_body);

// Time derivative of the quaternion coefficients (x, y, z, w order, as Eigen stores
// them) for body angular velocity omega_body (rad/s): q' = 1/2 q (x) (0, omega).
// The quaternion need not be unit length; the rate is exact for the given q.
Vec4 QuatRate(const Quat& q_ned_from_body, const Vec3& omega_body_radps);

// Euler angle rates (phi', theta', psi') from body rates (p, q, r). Singular at
// pitch = +-pi/2; only for output and for the reference's 13-state form.
Vec3 EulerRatesFromBodyRates(const EulerZyx& euler, const Vec3& omega_body_radps);

// R_body_from_wind for angle of attack alpha and sideslip beta: the wind x axis points
// along the velocity, v_body = R_body_from_wind * (V, 0, 0).
Mat3 BodyFromWind(double alpha_rad, double beta_rad);

}  // namespace sortie::math

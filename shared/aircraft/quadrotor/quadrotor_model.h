// The quadrotor model: the 3DR Iris of PX4's Gazebo SITL (data/parameters.csv, see
// README.md here) loaded from its data file and turned into the immutable model the
// step flies: mass and inertia, four rotors (thrust and reaction torque against rotor
// speed, a first-order motor, rotor drag), the X mixer, skids on the ground and the
// flight control's gains. Built once, then immutable; any number of vehicles and
// threads may share one model by const reference.
#pragma once

#include <array>
#include <expected>
#include <span>
#include <string_view>

#include "shared/common/embedded_file.h"
#include "shared/common/error.h"
#include "shared/control/rate_loop.h"
#include "shared/control/stick_shaping.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

// The rotors in PX4's order (iris.sdf.jinja rotor_0..3).
enum QuadrotorRotor { kFrontRightRotor, kBackLeftRotor, kFrontLeftRotor, kBackRightRotor };
inline constexpr int kRotorCount = 4;
enum QuadrotorSkid { kFrontRightSkid, kFrontLeftSkid, kBackLeftSkid, kBackRightSkid };
inline constexpr int kSkidCount = 4;
// Points of the airframe other than the skids that must never meet the ground: each
// rotor disc's outer tip (along its arm) and the top of the body.
enum QuadrotorStructurePoint {
  kFrontRightRotorTip,
  kBackLeftRotorTip,
  kFrontLeftRotorTip,
  kBackRightRotorTip,
  kBodyTop,
  kQuadrotorStructurePointCount
};

// The data file's values as read (SI; body axes FLU, x forward, y left, z up, as in
// the Gazebo/SDF source).
struct QuadrotorData {
  double mass_base_link_kg = 0.0;
  double mass_other_links_kg = 0.0;
  double ixx_kg_m2 = 0.0, iyy_kg_m2 = 0.0, izz_kg_m2 = 0.0;
  std::array<double, kRotorCount> rotor_x_m{}, rotor_y_m{};
  double rotor_z_m = 0.0;
  double rotor_radius_m = 0.0;
  double thrust_coefficient = 0.0;   // kF, N/(rad/s)^2
  double torque_per_thrust_m = 0.0;  // kM/kF
  double motor_time_constant_up_s = 0.0;
  double motor_time_constant_down_s = 0.0;
  double max_rotor_speed_radps = 0.0;
  double rotor_drag_coefficient = 0.0;      // N s/(m rad)
  double rolling_moment_coefficient = 0.0;  // N s/rad; read, not modelled (README.md)
  // The data's derived rows, kept as cross-checks of what was read (base-link mass).
  double xcheck_hover_rotor_speed_radps = 0.0;
  double xcheck_thrust_to_weight = 0.0;
};

// The data files the loader reads, and the embedded copies (generated at build time).
std::span<const std::string_view> QuadrotorDataFileNames();
std::span<const EmbeddedFile> EmbeddedQuadrotorDataFiles();

// Reads parameters.csv. Fails with "<file>:<line>: ..." on a wrong header, an unknown,
// duplicated or missing name, a non-numeric value or a wrong unit; then on physical
// nonsense (a non-positive mass, inertia, kF, time constant or rotor speed).
std::expected<QuadrotorData, Error> LoadQuadrotorData(const TextSource& source);
std::expected<QuadrotorData, Error> LoadEmbeddedQuadrotorData();

struct QuadrotorModel {
  QuadrotorData data;

  dynamics::MassProperties mass;  // base link plus the separate links; no rotor momentum
  double gravity_mps2 = 0.0;
  double weight_n = 0.0;

  // Rotors, body axes FRD (x forward, y right, z down) from the c.g.
  std::array<math::Vec3, kRotorCount> rotor_body_m{};
  // +1 for a rotor turning counter-clockwise seen from above: its drag torque turns the
  // body clockwise seen from above, +c f about body z (FRD).
  std::array<double, kRotorCount> spin{};
  double thrust_coefficient = 0.0;  // kF
  double torque_per_thrust_m = 0.0;
  double max_rotor_speed_radps = 0.0;
  double max_rotor_thrust_n = 0.0;       // kF omega_max^2
  double max_thrust_n = 0.0;             // all four
  double hover_rotor_speed_radps = 0.0;  // sqrt(m g / (4 kF))
  double hover_throttle = 0.0;           // m g / max_thrust_n
  double inverse_time_constant_up_per_s = 0.0;
  double inverse_time_constant_down_per_s = 0.0;
  double rotor_drag_coefficient = 0.0;
  // The wrench (T, L, M, N) the four thrusts make: T along -z, L, M, N about body x, y,
  // z, and the mixer, its inverse (square and invertible for a quad).
  Eigen::Matrix4d wrench_from_thrust = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d thrust_from_wrench = Eigen::Matrix4d::Zero();

  // Skids and structure, body axes FRD from the c.g.
  std::array<math::Vec3, kSkidCount> skid_body_m{};
  double skid_spring_n_per_m = 0.0;  // each skid
  double skid_damping_n_s_per_m = 0.0;
  std::array<double, 3> skid_friction{};  // by environment::Surface (grass, runway, water)
  std::array<math::Vec3, kQuadrotorStructurePointCount> structure_body_m{};
  double reach_m = 0.0;
  double ground_proximity_m = 0.0;  // skids skipped with the c.g. higher over the terrain

  // Flight control (quadrotor_flight_control.h gives the reasons).
  control::StickShaping acro_shaping;   // acro: stick to body rates
  control::StickShaping angle_shaping;  // angle mode: stick to roll and pitch angle, yaw rate
  control::RateLoop rate_loop;
  double attitude_gain_per_s = 0.0;       // angle mode: Euler-angle rate per radian of error
  double max_tilt_rate_radps = 0.0;       // angle mode: its limit on that rate
  double max_climb_rate_mps = 0.0;        // angle mode: throttle full
  double max_descent_rate_mps = 0.0;      // angle mode: throttle idle
  double climb_throttle_dead_band = 0.0;  // around the hover throttle
  double climb_kp_per_s = 0.0;
  double climb_ki_per_s2 = 0.0;
};

// Builds the model from the data.
std::expected<QuadrotorModel, Error> MakeQuadrotorModel(const QuadrotorData& data);
// MakeQuadrotorModel over the data compiled into the binary.
std::expected<QuadrotorModel, Error> MakeEmbeddedQuadrotorModel();

}  // namespace sortie::aircraft

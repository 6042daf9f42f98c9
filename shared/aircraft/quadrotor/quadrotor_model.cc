#include "shared/aircraft/quadrotor/quadrotor_model.h"

#include <Eigen/LU>
#include <cmath>
#include <map>
#include <string>

#include "shared/aircraft/quadrotor/quadrotor_flight_control.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"
#include "shared/tables/csv_table.h"

namespace sortie::aircraft {
namespace {

constexpr std::string_view kParametersFile = "parameters.csv";
constexpr std::string_view kFileNames[] = {kParametersFile};

// --- Choices the data do not make (README.md gives the reasons).

// The skids: four contact points 10 cm below the c.g., 0.20 m apart fore and aft and
// 0.24 m across (inside the rotors' 0.26 by 0.40-0.44 m), springing 5 mm under the
// weight and damped at 0.7 of critical.
constexpr double kSkidHalfLengthM = 0.10;
constexpr double kSkidHalfWidthM = 0.12;
constexpr double kSkidDepthM = 0.10;
constexpr double kSkidStaticDeflectionM = 0.005;
constexpr double kSkidDampingRatio = 0.7;
// Sliding friction of a plastic skid: on grass 0.6 (it digs in a little), on a runway
// 0.5 (plastic on asphalt); in water the vehicle has crashed.
constexpr double kSkidFrictionGrass = 0.6;
constexpr double kSkidFrictionRunway = 0.5;
// The top of the body (the Iris's shell and GPS mast), above the c.g.
constexpr double kBodyTopM = 0.06;

// Angle mode (PX4's multicopter defaults where it has them): attitude gain 6.5 /s
// (MC_ROLL_P, MC_PITCH_P), tilt rate at most 220 deg/s (the acro limit), climb at most
// 3 m/s up and 1 m/s down (MPC_Z_VEL_MAX_UP, MPC_Z_VEL_MAX_DN), the vertical speed PI
// 4 /s and 2 /s^2 (MPC_Z_VEL_P_ACC, MPC_Z_VEL_I_ACC), and a dead band of 0.05 of the
// throttle's travel about hover.
constexpr double kAttitudeGainPerS = 6.5;
constexpr double kMaxClimbRateMps = 3.0;
constexpr double kMaxDescentRateMps = 1.0;
constexpr double kClimbKpPerS = 4.0;
constexpr double kClimbKiPerS2 = 2.0;
constexpr double kClimbDeadBand = 0.05;

}  // namespace

std::span<const std::string_view> QuadrotorDataFileNames() { return kFileNames; }

std::expected<QuadrotorData, Error> LoadQuadrotorData(const TextSource& source) {
  const std::string_view file = kParametersFile;
  auto text = source(file);
  if (!text) return std::unexpected(text.error().WithContext(std::string(file)));
  QuadrotorData d;
  tables::NamedValues slots = {
      {"iris.mass_base_link", {&d.mass_base_link_kg, "kg"}},
      {"iris.mass_other_links", {&d.mass_other_links_kg, "kg"}},
      {"iris.Ixx", {&d.ixx_kg_m2, "kg*m2"}},
      {"iris.Iyy", {&d.iyy_kg_m2, "kg*m2"}},
      {"iris.Izz", {&d.izz_kg_m2, "kg*m2"}},
      {"iris.rotor0_x", {&d.rotor_x_m[0], "m"}},
      {"iris.rotor0_y", {&d.rotor_y_m[0], "m"}},
      {"iris.rotor1_x", {&d.rotor_x_m[1], "m"}},
      {"iris.rotor1_y", {&d.rotor_y_m[1], "m"}},
      {"iris.rotor2_x", {&d.rotor_x_m[2], "m"}},
      {"iris.rotor2_y", {&d.rotor_y_m[2], "m"}},
      {"iris.rotor3_x", {&d.rotor_x_m[3], "m"}},
      {"iris.rotor3_y", {&d.rotor_y_m[3], "m"}},
      {"iris.rotor_z", {&d.rotor_z_m, "m"}},
      {"iris.rotor_radius", {&d.rotor_radius_m, "m"}},
      {"iris.kF", {&d.thrust_coefficient, "N/(rad/s)^2"}},
      {"iris.torque_per_thrust", {&d.torque_per_thrust_m, "m"}},
      {"iris.motor_time_constant_up", {&d.motor_time_constant_up_s, "s"}},
      {"iris.motor_time_constant_down", {&d.motor_time_constant_down_s, "s"}},
      {"iris.max_rotor_speed", {&d.max_rotor_speed_radps, "rad/s"}},
      {"iris.rotor_drag_coefficient", {&d.rotor_drag_coefficient, "N*s/(m*rad)"}},
      {"iris.rolling_moment_coefficient", {&d.rolling_moment_coefficient, "N*s/rad"}},
      {"iris.hover_rotor_speed", {&d.xcheck_hover_rotor_speed_radps, "rad/s"}},
      {"iris.thrust_to_weight", {&d.xcheck_thrust_to_weight, "-"}},
  };
  if (auto read = tables::ReadNamedValues(file, *text, slots, 4); !read) return std::unexpected(read.error());

  const auto positive = [&](std::string_view name, double value) -> std::expected<void, Error> {
    if (value > 0.0) return {};
    return std::unexpected(
        Error{std::string(file) + ": '" + std::string(name) + "' must be positive"});
  };
  for (const auto& [name, value] :
       {std::pair<std::string_view, double>{"iris.mass_base_link", d.mass_base_link_kg},
        {"iris.Ixx", d.ixx_kg_m2},
        {"iris.Iyy", d.iyy_kg_m2},
        {"iris.Izz", d.izz_kg_m2},
        {"iris.rotor_radius", d.rotor_radius_m},
        {"iris.kF", d.thrust_coefficient},
        {"iris.torque_per_thrust", d.torque_per_thrust_m},
        {"iris.motor_time_constant_up", d.motor_time_constant_up_s},
        {"iris.motor_time_constant_down", d.motor_time_constant_down_s},
        {"iris.max_rotor_speed", d.max_rotor_speed_radps}})
    if (auto ok = positive(name, value); !ok) return std::unexpected(ok.error());
  if (d.mass_other_links_kg < 0.0 || d.rotor_drag_coefficient < 0.0)
    return std::unexpected(
        Error{std::string(file) + ": masses and drag coefficients must not be negative"});
  return d;
}

std::expected<QuadrotorData, Error> LoadEmbeddedQuadrotorData() {
  return LoadQuadrotorData(EmbeddedTextSource(EmbeddedQuadrotorDataFiles()));
}

std::expected<QuadrotorModel, Error> MakeQuadrotorModel(const QuadrotorData& d) {
  QuadrotorModel m;
  m.data = d;
  m.gravity_mps2 = units::kStandardGravityMps2;
  // Gazebo flies every link: the base link and the rotors, IMU and GPS attached to it.
  m.mass.mass_kg = d.mass_base_link_kg + d.mass_other_links_kg;
  m.mass.inverse_mass_per_kg = 1.0 / m.mass.mass_kg;
  // The base link's inertia (the small links' own are negligible: under 1e-4 kg m^2).
  m.mass.inertia_kg_m2 = math::Vec3(d.ixx_kg_m2, d.iyy_kg_m2, d.izz_kg_m2).asDiagonal();
  m.mass.constants =
      dynamics::InertiaConstantsFromInertia(d.ixx_kg_m2, d.iyy_kg_m2, d.izz_kg_m2, 0.0);
  m.weight_n = m.mass.mass_kg * m.gravity_mps2;

  // Rotors: FLU to FRD flips y and z. Rotors 0 and 1 turn counter-clockwise.
  for (int i = 0; i < kRotorCount; ++i) {
    m.rotor_body_m[i] = math::Vec3(d.rotor_x_m[i], -d.rotor_y_m[i], -d.rotor_z_m);
    m.spin[i] = i < 2 ? 1.0 : -1.0;
  }
  m.thrust_coefficient = d.thrust_coefficient;
  m.torque_per_thrust_m = d.torque_per_thrust_m;
  m.max_rotor_speed_radps = d.max_rotor_speed_radps;
  m.max_rotor_thrust_n = d.thrust_coefficient * d.max_rotor_speed_radps * d.max_rotor_speed_radps;
  m.max_thrust_n = kRotorCount * m.max_rotor_thrust_n;
  if (m.max_thrust_n <= 1.2 * m.weight_n)
    return std::unexpected(
        Error{"quadrotor: the rotors' thrust at their speed limit does not exceed 1.2 weights"});
  m.hover_rotor_speed_radps = std::sqrt(m.weight_n / (kRotorCount * m.thrust_coefficient));
  m.hover_throttle = m.weight_n / m.max_thrust_n;
  m.inverse_time_constant_up_per_s = 1.0 / d.motor_time_constant_up_s;
  m.inverse_time_constant_down_per_s = 1.0 / d.motor_time_constant_down_s;
  m.rotor_drag_coefficient = d.rotor_drag_coefficient;

  for (int i = 0; i < kRotorCount; ++i) {
    const math::Vec3& arm = m.rotor_body_m[i];
    m.wrench_from_thrust.col(i) =
        math::Vec4(1.0, -arm.y(), arm.x(), m.spin[i] * m.torque_per_thrust_m);
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(m.wrench_from_thrust);
  if (!lu.isInvertible())
    return std::unexpected(Error{"quadrotor: the rotor layout's mixer is singular"});
  m.thrust_from_wrench = lu.inverse();
  // The allocation shifts the collective along the mixer's first column; it must raise
  // every rotor alike (true of any layout symmetric enough to hover on equal rotors).
  for (int i = 0; i < kRotorCount; ++i)
    if (std::fabs(m.thrust_from_wrench(i, 0) - 0.25) > 1e-12)
      return std::unexpected(Error{"quadrotor: the collective does not load the rotors equally"});

  // Skids and structure.
  m.skid_body_m = {math::Vec3(kSkidHalfLengthM, kSkidHalfWidthM, kSkidDepthM),
                   math::Vec3(kSkidHalfLengthM, -kSkidHalfWidthM, kSkidDepthM),
                   math::Vec3(-kSkidHalfLengthM, -kSkidHalfWidthM, kSkidDepthM),
                   math::Vec3(-kSkidHalfLengthM, kSkidHalfWidthM, kSkidDepthM)};
  m.skid_spring_n_per_m = m.weight_n / (kSkidCount * kSkidStaticDeflectionM);
  m.skid_damping_n_s_per_m =
      2.0 * kSkidDampingRatio * std::sqrt(m.skid_spring_n_per_m * m.mass.mass_kg / kSkidCount);
  m.skid_friction = {kSkidFrictionGrass, kSkidFrictionRunway, kSkidFrictionGrass};
  for (int i = 0; i < kRotorCount; ++i) {
    const math::Vec3& hub = m.rotor_body_m[i];
    const math::Vec3 out = math::Vec3(hub.x(), hub.y(), 0.0).normalized();
    m.structure_body_m[i] = hub + d.rotor_radius_m * out;
  }
  m.structure_body_m[kBodyTop] = math::Vec3(0.0, 0.0, -kBodyTopM);
  m.reach_m = 0.0;
  for (const math::Vec3& p : m.skid_body_m) m.reach_m = std::max(m.reach_m, p.norm());
  for (const math::Vec3& p : m.structure_body_m) m.reach_m = std::max(m.reach_m, p.norm());
  // Twice the reach (ground up to 45 deg under the farthest point) plus a tick's travel
  // at any speed the vehicle reaches, with a metre to spare.
  m.ground_proximity_m = 2.0 * m.reach_m + 1.0;

  m.acro_shaping = QuadrotorAcroShaping();
  m.angle_shaping = QuadrotorAngleShaping();
  m.rate_loop = control::MakeRateLoop(QuadrotorRateLoopGains(), dynamics::kStepSeconds);
  m.attitude_gain_per_s = kAttitudeGainPerS;
  m.max_tilt_rate_radps = m.acro_shaping.max_rate_radps.x();
  m.max_climb_rate_mps = kMaxClimbRateMps;
  m.max_descent_rate_mps = kMaxDescentRateMps;
  m.climb_throttle_dead_band = kClimbDeadBand;
  m.climb_kp_per_s = kClimbKpPerS;
  m.climb_ki_per_s2 = kClimbKiPerS2;
  return m;
}

std::expected<QuadrotorModel, Error> MakeEmbeddedQuadrotorModel() {
  auto data = LoadEmbeddedQuadrotorData();
  if (!data) return std::unexpected(data.error());
  return MakeQuadrotorModel(*data);
}

}  // namespace sortie::aircraft

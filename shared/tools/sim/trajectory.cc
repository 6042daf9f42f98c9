#include "shared/tools/sim/trajectory.h"

#include <cmath>

#include "shared/dynamics/flight_path.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::tools {
namespace detail {

using units::RadToDeg;

std::string_view AirDataNames() {
  return "airspeed_mps,alpha_deg,beta_deg,roll_deg,pitch_deg,yaw_deg,heading_deg,flight_path_deg,"
         "altitude_m,mach,"
         "nx_g,ny_g,nz_g,status";
}

void AppendAirData(std::string& line, const vehicle::Pose& pose, const vehicle::Observation& o) {
  const math::EulerZyx euler = math::EulerFromQuat(pose.q_ned_from_body);
  const math::Vec3& v = pose.velocity_ned_mps;
  // Of the velocity over the ground; the same as the air's in the still air sortie-sim flies.
  const double heading = std::atan2(v.y(), v.x());
  const double gamma = std::atan2(-v.z(), std::hypot(v.x(), v.y()));
  // Load factors as an accelerometer reads them, in g; nz positive in a pull-up.
  const math::Vec3 n = o.specific_force_body_mps2 / units::kStandardGravityMps2;
  fmt::format_to(std::back_inserter(line),
                 ",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6f},{:.6g},{:.6g},{:."
                 "6g},{:.6g},{}",
                 o.airspeed_mps, RadToDeg(o.alpha_rad), RadToDeg(o.beta_rad),
                 RadToDeg(euler.roll_rad), RadToDeg(euler.pitch_rad), RadToDeg(euler.yaw_rad),
                 RadToDeg(heading), RadToDeg(gamma), -pose.position_ned_m.z(), o.mach, n.x(), n.y(),
                 -n.z(), o.status);
}

}  // namespace detail

void PrintFlightSummary(const FlightSummary& s, std::ostream& out) {
  using units::RadToDeg;
  const dynamics::FlightPath f = dynamics::FlightPathOf(s.final_body);
  fmt::print(out, "flew          {:.3f} s in {} RK4 steps of 1 ms, inputs: {}\n",
             static_cast<double>(s.steps) * dynamics::kStepSeconds, s.steps, s.inputs);
  fmt::print(
      out,
      "final         airspeed {:.2f} m/s, altitude {:.2f} m, alpha {:.3f} deg, heading {:.2f} deg, "
      "climb angle {:.3f} deg, position N {:.1f} m E {:.1f} m\n",
      f.air.airspeed_mps, -s.final_body.position_ned_m.z(), RadToDeg(f.air.alpha_rad),
      RadToDeg(f.heading_rad), RadToDeg(f.flight_path_angle_rad), s.final_body.position_ned_m.x(),
      s.final_body.position_ned_m.y());
  fmt::print(out,
             "range         airspeed {:.2f}..{:.2f} m/s, altitude {:.2f}..{:.2f} m, alpha "
             "{:.3f}..{:.3f} deg, "
             "nz {:.3f}..{:.3f} g\n",
             s.airspeed_mps.min, s.airspeed_mps.max, s.altitude_m.min, s.altitude_m.max,
             s.alpha_deg.min, s.alpha_deg.max, s.nz_g.min, s.nz_g.max);
  fmt::print(out, "envelope      {}\n",
             s.outside_steps == 0 ? std::string("inside the tabulated envelope throughout")
                                  : fmt::format("outside the tables for {} ms", s.outside_steps));
  fmt::print(out, "wrote         {} rows to {}\n", s.rows, s.out_path);
}

}  // namespace sortie::tools

#include "client/link/entity_track.h"

#include <algorithm>
#include <cmath>

namespace sortie::link {
namespace {

constexpr double kTickS = 1e-3;

// The attitude after turning at body rates `omega` for `dt` seconds.
math::Quat Rotated(const math::Quat& q, const math::Vec3& omega, double dt) {
  const double angle = omega.norm() * dt;
  if (angle < 1e-12) return q;
  return (q * math::Quat(Eigen::AngleAxisd(angle, omega.normalized()))).normalized();
}

wire::EntitySample Between(const wire::EntitySample& a, const wire::EntitySample& b, double ticks, double u) {
  wire::EntitySample s = b;  // flags, health, counters: the later snapshot's
  const double h = ticks * kTickS;
  // Cubic Hermite basis.
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  s.position_ned_m = h00 * a.position_ned_m + h10 * h * a.velocity_ned_mps + h01 * b.position_ned_m +
                     h11 * h * b.velocity_ned_mps;
  // Its derivative, for the velocity.
  const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
  s.velocity_ned_mps = (d00 * a.position_ned_m + d01 * b.position_ned_m) / h + d10 * a.velocity_ned_mps +
                       d11 * b.velocity_ned_mps;
  s.q_ned_from_body = a.q_ned_from_body.slerp(u, b.q_ned_from_body).normalized();
  s.omega_body_radps = a.omega_body_radps + u * (b.omega_body_radps - a.omega_body_radps);
  for (std::size_t i = 0; i < s.effectors.size(); ++i) s.effectors[i] = a.effectors[i] + u * (b.effectors[i] - a.effectors[i]);
  s.throttle = a.throttle + u * (b.throttle - a.throttle);
  s.specific_force_body_mps2 = a.specific_force_body_mps2 + u * (b.specific_force_body_mps2 - a.specific_force_body_mps2);
  s.angular_accel_body_radps2 =
      a.angular_accel_body_radps2 + u * (b.angular_accel_body_radps2 - a.angular_accel_body_radps2);
  return s;
}

}  // namespace

void EntityTrack::Add(std::uint64_t tick, const wire::EntitySample& sample) {
  if (count_ > 0 && tick <= FromNewest(0).tick) return;
  ring_[next_] = {tick, sample};
  next_ = (next_ + 1) % kCapacity;
  count_ = std::min(count_ + 1, kCapacity);
}

std::optional<std::uint64_t> EntityTrack::NewestTick() const {
  if (count_ == 0) return std::nullopt;
  return FromNewest(0).tick;
}

std::optional<TrackedEntity> EntityTrack::At(double tick) const {
  if (count_ == 0) return std::nullopt;
  const Entry& newest = FromNewest(0);
  if (tick >= static_cast<double>(newest.tick)) {
    const double age = tick - static_cast<double>(newest.tick);
    const double flown = std::min(age, kMaxExtrapolationTicks) * kTickS;
    TrackedEntity t;
    t.sample = newest.sample;
    t.sample.position_ned_m += flown * newest.sample.velocity_ned_mps;
    t.sample.q_ned_from_body = Rotated(newest.sample.q_ned_from_body, newest.sample.omega_body_radps, flown);
    t.age_ticks = age;
    t.state = age == 0.0 ? TrackState::kInterpolated
                         : (age <= kMaxExtrapolationTicks ? TrackState::kExtrapolated : TrackState::kHeld);
    return t;
  }
  // The two snapshots around `tick`, newest first.
  for (std::size_t back = 1; back < count_; ++back) {
    const Entry& older = FromNewest(back);
    if (static_cast<double>(older.tick) <= tick) {
      const Entry& newer = FromNewest(back - 1);
      const double span = static_cast<double>(newer.tick - older.tick);
      const double u = (tick - static_cast<double>(older.tick)) / span;
      return TrackedEntity{Between(older.sample, newer.sample, span, u), TrackState::kInterpolated, 0.0};
    }
  }
  return TrackedEntity{FromNewest(count_ - 1).sample, TrackState::kInterpolated, 0.0};
}

}  // namespace sortie::link

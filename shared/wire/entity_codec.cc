#include "shared/wire/entity_codec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "shared/math/units.h"

namespace sortie::wire {
namespace {

using google::protobuf::RepeatedField;

// The core's flag bits are the protocol's.
constexpr bool SameBit(EntityFlag core, v1::EntityFlag proto) {
  return static_cast<std::uint32_t>(core) == static_cast<std::uint32_t>(proto);
}
static_assert(SameBit(kFlagFrozen, v1::ENTITY_FLAG_FROZEN));
static_assert(SameBit(kFlagOutsideTables, v1::ENTITY_FLAG_OUTSIDE_TABLES));
static_assert(SameBit(kFlagSurfaceSaturated, v1::ENTITY_FLAG_SURFACE_SATURATED));
static_assert(SameBit(kFlagInputStale, v1::ENTITY_FLAG_INPUT_STALE));
static_assert(SameBit(kFlagOnGround, v1::ENTITY_FLAG_ON_GROUND));
static_assert(SameBit(kFlagStalled, v1::ENTITY_FLAG_STALLED));

std::int32_t Quantise(double value, double step) {
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  const double q = std::round(value / step);
  // NaN quantises to 0: a non-finite value never reaches a snapshot from a valid World,
  // and a station must not be handed one either.
  if (!(q == q)) return 0;
  return static_cast<std::int32_t>(std::clamp(q, -kMax, kMax));
}

void Put(const math::Vec3& v, double step, RepeatedField<std::int32_t>* out) {
  out->Reserve(3);
  for (int i = 0; i < 3; ++i) out->Add(Quantise(v[i], step));
}

std::expected<math::Vec3, Error> Get(const RepeatedField<std::int32_t>& in, double step, const char* field,
                                     bool optional = false) {
  if (optional && in.empty()) return math::Vec3::Zero();
  if (in.size() != 3)
    return std::unexpected(Error{std::string("EntityState.") + field + ": expected 3 components, found " +
                                 std::to_string(in.size())});
  return math::Vec3(in[0] * step, in[1] * step, in[2] * step);
}

}  // namespace

void EncodeEntity(const EntitySample& s, v1::EntityState& out) {
  out.Clear();
  out.set_entity_id(s.entity_id);
  Put(s.position_ned_m, kPositionStepM, out.mutable_position_cm());
  Put(s.velocity_ned_mps, kVelocityStepMps, out.mutable_velocity_cm_s());
  // Sign convention: w >= 0, so the same attitude always encodes the same way.
  const double sign = s.q_ned_from_body.w() < 0.0 ? -1.0 : 1.0;
  auto* q = out.mutable_attitude();
  q->Reserve(4);
  q->Add(Quantise(sign * s.q_ned_from_body.w(), 1.0 / kQuaternionScale));
  q->Add(Quantise(sign * s.q_ned_from_body.x(), 1.0 / kQuaternionScale));
  q->Add(Quantise(sign * s.q_ned_from_body.y(), 1.0 / kQuaternionScale));
  q->Add(Quantise(sign * s.q_ned_from_body.z(), 1.0 / kQuaternionScale));
  if (s.has_dynamics) {
    Put(s.omega_body_radps, kRateStepRadps, out.mutable_body_rates_mrad_s());
    Put(s.specific_force_body_mps2, kSpecificForceStepMps2, out.mutable_specific_force_mm_s2());
    Put(s.angular_accel_body_radps2, kAngularAccelStepRadps2, out.mutable_angular_accel_mrad_s2());
  }
  out.set_throttle_permille(static_cast<std::uint32_t>(std::clamp(std::round(s.throttle * 1000.0), 0.0, 1000.0)));
  auto* effectors = out.mutable_effectors_e4();
  effectors->Reserve(s.effector_count);
  for (std::size_t i = 0; i < s.effector_count && i < kMaxEffectors; ++i)
    effectors->Add(Quantise(s.effectors[i], kEffectorStep));
  out.set_health(s.health);
  out.set_flags(s.flags);
  out.set_last_input_sequence(s.last_input_sequence);
  out.set_rounds_left(s.rounds_left);
  out.set_rounds_fired(s.rounds_fired);
  out.set_hits(s.hits);
  out.set_targets_destroyed(s.targets_destroyed);
}

std::expected<EntitySample, Error> DecodeEntity(const v1::EntityState& in) {
  EntitySample s;
  s.entity_id = in.entity_id();
  auto position = Get(in.position_cm(), kPositionStepM, "position_cm");
  if (!position) return std::unexpected(position.error());
  auto velocity = Get(in.velocity_cm_s(), kVelocityStepMps, "velocity_cm_s");
  if (!velocity) return std::unexpected(velocity.error());
  // A sender leaves all three dynamics fields out for an entity without dynamics (a
  // target); either all three are there or none.
  const bool no_dynamics = in.body_rates_mrad_s().empty() && in.specific_force_mm_s2().empty() &&
                           in.angular_accel_mrad_s2().empty();
  auto rates = Get(in.body_rates_mrad_s(), kRateStepRadps, "body_rates_mrad_s", no_dynamics);
  if (!rates) return std::unexpected(rates.error());
  if (static_cast<std::size_t>(in.effectors_e4_size()) > kMaxEffectors)
    return std::unexpected(Error{"EntityState.effectors_e4: at most " + std::to_string(kMaxEffectors) +
                                 " values, found " + std::to_string(in.effectors_e4_size())});
  auto force = Get(in.specific_force_mm_s2(), kSpecificForceStepMps2, "specific_force_mm_s2", no_dynamics);
  if (!force) return std::unexpected(force.error());
  auto angular = Get(in.angular_accel_mrad_s2(), kAngularAccelStepRadps2, "angular_accel_mrad_s2", no_dynamics);
  if (!angular) return std::unexpected(angular.error());
  if (in.attitude_size() != 4)
    return std::unexpected(Error{"EntityState.attitude: expected 4 components, found " +
                                 std::to_string(in.attitude_size())});
  math::Quat q(in.attitude(0) / kQuaternionScale, in.attitude(1) / kQuaternionScale,
               in.attitude(2) / kQuaternionScale, in.attitude(3) / kQuaternionScale);
  if (q.norm() < 0.5) return std::unexpected(Error{"EntityState.attitude: not a rotation (norm below 0.5)"});
  q.normalize();
  s.position_ned_m = *position;
  s.velocity_ned_mps = *velocity;
  s.q_ned_from_body = q;
  s.omega_body_radps = *rates;
  s.effector_count = static_cast<std::uint8_t>(in.effectors_e4_size());
  for (int i = 0; i < in.effectors_e4_size(); ++i) s.effectors[static_cast<std::size_t>(i)] = in.effectors_e4(i) * kEffectorStep;
  s.throttle = in.throttle_permille() / 1000.0;
  s.health = in.health();
  s.specific_force_body_mps2 = *force;
  s.angular_accel_body_radps2 = *angular;
  s.flags = in.flags();
  s.last_input_sequence = in.last_input_sequence();
  s.rounds_left = in.rounds_left();
  s.rounds_fired = in.rounds_fired();
  s.hits = in.hits();
  s.targets_destroyed = in.targets_destroyed();
  s.has_dynamics = !no_dynamics;
  return s;
}

}  // namespace sortie::wire

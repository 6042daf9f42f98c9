// Entity state -> wire -> entity state: what the quantisation keeps, and what a bad
// message gets.
#include "shared/wire/entity_codec.h"

#include <random>

#include <gtest/gtest.h>

#include "shared/math/rotation.h"

namespace sortie::wire {
namespace {

EntitySample RandomSample(std::mt19937_64& random) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  EntitySample s;
  s.entity_id = static_cast<std::uint32_t>(random() % 1000);
  s.position_ned_m = math::Vec3(u(random) * 100e3, u(random) * 100e3, -5000.0 + u(random) * 5000.0);
  s.velocity_ned_mps = 300.0 * math::Vec3(u(random), u(random), u(random));
  s.q_ned_from_body = math::QuatFromEuler({3.0 * u(random), 1.5 * u(random), 3.0 * u(random)});
  s.omega_body_radps = 3.0 * math::Vec3(u(random), u(random), u(random));
  // A type's effectors: surfaces in rad, a rotor or propeller speed in rad/s, ratios.
  s.effector_count = static_cast<std::uint8_t>(random() % (kMaxEffectors + 1));
  for (std::size_t i = 0; i < s.effector_count; ++i) s.effectors[i] = (i == 4 ? 300.0 : 0.4) * u(random);
  s.throttle = 0.5 + 0.5 * u(random);
  s.health = static_cast<std::uint32_t>(random() % 101);
  s.specific_force_body_mps2 = 90.0 * math::Vec3(u(random), u(random), u(random));
  s.angular_accel_body_radps2 = 10.0 * math::Vec3(u(random), u(random), u(random));
  s.flags = static_cast<std::uint32_t>(random() % 64);
  s.last_input_sequence = static_cast<std::uint32_t>(random());
  return s;
}

TEST(EntityCodec, RoundTripKeepsEveryFieldWithinItsStep) {
  std::mt19937_64 random(0x5eed'0101);
  v1::EntityState wire;
  for (int i = 0; i < 2000; ++i) {
    const EntitySample in = RandomSample(random);
    EncodeEntity(in, wire);
    // Through bytes, as a station receives it.
    v1::EntityState received;
    ASSERT_TRUE(received.ParseFromString(wire.SerializeAsString()));
    const auto out = DecodeEntity(received);
    ASSERT_TRUE(out.has_value()) << out.error().message;
    // Rounding to the nearest step: at most half a step per component.
    EXPECT_LE((out->position_ned_m - in.position_ned_m).cwiseAbs().maxCoeff(), 0.5 * kPositionStepM + 1e-9);
    EXPECT_LE((out->velocity_ned_mps - in.velocity_ned_mps).cwiseAbs().maxCoeff(), 0.5 * kVelocityStepMps + 1e-12);
    EXPECT_LE((out->omega_body_radps - in.omega_body_radps).cwiseAbs().maxCoeff(), 0.5 * kRateStepRadps + 1e-12);
    ASSERT_EQ(out->effector_count, in.effector_count);
    for (std::size_t k = 0; k < in.effector_count; ++k)
      EXPECT_LE(std::fabs(out->effectors[k] - in.effectors[k]), 0.5 * kEffectorStep + 1e-12) << k;
    EXPECT_LE((out->specific_force_body_mps2 - in.specific_force_body_mps2).cwiseAbs().maxCoeff(),
              0.5 * kSpecificForceStepMps2 + 1e-12);
    // Attitude: components to 1/32767, so the rotation angle between the two is below
    // about 2 * sqrt(4) * 0.5 / 32767 rad = 6e-5 rad (0.0035 deg).
    EXPECT_LT(out->q_ned_from_body.angularDistance(in.q_ned_from_body), 6.2e-5);
    EXPECT_NEAR(out->throttle, in.throttle, 0.0005 + 1e-12);
    EXPECT_EQ(out->health, in.health);
    EXPECT_EQ(out->flags, in.flags);
    EXPECT_EQ(out->last_input_sequence, in.last_input_sequence);
    EXPECT_EQ(out->entity_id, in.entity_id);
  }
}

TEST(EntityCodec, AnAircraftFitsInAboutNinetyBytes) {
  // The snapshot budget: 100 aircraft in a few kilobytes. Measured for a typical
  // aircraft 3 km up, 150 m/s: about 75 bytes.
  std::mt19937_64 random(7);
  v1::EntityState wire;
  EncodeEntity(RandomSample(random), wire);
  EXPECT_LT(wire.ByteSizeLong(), 110u);
}

TEST(EntityCodec, MalformedStatesAreRejectedNamingTheField) {
  v1::EntityState wire;
  EncodeEntity(EntitySample{}, wire);
  v1::EntityState short_position = wire;
  short_position.mutable_position_cm()->RemoveLast();
  EXPECT_EQ(DecodeEntity(short_position).error().message, "EntityState.position_cm: expected 3 components, found 2");
  v1::EntityState zero_attitude = wire;
  for (int i = 0; i < 4; ++i) zero_attitude.set_attitude(i, 0);
  EXPECT_EQ(DecodeEntity(zero_attitude).error().message, "EntityState.attitude: not a rotation (norm below 0.5)");
  v1::EntityState no_rates = wire;
  no_rates.clear_body_rates_mrad_s();
  EXPECT_FALSE(DecodeEntity(no_rates).has_value());
  v1::EntityState too_many = wire;
  for (std::size_t i = 0; i <= kMaxEffectors; ++i) too_many.add_effectors_e4(1);
  EXPECT_EQ(DecodeEntity(too_many).error().message, "EntityState.effectors_e4: at most 8 values, found 9");
}

TEST(EntityCodec, NonFiniteAndHugeValuesNeverBreakTheEncoding) {
  EntitySample s;
  s.position_ned_m = math::Vec3(std::numeric_limits<double>::quiet_NaN(), 1e300, -1e300);
  v1::EntityState wire;
  EncodeEntity(s, wire);
  EXPECT_EQ(wire.position_cm(0), 0);
  EXPECT_EQ(wire.position_cm(1), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(wire.position_cm(2), -std::numeric_limits<std::int32_t>::max());
}

}  // namespace
}  // namespace sortie::wire

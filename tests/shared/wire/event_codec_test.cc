// Core events <-> the protocol's Event: every type both ways, the fields and their
// quantisation, and what a decoder refuses.
#include "shared/wire/event_codec.h"

#include <gtest/gtest.h>

#include "shared/wire/entity_state.h"

namespace sortie::wire {
namespace {

TEST(EventCodec, EveryTypeMapsBothWaysAndByName) {
  for (int i = 0; i < kEventTypeCount; ++i) {
    const auto type = static_cast<EventType>(i);
    EXPECT_EQ(FromProto(ToProto(type)), type) << ToString(type);
    EXPECT_EQ(EventTypeFromString(ToString(type)), type);
    // The protocol's name is the stored name in capitals, after EVENT_TYPE_.
    std::string upper = ToString(type);
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_EQ(v1::EventType_Name(ToProto(type)), "EVENT_TYPE_" + upper);
  }
  EXPECT_FALSE(FromProto(v1::EVENT_TYPE_UNSPECIFIED).has_value());
  EXPECT_FALSE(FromProto(static_cast<v1::EventType>(999)).has_value());
  EXPECT_FALSE(EventTypeFromString("nonsense").has_value());
}

TEST(EventCodec, AHitRoundTripsWithinItsQuantisation) {
  Event hit;
  hit.tick = 123456;
  hit.type = EventType::kHit;
  hit.entity = 7;
  hit.other = 3;
  hit.round = 901;
  hit.text = "truck-7 hit by VIPER1, 29 left";
  hit.position_ned_m = math::Vec3(4500.004, -12.345, -1.2);
  hit.velocity_ned_mps = math::Vec3(900.0, 10.0, 55.555);
  hit.point_local_m = math::Vec3(-2.0004, 0.3, 0.1);
  v1::Event wire;
  EncodeEvent(hit, wire);
  v1::Event received;
  ASSERT_TRUE(received.ParseFromString(wire.SerializeAsString()));
  const auto back = DecodeEvent(received);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(back->tick, hit.tick);
  EXPECT_EQ(back->type, hit.type);
  EXPECT_EQ(back->entity, hit.entity);
  EXPECT_EQ(back->other, hit.other);
  EXPECT_EQ(back->round, hit.round);
  EXPECT_EQ(back->text, hit.text);
  ASSERT_TRUE(back->position_ned_m && back->velocity_ned_mps && back->point_local_m);
  EXPECT_LE((*back->position_ned_m - *hit.position_ned_m).cwiseAbs().maxCoeff(), 0.5 * kPositionStepM + 1e-9);
  EXPECT_LE((*back->velocity_ned_mps - *hit.velocity_ned_mps).cwiseAbs().maxCoeff(), 0.5 * kVelocityStepMps + 1e-9);
  EXPECT_LE((*back->point_local_m - *hit.point_local_m).cwiseAbs().maxCoeff(), 0.0005 + 1e-12);

  // An event without vectors reads back without them.
  Event joined;
  joined.type = EventType::kJoined;
  EncodeEvent(joined, wire);
  const auto plain = DecodeEvent(wire);
  ASSERT_TRUE(plain.has_value());
  EXPECT_FALSE(plain->position_ned_m || plain->velocity_ned_mps || plain->point_local_m);
}

TEST(EventCodec, MalformedEventsAreRefusedNamingTheField) {
  v1::Event wire;
  wire.set_type(v1::EVENT_TYPE_HIT);
  wire.add_position_cm(1);
  wire.add_position_cm(2);
  EXPECT_EQ(DecodeEvent(wire).error().message, "Event.position_cm: expected 3 components, found 2");
  wire.clear_position_cm();
  wire.set_type(static_cast<v1::EventType>(77));
  EXPECT_EQ(DecodeEvent(wire).error().message, "Event.type: unknown value 77");
}

}  // namespace
}  // namespace sortie::wire

// Pilot controls through the wire's PilotInput: every field survives at float precision,
// and AsSent is exactly what the receiver decodes.
#include "shared/wire/pilot_input_codec.h"

#include <gtest/gtest.h>

namespace sortie::wire {
namespace {

TEST(PilotInputCodec, EveryFieldSurvivesAtFloatPrecision) {
  control::PilotControls c;
  c.stick = {0.123456789, -0.987654321, 0.5, 0.77};
  c.brake_left = 0.25;
  c.brake_right = 1.0 / 3.0;
  c.buttons = 4u | 1u;
  v1::PilotInput wire;
  EncodePilotControls(c, true, wire);
  EXPECT_TRUE(wire.trigger());
  const control::PilotControls back = DecodePilotControls(wire);
  EXPECT_EQ(back.stick.roll, static_cast<double>(static_cast<float>(c.stick.roll)));
  EXPECT_EQ(back.stick.pitch, static_cast<double>(static_cast<float>(c.stick.pitch)));
  EXPECT_EQ(back.stick.yaw, 0.5);
  EXPECT_EQ(back.stick.throttle, static_cast<double>(static_cast<float>(0.77)));
  EXPECT_EQ(back.brake_left, 0.25);
  EXPECT_EQ(back.brake_right, static_cast<double>(static_cast<float>(1.0 / 3.0)));
  EXPECT_EQ(back.buttons, 5u);
  const control::PilotControls sent = AsSent(c);
  EXPECT_EQ(sent.stick.roll, back.stick.roll);
  EXPECT_EQ(sent.stick.pitch, back.stick.pitch);
  EXPECT_EQ(sent.stick.yaw, back.stick.yaw);
  EXPECT_EQ(sent.stick.throttle, back.stick.throttle);
  EXPECT_EQ(sent.brake_left, back.brake_left);
  EXPECT_EQ(sent.brake_right, back.brake_right);
  EXPECT_EQ(sent.buttons, back.buttons);
}

}  // namespace
}  // namespace sortie::wire

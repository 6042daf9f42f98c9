// The station's input: axis shaping (dead zone, expo, inversion, levers) by its
// definition; mapping files and their errors; and SDL's virtual joystick driven axis by
// axis, read back as the normalised sticks a PilotInput carries on the wire.
#include <gtest/gtest.h>

#include <SDL2/SDL.h>

#include <cmath>
#include <fstream>

#include "client/station/axis_shaping.h"
#include "client/station/station_input.h"
#include "shared/wire/pilot_input_codec.h"
#include "tests/support/server_process.h"

namespace sortie::station {
namespace {

TEST(AxisShaping, DeadZoneExpoInversionAndLevers) {
  const AxisShape plain{0, 0.0, 0.0, false, false};
  EXPECT_DOUBLE_EQ(ShapeAxis(plain, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(ShapeAxis(plain, -1.0), -1.0);
  EXPECT_DOUBLE_EQ(ShapeAxis(plain, 3.0), 1.0) << "clamped";
  EXPECT_DOUBLE_EQ(ShapeAxis(plain, std::nan("")), 0.0) << "NaN reads centred";
  const AxisShape dead{0, 0.1, 0.0, false, false};
  EXPECT_DOUBLE_EQ(ShapeAxis(dead, 0.09), 0.0);
  EXPECT_DOUBLE_EQ(ShapeAxis(dead, -0.1), 0.0);
  EXPECT_NEAR(ShapeAxis(dead, 0.55), 0.5, 1e-12) << "rescaled outside the dead zone";
  EXPECT_DOUBLE_EQ(ShapeAxis(dead, 1.0), 1.0) << "full travel kept";
  const AxisShape expo{0, 0.0, 1.0, false, false};
  EXPECT_NEAR(ShapeAxis(expo, 0.5), 0.125, 1e-12) << "cubic";
  EXPECT_NEAR(ShapeAxis(expo, -0.5), -0.125, 1e-12);
  EXPECT_DOUBLE_EQ(ShapeAxis(expo, 1.0), 1.0);
  const AxisShape inverted{0, 0.0, 0.0, true, false};
  EXPECT_DOUBLE_EQ(ShapeAxis(inverted, 0.3), -0.3);
  const AxisShape lever{0, 0.2, 0.5, true, true};  // dead zone and expo do not apply to levers
  EXPECT_DOUBLE_EQ(ShapeAxis(lever, -1.0), 1.0) << "forward is full";
  EXPECT_DOUBLE_EQ(ShapeAxis(lever, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(ShapeAxis(lever, 0.0), 0.5);
}

class MappingFile : public ::testing::Test {
 protected:
  std::filesystem::path Write(const std::string& text) {
    const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "mapping");
    const auto path = dir / "stick.toml";
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(MappingFile, OverridesTheDefaults) {
  const auto m = LoadInputMapping(Write("[pitch]\naxis = 3\ninvert = true\nexpo = 0.4\n[buttons]\ntrigger = 5\n"),
                                  JoystickMapping());
  ASSERT_TRUE(m) << m.error().message;
  const AxisShape& pitch = m->axes[static_cast<int>(Control::kPitch)];
  EXPECT_EQ(pitch.axis, 3);
  EXPECT_TRUE(pitch.invert);
  EXPECT_DOUBLE_EQ(pitch.expo, 0.4);
  EXPECT_EQ(m->trigger_button, 5);
  EXPECT_EQ(m->axes[static_cast<int>(Control::kRoll)].axis, 0) << "the rest stays";
}

TEST_F(MappingFile, NamesWhatIsWrong) {
  const auto error = [&](const std::string& text) {
    const auto m = LoadInputMapping(Write(text), JoystickMapping());
    return m ? std::string("accepted") : m.error().message;
  };
  EXPECT_NE(error("[elevator]\naxis = 1\n").find("elevator is not a control"), std::string::npos);
  EXPECT_NE(error("[roll]\ndead_zone = 0.9\n").find("roll.dead_zone must be a number within 0..0.5"), std::string::npos);
  EXPECT_NE(error("[roll]\nexpo = \"high\"\n").find("roll.expo"), std::string::npos);
  EXPECT_NE(error("[roll]\naxis = 99\n").find("roll.axis must be -1..31"), std::string::npos);
  EXPECT_NE(error("[roll]\ncurve = 1\n").find("roll.curve is not known"), std::string::npos);
  EXPECT_NE(error("[buttons]\nfire = 1\n").find("buttons.fire is not a button"), std::string::npos);
  EXPECT_NE(error("[roll\n").find("stick.toml"), std::string::npos) << "a parse error names the file";
}

// SDL's virtual joystick: a four-axis stick with buttons, attached before the station's
// input opens the first device.
TEST(VirtualJoystick, AxesBecomeTheSticksOnTheWire) {
  ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError();
  const int index = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_FLIGHT_STICK, 4, 4, 1);
  ASSERT_GE(index, 0) << SDL_GetError();
  InputMapping mapping = JoystickMapping();
  mapping.axes[static_cast<int>(Control::kRoll)] = {0, 0.1, 0.0, false, false};
  mapping.axes[static_cast<int>(Control::kPitch)] = {1, 0.0, 1.0, true, false};
  {
    StationInput input(mapping);
    ASSERT_TRUE(input.HasDevice()) << input.DeviceDescription();
    SDL_Joystick* stick = SDL_JoystickFromInstanceID(SDL_JoystickGetDeviceInstanceID(index));
    ASSERT_NE(stick, nullptr);
    const auto set = [&](int axis, double value) {
      ASSERT_EQ(SDL_JoystickSetVirtualAxis(stick, axis, static_cast<Sint16>(std::lround(value * 32767))), 0);
    };
    set(0, 0.55);   // roll, past a 0.1 dead zone: 0.5
    set(1, 0.5);    // pitch, inverted and cubic: -0.125
    set(2, -1.0);   // throttle lever, forward: full
    set(3, 0.05);   // pedals, inside the default dead zone: 0
    ASSERT_EQ(SDL_JoystickSetVirtualButton(stick, 0, SDL_PRESSED), 0);
    SDL_JoystickUpdate();
    const PilotCommand c = input.Sample(0.01);
    // Sint16 steps of 1/32767 bound the comparisons.
    EXPECT_NEAR(c.controls.stick.roll, 0.5, 1e-4);
    EXPECT_NEAR(c.controls.stick.pitch, -0.125, 1e-4);
    EXPECT_NEAR(c.controls.stick.throttle, 1.0, 1e-4);
    EXPECT_DOUBLE_EQ(c.controls.stick.yaw, 0.0);
    EXPECT_TRUE(c.trigger);
    // What the server reads of them.
    v1::PilotInput wire;
    wire::EncodePilotControls(c.controls, c.trigger, wire);
    EXPECT_NEAR(wire.stick_roll(), 0.5f, 1e-4f);
    EXPECT_NEAR(wire.stick_pitch(), -0.125f, 1e-4f);
    EXPECT_NEAR(wire.throttle(), 1.0f, 1e-4f);
    EXPECT_TRUE(wire.trigger());
    // The hat looks right while held, and ahead again when released.
    ASSERT_EQ(SDL_JoystickSetVirtualHat(stick, 0, SDL_HAT_RIGHT), 0);
    SDL_JoystickUpdate();
    EXPECT_NEAR(input.Sample(0.01).look_yaw_rad, 1.05, 1e-9);
    ASSERT_EQ(SDL_JoystickSetVirtualHat(stick, 0, SDL_HAT_CENTERED), 0);
    SDL_JoystickUpdate();
    EXPECT_EQ(input.Sample(0.01).look_yaw_rad, 0.0);
  }
  SDL_JoystickDetachVirtual(index);
  {
    // No device: the keyboard flies, and says so.
    StationInput input;
    EXPECT_FALSE(input.HasDevice());
    EXPECT_EQ(input.DeviceDescription(), "keyboard (no joystick found)");
    const PilotCommand c = input.Sample(0.01);
    EXPECT_DOUBLE_EQ(c.controls.stick.roll, 0.0);
    EXPECT_DOUBLE_EQ(c.controls.stick.throttle, 0.7);
  }
  SDL_Quit();
}

}  // namespace
}  // namespace sortie::station

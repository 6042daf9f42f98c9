// The station's rendering of known states in a real offscreen OpenGL context (SDL's
// offscreen driver on Mesa): the horizon lies where roll and pitch put it, within two
// pixels; the chase view has the aircraft at the centre; the HUD's airspeed digits
// change with the airspeed and nothing else in the picture does; dusk is darker than
// noon; the weather's cloud deck is grey overhead under an overcast, white below from
// above its tops, a fog inside, and covers more of the sky with more oktas. And the
// sun's position against the solstice and equinox geometry. The F-16's elevator turns
// its stabilators and nothing ahead of the tail; the display models' parts turn by
// their effectors (the F-16's differential tail and flaperons, the C172's ailerons). An
// orthophoto's red patch is drawn where the image puts it.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>

#include "client/station/camera.h"
#include "client/station/cloud_deck.h"
#include "client/station/display_model.h"
#include "client/station/gl_window.h"
#include "client/station/hud.h"
#include "client/station/overlay.h"
#include "client/station/scene_renderer.h"
#include "client/station/sun_position.h"
#include "client/station/tracers.h"
#include "shared/geometry/target_meshes.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/vehicle/registry.h"

namespace sortie::station {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kWidth = 640, kHeight = 360;

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto w = GlWindow::Open({kWidth, kHeight, true, false, "render-test"});
    ASSERT_TRUE(w) << w.error().message;
    window_ = std::move(*w);
    terrain_ = std::make_unique<environment::Terrain>(*environment::Terrain::Flat(0.0));
    auto r = SceneRenderer::Create(*terrain_);
    ASSERT_TRUE(r) << r.error().message;
    renderer_ = std::move(*r);
    renderer_->AddMesh("f16", *geometry::LoadTargetMesh("f16"));
    auto o = Overlay::Create(*window_);
    ASSERT_TRUE(o) << o.error().message;
    overlay_ = std::move(*o);
  }
  static void TearDownTestSuite() {
    overlay_.reset();
    renderer_.reset();
    window_.reset();
  }

  static std::vector<std::uint8_t> Render(const SceneFrame& frame, const HudInfo* hud = nullptr) {
    renderer_->Draw(frame, kWidth, kHeight);
    ImDrawList& draw = overlay_->Frame();
    if (hud) DrawFighterHud(draw, overlay_->Font(), frame.camera, *hud, kWidth, kHeight);
    overlay_->Render();
    auto pixels = window_->ReadPixels();
    window_->Swap();
    return pixels;
  }

  // For a person to look at: SORTIE_TEST_PICTURES=DIR keeps the frames as PNGs.
  static void KeepPicture(const std::string& name, const std::vector<std::uint8_t>& pixels) {
    const char* dir = std::getenv("SORTIE_TEST_PICTURES");
    if (!dir) return;
    const auto written = WritePng(std::string(dir) + "/" + name + ".png", kWidth, kHeight, pixels);
    EXPECT_TRUE(written) << written.error().message;
  }

  static const std::uint8_t* Pixel(const std::vector<std::uint8_t>& p, int x, int y) {
    return p.data() + (static_cast<std::size_t>(y) * kWidth + x) * 4;
  }
  // Sky is clearly blue; the ground and the haze over it are not.
  static bool IsSky(const std::uint8_t* px) { return px[2] - px[0] > 35; }

  // A camera in the cockpit of an aircraft at 1000 m heading north with the sun behind.
  static SceneFrame Cockpit(double roll, double pitch) {
    ViewTarget t;
    t.position_ned_m = math::Vec3(0.0, 0.0, -1000.0);
    t.q_ned_from_body = math::QuatFromEuler({roll, pitch, 0.0});
    SceneFrame f;
    f.camera = MakeCamera(View::kCockpit, t, ViewOptions{}, 60.0 * kDeg);
    f.sun_ned = math::Vec3(-0.6, 0.0, -0.8);
    return f;
  }

  static inline std::unique_ptr<GlWindow> window_;
  static inline std::unique_ptr<environment::Terrain> terrain_;
  static inline std::unique_ptr<SceneRenderer> renderer_;
  static inline std::unique_ptr<Overlay> overlay_;
};

TEST_F(RenderTest, TheHorizonLiesWhereRollAndPitchPutIt) {
  const double focal = 0.5 * kHeight / std::tan(30.0 * kDeg);
  for (const auto& [roll_deg, pitch_deg] : {std::pair{0.0, 0.0}, {30.0, 5.0}, {-20.0, -8.0}, {10.0, 12.0}}) {
    const double roll = roll_deg * kDeg, pitch = pitch_deg * kDeg;
    const auto pixels = Render(Cockpit(roll, pitch));
    KeepPicture("horizon-" + std::to_string(static_cast<int>(roll_deg)), pixels);
    // Per column, the first ground row below sky; a least-squares line through them.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int x = 0; x < kWidth; x += 4) {
      for (int y = 1; y < kHeight; ++y)
        if (IsSky(Pixel(pixels, x, y - 1)) && !IsSky(Pixel(pixels, x, y))) {
          const double cx = x + 0.5 - 0.5 * kWidth, cy = y - 0.5 * kHeight;
          sx += cx, sy += cy, sxx += cx * cx, sxy += cx * cy;
          ++n;
          break;
        }
    }
    ASSERT_GT(n, kWidth / 8) << "roll " << roll_deg << " pitch " << pitch_deg;
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double at_centre = (sy - slope * sx) / n;
    // y = f tan(pitch) / cos(roll) - x tan(roll) (x right, y down, from the centre).
    const double expected_centre = focal * std::tan(pitch) / std::cos(roll);
    // Two pixels: the boundary is found to a pixel, and the camera's eye is 0.9 m above
    // the c.g., which moves the horizon by a negligible 0.05 pixel at 1000 m.
    EXPECT_NEAR(std::atan(slope), -roll, std::atan(2.0 / (0.5 * kWidth))) << "roll " << roll_deg;
    EXPECT_NEAR(at_centre, expected_centre, 2.0) << "roll " << roll_deg << " pitch " << pitch_deg;
  }
}

TEST_F(RenderTest, TheChaseViewHasTheAircraftAtTheCentre) {
  ViewTarget t;
  t.position_ned_m = math::Vec3(0.0, 0.0, -1000.0);
  t.q_ned_from_body = math::QuatFromEuler({0.0, 0.0, 30.0 * kDeg});
  SceneFrame empty;
  empty.camera = MakeCamera(View::kChase, t, ViewOptions{}, 60.0 * kDeg);
  SceneFrame with = empty;
  with.objects.push_back({"f16", t.position_ned_m, t.q_ned_from_body, {0.55f, 0.57f, 0.6f}});
  const auto a = Render(empty), b = Render(with);
  KeepPicture("chase", b);
  int changed_centre = 0, changed_border = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t *p = Pixel(a, x, y), *q = Pixel(b, x, y);
      const bool differs = std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30;
      if (!differs) continue;
      if (std::abs(x - kWidth / 2) < kWidth / 6 && std::abs(y - kHeight / 2) < kHeight / 6)
        ++changed_centre;
      else
        ++changed_border;
    }
  EXPECT_GT(changed_centre, 500) << "the aircraft is drawn at the centre";
  EXPECT_LT(changed_border, changed_centre / 10) << "and not elsewhere";
}

TEST_F(RenderTest, TheHudsAirspeedDigitsFollowTheAirspeed) {
  const SceneFrame frame = Cockpit(0.0, 2.0 * kDeg);
  HudInfo slow;
  slow.flight.position_ned_m = math::Vec3(0.0, 0.0, -1000.0);
  slow.flight.q_ned_from_body = math::QuatFromEuler({0.0, 2.0 * kDeg, 0.0});
  slow.flight.velocity_ned_mps = math::Vec3(150.0, 0.0, 0.0);
  slow.flight.calibrated_airspeed_mps = 150.0 * units::kMetresPerSecondPerKnot;
  HudInfo fast = slow;
  fast.flight.calibrated_airspeed_mps = 420.0 * units::kMetresPerSecondPerKnot;
  const auto a = Render(frame, &slow), b = Render(frame, &fast);
  KeepPicture("hud", b);
  // The airspeed box is left of centre at 22 % of the width.
  int inside = 0, outside = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      if (std::memcmp(Pixel(a, x, y), Pixel(b, x, y), 3) == 0) continue;
      const bool in_box = x > 0.20 * kWidth && x < 0.45 * kWidth && std::abs(y - kHeight / 2) < kHeight / 10;
      (in_box ? inside : outside) += 1;
    }
  EXPECT_GT(inside, 20) << "the digits changed";
  EXPECT_EQ(outside, 0) << "nothing else did";
}

TEST_F(RenderTest, DuskIsDarkerThanNoon) {
  SceneFrame noon = Cockpit(0.0, 5.0 * kDeg), dusk = noon;
  noon.sun_ned = math::Vec3(0.5, 0.0, -0.85).normalized();
  dusk.sun_ned = math::Vec3(0.99, 0.0, 0.05).normalized();  // just below the horizon ahead
  const auto a = Render(noon), b = Render(dusk);
  KeepPicture("dusk", b);
  double sum_a = 0, sum_b = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) sum_a += a[i] + a[i + 1] + a[i + 2], sum_b += b[i] + b[i + 1] + b[i + 2];
  EXPECT_LT(sum_b, 0.7 * sum_a);
}

TEST_F(RenderTest, ATracerAppearsAfterARoundIsFired) {
  // The F-16's gun and ballistics; a round fired from beside the chase camera's subject.
  const auto models = vehicle::VehicleModels::Load();
  ASSERT_TRUE(models);
  const weapons::GunType& gun = *vehicle::F16Vehicle::Gun(models->Get<vehicle::F16Vehicle>());
  const weapons::Ballistics ballistics(gun, 9.80665, true);
  Tracers tracers(ballistics, gun.max_time_of_flight_s);
  ViewTarget t;
  t.position_ned_m = math::Vec3(0.0, 0.0, -1000.0);
  SceneFrame frame;
  frame.camera = MakeCamera(View::kChase, t, ViewOptions{}, 60.0 * kDeg);
  const auto before = Render(frame);
  wire::Event fired;
  fired.tick = 1000;
  fired.type = wire::EventType::kRoundFired;
  fired.round = 7;
  fired.position_ned_m = t.position_ned_m + math::Vec3(5.0, 0.0, 0.0);
  fired.velocity_ned_mps = math::Vec3(1050.0, 0.0, 0.0);
  tracers.OnEvents({fired}, 1000.0);
  tracers.Advance(1020.0);  // 20 ms later: 21 m downrange
  ASSERT_EQ(tracers.Count(), 1u);
  tracers.AppendLines(frame.lines);
  ASSERT_EQ(frame.lines.size(), 1u);
  const auto after = Render(frame);
  KeepPicture("tracer", after);
  int changed = 0;
  for (std::size_t i = 0; i < after.size(); i += 4)
    changed += std::abs(after[i] - before[i]) + std::abs(after[i + 1] - before[i + 1]) > 60;
  EXPECT_GT(changed, 3) << "the streak is drawn";
  // Its impact ends it with a flash.
  wire::Event impact = fired;
  impact.type = wire::EventType::kRoundImpact;
  tracers.OnEvents({impact}, 1020.0);
  EXPECT_EQ(tracers.Count(), 0u);
}

// A camera at `altitude_m` looking at `pitch` (up positive) with a cloud deck.
SceneFrame Looking(double altitude_m, double pitch, int oktas, double base_m = 1500.0,
                   double tops_m = 2500.0) {
  ViewTarget t;
  t.position_ned_m = math::Vec3(0.0, 0.0, -altitude_m);
  t.q_ned_from_body = math::QuatFromEuler({0.0, pitch, 0.0});
  SceneFrame f;
  f.camera = MakeCamera(View::kCockpit, t, ViewOptions{}, 60.0 * kDeg);
  f.sun_ned = math::Vec3(-0.5, 0.3, -0.8).normalized();
  f.clouds = {oktas, base_m, tops_m};
  return f;
}

// The share of pixels that are cloud: grey to white, not blue, not green or brown.
double CloudShare(const std::vector<std::uint8_t>& p) {
  int n = 0;
  for (std::size_t i = 0; i < p.size(); i += 4) {
    const int r = p[i], g = p[i + 1], b = p[i + 2];
    n += std::abs(r - g) < 14 && b - r < 22 && b - r > -8 && r > 110;
  }
  return static_cast<double>(n) / (p.size() / 4);
}

TEST_F(RenderTest, AnOvercastHidesTheSkyFromBelowAndTheGroundFromAbove) {
  // Under the base, looking 60 degrees up: clear sky is blue, an overcast is grey.
  const auto clear = Render(Looking(800.0, 60.0 * kDeg, 0));
  const auto overcast = Render(Looking(800.0, 60.0 * kDeg, 8));
  KeepPicture("clouds-below-ovc", overcast);
  const std::uint8_t* sky = Pixel(clear, kWidth / 2, kHeight / 2);
  const std::uint8_t* cloud = Pixel(overcast, kWidth / 2, kHeight / 2);
  EXPECT_TRUE(IsSky(sky)) << int(sky[0]) << " " << int(sky[1]) << " " << int(sky[2]);
  EXPECT_FALSE(IsSky(cloud)) << int(cloud[0]) << " " << int(cloud[1]) << " " << int(cloud[2]);
  EXPECT_LT(CloudShare(clear), 0.01);
  EXPECT_GT(CloudShare(overcast), 0.95);
  // Above the tops, looking 45 degrees down: an overcast's white tops, not the ground.
  const auto ground = Render(Looking(3500.0, -45.0 * kDeg, 0));
  const auto tops = Render(Looking(3500.0, -45.0 * kDeg, 8));
  KeepPicture("clouds-above-ovc", tops);
  EXPECT_LT(CloudShare(ground), 0.01);
  EXPECT_GT(CloudShare(tops), 0.95);
  const std::uint8_t* top = Pixel(tops, kWidth / 2, kHeight / 2);
  EXPECT_GT(top[0] + top[1] + top[2], 3 * 180) << "lit by the sun";
  EXPECT_GT(top[0] + top[1] + top[2], cloud[0] + cloud[1] + cloud[2] + 60)
      << "brighter than the underside";
}

TEST_F(RenderTest, InsideACloudIsFog) {
  // Level in the middle of an overcast layer: the whole picture is one grey-white, the
  // horizon gone (the top and bottom rows alike).
  const auto fog = Render(Looking(2000.0, 0.0, 8));
  KeepPicture("clouds-inside", fog);
  EXPECT_GT(CloudShare(fog), 0.99);
  const std::uint8_t *top = Pixel(fog, kWidth / 2, 5),
                     *bottom = Pixel(fog, kWidth / 2, kHeight - 5);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(top[c], bottom[c], 4) << "channel " << c;
  // The same place with a clear sky has its horizon.
  const auto clear = Render(Looking(2000.0, 0.0, 0));
  EXPECT_TRUE(IsSky(Pixel(clear, kWidth / 2, 5)));
  EXPECT_FALSE(IsSky(Pixel(clear, kWidth / 2, kHeight - 5)));
}

TEST_F(RenderTest, MoreOktasCoverMoreOfTheSky) {
  // Looking straight up from under the base: the cloud's share grows with the coverage,
  // near n/8 (the pattern's quantiles) over four places a few kilometres apart (one
  // view sees about 6 by 2 km of the deck 1800 m up, a few of its cells).
  double last = -1.0;
  for (const int oktas : {0, 3, 6, 8}) {
    double share = 0.0;
    for (int place = 0; place < 4; ++place) {
      SceneFrame f = Looking(200.0, 89.0 * kDeg, oktas, 2000.0, 3000.0);
      f.camera.position_ned_m += math::Vec3(7300.0 * place, -4100.0 * place, 0.0);
      const auto p = Render(f);
      if (place == 0) KeepPicture("clouds-up-" + std::to_string(oktas), p);
      share += CloudShare(p) / 4.0;
    }
    EXPECT_GT(share, last) << oktas << " oktas";
    EXPECT_NEAR(share, oktas / 8.0, 0.2) << oktas << " oktas";
    last = share;
  }
}

TEST(CloudDeck, TheCameraIsInCloudWhereTheDeckIsDrawn) {
  const CloudDeck ovc{8, 1000.0, 2000.0};
  EXPECT_EQ(InCloud(ovc, math::Vec3(0.0, 0.0, -900.0)), 0.0);
  EXPECT_EQ(InCloud(ovc, math::Vec3(0.0, 0.0, -1500.0)), 1.0);
  EXPECT_EQ(InCloud(ovc, math::Vec3(0.0, 0.0, -2100.0)), 0.0);
  EXPECT_GT(InCloud(ovc, math::Vec3(0.0, 0.0, -1010.0)), 0.0) << "faded in over the lowest 40 m";
  EXPECT_LT(InCloud(ovc, math::Vec3(0.0, 0.0, -1010.0)), 0.5);
  // Scattered: the share of the range in cloud is near 3/8 (the pattern's quantile).
  const CloudDeck sct{3, 1000.0, 2000.0};
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j, ++n)
      sum += InCloud(sct, math::Vec3(i * 173.0 - 17000.0, j * 191.0 + 3000.0, -1500.0));
  EXPECT_NEAR(sum / n, 3.0 / 8.0, 0.06);
  EXPECT_EQ(InCloud(CloudDeck{0, 1000.0, 2000.0}, math::Vec3(0.0, 0.0, -1500.0)), 0.0);
  // The pattern repeats every tile, and the shaders' tile is the pattern (to its 8 bits),
  // so the CPU's fog is where the GPU draws cloud.
  for (const auto& [n, e] : {std::pair{123.0, -4567.0}, {-20000.0, 31000.0}, {7.5, 8.25}}) {
    EXPECT_NEAR(CloudPattern(n + kCloudTileM, e), CloudPattern(n, e), 1e-9);
    EXPECT_NEAR(CloudPattern(n, e - 3.0 * kCloudTileM), CloudPattern(n, e), 1e-9);
  }
  const std::vector<std::uint8_t> tile = CloudPatternTile(64);
  const double texel = kCloudTileM / 64;
  for (const auto& [r, c] : {std::pair{0, 0}, {5, 40}, {63, 17}, {31, 63}})
    EXPECT_NEAR(tile[static_cast<std::size_t>(r) * 64 + c] / 255.0,
                CloudPattern((r + 0.5) * texel, (c + 0.5) * texel), 0.5 / 255.0 + 1e-9);
}

TEST_F(RenderTest, TheElevatorMovesOnlyTheTail) {
  // The F-16 from its right side, 18 m away (nose to the right of the picture), with the
  // elevator at 0 and at +20 degrees (trailing edge down).
  const auto model = LoadDisplayModel("f16");
  ASSERT_TRUE(model) << model.error().message;
  renderer_->AddDisplayModel("f16-parts", *model);
  const math::Vec3 at(0.0, 0.0, -1000.0);
  SceneFrame frame;
  frame.camera.position_ned_m = at + math::Vec3(0.0, 18.0, 0.0);
  frame.camera.q_ned_from_camera = math::QuatFromEuler({0.0, 0.0, -90.0 * kDeg});  // looking west
  frame.camera.vertical_fov_rad = 60.0 * kDeg;
  frame.sun_ned = math::Vec3(-0.3, 0.6, -0.7).normalized();
  const std::array<std::string_view, 5> names = {"elevator_rad", "aileron_rad", "rudder_rad",
                                                 "power_percent", "afterburner_ratio"};
  std::array<double, 5> values{};
  SceneObject o{"f16-parts", at, math::Quat::Identity(), {0.55f, 0.57f, 0.62f}, {}};
  PartAngles(*model, names, values, o.part_angles_rad);
  frame.objects = {o};
  const auto rest = Render(frame);
  values[0] = 20.0 * kDeg;
  PartAngles(*model, names, values, frame.objects[0].part_angles_rad);
  const auto up = Render(frame);
  KeepPicture("elevator-0", rest);
  KeepPicture("elevator-20", up);
  // Everything that changed is aft of the stabilators' leading edge (6.3 m aft of the
  // c.g., a little ahead of it for the turned root), on the picture's left.
  const auto tail = ProjectDirection(
      frame.camera, at + math::Vec3(-6.0, 0.0, 0.0) - frame.camera.position_ned_m, kWidth, kHeight);
  ASSERT_TRUE(tail);
  int changed = 0, ahead = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if (std::memcmp(Pixel(rest, x, y), Pixel(up, x, y), 3) != 0) {
        ++changed;
        ahead += x > tail->x();
      }
  EXPECT_GT(changed, 200) << "the stabilators turned";
  EXPECT_EQ(ahead, 0) << "nothing ahead of the tail changed";
}

TEST_F(RenderTest, AnOrthophotoIsDrapedWhereItLies) {
  // A 2 km square image about the origin, 10 m texels: blue with a red patch 400..600 m
  // north and 100 m either side of the centre line; the ground beyond it keeps its
  // procedural grass.
  environment::Orthophoto photo;
  photo.north0_m = photo.east0_m = -1000.0;
  photo.spacing_m = 10.0;
  photo.rows = photo.cols = 201;
  photo.rgb.resize(201 * 201 * 3);
  for (int r = 0; r < 201; ++r)
    for (int c = 0; c < 201; ++c) {
      const double north = -1000.0 + 10.0 * r, east = -1000.0 + 10.0 * c;
      const bool red = north >= 400.0 && north <= 600.0 && std::abs(east) <= 100.0;
      std::uint8_t* t = photo.rgb.data() + (static_cast<std::size_t>(r) * 201 + c) * 3;
      t[0] = red ? 230 : 50;
      t[1] = red ? 20 : 60;
      t[2] = red ? 20 : 170;
    }
  auto draped = SceneRenderer::Create(*terrain_);
  ASSERT_TRUE(draped) << draped.error().message;
  (*draped)->SetOrthophoto(photo);
  EXPECT_TRUE((*draped)->HasOrthophoto());
  // Looking straight down from 800 m over 800 m north: the view spans about 340..1260 m
  // north, the image's northern edge (1005 m) across it.
  SceneFrame f;
  f.camera.position_ned_m = math::Vec3(800.0, 0.0, -800.0);
  f.camera.q_ned_from_camera = math::QuatFromEuler({0.0, -89.9 * kDeg, 0.0});
  f.camera.vertical_fov_rad = 60.0 * kDeg;
  f.sun_ned = math::Vec3(0.3, 0.2, -0.9).normalized();
  (*draped)->Draw(f, kWidth, kHeight);
  overlay_->Frame();
  overlay_->Render();
  const auto with = window_->ReadPixels();
  window_->Swap();
  KeepPicture("orthophoto", with);
  const auto without = Render(f);
  const auto at = [&](const std::vector<std::uint8_t>& p, double north, double east) {
    const auto xy = ProjectDirection(
        f.camera, math::Vec3(north, east, 0.0) - f.camera.position_ned_m, kWidth, kHeight);
    EXPECT_TRUE(xy) << north << ", " << east;
    return Pixel(p, static_cast<int>(xy->x()), static_cast<int>(xy->y()));
  };
  const std::uint8_t* patch = at(with, 500.0, 0.0);
  EXPECT_GT(patch[0], patch[1] + 80) << "the red patch where it lies";
  EXPECT_GT(patch[0], patch[2] + 80);
  const std::uint8_t* water = at(with, 500.0, 300.0);
  EXPECT_GT(water[2], water[0] + 50) << "the image's blue beside it";
  const std::uint8_t* beyond = at(with, 1150.0, 0.0);
  EXPECT_GT(beyond[1], beyond[2]) << "the procedural grass beyond the image";
  const std::uint8_t* plain = at(without, 500.0, 0.0);
  EXPECT_LT(plain[0], plain[1]) << "and grass there without the image";
}

TEST(DisplayModel, PartsTurnByTheirEffectorsWithTheF16sDifferentialTail) {
  const auto f16 = LoadDisplayModel("f16");
  ASSERT_TRUE(f16) << f16.error().message;
  ASSERT_EQ(f16->parts[0].name, "body");
  const auto angle = [](const DisplayModel& m, const std::array<float, kMaxMovingParts>& a,
                        const std::string& part) {
    for (std::size_t i = 1; i < m.parts.size(); ++i)
      if (m.parts[i].name == part) return static_cast<double>(a[i - 1]);
    ADD_FAILURE() << "no part " << part;
    return 0.0;
  };
  const std::array<std::string_view, 3> names = {"elevator_rad", "aileron_rad", "rudder_rad"};
  const std::array<double, 3> values = {0.1, 0.2, -0.3};
  std::array<float, kMaxMovingParts> a{};
  PartAngles(*f16, names, values, a);
  // A positive aileron rolls left wing down: the right flaperon and stabilator down.
  EXPECT_NEAR(angle(*f16, a, "stabilator_right"), 0.1 + 0.25 * 0.2, 1e-6);
  EXPECT_NEAR(angle(*f16, a, "stabilator_left"), 0.1 - 0.25 * 0.2, 1e-6);
  EXPECT_NEAR(angle(*f16, a, "flaperon_right"), 0.2, 1e-6);
  EXPECT_NEAR(angle(*f16, a, "flaperon_left"), -0.2, 1e-6);
  EXPECT_NEAR(angle(*f16, a, "rudder"), -0.3, 1e-6);
  // The C172: the data's aileron is the left one; flaps as a ratio of 30 degrees.
  const auto c172 = LoadDisplayModel("c172");
  ASSERT_TRUE(c172) << c172.error().message;
  const std::array<std::string_view, 4> c_names = {"elevator_rad", "aileron_rad", "rudder_rad",
                                                   "flaps_ratio"};
  const std::array<double, 4> c_values = {0.05, 0.1, 0.0, 0.5};
  PartAngles(*c172, c_names, c_values, a);
  EXPECT_NEAR(angle(*c172, a, "aileron_left"), 0.1, 1e-6);
  EXPECT_NEAR(angle(*c172, a, "aileron_right"), -0.1, 1e-6);
  EXPECT_NEAR(angle(*c172, a, "flap_left"), 15.0 * kDeg, 1e-6);
  EXPECT_NEAR(angle(*c172, a, "elevator"), 0.05, 1e-6);
  // At rest each moving part lies within the collision mesh's box (the same aircraft).
  for (const char* name : {"f16", "c172"}) {
    const auto m = LoadDisplayModel(name);
    const auto collision = geometry::LoadTargetMesh(name);
    ASSERT_TRUE(m && collision);
    geometry::Aabb box = collision->Bounds();
    box.min -= math::Vec3::Constant(1e-6);
    box.max += math::Vec3::Constant(1e-6);
    for (const DisplayPart& p : m->parts)
      for (const math::Vec3& v : p.mesh.Vertices())
        EXPECT_TRUE(box.Contains(v)) << name << "." << p.name;
  }
}

TEST(DisplayModel, BadFilesFailNamingTheLine) {
  const std::string obj =
      "o x\ng body\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\ng flap\nf 1 2 4\n";
  const auto error = [&](const std::string& o, const std::string& h) {
    const auto m = ParseDisplayModel("x", o, "x.obj", h, "x.hinges");
    return m ? std::string("accepted") : m.error().message;
  };
  EXPECT_EQ(error(obj, "flap 0 0 0 0 1 0 flaps_ratio*0.5\n"), "accepted");
  EXPECT_EQ(error(obj, "# nothing\n"), "x.hinges: no hinge for the moving part 'flap'");
  EXPECT_EQ(error(obj, "slat 0 0 0 0 1 0 flaps_ratio*0.5\n"),
            "x.hinges:1: 'slat' is not a moving part of x.obj");
  EXPECT_EQ(error(obj, "flap 0 0 0 0 0 0 flaps_ratio*0.5\n"),
            "x.hinges:1: the axis of 'flap' is zero");
  EXPECT_EQ(error(obj, "flap 0 0 0 0 1 0 flaps_ratio\n"),
            "x.hinges:1: 'flaps_ratio' is not effector*gain");
  EXPECT_EQ(error(obj + "f 1 2 9\n", "flap 0 0 0 0 1 0 a*1\n"),
            "x.obj:10: '9' is not a vertex defined above");
  EXPECT_EQ(error(obj + "vt 0 0\n", "flap 0 0 0 0 1 0 a*1\n"),
            "x.obj:10: unsupported statement 'vt'");
}

TEST(SunPosition, FollowsTheSolsticesAndEquinoxes) {
  // 2026-06-21 and 2026-12-21 near 12:00 local solar time at 0 deg longitude.
  const double june = 1782043200.0, december = 1797854400.0, march = 1774094400.0;  // 12:00 UTC
  // Declination at the solstices: +-23.44 degrees (to a tenth: the solstice moment is
  // within a day of noon).
  EXPECT_NEAR(SunAt(0.0, 0.0, june).declination_rad / kDeg, 23.44, 0.1);
  EXPECT_NEAR(SunAt(0.0, 0.0, december).declination_rad / kDeg, -23.44, 0.1);
  // Noon elevation at 40 N: 90 - 40 + declination (the equation of time moves noon by
  // minutes: a fraction of a degree).
  EXPECT_NEAR(SunAt(40.0, 0.0, june).elevation_rad / kDeg, 73.44, 0.5);
  EXPECT_NEAR(SunAt(40.0, 0.0, december).elevation_rad / kDeg, 26.56, 0.5);
  // At noon the sun is due south from the northern mid-latitudes.
  EXPECT_NEAR(SunAt(40.0, 0.0, june).azimuth_rad / kDeg, 180.0, 3.0);
  // Near the March equinox, six hours before noon it rises in the east.
  const SunPosition morning = SunAt(0.0, 0.0, march - 6 * 3600.0);
  EXPECT_NEAR(morning.elevation_rad / kDeg, 0.0, 2.0);
  EXPECT_NEAR(morning.azimuth_rad / kDeg, 90.0, 2.0);
  // And a longitude is an hour per 15 degrees: noon at 90 W is six hours later.
  EXPECT_NEAR(SunAt(40.0, -90.0, june + 6 * 3600.0).elevation_rad / kDeg, 73.44, 0.5);
}

}  // namespace
}  // namespace sortie::station

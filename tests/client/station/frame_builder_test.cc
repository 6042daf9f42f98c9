// From the world view to the frame: an observer following an F-16 gets the chase camera
// behind it and its instruments; a drone target ahead gets the gunsight's pipper, at
// the target's range and where the sight solution puts the burst; a target behind gets
// none; a C172 shows the six-pack and a piston engine, and the stall horn past its
// warning angle; the session's cloud layer, from the Joined and then from a WEATHER
// event.
#include "client/station/frame_builder.h"

#include <gtest/gtest.h>

#include "shared/wire/entity_codec.h"
#include "tests/support/test_world.h"

namespace sortie::station {
namespace {

using testing::TestAssets;
using testing::TestSpawn;
using testing::TestWorldConfig;

v1::Snapshot SnapshotOf(const range::World& world) {
  v1::Snapshot s;
  s.set_tick(world.CurrentTick());
  for (const range::Aircraft& a : world.AircraftList()) wire::EncodeEntity(world.Sample(a), *s.add_entities());
  for (const range::Target& t : world.Targets()) wire::EncodeEntity(world.Sample(t), *s.add_entities());
  return s;
}

v1::Joined Observer(const range::World& world) {
  v1::Joined j;
  j.mutable_session()->mutable_terrain()->set_name("flat");
  for (const range::Aircraft& a : world.AircraftList()) {
    v1::EntityInfo* i = j.mutable_session()->add_entities();
    i->set_entity_id(a.id);
    i->set_kind(v1::ENTITY_KIND_AIRCRAFT);
    i->set_aircraft_type(static_cast<v1::AircraftType>(vehicle::InfoOf(a.type).wire_type));
    i->set_callsign(a.callsign);
    for (auto name : vehicle::InfoOf(a.type).effectors) i->add_effectors(std::string(name));
  }
  for (const range::Target& t : world.Targets()) {
    v1::EntityInfo* i = j.mutable_session()->add_entities();
    i->set_entity_id(t.id);
    i->set_kind(v1::ENTITY_KIND_TARGET);
    i->set_mesh("drone");
  }
  return j;
}

// `world` flown for a second with snapshots into `view` at 60 Hz.
void Fly(range::World& world, link::WorldView& view) {
  for (int tick = 1; tick <= 1000; ++tick) {
    world.Step();
    if (tick % 16 == 0) view.OnSnapshot(SnapshotOf(world), world.CurrentTick() / 1000.0 + 0.02);
  }
  view.Poll(world.CurrentTick() / 1000.0 + 0.02);
}

TEST(FrameBuilder, APipperOnTheTargetAheadAndNoneBehind) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto f16 = world.AddAircraft("VIPER");
  ASSERT_TRUE(f16);
  const math::Vec3 start = world.Find(*f16)->pose.position_ned_m;
  const math::Vec3 nose = world.Find(*f16)->pose.q_ned_from_body * math::Vec3::UnitX();
  range::TargetPlacement ahead;
  ahead.mesh = "drone";
  ahead.position_ned_m = start + 1400.0 * nose;  // about 1,200 m ahead after the second flown
  ASSERT_TRUE(world.PlaceTargets(ahead, 1));
  link::WorldView view(TestAssets().Vehicles());
  view.OnJoined(Observer(world), 0.0);
  Fly(world, view);
  FrameBuilder builder(TestAssets().Vehicles());
  FrameChoice choice;
  choice.follow = *f16;
  choice.view = View::kChase;
  const BuiltFrame frame = builder.Build(view, choice);
  ASSERT_TRUE(frame.has_subject);
  EXPECT_FALSE(frame.light_aircraft);
  EXPECT_EQ(frame.sound.engine, SoundState::Engine::kJet);
  ASSERT_TRUE(frame.hud.pipper_ned_m) << "a target 1.2 km ahead is within the gun's reach";
  const math::Vec3 target = world.Targets()[0].pose.position_ned_m;
  EXPECT_NEAR(frame.hud.pipper_range_m, (target - start - 160.0 * nose).norm(), 80.0);
  // Level, the burst falls below the line to the target and passes within tens of metres.
  EXPECT_LT((*frame.hud.pipper_ned_m - target).norm(), 60.0);
  EXPECT_GT(frame.hud.pipper_ned_m->z(), target.z()) << "gravity drop: below the target";
  // The chase camera is behind the aircraft.
  const math::Vec3 own = view.EntityNow(*f16)->sample.position_ned_m;
  EXPECT_LT((frame.scene.camera.position_ned_m - own).dot(nose), -20.0);

  // A target behind: no pipper.
  range::World behind_world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto lone = behind_world.AddAircraft("VIPER");
  range::TargetPlacement behind = ahead;
  behind.position_ned_m = start - 800.0 * nose;
  ASSERT_TRUE(behind_world.PlaceTargets(behind, 1));
  link::WorldView other(TestAssets().Vehicles());
  other.OnJoined(Observer(behind_world), 0.0);
  Fly(behind_world, other);
  choice.follow = *lone;
  EXPECT_FALSE(builder.Build(other, choice).hud.pipper_ned_m);
}

TEST(FrameBuilder, ALightAircraftHasItsSixPackItsEngineAndItsHorn) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  const auto cub = world.AddAircraft("CUB", vehicle::kVehicleIndex<vehicle::C172Vehicle>);
  ASSERT_TRUE(cub);
  link::WorldView view(TestAssets().Vehicles());
  view.OnJoined(Observer(world), 0.0);
  Fly(world, view);
  FrameBuilder builder(TestAssets().Vehicles());
  FrameChoice choice;
  choice.follow = *cub;
  BuiltFrame frame = builder.Build(view, choice);
  ASSERT_TRUE(frame.has_subject);
  EXPECT_TRUE(frame.light_aircraft);
  EXPECT_FALSE(frame.hud.armed);
  EXPECT_EQ(frame.sound.engine, SoundState::Engine::kPiston);
  EXPECT_GT(frame.sound.power, 0.3);
  EXPECT_FALSE(frame.sound.stall_horn) << "cruise: well below the warning angle, alpha "
                                       << frame.hud.flight.alpha_rad;
  // Pull to a high angle of attack: the horn.
  for (int tick = 1; tick <= 3000; ++tick) {
    range::PilotInput pull{static_cast<std::uint32_t>(tick), {}, false};
    pull.controls.stick = {0.0, 1.0, 0.0, 0.0};
    world.SubmitInput(*cub, pull);
    world.Step();
    if (tick % 16 == 0) view.OnSnapshot(SnapshotOf(world), world.CurrentTick() / 1000.0 + 0.02);
    if (tick % 16 == 0) {
      view.Poll(world.CurrentTick() / 1000.0 + 0.02);
      frame = builder.Build(view, choice);
      if (frame.sound.stall_horn) break;
    }
  }
  EXPECT_TRUE(frame.sound.stall_horn) << "alpha " << frame.hud.flight.alpha_rad;
  EXPECT_GT(frame.hud.flight.alpha_rad, vehicle::C172Vehicle::kInfo.stall_warning_alpha_rad);
}

TEST(FrameBuilder, TheCloudsAreTheSessionsWeatherAndFollowItsChanges) {
  range::World world(TestAssets(), TestWorldConfig(), TestSpawn());
  link::WorldView view(TestAssets().Vehicles());
  v1::Joined joined = Observer(world);
  v1::Weather& w = *joined.mutable_session()->mutable_weather();
  w.set_cloud_coverage_oktas(6);
  w.set_cloud_base_m(900.0);
  w.set_cloud_tops_m(1800.0);
  view.OnJoined(joined, 0.0);
  view.Poll(0.0);
  FrameBuilder builder(TestAssets().Vehicles());
  const CloudDeck joined_deck = builder.Build(view, FrameChoice{}).scene.clouds;
  EXPECT_EQ(joined_deck.coverage_oktas, 6);
  EXPECT_EQ(joined_deck.base_m, 900.0);
  EXPECT_EQ(joined_deck.tops_m, 1800.0);
  // The instructor closes it to an overcast: the WEATHER event carries the new weather.
  v1::EventBatch batch;
  v1::Event& e = *batch.add_events();
  e.set_tick(10);
  e.set_type(v1::EVENT_TYPE_WEATHER);
  e.set_text("weather: ...");
  e.mutable_weather()->set_cloud_coverage_oktas(8);
  e.mutable_weather()->set_cloud_base_m(400.0);
  e.mutable_weather()->set_cloud_tops_m(1400.0);
  view.OnEvents(batch);
  view.Poll(0.1);
  const CloudDeck changed = builder.Build(view, FrameChoice{}).scene.clouds;
  EXPECT_EQ(changed.coverage_oktas, 8);
  EXPECT_EQ(changed.base_m, 400.0);
  EXPECT_EQ(changed.tops_m, 1400.0);
}

}  // namespace
}  // namespace sortie::station

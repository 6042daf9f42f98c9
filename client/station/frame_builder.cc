#include "client/station/frame_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>

#include "shared/atmosphere/us_standard_1976.h"
#include "shared/vehicle/registry.h"
#include "shared/weapons/gun_sight.h"

namespace sortie::station {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kSeaLevelDensity = 1.225;

std::string MeshOf(const v1::EntityInfo& info) {
  if (info.kind() == v1::ENTITY_KIND_AIRCRAFT)
    if (const auto type = vehicle::FindVehicleByWireType(info.aircraft_type()))
      return std::string(vehicle::InfoOf(*type).display_mesh);
  return info.mesh();
}

// The session's cloud layer as the renderer draws it (none when clear).
CloudDeck DeckOf(const v1::Weather& w) {
  CloudDeck deck;
  deck.coverage_oktas = static_cast<int>(std::min(w.cloud_coverage_oktas(), 8u));
  deck.base_m = w.cloud_base_m();
  deck.tops_m = w.cloud_tops_m();
  return deck;
}

}  // namespace

FrameBuilder::FrameBuilder(const vehicle::VehicleModels& models) {
  // The shipped display models are part of the build: one that does not load is a
  // build problem (station_render_test loads them), drawn as the one-piece mesh.
  for (const std::string_view name : DisplayModelNames())
    if (auto model = LoadDisplayModel(name)) display_.emplace(std::string(name), std::move(*model));
  // The rounds every armed type fires are the range's one round (the server checks it).
  vehicle::ForEachVehicle([&]<class V>() {
    if (ballistics_) return;
    if (const weapons::GunType* gun = V::Gun(models.Get<V>())) {
      ballistics_.emplace(*gun, kGravity, true);
      gun_ = gun;
      tracers_.emplace(*ballistics_, gun->max_time_of_flight_s);
    }
  });
}

BuiltFrame FrameBuilder::Build(const link::WorldView& view, const FrameChoice& choice) {
  BuiltFrame out;
  out.scene.sun_ned = choice.sun_ned;
  out.scene.clouds = DeckOf(view.Session().weather());
  const std::uint32_t own = view.OwnEntityId();
  out.subject = own != 0 ? own : choice.follow.value_or(0);

  for (const auto& [id, entity] : view.Entities()) {
    const auto now = view.EntityNow(id);
    if (!now) continue;
    const std::string mesh = MeshOf(entity.info);
    if (mesh.empty()) continue;
    SceneObject o;
    o.mesh = mesh;
    o.position_ned_m = now->sample.position_ned_m;
    o.q_ned_from_body = now->sample.q_ned_from_body;
    const bool target = entity.info.kind() == v1::ENTITY_KIND_TARGET;
    o.color = target ? Eigen::Vector3f(0.42f, 0.45f, 0.30f) : Eigen::Vector3f(0.55f, 0.57f, 0.62f);
    // Damage: a target blackens as its health goes.
    if (target && entity.info.max_health() > 0) {
      const float health = std::clamp(static_cast<float>(now->sample.health) / entity.info.max_health(), 0.0f, 1.0f);
      o.color = o.color * (0.35f + 0.65f * health) + Eigen::Vector3f(0.25f, 0.05f, 0.0f) * (1.0f - health);
    }
    if (now->state == link::TrackState::kHeld) o.color *= 0.5f;  // stale: shown dimmed
    // The moving surfaces, from the effectors as the type names them.
    if (const auto display = display_.find(mesh); display != display_.end()) {
      std::array<std::string_view, wire::kMaxEffectors> names{};
      const std::size_t count = std::min<std::size_t>(
          {names.size(), static_cast<std::size_t>(entity.info.effectors_size()),
           now->sample.effector_count});
      for (std::size_t i = 0; i < count; ++i) names[i] = entity.info.effectors(static_cast<int>(i));
      PartAngles(display->second, std::span(names).first(count),
                 std::span(now->sample.effectors).first(count), o.part_angles_rad);
    }
    // The afterburner's plume above military power (the F-16 paper's 0.77), for jets.
    if (!target && now->sample.throttle > 0.77 && mesh == "f16") {
      const float lit = static_cast<float>((now->sample.throttle - 0.77) / 0.23);
      const math::Vec3 nozzle = o.position_ned_m + o.q_ned_from_body * math::Vec3(-7.5, 0.0, 0.0);
      for (int k = 0; k < 8; ++k) {
        const double a = k * std::numbers::pi / 4.0;
        const math::Vec3 tip = o.q_ned_from_body * math::Vec3(-4.0 - 3.0 * lit, 0.35 * std::cos(a), 0.35 * std::sin(a));
        out.scene.lines.push_back({nozzle, nozzle + tip, Eigen::Vector3f(1.0f, 0.55f + 0.3f * lit, 0.2f)});
      }
    }
    // The pilot does not see the inside of the own airframe from the cockpit.
    if (id == out.subject && choice.view == View::kCockpit) continue;
    out.scene.objects.push_back(std::move(o));
  }

  for (const wire::Event& e : view.NewEvents())
    if (e.type == wire::EventType::kHit && e.other == out.subject && out.subject != 0) ++hits_heard_;
  out.sound.hits = hits_heard_;
  if (tracers_) {
    tracers_->OnEvents(view.NewEvents(), view.RenderTick());
    tracers_->Advance(view.RenderTick());
    tracers_->AppendLines(out.scene.lines);
  }

  const auto subject = out.subject != 0 ? view.EntityNow(out.subject) : std::nullopt;
  if (!subject) {
    out.scene.camera = MakeCamera(View::kTower, ViewTarget{math::Vec3(500.0, 0.0, -100.0)}, choice.options,
                                  choice.vertical_fov_rad);
    return out;
  }
  out.has_subject = true;
  const wire::EntitySample& s = subject->sample;
  const ViewTarget target{s.position_ned_m, s.q_ned_from_body, s.velocity_ned_mps};
  ViewOptions view_options = choice.options;
  if (const auto it = view.Entities().find(out.subject); it != view.Entities().end())
    if (const auto type = vehicle::FindVehicleByWireType(it->second.info.aircraft_type())) {
      const auto& eye = vehicle::InfoOf(*type).eye_body_m;
      view_options.eye_body_m = math::Vec3(eye[0], eye[1], eye[2]);
    }
  out.scene.camera = MakeCamera(choice.view, target, view_options, choice.vertical_fov_rad);

  // Instruments.
  FlightValues& f = out.hud.flight;
  f.position_ned_m = s.position_ned_m;
  f.velocity_ned_mps = s.velocity_ned_mps;
  f.q_ned_from_body = s.q_ned_from_body;
  f.omega_body_radps = s.omega_body_radps;
  const math::Vec3 air_body = s.q_ned_from_body.conjugate() * (s.velocity_ned_mps - view.OwnWindNed());
  f.airspeed_mps = air_body.norm();
  f.alpha_rad = std::atan2(air_body.z(), air_body.x());
  const atmosphere::AirData air = atmosphere::UsStandard1976(-s.position_ned_m.z(), f.airspeed_mps);
  f.mach = air.mach;
  // Equivalent airspeed stands for calibrated: the difference is compressibility, under
  // 1 % below Mach 0.4 and 4 % at Mach 0.8, where the pilot reads Mach.
  f.calibrated_airspeed_mps = f.airspeed_mps * std::sqrt(air.density_kg_m3 / kSeaLevelDensity);
  f.load_factor_g = -s.specific_force_body_mps2.z() / kGravity;
  f.height_above_ground_m = -s.position_ned_m.z() - view.Terrain().HeightAt(s.position_ned_m.x(), s.position_ned_m.y());

  const auto entity = view.Entities().find(out.subject);
  bool armed = true;
  double stall_warning_alpha = 0.0;
  out.sound.engine = SoundState::Engine::kJet;
  out.sound.power = s.throttle;
  if (entity != view.Entities().end()) {
    if (const auto type = vehicle::FindVehicleByWireType(entity->second.info.aircraft_type())) {
      armed = vehicle::InfoOf(*type).armed;
      out.light_aircraft = !armed;
      stall_warning_alpha = vehicle::InfoOf(*type).stall_warning_alpha_rad;
    }
    // A propeller among the effectors: a piston engine, heard by its rpm.
    const auto& names = entity->second.info.effectors();
    for (int i = 0; i < names.size() && i < static_cast<int>(s.effector_count); ++i)
      if (names[i] == "propeller_radps") {
        constexpr double kRatedRadps = 2700.0 * 2.0 * std::numbers::pi / 60.0;  // the engine's 2,700 rpm
        out.sound.engine = SoundState::Engine::kPiston;
        out.sound.power = std::clamp((s.effectors[static_cast<std::size_t>(i)] / kRatedRadps - 0.2) / 0.8, 0.0, 1.0);
      }
  }
  out.hud.armed = armed;
  out.hud.rounds_left = s.rounds_left;
  char score[64];
  std::snprintf(score, sizeof score, "HITS %u  KILLS %u", s.hits, s.targets_destroyed);
  out.hud.score_line = score;
  Warnings& w = out.hud.warnings;
  w.stall = (s.flags & wire::kFlagStalled) != 0;
  w.over_g = f.load_factor_g > 9.0;
  w.ground_proximity = f.height_above_ground_m < 150.0 && -s.velocity_ned_mps.z() < -10.0;
  w.out_of_ammunition = armed && s.rounds_left == 0 && s.rounds_fired > 0;
  // The gunsight, on the nearest target or other aircraft ahead within the gun's reach.
  if (armed && gun_ && ballistics_) {
    const math::Vec3 muzzle = s.position_ned_m + s.q_ned_from_body * gun_->muzzle_body_m;
    const math::Vec3 round_velocity =
        s.velocity_ned_mps + s.q_ned_from_body * (gun_->boresight_body * gun_->muzzle_velocity_mps);
    const math::Vec3 nose = s.q_ned_from_body * math::Vec3::UnitX();
    double best = 2500.0;
    for (const auto& [id, entity] : view.Entities()) {
      if (id == out.subject) continue;
      const auto other = view.EntityNow(id);
      if (!other) continue;
      const math::Vec3 to = other->sample.position_ned_m - muzzle;
      const double range = to.norm();
      if (range > best || range < 50.0 || to.dot(nose) < 0.9 * range) continue;  // within 25 degrees of the nose
      const weapons::SightSolution sight = weapons::SolveSight(*ballistics_, muzzle, round_velocity,
                                                               other->sample.position_ned_m,
                                                               other->sample.velocity_ned_mps, gun_->max_time_of_flight_s);
      if (!sight.valid) continue;
      best = range;
      out.hud.pipper_ned_m = other->sample.position_ned_m + sight.time_of_flight_s * other->sample.velocity_ned_mps +
                             sight.miss_ned_m;
      out.hud.pipper_range_m = range;
    }
  }
  w.stall_horn = stall_warning_alpha > 0.0 && f.alpha_rad > stall_warning_alpha && f.airspeed_mps > 10.0;
  out.sound.stall_horn = w.stall_horn;
  out.sound.warning = w.over_g || w.ground_proximity;
  return out;
}

}  // namespace sortie::station

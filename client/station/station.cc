#include "client/station/station.h"

#include <SDL2/SDL.h>
#include <imgui.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <numbers>
#include <thread>

#include "client/link/histogram.h"
#include "client/link/session_link.h"
#include "client/motion/motion_feed.h"
#include "client/motion/motion_loop.h"
#include "client/motion/platform_config.h"
#include "client/station/frame_builder.h"
#include "client/station/gl_window.h"
#include "client/station/hud.h"
#include "client/station/overlay.h"
#include "client/station/scene_renderer.h"
#include "client/station/station_input.h"
#include "client/station/sun_position.h"
#include "shared/environment/dem/dem_loader.h"
#include "shared/environment/dem/orthophoto.h"
#include "shared/environment/dem/range_config_file.h"
#include "shared/geometry/target_meshes.h"
#include "shared/vehicle/registry.h"

namespace sortie::station {
namespace {

using Clock = std::chrono::steady_clock;

double NowS() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

double UnixNowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

View NextView(View v) {
  switch (v) {
    case View::kCockpit:
      return View::kChase;
    case View::kChase:
      return View::kTower;
    case View::kTower:
      return View::kCockpit;
  }
  return View::kCockpit;
}

// The renderer for the session's terrain, with every mesh the range knows.
std::unique_ptr<SceneRenderer> MakeRenderer(const environment::Terrain& terrain) {
  auto renderer = SceneRenderer::Create(terrain);
  if (!renderer) {
    spdlog::error("station: {}", renderer.error().message);
    return nullptr;
  }
  for (const std::string_view name : geometry::TargetMeshNames())
    if (auto mesh = geometry::LoadTargetMesh(name)) (*renderer)->AddMesh(std::string(name), *mesh);
  // The aircraft's display models (moving surfaces) over their one-piece meshes.
  for (const std::string_view name : DisplayModelNames()) {
    if (auto model = LoadDisplayModel(name))
      (*renderer)->AddDisplayModel(std::string(name), *model);
    else
      spdlog::warn("station: {}", model.error().message);
  }
  return std::move(*renderer);
}

}  // namespace

int RunStation(const StationOptions& o) {
  const auto models = vehicle::VehicleModels::Load();
  if (!models) {
    spdlog::error("station: {}", models.error().message);
    return 1;
  }
  const auto type = vehicle::FindVehicleByName(o.aircraft);
  if (!type) {
    spdlog::error("station: --aircraft {}: not a type this build flies ({})", o.aircraft, vehicle::VehicleNames());
    return 2;
  }
  auto window = GlWindow::Open({o.width, o.height, o.headless, true, "Sortie station"});
  if (!window) {
    spdlog::error("station: {}", window.error().message);
    return 1;
  }
  spdlog::info("station: rendering with {}", (*window)->Renderer());
  auto overlay = Overlay::Create(**window);
  if (!overlay) {
    spdlog::error("station: {}", overlay.error().message);
    return 1;
  }
  std::optional<InputMapping> mapping;
  if (!o.input_mapping.empty()) {
    auto loaded = LoadInputMapping(o.input_mapping, JoystickMapping());
    if (!loaded) {
      spdlog::error("station: --input-mapping: {}", loaded.error().message);
      return 2;
    }
    mapping = *loaded;
  }
  StationInput input(mapping);
  std::unique_ptr<SoundOutput> sound;
  if (auto opened = SoundOutput::Open()) {
    sound = std::move(*opened);
  } else {
    spdlog::warn("station: running silent: {}", opened.error().message);
  }

  link::WorldView view(*models);
  link::SessionLinkOptions link_options;
  link_options.server = o.server;
  link_options.session_id = o.session_id;
  link_options.join_code = o.join_code;
  link_options.callsign = o.callsign;
  link_options.aircraft_type = vehicle::InfoOf(*type).wire_type;
  link_options.observer = o.observer;
  link_options.input_rate_hz = o.input_rate_hz;
  // The motion platform (--motion): its own loop on its own thread, fed by the same
  // link; a platform that cannot be opened leaves the station flying without motion.
  std::unique_ptr<motion::MotionFeed> motion_feed;
  std::unique_ptr<motion::MotionLoop> motion_loop;
  std::string motion_trouble;
  if (!o.motion_file.empty()) {
    auto config = motion::LoadMotionConfig(o.motion_file);
    if (!config) {
      spdlog::error("station: --motion: {}", config.error().message);
      return 2;
    }
    motion_feed = std::make_unique<motion::MotionFeed>(
        motion::FollowTarget{.own = !o.observer, .callsign = o.follow});
    motion_loop = std::make_unique<motion::MotionLoop>(*config, *motion_feed,
                                                       motion::MakeSink(config->output));
    if (auto started = motion_loop->Start(); !started) {
      spdlog::error("station: motion platform: {}; flying without motion", started.error().message);
      motion_trouble = "MOTION PLATFORM: " + started.error().message;
      motion_loop.reset();
    } else {
      spdlog::info("station: motion platform {} to {} (F12: emergency stop)", o.motion_file,
                   motion_loop->SinkName());
    }
  }
  link::ListenerFanOut listeners({&view, motion_feed.get()});
  link::SessionLink station_link(link_options, motion_loop
                                                   ? static_cast<link::SessionListener&>(listeners)
                                                   : static_cast<link::SessionListener&>(view));
  bool motion_stopped = false;

  FrameBuilder builder(*models);
  std::unique_ptr<SceneRenderer> renderer = MakeRenderer(view.Terrain());
  if (!renderer) return 1;
  std::shared_ptr<const environment::Terrain> drawn_terrain = view.SharedTerrain();
  FrameChoice choice;
  choice.view = o.view;
  choice.vertical_fov_rad = o.vertical_fov_deg * std::numbers::pi / 180.0;
  if (!o.record_directory.empty()) std::filesystem::create_directories(o.record_directory);

  // The range's own terrain (--range: the server's description), loaded off the render
  // thread once the session's origin is known, and used if it is the session's.
  std::optional<environment::RangeEnvironmentConfig> range_config;
  if (!o.range_file.empty()) {
    auto loaded = environment::LoadRangeConfigFile(o.range_file);
    if (!loaded) {
      spdlog::error("station: --range: {}", loaded.error().message);
      return 2;
    }
    range_config = std::move(*loaded);
  }
  std::future<std::expected<environment::Terrain, Error>> terrain_loading;
  std::uint32_t terrain_for_session = 0;
  // Its orthophoto (loaded beside the terrain), draped once the renderer draws that terrain.
  std::future<std::expected<environment::Orthophoto, Error>> photo_loading;
  std::optional<environment::Orthophoto> photo;
  std::shared_ptr<const environment::Terrain> range_terrain;  // the --range terrain, once in use
  bool photo_draped = false;

  link::Histogram frame_us, work_us;
  std::uint64_t frame = 0, lost_at_frame = 0;
  link::LinkState last_state = view.State();
  bool quit = false;
  double last_s = NowS();
  const double frame_period_s = 1.0 / o.frame_rate_hz;
  auto next_frame = Clock::now();
  while (!quit) {
    const auto frame_start = Clock::now();
    SDL_Event event;
    while (SDL_PollEvent(&event)) {
      overlay.value()->HandleEvent(&event);
      input.HandleEvent(event);
      if (event.type == SDL_QUIT) quit = true;
      if (event.type == SDL_KEYDOWN && event.key.keysym.sym == SDLK_ESCAPE) quit = true;
      // The motion platform's emergency stop: to neutral, latched until pressed again.
      if (motion_loop && event.type == SDL_KEYDOWN && event.key.keysym.sym == SDLK_F12 &&
          event.key.repeat == 0) {
        motion_stopped = !motion_stopped;
        motion_loop->EmergencyStop(motion_stopped);
        spdlog::warn("station: motion platform {}", motion_stopped ? "emergency stop" : "released");
      }
    }
    const double now_s = NowS();
    const PilotCommand command = input.Sample(std::min(0.1, now_s - last_s));
    last_s = now_s;
    station_link.SetControls(command.controls, command.trigger);
    if (command.next_view) choice.view = NextView(choice.view);
    choice.options.look_yaw_rad = command.look_yaw_rad;
    choice.options.look_pitch_rad = command.look_pitch_rad;

    view.Poll(now_s);
    if (range_config && view.Session().session_id() != 0 && view.Session().session_id() != terrain_for_session &&
        view.Session().terrain().name() != "flat") {
      terrain_for_session = view.Session().session_id();
      const v1::Geodetic& g = view.Session().range_origin();
      terrain_loading = std::async(std::launch::async, [config = range_config->terrain,
                                                        origin = geodesy::Geodetic{g.latitude_deg(), g.longitude_deg(),
                                                                                   g.altitude_m()}]()
                                                           -> std::expected<environment::Terrain, Error> {
        auto range_origin = geodesy::RangeOrigin::Make(origin);
        if (!range_origin) return std::unexpected(range_origin.error());
        return environment::LoadRangeTerrain(config, *range_origin);
      });
      if (!range_config->terrain.orthophoto.empty())
        photo_loading = std::async(
            std::launch::async,
            [file = range_config->terrain.orthophoto,
             radius = range_config->terrain.dem_options.radius_m,
             origin = geodesy::Geodetic{g.latitude_deg(), g.longitude_deg(), g.altitude_m()}]()
                -> std::expected<environment::Orthophoto, Error> {
              auto range_origin = geodesy::RangeOrigin::Make(origin);
              if (!range_origin) return std::unexpected(range_origin.error());
              return environment::LoadOrthophoto(file, *range_origin, radius);
            });
    }
    if (photo_loading.valid() &&
        photo_loading.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      auto loaded = photo_loading.get();
      if (!loaded) {
        spdlog::error("station: the range's orthophoto: {} (drawing the procedural ground)",
                      loaded.error().message);
      } else {
        spdlog::info("station: orthophoto {} x {} texels of {:.1f} m", loaded->cols, loaded->rows,
                     loaded->spacing_m);
        photo = std::move(*loaded);
        photo_draped = false;
      }
    }
    if (terrain_loading.valid() && terrain_loading.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      auto terrain = terrain_loading.get();
      const v1::TerrainInfo& expected = view.Session().terrain();
      if (!terrain) {
        spdlog::error("station: the range's terrain: {}", terrain.error().message);
      } else if (terrain->Checksum() != expected.checksum()) {
        spdlog::warn("station: --range's terrain '{}' (checksum {:016x}) is not the session's '{}' ({:016x}): "
                     "flying over flat ground",
                     terrain->Name(), terrain->Checksum(), expected.name(), expected.checksum());
      } else {
        spdlog::info("station: terrain '{}' loaded, the session's", terrain->Name());
        range_terrain = std::make_shared<const environment::Terrain>(std::move(*terrain));
        view.SetTerrain(range_terrain);
      }
    }
    // Link state changes, with how many frames went by meanwhile (frames never wait).
    if (view.State() != last_state) {
      if (view.State() == link::LinkState::kLost) {
        spdlog::warn("station: link lost at frame {}: {}", frame, view.LostReason());
        lost_at_frame = frame;
      } else if (view.State() == link::LinkState::kLive && last_state == link::LinkState::kLost) {
        spdlog::info("station: link live again at frame {}, {} frames drawn while it was lost", frame,
                     frame - lost_at_frame);
      }
      last_state = view.State();
    }
    // The session's terrain arrives with the join: the renderer follows it.
    if (view.SharedTerrain() != drawn_terrain) {
      drawn_terrain = view.SharedTerrain();
      renderer = MakeRenderer(*drawn_terrain);
      if (!renderer) return 1;
      photo_draped = false;
    }
    if (photo && !photo_draped && range_terrain && drawn_terrain == range_terrain) {
      renderer->SetOrthophoto(*photo);
      photo_draped = true;
    }
    if (o.observer && !o.follow.empty()) {
      for (const auto& [id, e] : view.Entities())
        if (e.info.callsign() == o.follow) choice.follow = id;
    } else if (o.observer && !choice.follow) {
      for (const auto& [id, e] : view.Entities())
        if (e.info.kind() == v1::ENTITY_KIND_AIRCRAFT) {
          choice.follow = id;
          break;
        }
    }
    const v1::Geodetic& origin = view.Session().range_origin();
    choice.sun_ned = SunAt(origin.latitude_deg(), origin.longitude_deg(), o.unix_time.value_or(UnixNowS())).DirectionNed();

    BuiltFrame built = builder.Build(view, choice);
    if (view.State() == link::LinkState::kLost)
      built.hud.warnings.banner = "CONNECTION LOST: " + view.LostReason();
    else if (view.State() == link::LinkState::kConnecting)
      built.hud.warnings.banner = station_link.Status();
    else if (motion_stopped)
      built.hud.warnings.banner = "MOTION STOPPED (F12 releases)";
    else if (!motion_trouble.empty() && frame < 600)
      built.hud.warnings.banner = motion_trouble;
    if (sound) {
      SoundState s = built.sound;
      if (!built.has_subject) s = SoundState{}, s.engine = SoundState::Engine::kNone;
      s.gun = command.trigger && built.hud.armed && built.hud.rounds_left > 0;
      s.warning = s.warning || view.State() == link::LinkState::kLost;
      sound->Set(s);
    }
    renderer->Draw(built.scene, (*window)->Width(), (*window)->Height());
    ImDrawList& draw = overlay.value()->Frame();
    ImFont* font = overlay.value()->Font();
    if (built.has_subject) {
      if (!built.light_aircraft && choice.view == View::kCockpit)
        DrawFighterHud(draw, font, built.scene.camera, built.hud, (*window)->Width(), (*window)->Height());
      if (built.light_aircraft)
        DrawSixPack(draw, font, built.hud.flight, (*window)->Height() / 4.5f, (*window)->Width(), (*window)->Height());
    }
    DrawWarnings(draw, font, built.hud.warnings, (*window)->Width(), (*window)->Height());
    if (!o.observer && !input.HasDevice() && frame < 300)
      draw.AddText(font, 18.0f, ImVec2(10, 10), IM_COL32(255, 255, 255, 220), "No joystick found: keyboard flying");
    overlay.value()->Render();

    ++frame;
    const bool last = o.frames != 0 && frame >= o.frames;
    if (!o.record_directory.empty() || (last && !o.screenshot.empty())) {
      const auto pixels = (*window)->ReadPixels();
      if (!o.record_directory.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "/frame-%06llu.png", static_cast<unsigned long long>(frame));
        if (auto w = WritePng(o.record_directory + name, (*window)->Width(), (*window)->Height(), pixels); !w)
          spdlog::error("station: {}", w.error().message);
      }
      if (last && !o.screenshot.empty()) {
        if (auto w = WritePng(o.screenshot, (*window)->Width(), (*window)->Height(), pixels); !w) {
          spdlog::error("station: {}", w.error().message);
          return 1;
        }
        spdlog::info("station: screenshot {}", o.screenshot);
      }
    }
    work_us.Add(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - frame_start).count());
    (*window)->Swap();
    if (last) quit = true;
    if (o.headless) {
      // Headless frames keep a steady pace on the clock (never on the network).
      next_frame += std::chrono::microseconds(static_cast<long>(frame_period_s * 1e6));
      if (next_frame > Clock::now()) std::this_thread::sleep_until(next_frame);
      else next_frame = Clock::now();
    }
    frame_us.Add(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - frame_start).count());
  }

  if (motion_loop) {
    motion_loop->Shutdown();  // to neutral before the link goes
    const auto m = motion_loop->Stats();
    spdlog::info(
        "station: motion platform: {} frames written, {} failed; snapshot to command p50 {:.0f} us "
        "p99 {:.0f} us",
        m.frames_written, m.write_failures, m.arrival_to_written_us.Percentile(0.5),
        m.arrival_to_written_us.Percentile(0.99));
  }
  const link::PredictionStats& p = view.Prediction();
  spdlog::info(
      "station: {} frames; frame work p50 {:.1f} ms p99 {:.1f} ms; snapshots {}, own states {}, inputs sent {}; "
      "prediction corrections p50 {:.0f} mm / {:.0f} mdeg, p99 {:.0f} mm / {:.0f} mdeg",
      frame, work_us.Percentile(0.5) / 1000.0, work_us.Percentile(0.99) / 1000.0, view.Stats().snapshots,
      view.Stats().own_states, station_link.InputsSent(), p.correction_mm.Percentile(0.5),
      p.correction_mdeg.Percentile(0.5), p.correction_mm.Percentile(0.99), p.correction_mdeg.Percentile(0.99));
  if (o.headless && !station_link.EverJoined()) {
    spdlog::error("station: never joined a session ({})", station_link.Status());
    return 3;
  }
  return 0;
}

}  // namespace sortie::station

// From the world view to what is drawn: the scene (every entity with its mesh, the own
// aircraft where the prediction has it, tracers and flashes), the camera of the chosen
// view, and the instruments' values (air data from the predicted state and the
// server's wind, load factor, rounds and score from the newest snapshot, warnings).
// Render thread only.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "client/link/world_view.h"
#include "client/station/camera.h"
#include "client/station/display_model.h"
#include "client/station/hud.h"
#include "client/station/scene_renderer.h"
#include "client/station/sound.h"
#include "client/station/tracers.h"

namespace sortie::station {

struct FrameChoice {
  View view = View::kCockpit;
  ViewOptions options;
  double vertical_fov_rad = 1.0;
  // The aircraft the view is about: the own one, else this one (observers).
  std::optional<std::uint32_t> follow;
  math::Vec3 sun_ned = math::Vec3(0.5, 0.3, -0.8).normalized();
};

struct BuiltFrame {
  SceneFrame scene;
  HudInfo hud;
  SoundState sound;                  // without the gun (the station adds its trigger)
  bool has_subject = false;          // an aircraft to fly or follow exists
  bool light_aircraft = false;       // draw the six-pack (types without a HUD)
  std::uint32_t subject = 0;
};

class FrameBuilder {
 public:
  explicit FrameBuilder(const vehicle::VehicleModels& models);
  // Takes this Poll's events (tracers) and builds the frame.
  BuiltFrame Build(const link::WorldView& view, const FrameChoice& choice);

 private:
  const weapons::GunType* gun_ = nullptr;  // the armed types' gun
  std::optional<weapons::Ballistics> ballistics_;
  std::optional<Tracers> tracers_;
  std::uint64_t hits_heard_ = 0;  // the subject's hits seen in events so far
  std::map<std::string, DisplayModel, std::less<>> display_;  // by mesh name: the moving parts' hinges
};

}  // namespace sortie::station

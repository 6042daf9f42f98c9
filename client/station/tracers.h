// Rounds in flight as the station draws them: each ROUND_FIRED starts a tracer at the
// muzzle state the event carries, flown here with the same ballistics as the server's
// (shared/weapons), from the event's tick to the frame's; its ROUND_IMPACT or HIT ends
// it with a flash where it ended. Render thread only.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "client/station/scene_renderer.h"
#include "shared/weapons/ballistics.h"
#include "shared/wire/event.h"

namespace sortie::station {

class Tracers {
 public:
  explicit Tracers(const weapons::Ballistics& ballistics, double max_time_of_flight_s)
      : ballistics_(ballistics), max_time_s_(max_time_of_flight_s) {}

  // Takes the gunnery events among `events`, at the view's render tick.
  void OnEvents(const std::vector<wire::Event>& events, double render_tick);
  // Flies every tracer to `render_tick`.
  void Advance(double render_tick);
  // Streaks for the tracers (the last 15 ms of each) and the flashes.
  void AppendLines(std::vector<SceneLine>& lines) const;
  std::size_t Count() const { return rounds_.size(); }

 private:
  struct Round {
    math::Vec3 position_ned_m, velocity_ned_mps;
    double tick = 0.0;   // the state's time, server ticks
    double fired = 0.0;
  };
  struct Flash {
    math::Vec3 at;
    double until_tick = 0.0;
    bool hit = false;
  };
  void Fly(Round& r, double to_tick) const;

  const weapons::Ballistics& ballistics_;
  double max_time_s_;
  std::unordered_map<std::uint32_t, Round> rounds_;
  std::vector<Flash> flashes_;
  double now_tick_ = 0.0;
};

}  // namespace sortie::station

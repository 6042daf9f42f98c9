#include "client/station/tracers.h"

#include <algorithm>
#include <cmath>

namespace sortie::station {
namespace {

// Integration step of a drawn tracer: 5 ms is far finer than a frame's change of a
// round's path, and the server's 1 ms would cost 20 steps a frame a round.
constexpr double kStepTicks = 5.0;
constexpr double kFlashTicks = 250.0;

}  // namespace

void Tracers::Fly(Round& r, double to_tick) const {
  while (r.tick < to_tick) {
    const double step = std::min(kStepTicks, to_tick - r.tick);
    ballistics_.Step(r.position_ned_m, r.velocity_ned_mps, step * 1e-3);
    r.tick += step;
  }
}

void Tracers::OnEvents(const std::vector<wire::Event>& events, double render_tick) {
  for (const wire::Event& e : events) {
    switch (e.type) {
      case wire::EventType::kRoundFired:
        if (e.position_ned_m && e.velocity_ned_mps) {
          Round r{*e.position_ned_m, *e.velocity_ned_mps, static_cast<double>(e.tick), static_cast<double>(e.tick)};
          rounds_[e.round] = r;
        }
        break;
      case wire::EventType::kRoundImpact:
      case wire::EventType::kHit: {
        rounds_.erase(e.round);
        if (e.position_ned_m)
          flashes_.push_back({*e.position_ned_m, render_tick + kFlashTicks, e.type == wire::EventType::kHit});
        break;
      }
      case wire::EventType::kExplosion:
        if (e.position_ned_m) flashes_.push_back({*e.position_ned_m, render_tick + 4 * kFlashTicks, true});
        break;
      default:
        break;
    }
  }
}

void Tracers::Advance(double render_tick) {
  now_tick_ = render_tick;
  for (auto it = rounds_.begin(); it != rounds_.end();) {
    if ((render_tick - it->second.fired) * 1e-3 > max_time_s_) {
      it = rounds_.erase(it);
      continue;
    }
    Fly(it->second, render_tick);
    ++it;
  }
  std::erase_if(flashes_, [&](const Flash& f) { return f.until_tick < render_tick; });
}

void Tracers::AppendLines(std::vector<SceneLine>& lines) const {
  for (const auto& [id, r] : rounds_) {
    if (r.tick > now_tick_ + 1.0) continue;  // fired after the tick this frame shows
    lines.push_back({r.position_ned_m - 0.015 * r.velocity_ned_mps, r.position_ned_m, {1.0f, 0.85f, 0.35f}});
  }
  for (const Flash& f : flashes_) {
    const double size = f.hit ? 3.0 : 1.5;
    const Eigen::Vector3f colour = f.hit ? Eigen::Vector3f(1.0f, 0.4f, 0.1f) : Eigen::Vector3f(0.8f, 0.75f, 0.6f);
    for (int k = 0; k < 3; ++k) {
      const math::Vec3 axis = math::Vec3::Unit(k);
      lines.push_back({f.at - size * axis, f.at + size * axis, colour});
    }
  }
}

}  // namespace sortie::station

// The mapping between the server's ticks and the station's steady clock, learned from
// when snapshots arrive. A snapshot of tick T that arrives at local time a says the
// server had finished T by a minus the network's delay; the smallest (a - T) over a
// sliding window is the fastest path seen, so TickAt(now) = now - that minimum is the
// newest tick the server can have finished. Jitter is how much later than that fastest
// path snapshots usually come (the 90th percentile of the excess); it sets how far
// behind the newest tick the world view interpolates. A window, not a running minimum,
// so that clock drift and route changes are followed within a few seconds.
//
// Plain value; one thread at a time.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

namespace sortie::link {

class ServerClock {
 public:
  // Samples kept (about 2 s at 60 Hz).
  static constexpr std::size_t kWindow = 128;

  // A snapshot of server tick `tick` (1 ms each) arrived at local time `arrival_s`.
  void OnSnapshot(std::uint64_t tick, double arrival_s);

  // The newest tick (fractional) the server has finished at local time `now_s`;
  // nothing before the first snapshot.
  std::optional<double> TickAt(double now_s) const;
  // How much later than the fastest path snapshots come: the 90th percentile, in ms.
  double JitterMs() const { return jitter_ms_; }
  // The median interval between snapshots, in ticks (0 before two).
  double IntervalTicks() const { return interval_ticks_; }

 private:
  struct Sample {
    std::uint64_t tick = 0;
    double offset_ms = 0.0;  // arrival_ms - tick
  };
  std::deque<Sample> samples_;
  double min_offset_ms_ = 0.0;
  double jitter_ms_ = 0.0;
  double interval_ticks_ = 0.0;
};

}  // namespace sortie::link

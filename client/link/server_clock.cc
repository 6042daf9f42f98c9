#include "client/link/server_clock.h"

#include <algorithm>
#include <vector>

namespace sortie::link {

void ServerClock::OnSnapshot(std::uint64_t tick, double arrival_s) {
  // A tick older than the newest is a snapshot from before a reconnection: start over.
  if (!samples_.empty() && tick <= samples_.back().tick) samples_.clear();
  samples_.push_back({tick, arrival_s * 1000.0 - static_cast<double>(tick)});
  while (samples_.size() > kWindow) samples_.pop_front();

  min_offset_ms_ = samples_.front().offset_ms;
  for (const Sample& s : samples_) min_offset_ms_ = std::min(min_offset_ms_, s.offset_ms);
  std::vector<double> excess, intervals;
  excess.reserve(samples_.size());
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    excess.push_back(samples_[i].offset_ms - min_offset_ms_);
    if (i > 0) intervals.push_back(static_cast<double>(samples_[i].tick - samples_[i - 1].tick));
  }
  const auto p90 = excess.begin() + static_cast<long>((excess.size() - 1) * 9 / 10);
  std::nth_element(excess.begin(), p90, excess.end());
  jitter_ms_ = *p90;
  if (!intervals.empty()) {
    const auto mid = intervals.begin() + static_cast<long>(intervals.size() / 2);
    std::nth_element(intervals.begin(), mid, intervals.end());
    interval_ticks_ = *mid;
  }
}

std::optional<double> ServerClock::TickAt(double now_s) const {
  if (samples_.empty()) return std::nullopt;
  return now_s * 1000.0 - min_offset_ms_;
}

}  // namespace sortie::link

// Timing figures of the simulation loop, for the load test and the shutdown log:
// how many ticks ran late or were skipped, and the distribution of the compute time
// of a tick. Written by the simulation thread; read after it stopped (or copied under
// the server's stats lock).
#pragma once

#include <array>
#include <cstdint>

namespace sortie::server {

struct TickStats {
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;     // started more than 1 ms after their scheduled time
  std::uint64_t skipped_ticks = 0;  // dropped when the loop fell further behind than it may catch up
  std::uint64_t max_compute_ns = 0;
  // Compute time per tick in 10 us buckets up to 10 ms; the last bucket holds the rest.
  std::array<std::uint64_t, 1001> compute_histogram{};

  void AddCompute(std::uint64_t ns) {
    const std::uint64_t bucket = ns / 10'000;
    ++compute_histogram[bucket < compute_histogram.size() ? bucket : compute_histogram.size() - 1];
    if (ns > max_compute_ns) max_compute_ns = ns;
  }
  // The compute time below which `fraction` of the ticks fell (upper bucket edge), ns.
  std::uint64_t ComputePercentileNs(double fraction) const {
    std::uint64_t total = 0;
    for (std::uint64_t c : compute_histogram) total += c;
    if (total == 0) return 0;
    const auto target = static_cast<std::uint64_t>(fraction * static_cast<double>(total));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < compute_histogram.size(); ++i) {
      seen += compute_histogram[i];
      if (seen > target) return (i + 1) * 10'000;
    }
    return max_compute_ns;
  }
};

}  // namespace sortie::server

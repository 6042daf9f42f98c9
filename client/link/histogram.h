// A histogram of non-negative durations (or any integer quantity) with bounded memory
// and 0.4 % resolution (exact below 256): what the links measure (round trips, snapshot
// intervals, input-to-acknowledgement latency) over runs of any length. A plain value:
// one thread at a time; copies and merges are cheap (about 20 kB for microseconds up to
// minutes).
#pragma once

#include <cstdint>
#include <vector>

namespace sortie::link {

class Histogram {
 public:
  // Records one value (negative values count as 0).
  void Add(std::int64_t value);
  // Adds every value recorded in `other`.
  void Merge(const Histogram& other);

  std::uint64_t Count() const { return count_; }
  // The value below which a fraction `p` (0..1) of the recorded values lie, within the
  // bucket resolution (exact below 256, else within 0.4 %), never outside Min()..Max().
  // 0 if empty.
  double Percentile(double p) const;
  std::int64_t Min() const { return count_ ? min_ : 0; }
  std::int64_t Max() const { return count_ ? max_ : 0; }
  double Mean() const {
    return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0;
  }

 private:
  // Buckets: values 0..255 exactly; above, 128 buckets per power of two (log-linear).
  static std::size_t BucketOf(std::uint64_t value);
  static double MidpointOf(std::size_t bucket);

  std::vector<std::uint64_t> counts_;  // grows to the highest bucket used
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  // Saturates rather than overflows (2^63 us is longer than any run).
  std::uint64_t sum_ = 0;
};

}  // namespace sortie::link

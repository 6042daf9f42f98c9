#include "client/link/histogram.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace sortie::link {

namespace {
constexpr unsigned kSubBits = 7;  // 2^7 = 128 buckets per power of two
constexpr std::uint64_t kSub = 1u << kSubBits;
constexpr std::size_t kExact = 2 * kSub;  // values below this have their own bucket
}  // namespace

std::size_t Histogram::BucketOf(std::uint64_t value) {
  if (value < kExact) return static_cast<std::size_t>(value);
  // value = sub * 2^shift with sub in [kSub, 2 kSub): the top kSubBits + 1 bits pick
  // the bucket.
  const unsigned shift = static_cast<unsigned>(std::bit_width(value)) - (kSubBits + 1);
  const std::uint64_t sub = value >> shift;
  return kExact + (shift - 1) * kSub + static_cast<std::size_t>(sub - kSub);
}

double Histogram::MidpointOf(std::size_t bucket) {
  if (bucket < kExact) return static_cast<double>(bucket);
  const std::size_t above = bucket - kExact;
  const unsigned shift = static_cast<unsigned>(above / kSub) + 1;
  const double sub = static_cast<double>(kSub + above % kSub);
  const double low = std::ldexp(sub, static_cast<int>(shift));
  return low + std::ldexp(0.5, static_cast<int>(shift));  // half the bucket's width above
}

void Histogram::Add(std::int64_t value) {
  value = std::max<std::int64_t>(value, 0);
  const std::size_t bucket = BucketOf(static_cast<std::uint64_t>(value));
  if (bucket >= counts_.size()) counts_.resize(bucket + 1, 0);
  ++counts_[bucket];
  if (count_ == 0 || value < min_) min_ = value;
  if (count_ == 0 || value > max_) max_ = value;
  ++count_;
  const auto v = static_cast<std::uint64_t>(value);
  sum_ = sum_ > std::numeric_limits<std::uint64_t>::max() - v
             ? std::numeric_limits<std::uint64_t>::max()
             : sum_ + v;
}

void Histogram::Merge(const Histogram& other) {
  if (other.count_ == 0) return;
  if (other.counts_.size() > counts_.size()) counts_.resize(other.counts_.size(), 0);
  for (std::size_t i = 0; i < other.counts_.size(); ++i) counts_[i] += other.counts_[i];
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  count_ += other.count_;
  sum_ = sum_ > std::numeric_limits<std::uint64_t>::max() - other.sum_
             ? std::numeric_limits<std::uint64_t>::max()
             : sum_ + other.sum_;
}

double Histogram::Percentile(double p) const {
  if (count_ == 0) return 0.0;
  p = std::clamp(p, 0.0, 1.0);
  // The rank of the wanted value, 1-based: p = 0.5 of 10 values is the 5th.
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    seen += counts_[i];
    if (seen >= rank)
      return std::clamp(MidpointOf(i), static_cast<double>(min_), static_cast<double>(max_));
  }
  return static_cast<double>(max_);
}

}  // namespace sortie::link

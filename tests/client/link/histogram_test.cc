#include "client/link/histogram.h"

#include <gtest/gtest.h>

#include <random>

namespace sortie::link {
namespace {

TEST(Histogram, EmptyReportsZero) {
  Histogram h;
  EXPECT_EQ(h.Count(), 0u);
  EXPECT_EQ(h.Percentile(0.5), 0.0);
  EXPECT_EQ(h.Max(), 0);
  EXPECT_EQ(h.Mean(), 0.0);
}

TEST(Histogram, SmallValuesAreExact) {
  Histogram h;
  for (int v = 1; v <= 10; ++v) h.Add(v * 20);
  EXPECT_EQ(h.Count(), 10u);
  EXPECT_EQ(h.Percentile(0.5), 100.0);
  EXPECT_EQ(h.Percentile(0.9), 180.0);
  EXPECT_EQ(h.Percentile(1.0), 200.0);
  EXPECT_EQ(h.Percentile(0.0), 20.0);
  EXPECT_EQ(h.Min(), 20);
  EXPECT_EQ(h.Max(), 200);
  EXPECT_DOUBLE_EQ(h.Mean(), 110.0);
}

TEST(Histogram, LargeValuesWithinOnePercent) {
  // Uniform 1000..101000 us: the p-th percentile is 1000 + p * 100000.
  Histogram h;
  std::mt19937 random(7);
  std::uniform_int_distribution<std::int64_t> value(1000, 101000);
  for (int i = 0; i < 200000; ++i) h.Add(value(random));
  for (double p : {0.1, 0.5, 0.9, 0.99}) {
    const double expected = 1000.0 + p * 100000.0;
    EXPECT_NEAR(h.Percentile(p), expected, 0.01 * expected) << "p = " << p;
  }
  EXPECT_LE(h.Percentile(1.0), static_cast<double>(h.Max()));
}

TEST(Histogram, OneValueComesBackWithinTheResolution) {
  for (std::int64_t v : {300, 16667, 1000000, 123456789}) {
    Histogram h;
    for (int i = 0; i < 3; ++i) h.Add(v);
    h.Add(v / 2);
    EXPECT_NEAR(h.Percentile(0.9), static_cast<double>(v), 0.004 * static_cast<double>(v)) << v;
  }
}

TEST(Histogram, NegativeValuesCountAsZero) {
  Histogram h;
  h.Add(-5);
  EXPECT_EQ(h.Count(), 1u);
  EXPECT_EQ(h.Max(), 0);
  EXPECT_EQ(h.Percentile(0.5), 0.0);
}

TEST(Histogram, MergeEqualsRecordingEverything) {
  Histogram a, b, all;
  for (int v = 0; v < 5000; v += 3) {
    a.Add(v);
    all.Add(v);
  }
  for (int v = 100000; v < 200000; v += 7) {
    b.Add(v);
    all.Add(v);
  }
  a.Merge(b);
  EXPECT_EQ(a.Count(), all.Count());
  EXPECT_EQ(a.Min(), all.Min());
  EXPECT_EQ(a.Max(), all.Max());
  EXPECT_DOUBLE_EQ(a.Mean(), all.Mean());
  for (double p : {0.01, 0.25, 0.5, 0.75, 0.99}) EXPECT_EQ(a.Percentile(p), all.Percentile(p));
  Histogram empty;
  empty.Merge(a);
  EXPECT_EQ(empty.Percentile(0.5), a.Percentile(0.5));
}

TEST(Histogram, HugeValuesStayBounded) {
  Histogram h;
  h.Add(std::int64_t{1} << 62);
  h.Add(1);
  EXPECT_EQ(h.Count(), 2u);
  EXPECT_EQ(h.Max(), std::int64_t{1} << 62);
  EXPECT_LE(h.Percentile(1.0), static_cast<double>(h.Max()));
}

}  // namespace
}  // namespace sortie::link

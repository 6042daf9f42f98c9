// The wind: the MIL-F-8785C profile at known heights, the Dryden parameters against the
// specification's formulas and Figure 7, the turbulence's statistics against the Dryden
// forms over a long fixed-seed run, its axes, its determinism, and bad input.
#include "shared/environment/wind.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "shared/math/units.h"

namespace sortie::environment {
namespace {

using ::testing::HasSubstr;
constexpr double kFt = 0.3048;
constexpr double kKt = 1852.0 / 3600.0;
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

WindModel Make(const WeatherConfig& config) {
  auto m = WindModel::Make(config);
  EXPECT_TRUE(m.has_value()) << m.error().message;
  return *m;
}

WeatherConfig Turbulent(TurbulenceSeverity severity, double wind_from_rad = kPi) {
  WeatherConfig c;
  c.turbulence = severity;
  c.wind_from_rad = wind_from_rad;
  return c;
}

math::Vec3 Step(const WindModel& m, TurbulenceState& s, double height_m, double airspeed_mps,
                const math::Quat& q = math::Quat::Identity()) {
  const auto v = StepWind(m, WindInput{height_m, airspeed_mps, q}, s);
  EXPECT_TRUE(v.has_value()) << Describe(v.error());
  return *v;
}

TEST(Wind, ProfileFollowsTheLogLawAtKnownHeights) {
  WeatherConfig c;
  c.wind_speed_mps = 10.0;
  c.wind_from_rad = 1.5 * kPi;  // from the west: blows east
  const WindModel m = Make(c);
  const double z0 = c.roughness_length_m;
  const auto speed = [&](double h) { return 10.0 * std::log(h / z0) / std::log(10.0 / z0); };
  EXPECT_LT((m.SteadyWindNed(10.0) - math::Vec3(0.0, 10.0, 0.0)).norm(), 1e-12);
  for (const double h : {1.0, 5.0, 50.0, 150.0, 300.0})
    EXPECT_NEAR(m.SteadyWindNed(h).y(), speed(h), 1e-12) << h;
  EXPECT_NEAR(m.SteadyWindNed(1.0).x(), 0.0, 1e-12);
  // Held below 3 ft and above 1000 ft, the profile's range.
  EXPECT_NEAR(m.SteadyWindNed(0.0).y(), speed(3.0 * kFt), 1e-12);
  EXPECT_NEAR(m.SteadyWindNed(-20.0).y(), speed(3.0 * kFt), 1e-12);
  EXPECT_NEAR(m.SteadyWindNed(5000.0).y(), speed(1000.0 * kFt), 1e-12);

  // MIL-F-8785C's own form, in feet: W20 ln(h / 0.15) / ln(20 / 0.15); at 200 ft, 1.4706 W20.
  WeatherConfig mil;
  mil.wind_speed_mps = 15.0 * kKt;
  mil.reference_height_m = 20.0 * kFt;
  mil.roughness_length_m = 0.15 * kFt;
  mil.wind_from_rad = 0.0;  // from the north: blows south
  const math::Vec3 at_200ft = Make(mil).SteadyWindNed(200.0 * kFt);
  EXPECT_NEAR(-at_200ft.x() / (15.0 * kKt), std::log(200.0 / 0.15) / std::log(20.0 / 0.15), 1e-12);
  EXPECT_NEAR(std::log(200.0 / 0.15) / std::log(20.0 / 0.15), 1.4706, 5e-5);

  // Rough ground (z0 = 2 m): no wind at or below z0.
  WeatherConfig rough = c;
  rough.roughness_length_m = 2.0;
  rough.reference_height_m = 20.0;
  EXPECT_EQ(Make(rough).SteadyWindNed(1.0), math::Vec3::Zero());
  EXPECT_EQ(WindModel::Calm().SteadyWindNed(100.0), math::Vec3::Zero());
}

TEST(Wind, DrydenParametersFollowTheSpecification) {
  // Low altitude, moderate, 100 ft: sigma_w = 0.1 W20 = 3 kt, the ratios of 3.7.3.4.
  const WindModel moderate = Make(Turbulent(TurbulenceSeverity::kModerate));
  const DrydenParameters low = moderate.Dryden(100.0 * kFt);
  const double c = 0.177 + 0.000823 * 100.0;
  EXPECT_NEAR(low.sigma_w_mps, 3.0 * kKt, 1e-12);
  EXPECT_NEAR(low.sigma_u_mps, 3.0 * kKt / std::pow(c, 0.4), 1e-12);
  EXPECT_NEAR(low.sigma_v_mps, low.sigma_u_mps, 1e-15);
  EXPECT_NEAR(low.length_w_m, 100.0 * kFt, 1e-12);
  EXPECT_NEAR(low.length_u_m, 100.0 * kFt / std::pow(c, 1.2), 1e-9);
  EXPECT_EQ(low.body_axes_fraction, 0.0);
  // Between the 1 ft steps of its table: within 1.4e-6 of the power, 4e-6 of the length.
  const double c_odd = 0.177 + 0.000823 * 37.3;
  const DrydenParameters odd = moderate.Dryden(37.3 * kFt);
  EXPECT_NEAR(odd.sigma_u_mps / (3.0 * kKt / std::pow(c_odd, 0.4)), 1.0, 1.4e-6);
  EXPECT_NEAR(odd.length_u_m / (37.3 * kFt / std::pow(c_odd, 1.2)), 1.0, 4e-6);
  // Figure 7, light (10^-2), 10,000 ft: 6.7 ft/s at 7500, 4.6 at 15,000: 6.0 ft/s.
  const DrydenParameters high = Make(Turbulent(TurbulenceSeverity::kLight)).Dryden(10000.0 * kFt);
  EXPECT_NEAR(high.sigma_u_mps, 6.0 * kFt, 1e-12);
  EXPECT_NEAR(high.sigma_w_mps, 6.0 * kFt, 1e-12);
  EXPECT_NEAR(high.length_u_m, 1750.0 * kFt, 1e-12);
  EXPECT_NEAR(high.length_w_m, 1750.0 * kFt, 1e-12);
  EXPECT_EQ(high.body_axes_fraction, 1.0);
  // Severe above Figure 7's top: held at 5.1 ft/s; light up there: calm.
  const WindModel severe = Make(Turbulent(TurbulenceSeverity::kSevere));
  EXPECT_NEAR(severe.Dryden(30000.0).sigma_w_mps, 5.1 * kFt, 1e-12);
  EXPECT_EQ(Make(Turbulent(TurbulenceSeverity::kLight)).Dryden(15000.0).sigma_w_mps, 0.0);
  // The transition, severe, 1500 ft: halfway between 0.1 * 45 kt (at 1000 ft) and
  // Figure 7 at 2000 ft (17.6 + 5.4 * 250 / 2000 ft/s); L halfway from 1000 to 1750 ft.
  const DrydenParameters mid = severe.Dryden(1500.0 * kFt);
  EXPECT_NEAR(mid.sigma_w_mps, 0.5 * (4.5 * kKt + (17.6 + 5.4 * 0.125) * kFt), 1e-12);
  EXPECT_NEAR(mid.length_v_m, 1375.0 * kFt, 1e-9);
  EXPECT_NEAR(mid.body_axes_fraction, 0.5, 1e-12);
  // Continuous at both ends of the transition.
  for (const double edge_ft : {1000.0, 2000.0}) {
    const DrydenParameters below = severe.Dryden((edge_ft - 1e-6) * kFt),
                           above = severe.Dryden((edge_ft + 1e-6) * kFt);
    EXPECT_NEAR(below.sigma_u_mps, above.sigma_u_mps, 1e-6) << edge_ft;
    EXPECT_NEAR(below.sigma_w_mps, above.sigma_w_mps, 1e-6) << edge_ft;
    EXPECT_NEAR(below.length_u_m, above.length_u_m, 1e-5) << edge_ft;
    EXPECT_NEAR(below.length_w_m, above.length_w_m, 1e-5) << edge_ft;
  }
  // Below 10 ft: 10 ft's values. Off: nothing.
  EXPECT_EQ(moderate.Dryden(0.5).length_w_m, moderate.Dryden(10.0 * kFt).length_w_m);
  EXPECT_EQ(moderate.Dryden(-30.0).sigma_u_mps, moderate.Dryden(10.0 * kFt).sigma_u_mps);
  EXPECT_EQ(WindModel::Calm().Dryden(100.0).sigma_u_mps, 0.0);
}

// Running sums for the mean, variance, kurtosis and autocorrelation at chosen lags.
class SeriesStats {
 public:
  explicit SeriesStats(std::vector<int> lags)
      : lags_(std::move(lags)), lagged_(lags_.size(), 0.0), ring_(1024, 0.0) {}

  void Add(double x) {
    for (std::size_t k = 0; k < lags_.size(); ++k)
      if (count_ >= static_cast<std::size_t>(lags_[k]))
        lagged_[k] += x * ring_[(count_ - lags_[k]) % ring_.size()];
    ring_[count_ % ring_.size()] = x;
    ++count_;
    sum_ += x;
    sum2_ += x * x;
    sum4_ += x * x * x * x;
  }
  double Mean() const { return sum_ / count_; }
  double Variance() const { return sum2_ / count_ - Mean() * Mean(); }
  double Kurtosis() const {
    return (sum4_ / count_) / (Variance() * Variance());
  }  // zero mean assumed
  // Normalised autocorrelation at the k-th lag.
  double Correlation(std::size_t k) const {
    return lagged_[k] / (count_ - lags_[k]) / (sum2_ / count_);
  }

 private:
  std::vector<int> lags_;
  std::vector<double> lagged_;
  std::vector<double> ring_;
  std::size_t count_ = 0;
  double sum_ = 0.0, sum2_ = 0.0, sum4_ = 0.0;
};

// The Dryden correlations along the path: longitudinal e^-x, lateral and vertical
// (1 - x / 2) e^-x, with x the separation over the scale length.
double LongitudinalCorrelation(double x) { return std::exp(-x); }
double LateralCorrelation(double x) { return (1.0 - 0.5 * x) * std::exp(-x); }

TEST(Wind, TurbulenceHasTheDrydenVarianceAndCorrelation) {
  // Moderate, 20 ft above the ground at 250 m/s, calm mean wind from the south so the
  // turbulence axes are north, east, down. L_u = L_v = 43.8 m (175 ticks), L_w = 6.1 m
  // (24 ticks): a filter step of 0.041 L_w, where only an exact discretisation holds.
  const WindModel m = Make(Turbulent(TurbulenceSeverity::kModerate));
  const double h = 20.0 * kFt, speed = 250.0, step_m = speed * 1e-3;
  const DrydenParameters p = m.Dryden(h);
  const int lag_uv = static_cast<int>(std::lround(p.length_u_m / step_m));
  const int lag_w = static_cast<int>(std::lround(p.length_w_m / step_m));
  SeriesStats u({lag_uv / 2, lag_uv, 2 * lag_uv}), v({lag_uv / 2, lag_uv, 2 * lag_uv}),
      w({lag_w / 2, lag_w, 2 * lag_w});
  TurbulenceState s = MakeTurbulenceState(20240611, 7);
  double uw = 0.0;
  constexpr int kTicks = 3'000'000;  // 3000 s of flight, 17,000 L_u
  for (int i = 0; i < kTicks; ++i) {
    const math::Vec3 g = *StepWind(m, WindInput{h, speed, math::Quat::Identity()}, s);
    u.Add(g.x() / p.sigma_u_mps);
    v.Add(g.y() / p.sigma_v_mps);
    w.Add(g.z() / p.sigma_w_mps);
    uw += g.x() / p.sigma_u_mps * g.z() / p.sigma_w_mps;
  }
  // The estimators' standard deviations over a run of D seconds with correlation time
  // T = L / V: the variance's sqrt(2 T / D) for u and sqrt(5 T / (4 D)) for the lateral
  // form, so 1.1 %, 0.9 % and 0.3 % here; the correlations' about the same in absolute
  // terms. Tolerances are four to five of those: the seed is fixed, the test cannot
  // flicker, and an error in a filter coefficient or scale length of a few percent fails.
  RecordProperty("variance_u", std::to_string(u.Variance()));
  RecordProperty("variance_v", std::to_string(v.Variance()));
  RecordProperty("variance_w", std::to_string(w.Variance()));
  EXPECT_NEAR(u.Variance(), 1.0, 0.04);
  EXPECT_NEAR(v.Variance(), 1.0, 0.03);
  EXPECT_NEAR(w.Variance(), 1.0, 0.015);
  EXPECT_NEAR(u.Mean(), 0.0, 0.04);
  EXPECT_NEAR(v.Mean(), 0.0, 0.03);
  EXPECT_NEAR(w.Mean(), 0.0, 0.015);
  EXPECT_NEAR(uw / kTicks, 0.0, 0.02);  // independent components
  const double x_uv = step_m / p.length_u_m, x_w = step_m / p.length_w_m;
  const int uv_lags[3] = {lag_uv / 2, lag_uv, 2 * lag_uv},
            w_lags[3] = {lag_w / 2, lag_w, 2 * lag_w};
  for (std::size_t k = 0; k < 3; ++k) {
    RecordProperty("correlation_u_" + std::to_string(k), std::to_string(u.Correlation(k)));
    RecordProperty("correlation_v_" + std::to_string(k), std::to_string(v.Correlation(k)));
    RecordProperty("correlation_w_" + std::to_string(k), std::to_string(w.Correlation(k)));
    EXPECT_NEAR(u.Correlation(k), LongitudinalCorrelation(uv_lags[k] * x_uv), 0.03)
        << "u lag " << uv_lags[k];
    EXPECT_NEAR(v.Correlation(k), LateralCorrelation(uv_lags[k] * x_uv), 0.02)
        << "v lag " << uv_lags[k];
    EXPECT_NEAR(w.Correlation(k), LateralCorrelation(w_lags[k] * x_w), 0.01)
        << "w lag " << w_lags[k];
  }
  // The scale length from the longitudinal correlation at one L: within 8 %.
  const double length_u_estimate = -uv_lags[1] * step_m / std::log(u.Correlation(1));
  RecordProperty("length_u_estimate_m", std::to_string(length_u_estimate));
  EXPECT_NEAR(length_u_estimate / p.length_u_m, 1.0, 0.08);
  // Near Gaussian: the driving noise's kurtosis (2.4) is averaged over the filters' memory.
  RecordProperty("kurtosis_u", std::to_string(u.Kurtosis()));
  RecordProperty("kurtosis_w", std::to_string(w.Kurtosis()));
  EXPECT_NEAR(u.Kurtosis(), 3.0, 0.15);
  EXPECT_NEAR(w.Kurtosis(), 3.0, 0.1);
}

TEST(Wind, FilterStepsMatchTheClosedForms) {
  // e^-x and the noise's Cholesky factor, l11 = sqrt(1 - e^-2x), l21 = (1/2 (1 - e^-2x) -
  // x e^-2x) / l11, l22 = sqrt(e^-x (sinh^2 x - x^2) / (2 sinh x)), evaluated to 60 digits
  // (Python's decimal) from high-altitude cruise (x = 1e-6) to 10 ft at 1500 m/s (0.49).
  struct Reference {
    double x, e, l11, l21, l22;
  };
  const Reference references[] = {
      {1e-6, 9.99999000000500016e-01, 1.41421285526660860e-03, 7.07106191931161746e-10,
       4.08248086339762012e-10},
      {3e-4, 9.99700044995500359e-01, 2.44912236524555994e-02, 3.67331617951575749e-06,
       2.12100216619026617e-06},
      {0.041, 9.59829129947798898e-01, 2.80585176557228977e-01, 5.67339431401036806e-03,
       3.32035836387742714e-03},
      {0.49, 6.12626394184416112e-01, 7.90372634362172533e-01, 1.62508172162067116e-01,
       1.09182925787127461e-01},
  };
  for (const Reference& r : references) {
    const WindModel::FilterStep k = ExactFilterStepForTest(r.x);
    // A few units in the last place: the series and the square roots round.
    EXPECT_NEAR(k.e / r.e, 1.0, 4e-16) << r.x;
    EXPECT_NEAR(k.l11 / r.l11, 1.0, 4e-16) << r.x;
    EXPECT_NEAR(k.l21 / r.l21, 1.0, 1e-15) << r.x;
    EXPECT_NEAR(k.l22 / r.l22, 1.0, 1e-15) << r.x;
  }
  // A tick uses its bucket's step: exact for an x within 0.2 % of its own.
  const WindModel m = Make(Turbulent(TurbulenceSeverity::kLight));
  for (const double x : {2e-5, 4.7e-4, 0.0123, 0.3}) {
    const WindModel::FilterStep tick = TickFilterStepForTest(m, x);
    EXPECT_NEAR(tick.x / x, 1.0, 0.002) << x;
    const WindModel::FilterStep exact = ExactFilterStepForTest(tick.x);
    EXPECT_EQ(std::memcmp(&tick, &exact, sizeof tick), 0) << x;
  }
  // Off the table (slower than 4 m/s through 533 m): computed directly.
  EXPECT_EQ(TickFilterStepForTest(m, 1e-7).x, 1e-7);
}

TEST(Wind, FilterStatesStayStationaryWhenSpeedAndHeightChange) {
  // The exact discretisation keeps the normalised covariance at every tick, so a
  // vehicle that speeds up, slows down and climbs sees no transient.
  const WindModel m = Make(Turbulent(TurbulenceSeverity::kSevere));
  TurbulenceState s = MakeTurbulenceState(99, 3);
  SeriesStats w1({}), w2({});
  double cross = 0.0;
  constexpr int kTicks = 1'000'000;
  for (int i = 0; i < kTicks; ++i) {
    const int phase = (i / 2000) % 4;
    const double speed = phase == 0 ? 60.0 : phase == 1 ? 300.0 : phase == 2 ? 150.0 : 500.0;
    const double h = 5.0 + 0.02 * (i % 3000);
    ASSERT_TRUE(StepWind(m, WindInput{h, speed, math::Quat::Identity()}, s).has_value());
    w1.Add(s.w1);
    w2.Add(s.w2);
    cross += s.w1 * s.w2;
  }
  // Stationary covariance [[1, 1/2], [1/2, 1/2]]; the run spans ~10^5 correlation times.
  EXPECT_NEAR(w1.Variance(), 1.0, 0.03);
  EXPECT_NEAR(w2.Variance() + w2.Mean() * w2.Mean(), 0.5, 0.02);
  EXPECT_NEAR(cross / kTicks, 0.5, 0.02);
}

TEST(Wind, TurbulenceAxesFollowTheMeanWindLowAndTheBodyHigh) {
  // Calm mean wind so only the gust is returned. Same stream, two directions: the
  // gust turns with the wind's direction below 1000 ft.
  const WindModel from_south = Make(Turbulent(TurbulenceSeverity::kModerate, kPi));
  const WindModel from_west = Make(Turbulent(TurbulenceSeverity::kModerate, 1.5 * kPi));
  TurbulenceState a = MakeTurbulenceState(5, 1), b = a;
  const math::Quat roll(Eigen::AngleAxisd(0.7, math::Vec3::UnitX()) *
                        Eigen::AngleAxisd(0.3, math::Vec3::UnitY()));
  for (int i = 0; i < 100; ++i) {
    const math::Vec3 ga = Step(from_south, a, 50.0, 120.0, roll),
                     gb = Step(from_west, b, 50.0, 120.0, roll);
    // From the south the wind blows north (u north); from the west it blows east.
    ASSERT_LT((gb - math::Vec3(-ga.y(), ga.x(), ga.z())).norm(), 1e-12);
  }
  // Above 2000 ft: body axes, so the same stream rotated by the attitude.
  TurbulenceState c = MakeTurbulenceState(5, 2), d = c;
  for (int i = 0; i < 100; ++i) {
    const math::Vec3 level = Step(from_south, c, 3000.0, 200.0),
                     rolled = Step(from_south, d, 3000.0, 200.0, roll);
    ASSERT_LT((rolled - roll * level).norm(), 1e-12);
  }
  // In the transition the axes turn between the two; the gust keeps its size.
  TurbulenceState e = MakeTurbulenceState(5, 3), f = e;
  for (int i = 0; i < 100; ++i)
    ASSERT_NEAR(Step(from_south, e, 450.0, 200.0).norm(),
                Step(from_south, f, 450.0, 200.0, roll).norm(), 1e-12);
  // And it is continuous across 1000 ft and 2000 ft.
  for (const double edge_ft : {1000.0, 2000.0}) {
    TurbulenceState below = MakeTurbulenceState(6, 1), above = below;
    const math::Vec3 g_below = Step(from_south, below, (edge_ft - 1e-7) * kFt, 200.0, roll);
    const math::Vec3 g_above = Step(from_south, above, (edge_ft + 1e-7) * kFt, 200.0, roll);
    EXPECT_LT((g_below - g_above).norm(), 1e-6) << edge_ft;
  }
}

TEST(Wind, SteadyWindAndGustAdd) {
  WeatherConfig c = Turbulent(TurbulenceSeverity::kLight, 0.25 * kPi);
  c.wind_speed_mps = 8.0;
  const WindModel windy = Make(c);
  c.wind_speed_mps = 0.0;
  const WindModel gusts_only = Make(c);
  TurbulenceState a = MakeTurbulenceState(1, 1), b = a;
  for (int i = 0; i < 10; ++i)
    EXPECT_LT(
        (Step(windy, a, 30.0, 80.0) - Step(gusts_only, b, 30.0, 80.0) - windy.SteadyWindNed(30.0))
            .norm(),
        1e-12);
}

TEST(Wind, OffCostsNothingAndLeavesTheStateAlone) {
  WeatherConfig c;
  c.wind_speed_mps = 5.0;
  const WindModel m = Make(c);
  TurbulenceState s = MakeTurbulenceState(1, 2);
  const TurbulenceState before = s;
  EXPECT_EQ(Step(m, s, 40.0, 100.0), m.SteadyWindNed(40.0));
  EXPECT_EQ(std::memcmp(&s, &before, sizeof s), 0);
}

TEST(Wind, FrozenFieldAtRest) {
  const WindModel m = Make(Turbulent(TurbulenceSeverity::kSevere));
  TurbulenceState s = MakeTurbulenceState(8, 8);
  const math::Vec3 first = Step(m, s, 2.0, 0.0);
  for (int i = 0; i < 50; ++i) ASSERT_EQ(Step(m, s, 2.0, 0.0), first);
  EXPECT_TRUE(first.allFinite());
}

TEST(Wind, SameSeedSameGustsBitForBit) {
  const WindModel m = Make(Turbulent(TurbulenceSeverity::kModerate, 0.3));
  TurbulenceState a = MakeTurbulenceState(0xfeedface, 42), b = MakeTurbulenceState(0xfeedface, 42);
  TurbulenceState other_entity = MakeTurbulenceState(0xfeedface, 43),
                  other_seed = MakeTurbulenceState(0xfeedfacf, 42);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  int same_as_other_entity = 0, same_as_other_seed = 0;
  for (int i = 0; i < 20000; ++i) {
    const WindInput in{
        0.05 * i, 80.0 + 0.01 * i,
        math::Quat(Eigen::AngleAxisd(1e-4 * i, math::Vec3(0.3, 0.4, 0.5).normalized()))};
    const math::Vec3 ga = *StepWind(m, in, a), gb = *StepWind(m, in, b);
    ASSERT_EQ(std::memcmp(ga.data(), gb.data(), sizeof(double) * 3), 0) << i;
    same_as_other_entity += *StepWind(m, in, other_entity) == ga;
    same_as_other_seed += *StepWind(m, in, other_seed) == ga;
  }
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  EXPECT_EQ(same_as_other_entity, 0);
  EXPECT_EQ(same_as_other_seed, 0);
}

TEST(Wind, StateListCoversEveryByte) {
  std::size_t bytes = 0;
  TurbulenceState s;
  VisitTurbulenceState(s, [&](std::string_view, auto& field) { bytes += sizeof field; });
  EXPECT_EQ(bytes, sizeof(TurbulenceState));
}

TEST(Wind, BadWeatherIsRejectedByName) {
  const auto error = [](const WeatherConfig& c) {
    const auto m = WindModel::Make(c);
    return m.has_value() ? std::string("accepted") : m.error().message;
  };
  WeatherConfig c;
  c.wind_speed_mps = kNaN;
  EXPECT_THAT(error(c), HasSubstr("wind_speed_mps"));
  c.wind_speed_mps = 500.0 * kKt;
  EXPECT_THAT(error(c), HasSubstr("wind_speed_mps 257"));
  c.wind_speed_mps = -1.0;
  EXPECT_THAT(error(c), HasSubstr("wind_speed_mps"));
  c = WeatherConfig{};
  c.wind_from_rad = units::DegToRad(400.0);
  EXPECT_THAT(error(c), HasSubstr("wind_from_rad"));
  c = WeatherConfig{};
  c.roughness_length_m = 0.0;
  EXPECT_THAT(error(c), HasSubstr("roughness_length_m"));
  c = WeatherConfig{};
  c.roughness_length_m = 1.5;
  EXPECT_THAT(error(c), HasSubstr("reference_height_m 10.0"));  // below 10 z0
  c = WeatherConfig{};
  c.reference_height_m = kNaN;
  EXPECT_THAT(error(c), HasSubstr("reference_height_m"));
  c = WeatherConfig{};
  c.turbulence = static_cast<TurbulenceSeverity>(7);
  EXPECT_THAT(error(c), HasSubstr("turbulence severity 7"));
  // The cloud layer: oktas 0..8, a base and tops in range and in order; a clear sky's
  // heights are not checked but must be numbers.
  c = WeatherConfig{};
  c.clouds = {8, 1200.0, 2000.0};
  EXPECT_EQ(error(c), "accepted");
  c.clouds = {9, 1200.0, 2000.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.coverage_oktas 9 is outside 0..8"));
  c.clouds = {-1, 1200.0, 2000.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.coverage_oktas -1"));
  c.clouds = {5, kNaN, 2000.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.base_m"));
  c.clouds = {5, 25000.0, 26000.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.base_m 25000"));
  c.clouds = {5, -900.0, 2000.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.base_m -900"));
  c.clouds = {5, 1200.0, 1210.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.tops_m 1210"));  // thinner than 30 m
  c.clouds = {5, 1200.0, 900.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.tops_m 900"));  // below the base
  c.clouds = {5, 1200.0, 21000.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.tops_m 21000"));
  c.clouds = {0, 0.0, 0.0};
  EXPECT_EQ(error(c), "accepted");  // clear: the heights do not matter
  c.clouds = {0, kNaN, 0.0};
  EXPECT_THAT(error(c), HasSubstr("clouds.base_m"));
  EXPECT_STREQ(CloudCoverName(0), "SKC");
  EXPECT_STREQ(CloudCoverName(2), "FEW");
  EXPECT_STREQ(CloudCoverName(3), "SCT");
  EXPECT_STREQ(CloudCoverName(7), "BKN");
  EXPECT_STREQ(CloudCoverName(8), "OVC");
  EXPECT_THAT(ParseTurbulenceSeverity("strong").error().message, HasSubstr("'strong'"));
  EXPECT_EQ(ParseTurbulenceSeverity("severe").value(), TurbulenceSeverity::kSevere);
  EXPECT_EQ(ParseTurbulenceSeverity("none").value(), TurbulenceSeverity::kNone);
}

TEST(Wind, BadStepInputIsAFaultAndLeavesTheStateAlone) {
  const WindModel m = Make(Turbulent(TurbulenceSeverity::kModerate));
  TurbulenceState s = MakeTurbulenceState(3, 3);
  const TurbulenceState before = s;
  const auto fault = [&](const WindInput& in) {
    const auto r = StepWind(m, in, s);
    return r.has_value() ? std::string("accepted") : std::string(r.error().field);
  };
  EXPECT_EQ(fault({kNaN, 100.0, math::Quat::Identity()}), "wind.height_agl_m");
  EXPECT_EQ(fault({100.0, -1.0, math::Quat::Identity()}), "wind.airspeed_mps");
  EXPECT_EQ(fault({100.0, kNaN, math::Quat::Identity()}), "wind.airspeed_mps");
  EXPECT_EQ(fault({100.0, std::numeric_limits<double>::infinity(), math::Quat::Identity()}),
            "wind.airspeed_mps");
  EXPECT_EQ(fault({100.0, 100.0, math::Quat(kNaN, 0.0, 0.0, 0.0)}), "wind.q_ned_from_body");
  EXPECT_EQ(std::memcmp(&s, &before, sizeof s), 0);
  // Extreme but finite input is clamped, not a fault.
  EXPECT_TRUE(StepWind(m, {1e9, 1e9, math::Quat::Identity()}, s).value().allFinite());
  EXPECT_TRUE(StepWind(m, {-1e9, 1e-300, math::Quat::Identity()}, s).value().allFinite());
}

}  // namespace
}  // namespace sortie::environment

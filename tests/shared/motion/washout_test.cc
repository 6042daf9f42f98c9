// The washout's filters against their transfer functions (closed-form responses and
// the frequency response computed in complex arithmetic), and the washout's channels
// against what the classical algorithm promises: a sustained surge becomes a tilt no
// faster than the rate limit while the platform returns to neutral; a rate step washes
// out; a platform without a degree of freedom is never asked for it.
#include "shared/motion/washout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "shared/motion/linear_filter.h"

namespace sortie::motion {
namespace {

constexpr double kG = kStandardGravityMps2;
constexpr double kDeg = std::numbers::pi / 180.0;

int Steps(double seconds) { return static_cast<int>(std::lround(seconds / kWashoutStepS)); }

// Tustin's only error is the frequency warping, (2/T) tan(wT/2) for w: at T = 1 ms and
// w <= 10 rad/s it is below 1e-5 relative, so a step response is within about 1e-5 of
// the continuous one plus the half-step shift of the bilinear map's impulse (O(T)).
TEST(LinearFilterTest, SecondOrderLowPassStepMatchesClosedForm) {
  const double wn = 2.5;
  LinearFilter<2> f({0.0, 0.0, wn * wn}, {1.0, 2.0 * wn, wn * wn}, kWashoutStepS);
  double worst = 0.0;
  for (int k = 1; k <= Steps(5.0); ++k) {
    const double y = f.Step(1.0);
    const double t = k * kWashoutStepS;
    const double exact = 1.0 - (1.0 + wn * t) * std::exp(-wn * t);  // critically damped
    worst = std::max(worst, std::abs(y - exact));
  }
  EXPECT_LT(worst, 2e-3);  // O(w T): the half-step shift
}

TEST(LinearFilterTest, TranslationFilterStepMatchesPartialFractions) {
  // Position after an acceleration step through s / ((s + a)^2 (s + b)), zeta = 1:
  // L^-1 {1 / ((s + a)^2 (s + b))} = A e^-bt - A e^-at + C t e^-at, A = 1/(a-b)^2, C = 1/(b-a).
  const double a = 2.5, b = 0.25;
  LinearFilter<3> f({0.0, 0.0, 1.0, 0.0}, {1.0, 2.0 * a + b, a * a + 2.0 * a * b, a * a * b},
                    kWashoutStepS);
  const double A = 1.0 / ((a - b) * (a - b)), C = 1.0 / (b - a);
  double worst = 0.0, peak = 0.0;
  for (int k = 1; k <= Steps(40.0); ++k) {
    const double y = f.Step(1.0);
    const double t = k * kWashoutStepS;
    const double exact = A * std::exp(-b * t) - A * std::exp(-a * t) + C * t * std::exp(-a * t);
    worst = std::max(worst, std::abs(y - exact));
    peak = std::max(peak, std::abs(exact));
  }
  EXPECT_LT(worst, 1e-3 * peak);  // the O(T) shift on a response of seconds
  EXPECT_GT(peak, 0.05);
}

TEST(LinearFilterTest, FrequencyResponseMatchesTransferFunction) {
  // The rotational high-pass integrated, s / (s^2 + 2 zeta wn s + wn^2), driven by a sine:
  // amplitude and phase after the transient against H(jw).
  const double wn = 1.0, zeta = 0.7;
  for (double w : {0.3, 1.0, 3.0, 10.0}) {
    LinearFilter<2> f({0.0, 1.0, 0.0}, {1.0, 2.0 * zeta * wn, wn * wn}, kWashoutStepS);
    const std::complex<double> s(0.0, w);
    const std::complex<double> h = s / (s * s + 2.0 * zeta * wn * s + wn * wn);
    // Settle for 30 time constants, then correlate over whole periods.
    const int settle = Steps(30.0 / (zeta * wn));
    const double period = 2.0 * std::numbers::pi / w;
    const int cycles = 4, n = Steps(cycles * period);
    std::complex<double> sum = 0.0;
    for (int k = 0; k < settle + n; ++k) {
      const double t = k * kWashoutStepS;
      const double y = f.Step(std::sin(w * t));
      if (k >= settle) sum += y * std::exp(std::complex<double>(0.0, -w * t));
    }
    // y = |H| sin(wt + arg H) correlates to |H| e^{j arg H} / (2j) per sample.
    const std::complex<double> measured =
        sum * 2.0 * std::complex<double>(0.0, 1.0) / static_cast<double>(n);
    EXPECT_NEAR(std::abs(measured), std::abs(h), 2e-3 * std::abs(h))
        << w;  // whole-period rounding of n
    EXPECT_NEAR(std::arg(measured), std::arg(h), 2e-3 + w * kWashoutStepS)
        << w;  // + half a step of phase
  }
}

TEST(WashoutTest, SpecificForceAtTheEyeAddsCentripetalAndTangentialTerms) {
  // Yaw at 1 rad/s, eye 2 m ahead: the centripetal pull toward the axis is -r w^2 in x;
  // a yaw acceleration of 0.5 rad/s^2 adds alpha x r = +1 m/s^2 in y.
  const math::Vec3 f = SpecificForceAtPoint(math::Vec3(0.0, 0.0, -kG), math::Vec3(0.0, 0.0, 1.0),
                                            math::Vec3(0.0, 0.0, 0.5), math::Vec3(2.0, 0.0, 0.0));
  EXPECT_NEAR(f.x(), -2.0, 1e-12);
  EXPECT_NEAR(f.y(), 1.0, 1e-12);
  EXPECT_NEAR(f.z(), -kG, 1e-12);
}

TEST(WashoutTest, LevelFlightAtOneGAsksNothing) {
  Washout washout{WashoutParams{}};
  for (int k = 0; k < Steps(10.0); ++k) washout.Step(WashoutInput{});
  const PlatformPose& pose = washout.Output().pose;
  EXPECT_LT(pose.position_m.norm(), 1e-12);
  EXPECT_LT(std::abs(pose.roll_rad) + std::abs(pose.pitch_rad) + std::abs(pose.yaw_rad), 1e-12);
}

TEST(WashoutTest, SustainedSurgeTiltsAtTheRateLimitAndReturnsToNeutral) {
  const WashoutParams params;
  Washout washout{params};
  WashoutInput accelerating;
  accelerating.specific_force_body_mps2 = math::Vec3(2.0, 0.0, -kG);  // 0.2 g forward, sustained
  double previous_tilt = 0.0, peak_surge = 0.0, fastest = 0.0;
  for (int k = 0; k < Steps(120.0); ++k) {
    const WashoutOutput& out = washout.Step(accelerating);
    fastest = std::max(fastest, std::abs(out.tilt_pitch_rad - previous_tilt) / kWashoutStepS);
    previous_tilt = out.tilt_pitch_rad;
    peak_surge = std::max(peak_surge, out.translation_m.x());
  }
  const WashoutOutput& out = washout.Output();
  // The tilt never turns faster than the limit (3 deg/s), and it holds the sustained
  // part: asin of the scaled, soft-limited force over g.
  EXPECT_LE(fastest, params.tilt_rate_limit_radps * (1.0 + 1e-12));
  const double wanted = std::asin(SoftLimit(params.tilt_gain * 2.0, params.tilt_limit_mps2) / kG);
  EXPECT_NEAR(out.tilt_pitch_rad, wanted, 1e-6);
  EXPECT_GT(out.pose.pitch_rad, 0.0);  // nose up: the seat back pushes as in acceleration
  // The onset moved the platform forward, and the third-order filter brought it back:
  // with the cab tilted, gravity's share along x cancels most of the force anyway, and
  // what remains is washed out.
  EXPECT_GT(peak_surge, 0.005);
  EXPECT_LT(std::abs(out.translation_m.x()), 1e-3 * peak_surge);
}

TEST(WashoutTest, RollRateStepWashesOutWithThePredictedPeak) {
  const WashoutParams params;
  Washout washout{params};
  WashoutInput rolling;
  rolling.omega_body_radps = math::Vec3(0.3, 0.0, 0.0);
  double peak = 0.0;
  for (int k = 0; k < Steps(30.0); ++k)
    peak = std::max(peak, washout.Step(rolling).rotation_rad.x());
  // s / (s + w)^2 (zeta = 1) answers a step with t e^-wt: its peak is 1 / (w e).
  const double rate = SoftLimit(params.rotation_gain.x() * 0.3, params.rotation_limit_radps.x());
  const double w = params.rotation_wn_radps.x();
  EXPECT_NEAR(peak, rate / (w * std::numbers::e), 1e-4 * rate);
  EXPECT_LT(std::abs(washout.Output().rotation_rad.x()), 1e-3 * peak);  // washed out
}

TEST(WashoutTest, ThreeDofPlatformIsNeverAskedForSurgeSwayOrYaw) {
  WashoutParams params;
  params.dofs = DofSet{}.With(Dof::kHeave).With(Dof::kRoll).With(Dof::kPitch);
  Washout washout{params};
  WashoutInput turning;
  turning.specific_force_body_mps2 = math::Vec3(3.0, 2.0, -1.5 * kG);
  turning.omega_body_radps = math::Vec3(0.2, 0.1, 0.3);
  double heave = 0.0;
  for (int k = 0; k < Steps(5.0); ++k) {
    const WashoutOutput& out = washout.Step(turning);
    ASSERT_EQ(out.pose.position_m.x(), 0.0);
    ASSERT_EQ(out.pose.position_m.y(), 0.0);
    ASSERT_EQ(out.pose.yaw_rad, 0.0);
    heave = std::max(heave, std::abs(out.pose.position_m.z()));
  }
  EXPECT_GT(heave, 0.001);                               // heave still cued
  EXPECT_GT(washout.Output().pose.pitch_rad, 1 * kDeg);  // surge by tilt
}

TEST(WashoutTest, NonFiniteInputIsTreatedAsNeutralAndLeavesTheFiltersFinite) {
  Washout washout{WashoutParams{}};
  WashoutInput bad;
  bad.specific_force_body_mps2 = math::Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, -kG);
  bad.omega_body_radps = math::Vec3(std::numeric_limits<double>::infinity(), 0.0, 0.0);
  for (int k = 0; k < 1000; ++k) washout.Step(bad);
  EXPECT_TRUE(IsFinite(washout.Output().pose));
  EXPECT_LT(washout.Output().pose.position_m.norm(), 1e-12);
}

TEST(WashoutTest, SoftLimitPassesSmallCuesAndBoundsLargeOnes) {
  EXPECT_NEAR(SoftLimit(0.01, 4.0), 0.01, 1e-7);
  EXPECT_LT(SoftLimit(1e9, 4.0), 4.0 + 1e-12);
  EXPECT_GT(SoftLimit(-1e9, 4.0), -4.0 - 1e-12);
  EXPECT_EQ(SoftLimit(std::numeric_limits<double>::quiet_NaN(), 4.0), 0.0);
}

}  // namespace
}  // namespace sortie::motion

// Attitude representations: quaternion, z-y-x Euler angles and rotation matrices agree
// with each other and with the target_from_source naming; the rate functions agree with
// finite differences of exactly known motions.
#include "shared/math/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace sortie::math {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2.0;
constexpr std::uint64_t kSeed = 0x5eed'0001;
constexpr int kAttitudeCount = 5000;

// The signed difference a - b of two angles, folded into [-pi, pi].
double AngleDifference(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

double MaxAbsDifference(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff(); }

// Distance between two quaternions as attitudes: q and -q are the same rotation.
double QuatDistance(const Quat& a, const Quat& b) {
  return std::fmin((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

// Uniformly spread Euler angles with |pitch| <= max_abs_pitch.
std::vector<EulerZyx> RandomAttitudes(double max_abs_pitch_rad, std::uint64_t seed = kSeed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> pitch(-max_abs_pitch_rad, max_abs_pitch_rad);
  std::vector<EulerZyx> attitudes;
  for (int i = 0; i < kAttitudeCount; ++i) {
    EulerZyx e;
    e.roll_rad = angle(rng);
    e.pitch_rad = pitch(rng);
    e.yaw_rad = angle(rng);
    attitudes.push_back(e);
  }
  return attitudes;
}

// Uniformly distributed unit quaternions (normalised 4-D Gaussians).
std::vector<Quat> RandomQuats(std::uint64_t seed = kSeed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<Quat> quats;
  for (int i = 0; i < kAttitudeCount; ++i) {
    Quat q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));  // w, x, y, z
    q.normalize();
    quats.push_back(q);
  }
  return quats;
}

Vec3 RandomVector(std::mt19937_64& rng, double max_abs) {
  std::uniform_real_distribution<double> component(-max_abs, max_abs);
  const double x = component(rng), y = component(rng), z = component(rng);
  return Vec3(x, y, z);
}

EulerZyx Euler(double roll_deg, double pitch_deg, double yaw_deg) {
  EulerZyx e;
  e.roll_rad = roll_deg * kPi / 180.0;
  e.pitch_rad = pitch_deg * kPi / 180.0;
  e.yaw_rad = yaw_deg * kPi / 180.0;
  return e;
}

// q(t) = q0 (x) exp((0, omega) t / 2): the exact attitude under constant body rates.
Quat RotatingAttitude(const Quat& q0, const Vec3& omega_body_radps, double t) {
  const double rate = omega_body_radps.norm();
  const Quat step(Eigen::AngleAxisd(rate * t, omega_body_radps / rate));
  return q0 * step;
}

// --- Round trips over many attitudes -------------------------------------------------

// Away from gimbal lock the extraction is well conditioned, but its rounding (~1e-16)
// grows like 1/cos(pitch), which reaches 1e3 at 1e-3 rad from the lock; 1e-12 rad
// leaves a factor of ten on that.
constexpr double kMaxAbsPitchRad = kHalfPi - 1e-3;
constexpr double kEulerRoundTripRad = 1e-12;

TEST(Rotation, EulerToQuatToEulerRoundTrips) {
  for (const EulerZyx& e : RandomAttitudes(kMaxAbsPitchRad)) {
    const EulerZyx back = EulerFromQuat(QuatFromEuler(e));
    EXPECT_NEAR(AngleDifference(back.roll_rad, e.roll_rad), 0.0, kEulerRoundTripRad);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, kEulerRoundTripRad);
    EXPECT_NEAR(AngleDifference(back.yaw_rad, e.yaw_rad), 0.0, kEulerRoundTripRad);
  }
}

TEST(Rotation, EulerToMatrixToEulerRoundTrips) {
  for (const EulerZyx& e : RandomAttitudes(kMaxAbsPitchRad)) {
    const EulerZyx back = EulerFromRotation(RotationFromEuler(e));
    EXPECT_NEAR(AngleDifference(back.roll_rad, e.roll_rad), 0.0, kEulerRoundTripRad);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, kEulerRoundTripRad);
    EXPECT_NEAR(AngleDifference(back.yaw_rad, e.yaw_rad), 0.0, kEulerRoundTripRad);
  }
}

TEST(Rotation, QuatToEulerToQuatRoundTrips) {
  for (const Quat& q : RandomQuats()) {
    const EulerZyx e = EulerFromQuat(q);
    // Eigen's quaternion-to-matrix and the trigonometry each round at ~1e-16; 1e-13
    // allows for the (rare) attitudes within a few degrees of the lock.
    EXPECT_LT(QuatDistance(QuatFromEuler(e), q), 1e-13);
    EXPECT_LT(MaxAbsDifference(RotationFromEuler(e), q.toRotationMatrix()), 1e-13);
  }
}

TEST(Rotation, ExtractedAnglesStayInTheirDocumentedRanges) {
  for (const Quat& q : RandomQuats()) {
    const EulerZyx e = EulerFromQuat(q);
    EXPECT_GE(e.roll_rad, -kPi);
    EXPECT_LE(e.roll_rad, kPi);
    EXPECT_GE(e.pitch_rad, -kHalfPi);
    EXPECT_LE(e.pitch_rad, kHalfPi);
    EXPECT_GE(e.yaw_rad, -kPi);
    EXPECT_LE(e.yaw_rad, kPi);
  }
}

TEST(Rotation, QuatFromEulerAgreesWithRotationFromEuler) {
  for (const EulerZyx& e : RandomAttitudes(kHalfPi)) {
    // Two independent constructions (Eigen's angle-axis products and the written-out
    // matrix) of the same O(1) elements: a few ulps each, 1e-14 is ~50 ulps.
    EXPECT_LT(MaxAbsDifference(QuatFromEuler(e).toRotationMatrix(), RotationFromEuler(e)), 1e-14);
    EXPECT_NEAR(QuatFromEuler(e).norm(), 1.0, 1e-15);  // unit length to rounding
  }
}

TEST(Rotation, RotationFromEulerIsProperOrthonormal) {
  for (const EulerZyx& e : RandomAttitudes(kHalfPi)) {
    const Mat3 r = RotationFromEuler(e);
    // Sums of three products of O(1) rounded sines and cosines.
    EXPECT_LT(MaxAbsDifference(r.transpose() * r, Mat3::Identity()), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
}

// --- Naming and sequence ----------------------------------------------------------------

// Hand-worked cases are exact up to the rounding of sin/cos of the angles: 1e-15.
constexpr double kExactCase = 1e-15;

TEST(Rotation, YawNinetyTakesBodyNoseToEast) {
  const EulerZyx yaw90 = Euler(0, 0, 90);
  const Vec3 nose_ned = QuatFromEuler(yaw90) * Vec3::UnitX();
  EXPECT_NEAR(nose_ned.x(), 0.0, kExactCase);
  EXPECT_NEAR(nose_ned.y(), 1.0, kExactCase);  // east
  EXPECT_NEAR(nose_ned.z(), 0.0, kExactCase);
  EXPECT_LT((RotationFromEuler(yaw90) * Vec3::UnitX() - Vec3::UnitY()).norm(), kExactCase);
  // And back: yaw is clockwise from north seen from above, so +90 deg here.
  EXPECT_NEAR(EulerFromQuat(QuatFromEuler(yaw90)).yaw_rad, kHalfPi, kExactCase);
}

TEST(Rotation, PitchUpRaisesTheNoseAndRollRightLowersTheRightWing) {
  // Nose up 30 deg: the nose points north and up, i.e. negative down.
  const Vec3 nose = RotationFromEuler(Euler(0, 30, 0)) * Vec3::UnitX();
  EXPECT_LT((nose - Vec3(std::cos(kPi / 6), 0, -0.5)).norm(), kExactCase);
  // Roll right 90 deg: the right wing (body y) points down.
  const Vec3 right_wing = QuatFromEuler(Euler(90, 0, 0)) * Vec3::UnitY();
  EXPECT_LT((right_wing - Vec3::UnitZ()).norm(), kExactCase);
}

TEST(Rotation, SequenceIsYawThenPitchThenRoll) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): on a body vector, roll acts first, yaw last. With
  // yaw 90 and pitch 30 the nose points east and up; the other order would give east
  // and level.
  const EulerZyx e = Euler(0, 30, 90);
  const Vec3 nose = QuatFromEuler(e) * Vec3::UnitX();
  EXPECT_LT((nose - Vec3(0, std::cos(kPi / 6), -0.5)).norm(), kExactCase);
  // Roll 90 then yaw 90: the right wing points down whatever the heading.
  const Vec3 right_wing = RotationFromEuler(Euler(90, 0, 90)) * Vec3::UnitY();
  EXPECT_LT((right_wing - Vec3::UnitZ()).norm(), kExactCase);
  // The matrix is the product of the three elementary rotations in that order.
  const Mat3 product =
      (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.7, Vec3::UnitY()) *
       Eigen::AngleAxisd(2.1, Vec3::UnitX()))
          .toRotationMatrix();
  EulerZyx angles;
  angles.roll_rad = 2.1;
  angles.pitch_rad = -0.7;
  angles.yaw_rad = 0.3;
  EXPECT_LT(MaxAbsDifference(RotationFromEuler(angles), product), 1e-15);
}

// --- Gimbal lock ----------------------------------------------------------------------

// At pitch = +90 deg only yaw - roll is observable, at -90 deg only yaw + roll; the
// documented split puts all of it into yaw and returns roll = 0.
TEST(Rotation, GimbalLockReturnsZeroRollAndTheWholeHeadingInYaw) {
  const double rolls[] = {0.0, 0.4, -1.3, 2.9};
  const double yaws[] = {0.0, 1.1, -2.5, 3.0};
  for (const double pitch : {kHalfPi, -kHalfPi}) {
    for (const double roll : rolls) {
      for (const double yaw : yaws) {
        EulerZyx e;
        e.roll_rad = roll;
        e.pitch_rad = pitch;
        e.yaw_rad = yaw;
        const double observable_yaw = pitch > 0 ? yaw - roll : yaw + roll;
        for (const Mat3& r : {RotationFromEuler(e), Mat3(QuatFromEuler(e).toRotationMatrix())}) {
          const EulerZyx back = EulerFromRotation(r);
          EXPECT_EQ(back.roll_rad, 0.0);
          // Both constructions hold the matrix elements to ~1e-16; a pitch read with
          // asin would be off by sqrt(1e-16) = 1e-8 here, atan2 keeps full precision.
          EXPECT_NEAR(back.pitch_rad, pitch, 1e-14);
          EXPECT_NEAR(AngleDifference(back.yaw_rad, observable_yaw), 0.0, 1e-14);
          EXPECT_LT(MaxAbsDifference(RotationFromEuler(back), r), 1e-14);
        }
      }
    }
  }
}

TEST(Rotation, AnglesReproduceTheAttitudeCloseToGimbalLock) {
  // Between the lock threshold (cos(pitch) = 1e-12) and ordinary attitudes roll is read
  // from two tiny elements and carries large rounding error; yaw must absorb it so the
  // angles still describe the same attitude. Quaternion-built matrices are the hard case:
  // their elements carry absolute (not relative) rounding.
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const double from_lock : {1e-4, 1e-6, 1e-8, 1e-10, 1e-11, 1e-12, 1e-13, 0.0}) {
    for (const double sign : {1.0, -1.0}) {
      for (int i = 0; i < 200; ++i) {
        EulerZyx e;
        e.roll_rad = angle(rng);
        e.pitch_rad = sign * (kHalfPi - from_lock);
        e.yaw_rad = angle(rng);
        const Quat q = QuatFromEuler(e);
        const EulerZyx back = EulerFromQuat(q);
        // Rounding (~1e-15) plus, inside the lock threshold, the dropped roll, whose
        // effect is at most cos(pitch) <= 1e-12 per element (twice that in a difference).
        EXPECT_LT(MaxAbsDifference(RotationFromEuler(back), q.toRotationMatrix()),
                  1e-14 + 2 * from_lock)
            << "pitch " << e.pitch_rad;
        // Pitch is well determined right up to the lock.
        EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-14);
      }
    }
  }
}

// --- Rates ----------------------------------------------------------------------------

TEST(Rotation, QuatRateMatchesFiniteDifferenceOfExactRotation) {
  std::mt19937_64 rng(kSeed);
  const double kStepS = 1e-5;
  for (const Quat& unit_q0 : RandomQuats()) {
    // QuatRate must not assume unit length: scale some starts.
    const double scale = 0.5 + (rng() % 4);
    const Quat q0(scale * unit_q0.w(), scale * unit_q0.x(), scale * unit_q0.y(),
                  scale * unit_q0.z());
    const Vec3 omega = RandomVector(rng, 3.0);
    const double t = 0.7;
    const Vec4 numeric = (RotatingAttitude(q0, omega, t + kStepS).coeffs() -
                          RotatingAttitude(q0, omega, t - kStepS).coeffs()) /
                         (2 * kStepS);
    const Vec4 analytic = QuatRate(RotatingAttitude(q0, omega, t), omega);
    // Central difference: truncation h^2/6 |q'''| <= 1e-10 * 3.5 * (|omega|/2)^3 / 6 ~ 1e-9
    // for |q| <= 3.5 and |omega| <= 5.2; rounding eps |q| / h ~ 1e-10. A wrong sign or
    // the NED-frame product would be off by O(|omega|).
    EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff(), 1e-8 * scale);
  }
}

TEST(Rotation, QuatRateKeepsUnitLengthAndIsLinearInQ) {
  std::mt19937_64 rng(kSeed);
  for (const Quat& q : RandomQuats()) {
    const Vec3 omega = RandomVector(rng, 3.0);
    const Vec4 rate = QuatRate(q, omega);
    // d|q|^2/dt = 2 q . q' = 0 exactly in exact arithmetic; products of O(1) terms.
    EXPECT_NEAR(q.coeffs().dot(rate), 0.0, 1e-15);
    // |q'| = |omega| / 2 for unit q.
    EXPECT_NEAR(rate.norm(), omega.norm() / 2, 1e-15 * (1 + omega.norm()));
    const Quat doubled(2 * q.w(), 2 * q.x(), 2 * q.y(), 2 * q.z());
    EXPECT_LT((QuatRate(doubled, omega) - 2 * rate).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Rotation, EulerRatesMatchFiniteDifferenceOfTheAngles) {
  std::mt19937_64 rng(kSeed);
  // Keep clear of the singularity at +-90 deg, where the rates are unbounded.
  const double kMaxPitch = 70.0 * kPi / 180.0;
  const double kStepS = 1e-6;
  for (const EulerZyx& e0 : RandomAttitudes(kMaxPitch)) {
    const Vec3 omega = RandomVector(rng, 1.2);
    const Quat q0 = QuatFromEuler(e0);
    const EulerZyx ahead = EulerFromQuat(RotatingAttitude(q0, omega, kStepS));
    const EulerZyx behind = EulerFromQuat(RotatingAttitude(q0, omega, -kStepS));
    const Vec3 numeric(AngleDifference(ahead.roll_rad, behind.roll_rad) / (2 * kStepS),
                       (ahead.pitch_rad - behind.pitch_rad) / (2 * kStepS),
                       AngleDifference(ahead.yaw_rad, behind.yaw_rad) / (2 * kStepS));
    const Vec3 analytic = EulerRatesFromBodyRates(e0, omega);
    // Rounding of the extracted angles (~1e-16 / cos(pitch) <= 3e-16) over 2h gives
    // ~3e-10; truncation h^2/6 times third derivatives that grow like |omega|^3 /
    // cos^3(pitch) (<= 2 * 25 = 50 here) is ~1e-11. A formula error is O(|omega|).
    EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff(), 1e-8)
        << "pitch " << e0.pitch_rad << " omega " << omega.transpose();
  }
}

TEST(Rotation, EulerRatesOfSimpleMotions) {
  // Level: body rates are the Euler rates.
  const Vec3 level = EulerRatesFromBodyRates(Euler(0, 0, 40), Vec3(0.1, 0.2, 0.3));
  EXPECT_LT((level - Vec3(0.1, 0.2, 0.3)).norm(), kExactCase);
  // Banked 90 deg right: body q (pitch rate) turns the heading to the right.
  const Vec3 banked = EulerRatesFromBodyRates(Euler(90, 0, 0), Vec3(0, 0.2, 0));
  EXPECT_LT((banked - Vec3(0, 0, 0.2)).norm(), kExactCase);
}

// --- Wind axes ------------------------------------------------------------------------

TEST(Rotation, BodyFromWindGivesAlphaAndBetaOfTheVelocity) {
  std::mt19937_64 rng(kSeed);
  // alpha = atan2(w, u) needs u > 0, so |alpha| < 90 deg; likewise |beta| < 90 deg.
  std::uniform_real_distribution<double> angle(-85.0 * kPi / 180.0, 85.0 * kPi / 180.0);
  std::uniform_real_distribution<double> speed(1.0, 700.0);
  for (int i = 0; i < kAttitudeCount; ++i) {
    const double alpha = angle(rng), beta = angle(rng), airspeed = speed(rng);
    const Mat3 r = BodyFromWind(alpha, beta);
    const Vec3 v_body = r * Vec3(airspeed, 0, 0);
    // atan2 is well conditioned; asin near +-85 deg amplifies rounding by 1/cos <= 12.
    EXPECT_NEAR(std::atan2(v_body.z(), v_body.x()), alpha, 1e-14);
    EXPECT_NEAR(std::asin(v_body.y() / airspeed), beta, 1e-13);
    EXPECT_NEAR(v_body.norm(), airspeed, 1e-15 * airspeed);
    // A proper rotation, equal to body_from_stability * stability_from_wind =
    // Ry(-alpha) Rz(beta); the wind z axis stays in the body's plane of symmetry.
    EXPECT_LT(MaxAbsDifference(r.transpose() * r, Mat3::Identity()), 1e-15);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
    const Mat3 composed =
        (Eigen::AngleAxisd(-alpha, Vec3::UnitY()) * Eigen::AngleAxisd(beta, Vec3::UnitZ()))
            .toRotationMatrix();
    EXPECT_LT(MaxAbsDifference(r, composed), 1e-15);
    EXPECT_EQ((r * Vec3::UnitZ()).y(), 0.0);
  }
}

}  // namespace
}  // namespace sortie::math

// Pins the rotation conventions of common/rotation.h: Hamilton quaternions,
// scalar first, q_AB maps B-frame components to A-frame components, and the
// kinematics dq_NB/dt = 1/2 q_NB (x) [0, omega_BN_B] (thesis Eq. 3.41).
//
// Everything here is exact algebra evaluated in double precision, so the
// tolerance is a few ulps of O(1) quantities: kRoundoff = 1e-14 (~45 eps)
// leaves room for the dozen or so multiply-adds in each product. A wrong sign
// or a transposed convention shows up as an O(1) error.
#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.h"
#include "common/rotation.h"

namespace rvd {
namespace {

constexpr double kRoundoff = 1e-14;

Quat random_quat(Rng& rng) {
  // A normalised 4D Gaussian is uniform on the rotation group.
  Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

Vec3 random_vec(Rng& rng) {
  return Vec3(rng.normal(), rng.normal(), rng.normal());
}

// Hamilton product written out by hand, independent of Eigen's operator*.
Vec4 hamilton(const Vec4& a, const Vec4& b) {
  return Vec4(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

TEST(RotationTest, ScalarFirstComponents) {
  const Quat q = quat_from_wxyz(0.1, 0.2, 0.3, 0.4);
  EXPECT_EQ(q.w(), 0.1);
  EXPECT_EQ(q.x(), 0.2);
  EXPECT_EQ(q.y(), 0.3);
  EXPECT_EQ(q.z(), 0.4);
  EXPECT_EQ(quat_to_wxyz(q), Vec4(0.1, 0.2, 0.3, 0.4));
}

TEST(RotationTest, QuatABRotatesBToA) {
  // Frame B is frame A turned by +90 deg about the common z axis, so B's x
  // axis is A's y axis and B's y axis is A's -x axis.
  const Quat q_AB = quat_from_wxyz(std::cos(kPi / 4), 0.0, 0.0, std::sin(kPi / 4));
  EXPECT_LT((q_AB * Vec3::UnitX() - Vec3::UnitY()).norm(), kRoundoff);
  EXPECT_LT((q_AB * Vec3::UnitY() + Vec3::UnitX()).norm(), kRoundoff);
  EXPECT_LT((dcm_from_quat(q_AB) * Vec3::UnitX() - Vec3::UnitY()).norm(), kRoundoff);
  // Components of a fixed A vector seen from B: the inverse map.
  EXPECT_LT((q_AB.conjugate() * Vec3::UnitY() - Vec3::UnitX()).norm(), kRoundoff);
}

TEST(RotationTest, DcmMatchesQuaternionRotation) {
  Rng rng(1, "rotation.dcm");
  for (int i = 0; i < 100; ++i) {
    const Quat q = random_quat(rng);
    const Vec3 v = random_vec(rng);
    EXPECT_LT((dcm_from_quat(q) * v - q * v).norm(), kRoundoff * v.norm());
    // q and -q are the same rotation.
    const Quat neg(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT((dcm_from_quat(neg) - dcm_from_quat(q)).norm(), kRoundoff);
    // dcm_from_quat normalises: a scaled quaternion gives the same matrix.
    const Quat scaled(3.0 * q.w(), 3.0 * q.x(), 3.0 * q.y(), 3.0 * q.z());
    EXPECT_LT((dcm_from_quat(scaled) - dcm_from_quat(q)).norm(), kRoundoff);
  }
}

TEST(RotationTest, CompositionIsLeftToRightAlongFrameChain) {
  // q_AC = q_AB q_BC: map C -> B first, then B -> A.
  Rng rng(2, "rotation.compose");
  for (int i = 0; i < 100; ++i) {
    const Quat q_AB = random_quat(rng);
    const Quat q_BC = random_quat(rng);
    const Vec3 v_C = random_vec(rng);
    const Quat q_AC = q_AB * q_BC;
    EXPECT_LT((q_AC * v_C - q_AB * (q_BC * v_C)).norm(), kRoundoff * v_C.norm());
    EXPECT_LT((dcm_from_quat(q_AC) - dcm_from_quat(q_AB) * dcm_from_quat(q_BC)).norm(), kRoundoff);
    // Eigen's product is the Hamilton product (not the JPL one).
    EXPECT_LT((quat_to_wxyz(q_AC) - hamilton(quat_to_wxyz(q_AB), quat_to_wxyz(q_BC))).norm(),
              kRoundoff);
  }
}

TEST(RotationTest, ElementaryRotationsArePassive) {
  // dcm_axis_k(a) maps components in the original frame A into the frame B
  // rotated by +a about k: it is dcm_BA = dcm_AB^T with q_AB the +a rotation.
  const double angles[] = {0.0, 0.3, -1.2, 2.5, kPi, -3.0};
  for (double a : angles) {
    const Mat3 rx = Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
    const Mat3 ry = Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
    const Mat3 rz = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    EXPECT_LT((dcm_axis_x(a) - rx.transpose()).norm(), kRoundoff) << a;
    EXPECT_LT((dcm_axis_y(a) - ry.transpose()).norm(), kRoundoff) << a;
    EXPECT_LT((dcm_axis_z(a) - rz.transpose()).norm(), kRoundoff) << a;
  }
  // Concrete case: after turning the frame +90 deg about z, A's y axis is the
  // new x axis.
  EXPECT_LT((dcm_axis_z(kPi / 2) * Vec3::UnitY() - Vec3::UnitX()).norm(), kRoundoff);
  // The y case is the one the thesis misprints (docs/thesis-corrections.md, Eq. 3.23-3.24).
  Mat3 pitch;
  const double c = std::cos(0.4), s = std::sin(0.4);
  pitch << c, 0, -s, 0, 1, 0, s, 0, c;
  EXPECT_LT((dcm_axis_y(0.4) - pitch).norm(), kRoundoff);
}

TEST(RotationTest, SkewIsCrossProduct) {
  Rng rng(3, "rotation.skew");
  for (int i = 0; i < 20; ++i) {
    const Vec3 a = random_vec(rng), b = random_vec(rng);
    EXPECT_LT((skew(a) * b - a.cross(b)).norm(), kRoundoff * a.norm() * b.norm());
  }
}

TEST(RotationTest, QuatRateIsHalfQTimesPureOmega) {
  Rng rng(4, "rotation.rate");
  for (int i = 0; i < 100; ++i) {
    const Vec4 q = quat_to_wxyz(random_quat(rng));
    const Vec3 w = random_vec(rng);
    const Vec4 expected = 0.5 * hamilton(q, Vec4(0.0, w.x(), w.y(), w.z()));
    EXPECT_LT((quat_rate_wxyz(q, w) - expected).norm(), kRoundoff * w.norm());
  }
}

TEST(RotationTest, QuatRateMatchesThesisEq341MatrixForm) {
  // Eq. 3.41: q' = 1/2 Omega(w) q with Omega as printed in the thesis.
  Rng rng(5, "rotation.eq341");
  for (int i = 0; i < 100; ++i) {
    const Vec4 q = quat_to_wxyz(random_quat(rng));
    const Vec3 w = random_vec(rng);
    Eigen::Matrix4d omega;
    omega << 0, -w.x(), -w.y(), -w.z(),  //
        w.x(), 0, w.z(), -w.y(),         //
        w.y(), -w.z(), 0, w.x(),         //
        w.z(), w.y(), -w.x(), 0;
    EXPECT_LT((quat_rate_wxyz(q, w) - 0.5 * omega * q).norm(), kRoundoff * w.norm());
  }
}

TEST(RotationTest, QuatRateOmegaIsBodyRateInBodyFrame) {
  // Physical meaning of the kinematics: a body-fixed vector p_B seen in N
  // moves as d(p_N)/dt = omega_N x p_N with omega_N = q_NB omega_B. Compare a
  // central difference of R(q(t)) p_B, with q(t) = q0 + t q', against that.
  // Central difference error is O(h^2 |q''|) ~ 1e-10 for h = 1e-5 and O(1)
  // rates, plus roundoff eps/h ~ 1e-11: tolerance 1e-8.
  Rng rng(6, "rotation.body_rate");
  const double h = 1e-5;
  for (int i = 0; i < 20; ++i) {
    const Vec4 q0 = quat_to_wxyz(random_quat(rng));
    const Vec3 w_B = random_vec(rng);
    const Vec3 p_B = random_vec(rng);
    const Vec4 qd = quat_rate_wxyz(q0, w_B);
    auto rot = [&](double t) {
      const Vec4 q = q0 + t * qd;
      return Vec3(dcm_from_quat(quat_from_wxyz(q[0], q[1], q[2], q[3])) * p_B);
    };
    const Vec3 numeric = (rot(h) - rot(-h)) / (2 * h);
    const Quat q_NB = quat_from_wxyz(q0[0], q0[1], q0[2], q0[3]);
    const Vec3 expected = (q_NB * w_B).cross(q_NB * p_B);
    EXPECT_LT((numeric - expected).norm(), 1e-8 * w_B.norm() * p_B.norm());
  }
}

TEST(RotationTest, RotationVectorOfAxisAngle) {
  Rng rng(7, "rotation.rotvec");
  for (int i = 0; i < 100; ++i) {
    const Vec3 axis = random_vec(rng).normalized();
    const double angle = rng.uniform(0.0, kPi);
    const Quat q(Eigen::AngleAxisd(angle, axis));
    EXPECT_LT((rotation_vector(q) - angle * axis).norm(), kRoundoff);
    EXPECT_NEAR(rotation_angle(q), angle, kRoundoff);
    // -q is the same rotation: same rotation vector.
    const Quat neg(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT((rotation_vector(neg) - angle * axis).norm(), kRoundoff);
  }
}

TEST(RotationTest, RotationVectorTakesShortWay) {
  // +270 deg about z is -90 deg about z.
  const Quat q(Eigen::AngleAxisd(1.5 * kPi, Vec3::UnitZ()));
  EXPECT_LT((rotation_vector(q) - Vec3(0, 0, -kPi / 2)).norm(), kRoundoff);
  EXPECT_NEAR(rotation_angle(q), kPi / 2, kRoundoff);
  // Exactly a half turn: angle pi.
  EXPECT_NEAR(rotation_angle(quat_from_wxyz(0, 1, 0, 0)), kPi, kRoundoff);
  // Unnormalised input is accepted.
  const Quat big(2.0 * q.w(), 2.0 * q.x(), 2.0 * q.y(), 2.0 * q.z());
  EXPECT_LT((rotation_vector(big) - Vec3(0, 0, -kPi / 2)).norm(), kRoundoff);
}

TEST(RotationTest, RotationVectorSmallAngles) {
  // The small-angle branch must stay accurate relative to the angle itself.
  for (double angle : {1e-6, 1e-9, 1e-13, 1e-15}) {
    const Vec3 axis = Vec3(1, -2, 0.5).normalized();
    const Quat q(Eigen::AngleAxisd(angle, axis));
    EXPECT_LT((rotation_vector(q) - angle * axis).norm(), 1e-12 * angle) << angle;
  }
  EXPECT_EQ(rotation_vector(Quat::Identity()), Vec3::Zero());
}

TEST(RotationTest, RotationAngleRange) {
  Rng rng(8, "rotation.range");
  for (int i = 0; i < 10000; ++i) {
    const Quat q = random_quat(rng);
    const double a = rotation_angle(q);
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, kPi);
    // The rotation vector rebuilds the rotation.
    const Vec3 rv = rotation_vector(q);
    const Quat back =
        rv.norm() > 0 ? Quat(Eigen::AngleAxisd(rv.norm(), rv.normalized())) : Quat::Identity();
    EXPECT_LT((dcm_from_quat(back) - dcm_from_quat(q)).norm(), kRoundoff);
  }
}

}  // namespace
}  // namespace rvd

// Relative EKF (gnc/nav/relative.h): the range/azimuth/elevation convention,
// the measurement Jacobians against finite differences, propagation and
// process noise against integration, sequential fusion against the batch
// solution, convergence, outlier gating, and NEES / NIS over seeded Monte
// Carlo runs against a truth simulated here (CW motion with white
// acceleration, two sensors with range/bearing noise, attitude errors).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/cw.h"
#include "common/rng.h"
#include "common/rotation.h"
#include "gnc/nav/attitude.h"
#include "gnc/nav/kalman.h"
#include "gnc/nav/relative.h"
#include "support/test_support.h"

namespace rvd {
namespace {

const double kW = test::kW_exact;  // sqrt(kMu / 6871 km^3)

Vec3 normal3(Rng& rng) {
  return Vec3(rng.normal(), rng.normal(), rng.normal());
}
Quat random_rotation(Rng& rng, double scale) {
  return quat_from_rotation_vector(scale * normal3(rng));
}

using test::state;

TEST(RelativeMeasurement, RangeAzimuthElevationConvention) {
  // Sensor and body aligned with the Hill axes (x V-bar, y H-bar, z R-bar to
  // Earth), no lever arm: the target ahead is on the boresight; to +y is
  // azimuth +90 deg; above (towards -z, away from Earth) is elevation +.
  SensorGeometry g;
  auto rae = [&](const Vec3& r_CT_H) {
    return range_azimuth_elevation(target_in_sensor(r_CT_H, g));
  };
  EXPECT_LT((rae(Vec3(-100, 0, 0)) - Vec3(100, 0, 0)).norm(), 1e-12);
  EXPECT_LT((rae(Vec3(0, -100, 0)) - Vec3(100, kPi / 2, 0)).norm(), 1e-12);
  EXPECT_LT((rae(Vec3(-100, 0, 100)) - Vec3(std::sqrt(2.0) * 100, 0, kPi / 4)).norm(), 1e-12);
  EXPECT_NEAR(std::abs(rae(Vec3(100, 0, 0))[1]), kPi, 1e-12);  // target behind
  // A sensor 1 m ahead of the CoM is 1 m closer.
  g.lever_arm_B = Vec3(1, 0, 0);
  EXPECT_NEAR(rae(Vec3(-100, 0, 0))[0], 99.0, 1e-12);
  // Body yawed by +10 deg about z_H (q_HB): the target ahead appears at
  // azimuth -10 deg. Sensor mounted with its boresight 5 deg down (towards
  // +z_B; q_SB = +5 deg about y): the target ahead appears 5 deg high.
  g = SensorGeometry{};
  g.q_HB = Quat(Eigen::AngleAxisd(10 * kDegToRad, Vec3::UnitZ()));
  EXPECT_NEAR(rae(Vec3(-100, 0, 0))[1], -10 * kDegToRad, 1e-12);
  g = SensorGeometry{};
  g.q_SB = Quat(Eigen::AngleAxisd(5 * kDegToRad, Vec3::UnitY()));  // S = B rotated about y
  EXPECT_NEAR(rae(Vec3(-100, 0, 0))[2], 5 * kDegToRad, 1e-12);
  // Inverse model.
  Rng rng(41, "rel.inverse");
  for (int k = 0; k < 10; ++k) {
    const Vec3 p = 500.0 * normal3(rng);
    const Vec3 m = range_azimuth_elevation(p);
    EXPECT_LT((sensor_vector_from_range_bearing(m[0], m[1], m[2]) - p).norm(), 1e-10);
  }
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-3.0), -3.0, 1e-15);
}

SensorGeometry random_geometry(Rng& rng) {
  SensorGeometry g;
  g.q_SB = random_rotation(rng, 0.3);
  g.lever_arm_B = Vec3(1.5, -0.4, 0.7) + 0.2 * normal3(rng);
  g.q_HB = random_rotation(rng, 0.2);
  return g;
}

TEST(RelativeMeasurement, JacobiansMatchFiniteDifferences) {
  Rng rng(42, "rel.jacobian");
  for (int k = 0; k < 50; ++k) {
    SensorGeometry g = random_geometry(rng);
    g.attitude_cov_B = Mat3::Identity();  // R_attitude = Ja Ja'
    // Target roughly ahead of the chaser, 20 m to 30 km.
    const double range = std::pow(10.0, 1.3 + 3.2 * rng.uniform());
    const Vec3 r_CT = -range * (Vec3(1, 0, 0) + 0.4 * normal3(rng)).normalized();
    const Vec6 x = state(r_CT, 0.1 * normal3(rng));
    const RangeBearingPrediction pred = predict_range_bearing(x, g);
    ASSERT_TRUE(pred.ok);
    EXPECT_LT((pred.h - range_azimuth_elevation(target_in_sensor(r_CT, g))).norm(), 1e-12 * range);
    // State Jacobian, central differences with a step of 1e-6 of the range.
    Eigen::Matrix<double, 3, 6> fd = Eigen::Matrix<double, 3, 6>::Zero();
    const double h = 1e-6 * range;
    for (int j = 0; j < 6; ++j) {
      Vec6 e = Vec6::Zero();
      e[j] = h;
      Vec3 d = predict_range_bearing(x + e, g).h - predict_range_bearing(x - e, g).h;
      d[1] = wrap_angle(d[1]);
      fd.col(j) = d / (2 * h);
    }
    for (int i = 0; i < 3; ++i)
      EXPECT_LT((pred.H.row(i) - fd.row(i)).norm(), 1e-7 * pred.H.row(i).norm())
          << "row " << i << " range " << range;
    EXPECT_EQ(pred.H.rightCols<3>(), (Eigen::Matrix3d::Zero()));
    // Attitude Jacobian: perturb q_HB by q_HB (x) dq(dtheta).
    Mat3 fa;
    for (int j = 0; j < 3; ++j) {
      SensorGeometry gp = g, gm = g;
      gp.q_HB = g.q_HB * quat_from_rotation_vector(1e-5 * Vec3::Unit(j));
      gm.q_HB = g.q_HB * quat_from_rotation_vector(-1e-5 * Vec3::Unit(j));
      Vec3 d = predict_range_bearing(x, gp).h - predict_range_bearing(x, gm).h;
      d[1] = wrap_angle(d[1]);
      fa.col(j) = d / 2e-5;
    }
    const Mat3 R_att = fa * fa.transpose();
    EXPECT_LT((pred.R_attitude - R_att).norm(), 1e-6 * R_att.norm()) << "range " << range;
  }
  // On the sensor's z axis the azimuth is undefined: refused.
  SensorGeometry g;
  EXPECT_FALSE(predict_range_bearing(state(Vec3(0, 0, 100), Vec3::Zero()), g).ok);
}

// The CW equations with a constant acceleration, written out (thesis Eq.
// 3.32-3.34 with the corrected sign on y), for RK4 truth integration.
Vec6 cw_rhs(const Vec6& s, const Vec3& a) {
  Vec6 d;
  d << s.tail<3>(), 2 * kW * s[5] + a.x(), -kW * kW * s[1] + a.y(),
      3 * kW * kW * s[2] - 2 * kW * s[3] + a.z();
  return d;
}
Vec6 rk4(const Vec6& s, const Vec3& a, double h) {
  const Vec6 k1 = cw_rhs(s, a), k2 = cw_rhs(s + 0.5 * h * k1, a), k3 = cw_rhs(s + 0.5 * h * k2, a),
             k4 = cw_rhs(s + h * k3, a);
  return s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

TEST(RelativeEkf, PropagationAndProcessNoiseMatchIntegration) {
  const Vec6 x0 = state(Vec3(-3000, 40, 500), Vec3(0.9, -0.05, 0.1));
  const Vec3 a(2e-4, -1e-5, 5e-5);
  RelativeEkf f;
  f.initialize(0.0, x0, Mat6::Identity());
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(f.propagate_to(3.0 * (k + 1), kW, a));
  Vec6 ref = x0;
  for (int k = 0; k < 30000; ++k) ref = rk4(ref, a, 0.01);
  EXPECT_LT((f.state() - ref).head<3>().norm(), 1e-8 * ref.head<3>().norm());
  EXPECT_LT((f.state() - ref).tail<3>().norm(), 1e-8 * ref.tail<3>().norm());

  // Qd against Simpson's rule on int_0^T Phi(s) G Qc G' Phi(s)' ds, T long
  // enough (300 s, w T = 0.33) for the CW coupling to matter.
  const double T = 300.0;
  const Vec3 q(1e-8, 2e-8, 4e-8);
  const int n = 600;
  Mat6 integral = Mat6::Zero();
  for (int i = 0; i <= n; ++i) {
    const double s = T * i / n;
    const Eigen::Matrix<double, 6, 3> PhiG = cw_transition(kW, s).rightCols<3>();
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    integral += weight * PhiG * q.asDiagonal() * PhiG.transpose();
  }
  integral *= T / (3.0 * n);
  const Mat6 Qd = RelativeEkf::process_noise(kW, T, q);
  EXPECT_LT((Qd - integral).norm(), 1e-9 * integral.norm());
  // A per-interval extra density adds to the configured one.
  RelativeEkfParams pa, pb;
  pa.accel_noise_psd_m2_s3 = q;
  pb.accel_noise_psd_m2_s3 = 3.0 * q;
  RelativeEkf fa(pa), fb(pb);
  fa.initialize(0.0, x0, Mat6::Identity());
  fb.initialize(0.0, x0, Mat6::Identity());
  for (int k = 1; k <= 50; ++k) {
    ASSERT_TRUE(fa.propagate_to(10.0 * k, kW, a, 2.0 * q));
    ASSERT_TRUE(fb.propagate_to(10.0 * k, kW, a));
  }
  EXPECT_LT((fa.covariance() - fb.covariance()).norm(), 1e-12 * fb.covariance().norm());
  EXPECT_FALSE(fa.propagate_to(600.0, kW, a, Vec3(-1e-9, 0, 0)));
  // Far from the orbit rate it is the double integrator's q T^3 / 3.
  EXPECT_NEAR(RelativeEkf::process_noise(kW, 1.0, q)(0, 0), q.x() / 3.0, 1e-6 * q.x());
}

// A radio finder (long range: good range, poor angles) and a lidar (good
// angles), mounted at different places on the chaser, boresights near +x_B.
struct Sensor {
  Quat q_SB;
  Vec3 lever_arm_B;
  double sigma_range, sigma_angle;
  Mat3 R() const {
    return Vec3(sigma_range * sigma_range, sigma_angle * sigma_angle, sigma_angle * sigma_angle)
        .asDiagonal();
  }
};
const Sensor kRadioFinder{Quat(Eigen::AngleAxisd(0.02, Vec3(0, 1, 1).normalized())),
                          Vec3(1.2, 0.5, -0.8), 2.0, 2e-3};
const Sensor kLidar{Quat(Eigen::AngleAxisd(-0.03, Vec3(1, 0, 1).normalized())),
                    Vec3(1.4, -0.6, 0.3), 1.0, 1e-4};

// Measurement of the true relative position by a sensor, with the chaser at
// true attitude q_HB_true and the filter's attitude estimate q_HB_est (of
// error covariance P_att, told to the filter when tell_attitude).
RangeBearingMeasurement measure(double t, const Sensor& s, const Vec3& r_CT_true,
                                const Quat& q_HB_true, const Quat& q_HB_est, const Mat3& P_att,
                                Rng& rng) {
  SensorGeometry truth;
  truth.q_SB = s.q_SB;
  truth.lever_arm_B = s.lever_arm_B;
  truth.q_HB = q_HB_true;
  const Vec3 h = range_azimuth_elevation(target_in_sensor(r_CT_true, truth));
  RangeBearingMeasurement m;
  m.valid = true;
  m.time_s = t;
  m.range_m = h[0] + s.sigma_range * rng.normal();
  m.azimuth_rad = wrap_angle(h[1] + s.sigma_angle * rng.normal());
  m.elevation_rad = h[2] + s.sigma_angle * rng.normal();
  m.R = s.R();
  m.geometry = truth;
  m.geometry.q_HB = q_HB_est;
  m.geometry.attitude_cov_B = P_att;
  return m;
}

TEST(RelativeEkf, ConvergesFromAWrongStateAndGatesAnOutlier) {
  // Drifting 5 km behind, 300 m below (x' = 3/2 w z), the filter started
  // 560 m and 0.7 m/s wrong (bearing errors of 0.1 rad) with a covariance
  // that admits it; radio finder at 1 Hz.
  const Vec6 truth0 = state(Vec3(-5000, 20, 300), Vec3(1.5 * kW * 300, 0.0, 0.0));
  Mat6 P0 = Mat6::Zero();
  P0.diagonal() << Vec3::Constant(500.0 * 500.0), Vec3::Constant(1.0);
  const Vec6 wrong = truth0 + state(Vec3(400, -300, 250), Vec3(-0.5, 0.4, 0.3));
  const Quat q_HB = Quat::Identity();
  // The plain EKF (one linearisation) ends overconfident after its first
  // update from this far off and then gates out good measurements; the
  // iterated update (the default) accepts every one of them.
  for (int iterations : {1, 5}) {
    RelativeEkfParams params;
    params.max_iterations = iterations;
    RelativeEkf plain(params);
    plain.initialize(0.0, wrong, P0);
    Rng rng(43, "rel.converge");
    Vec6 truth = truth0;
    for (int k = 1; k <= 60; ++k) {
      for (int i = 0; i < 10; ++i) truth = rk4(truth, Vec3::Zero(), 0.1);
      plain.propagate_to(k, kW);
      plain.update(measure(k, kRadioFinder, truth.head<3>(), q_HB, q_HB, Mat3::Zero(), rng));
    }
    std::printf("relative acquisition, %d pass(es): %llu of 60 good measurements gated out\n",
                iterations, static_cast<unsigned long long>(plain.outliers_rejected()));
    if (iterations == 1) {
      EXPECT_GT(plain.outliers_rejected(), 0u);
    } else {
      EXPECT_EQ(plain.outliers_rejected(), 0u);
    }
  }
  Rng rng(43, "rel.converge");
  Vec6 truth = truth0;
  RelativeEkf f;
  f.initialize(0.0, wrong, P0);
  for (int k = 1; k <= 600; ++k) {
    for (int i = 0; i < 10; ++i) truth = rk4(truth, Vec3::Zero(), 0.1);
    ASSERT_TRUE(f.propagate_to(k, kW));
    const UpdateResult r =
        f.update(measure(k, kRadioFinder, truth.head<3>(), q_HB, q_HB, Mat3::Zero(), rng));
    ASSERT_TRUE(r.applied()) << k << " nis " << r.nis;
  }
  const Vec6 e = truth - f.state();
  const Vec6 sigma = f.covariance().diagonal().cwiseSqrt();
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(e[i]), 3.0 * sigma[i]) << i;
  EXPECT_LT(sigma.head<3>().maxCoeff(), 5.0);   // m, from 500 m
  EXPECT_LT(sigma.tail<3>().maxCoeff(), 0.02);  // m/s, from 1 m/s
  std::printf("relative converge: |dr| %.2f m (sigma max %.2f), |dv| %.4f m/s (sigma max %.4f)\n",
              e.head<3>().norm(), sigma.head<3>().maxCoeff(), e.tail<3>().norm(),
              sigma.tail<3>().maxCoeff());

  // A range outlier of 100 m (50 sigma of the radio finder): rejected, counted.
  RangeBearingMeasurement bad =
      measure(600.0, kRadioFinder, truth.head<3>(), q_HB, q_HB, Mat3::Zero(), rng);
  bad.range_m += 100.0;
  const Vec6 before = f.state();
  const Mat6 P_before = f.covariance();
  const UpdateResult r = f.update(bad);
  EXPECT_EQ(r.status, UpdateStatus::kRejectedGate);
  EXPECT_GT(r.nis, 1000.0);
  EXPECT_EQ(f.outliers_rejected(), 1u);
  EXPECT_EQ(f.state(), before);
  EXPECT_EQ(f.covariance(), P_before);
  RangeBearingMeasurement invalid = bad;
  invalid.valid = false;
  EXPECT_EQ(f.update(invalid).status, UpdateStatus::kInvalid);
  EXPECT_TRUE(f.update(measure(600.0, kRadioFinder, truth.head<3>(), q_HB, q_HB, Mat3::Zero(), rng))
                  .applied());
}

TEST(RelativeEkf, AzimuthInnovationIsWrapped) {
  // A sensor looking backwards (-x_B): the target behind the chaser sits at
  // azimuth ~ +-pi; a measurement of -pi + 1e-4 against a prediction of
  // pi - 1e-4 is a 2e-4 rad innovation, not 2 pi.
  Rng rng(44, "rel.wrap");
  SensorGeometry g;
  g.q_SB = Quat(Eigen::AngleAxisd(1e-4, Vec3::UnitZ()));
  RelativeEkf f;
  Mat6 P0 = Mat6::Identity();
  f.initialize(0.0, state(Vec3(1000, 0, 0), Vec3::Zero()), P0);
  const RangeBearingPrediction pred = predict_range_bearing(f.state(), g);
  ASSERT_NEAR(std::abs(pred.h[1]), kPi - 1e-4, 1e-9);
  RangeBearingMeasurement m;
  m.valid = true;
  m.geometry = g;
  m.R = Vec3(1.0, 1e-6, 1e-6).asDiagonal();
  m.range_m = pred.h[0];
  m.azimuth_rad = -pred.h[1];  // mirrored across the cut: 2e-4 rad away
  m.elevation_rad = pred.h[2];
  const UpdateResult r = f.update(m);
  EXPECT_TRUE(r.applied());
  EXPECT_LT(r.nis, 10.0);  // (2e-4)^2 / (1e-6 + ~1e-6): a few, not (2 pi)^2 / 2e-6
}

TEST(RelativeEkf, DelayedMeasurementEqualsTheUpdateAtItsTime) {
  // Without process noise the CW filter is linear in the state: updating at
  // the measurement time and propagating on (with the commanded
  // acceleration) is the same as mapping a late measurement back through
  // Phi(-d). Both kinds of measurement, 0.3 s late.
  RelativeEkfParams params;
  params.accel_noise_psd_m2_s3.setZero();
  params.gate_probability = 1.0;  // made-up measurements
  Mat6 P0 = Mat6::Zero();
  P0.diagonal() << 400, 900, 100, 0.01, 0.04, 0.01;
  P0(0, 5) = P0(5, 0) = 0.3;
  const Vec6 x0 = state(Vec3(-1200, 30, 80), Vec3(0.2, -0.01, 0.05));
  const Vec3 accel(2e-4, 1e-5, -3e-5);
  Rng rng(48, "rel.delay");
  const Quat q_HB = random_rotation(rng, 0.1);
  RangeBearingMeasurement rb =
      measure(20.0, kLidar, Vec3(-1190, 25, 90), q_HB, q_HB, Mat3::Zero(), rng);
  RelativePositionMeasurement pos;
  pos.valid = true;
  pos.time_s = 20.0;
  pos.geometry = random_geometry(rng);
  pos.R_S = Vec3(4.0, 9.0, 1.0).asDiagonal();
  pos.p_S = target_in_sensor(Vec3(-1195, 32, 85), pos.geometry);
  RelativeEkf on_time(params), late(params);
  on_time.initialize(19.0, x0, P0);
  late.initialize(19.0, x0, P0);
  ASSERT_TRUE(on_time.propagate_to(20.0, kW, accel));
  ASSERT_TRUE(on_time.update(rb).applied());
  ASSERT_TRUE(on_time.update_position(pos).applied());
  ASSERT_TRUE(on_time.propagate_to(20.3, kW, accel));
  ASSERT_TRUE(late.propagate_to(20.3, kW, accel));
  ASSERT_TRUE(late.update(rb).applied());
  ASSERT_TRUE(late.update_position(pos).applied());
  EXPECT_LT((late.state() - on_time.state()).head<3>().norm(), 1e-9);
  EXPECT_LT((late.state() - on_time.state()).tail<3>().norm(), 1e-12);
  EXPECT_LT((late.covariance() - on_time.covariance()).norm(), 1e-10 * on_time.covariance().norm());
  // Outside the window, or from the future: refused.
  rb.time_s = 19.2;  // 1.1 s old
  EXPECT_EQ(late.update(rb).status, UpdateStatus::kRejectedTime);
  rb.time_s = 20.4;
  EXPECT_EQ(late.update(rb).status, UpdateStatus::kRejectedTime);
  EXPECT_FALSE(late.propagate_to(20.0, kW));
}

TEST(RelativeEkf, SequentialPositionUpdatesEqualTheBatchSolution) {
  // Position measurements are linear in the state: fusing two sensors one
  // after the other must give the stacked information-form solution.
  Rng rng(45, "rel.sequential");
  Mat6 P0 = Mat6::Zero();
  P0.diagonal() << 100, 200, 50, 0.01, 0.02, 0.01;
  P0(0, 3) = P0(3, 0) = 0.5;
  const Vec6 x0 = state(Vec3(-80, 3, 6), Vec3(0.1, 0, -0.02));
  RelativeEkf f;
  f.initialize(0.0, x0, P0);
  Mat6 info = P0.inverse();
  Vec6 info_vec = info * x0;
  for (int s = 0; s < 2; ++s) {
    RelativePositionMeasurement m;
    m.valid = true;
    m.geometry = random_geometry(rng);
    m.R_S = Vec3(0.04, 0.09, 0.25).asDiagonal();
    m.p_S = target_in_sensor(Vec3(-78, 4, 5), m.geometry) + 0.1 * normal3(rng);
    ASSERT_TRUE(f.update_position(m).applied());
    // p_S = -dcm_SB dcm_BH r - dcm_SB arm: linear, H = [-dcm_SB dcm_BH, 0].
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.leftCols<3>() = -dcm_from_quat(m.geometry.q_SB) * dcm_from_quat(m.geometry.q_HB).transpose();
    const Vec3 offset = -dcm_from_quat(m.geometry.q_SB) * m.geometry.lever_arm_B;
    info += H.transpose() * m.R_S.inverse() * H;
    info_vec += H.transpose() * m.R_S.inverse() * (m.p_S - offset);
  }
  const Mat6 P_batch = info.inverse();
  const Vec6 x_batch = P_batch * info_vec;
  EXPECT_LT((f.state() - x_batch).norm(), 1e-10 * x_batch.norm());
  EXPECT_LT((f.covariance() - P_batch).norm(), 1e-10 * P_batch.norm());
  EXPECT_EQ(f.updates_applied(), 2u);
}

TEST(RelativeEkf, InitialisesFromOneMeasurementAndPassesTheCameraAttitudeThrough) {
  Rng rng(46, "rel.init");
  const Vec3 r_CT(-1500, 30, 120);
  const Quat q_HB = random_rotation(rng, 0.05);
  RangeBearingMeasurement m = measure(7.0, kLidar, r_CT, q_HB, q_HB, Mat3::Zero(), rng);
  RelativeEkf f;
  ASSERT_TRUE(f.initialize_from(m, Vec3(0.2, 0, 0), 0.01 * Mat3::Identity()));
  // The initial state reproduces the measurement, and the position
  // covariance maps back to exactly R through the measurement Jacobian.
  const RangeBearingPrediction pred = predict_range_bearing(f.state(), m.geometry);
  EXPECT_NEAR(pred.h[0], m.range_m, 1e-9);
  EXPECT_NEAR(pred.h[1], m.azimuth_rad, 1e-12);
  EXPECT_NEAR(pred.h[2], m.elevation_rad, 1e-12);
  const Mat3 Hr = pred.H.leftCols<3>();
  const Mat3 back = Hr * f.covariance().topLeftCorner<3, 3>() * Hr.transpose();
  EXPECT_LT((back - m.R).norm(), 1e-9 * m.R.norm());
  EXPECT_LT((f.r_CT_H() - r_CT).norm(), 5.0);  // lidar noise: 1 m and 1e-4 rad at 1.5 km
  EXPECT_EQ(f.time_s(), 7.0);

  // Camera: target attitude in body = mounting^-1 (x) measured attitude in
  // the sensor frame; check on a vector.
  const Quat q_SB = random_rotation(rng, 1.0), q_ST = random_rotation(rng, 1.0);
  const RelativeAttitude a = camera_relative_attitude(true, 12.5, q_ST, q_SB);
  ASSERT_TRUE(a.valid);
  const Vec3 v_T(0.3, -1.2, 0.8);
  EXPECT_LT((a.q_BT * v_T - q_SB.conjugate() * (q_ST * v_T)).norm(), 1e-14);
  EXPECT_EQ(a.time_s, 12.5);
  EXPECT_FALSE(camera_relative_attitude(false, 0.0, q_ST, q_SB).valid);
  // From the camera message's angles, read from dcm_ST as sim/sensors/camera.h
  // documents (yaw = atan2(D12, D11), pitch = asin(-D13), roll = atan2(D23, D33)).
  const Mat3 D = dcm_from_quat(q_ST);
  const RelativeAttitude e =
      camera_relative_attitude_321(true, 3.0, std::atan2(D(1, 2), D(2, 2)), std::asin(-D(0, 2)),
                                   std::atan2(D(0, 1), D(0, 0)), q_SB);
  ASSERT_TRUE(e.valid);
  EXPECT_LT(rotation_angle(e.q_BT.conjugate() * a.q_BT), 1e-12);
  // A target yawed by +0.1 rad about the camera's z reads yaw = -0.1.
  const Quat q_ST_yawed(
      Eigen::AngleAxisd(-0.1, Vec3::UnitZ()));  // target axes seen from the camera
  const Mat3 Dy = dcm_from_quat(q_ST_yawed);
  EXPECT_NEAR(std::atan2(Dy(0, 1), Dy(0, 0)), 0.1, 1e-15);
}

// Monte Carlo: 50 runs of 600 s; CW truth with a known commanded
// acceleration and white acceleration noise of density q (realised per 0.1 s
// truth step); both sensors at 1 Hz, delivered 0.1 s after their time of
// validity, fused one after the other; the chaser's
// true attitude differs from the estimate given to the filter by a fresh
// N(0, P_att) error at each measurement; initial errors drawn from P0.
struct RelativeMonteCarlo {
  std::vector<int> checkpoints = {60, 180, 300, 420, 600};
  std::vector<double> anees;
  double anis = 0.0;
  long nis_count = 0;
};
constexpr int kRelRuns = 50;

RelativeMonteCarlo run_relative_monte_carlo(bool tell_attitude_cov) {
  const Vec3 q(1e-8, 1e-8, 1e-8);
  RelativeEkfParams params;
  params.accel_noise_psd_m2_s3 = q;
  params.gate_probability = 1.0;  // no truncation of the NIS distribution
  const double sigma_att = 1e-4;  // 20 arcsec, a star-tracker-grade attitude estimate
  const Mat3 P_att = Mat3::Identity() * sigma_att * sigma_att;
  Mat6 P0 = Mat6::Zero();
  P0.diagonal() << Vec3::Constant(400.0), Vec3::Constant(1e-3);
  const Mat6 L0 = P0.llt().matrixL();
  const Vec3 accel(3e-5, 0.0, -1e-5);
  RelativeMonteCarlo mc;
  mc.anees.assign(mc.checkpoints.size(), 0.0);
  double nis_sum = 0.0;
  Rng rng(47, "rel.monte_carlo");
  for (int run = 0; run < kRelRuns; ++run) {
    Vec6 truth = state(Vec3(-2000 + 200 * rng.normal(), 30 * rng.normal(), 200 + 50 * rng.normal()),
                       Vec3(0.3 * rng.normal(), 0.02 * rng.normal(), 0.02 * rng.normal()));
    Vec6 n0;
    for (int i = 0; i < 6; ++i) n0[i] = rng.normal();
    RelativeEkf f(params);
    f.initialize(0.0, truth - L0 * n0, P0);
    const Quat q_HB_est = random_rotation(rng, 0.05);
    std::size_t next = 0;
    for (int k = 1; k <= 600; ++k) {
      Vec6 truth_delayed = truth;  // 0.1 s before the update: the sensors' output delay
      for (int i = 0; i < 10; ++i) {
        if (i == 9) truth_delayed = truth;
        truth = rk4(truth, accel + std::sqrt(q.x() / 0.1) * normal3(rng), 0.1);
      }
      f.propagate_to(k, kW, accel);
      for (const Sensor* s : {&kRadioFinder, &kLidar}) {
        const Quat q_HB_true = q_HB_est * quat_from_rotation_vector(sigma_att * normal3(rng));
        const RangeBearingMeasurement m =
            measure(k - 0.1, *s, truth_delayed.head<3>(), q_HB_true, q_HB_est,
                    tell_attitude_cov ? P_att : Mat3::Zero(), rng);
        const UpdateResult r = f.update(m);
        EXPECT_TRUE(r.applied());
        nis_sum += r.nis;
        ++mc.nis_count;
      }
      if (next < mc.checkpoints.size() && k == mc.checkpoints[next]) {
        const Vec6 e = truth - f.state();
        mc.anees[next] += e.dot(f.covariance().ldlt().solve(e)) / kRelRuns;
        ++next;
      }
    }
  }
  mc.anis = nis_sum / mc.nis_count;
  return mc;
}

TEST(RelativeEkf, MonteCarloNeesAndNisAreConsistent) {
  // Two-sided 95 % bounds: the NEES at 5 checkpoints (Bonferroni, each at
  // 1 - 0.01), 6 x 50 dof; the NIS pooled over 50 runs x 600 s x 2 sensors,
  // 3 dof each.
  const RelativeMonteCarlo mc = run_relative_monte_carlo(true);
  const double alpha = 0.05 / mc.checkpoints.size();
  const double lo = chi_square_quantile(alpha / 2, 6 * kRelRuns) / kRelRuns;
  const double hi = chi_square_quantile(1 - alpha / 2, 6 * kRelRuns) / kRelRuns;
  for (std::size_t i = 0; i < mc.checkpoints.size(); ++i) {
    std::printf("relative ANEES at t = %3d s: %.3f  (bounds [%.3f, %.3f], 6 dof)\n",
                mc.checkpoints[i], mc.anees[i], lo, hi);
    EXPECT_GT(mc.anees[i], lo);
    EXPECT_LT(mc.anees[i], hi);
  }
  const int dof = 3 * static_cast<int>(mc.nis_count);
  const double nis_lo = chi_square_quantile(0.025, dof) / mc.nis_count;
  const double nis_hi = chi_square_quantile(0.975, dof) / mc.nis_count;
  std::printf("relative ANIS over %ld updates: %.4f  (95 %% bounds [%.4f, %.4f], 3 dof)\n",
              mc.nis_count, mc.anis, nis_lo, nis_hi);
  EXPECT_GT(mc.anis, nis_lo);
  EXPECT_LT(mc.anis, nis_hi);
}

TEST(RelativeEkf, MonteCarloDetectsAnIgnoredAttitudeError) {
  // The same runs without telling the filter the attitude uncertainty: at
  // 2 km, 20 arcsec is 0.2 m, twice the lidar's angular noise, and the
  // consistency test must fail.
  const RelativeMonteCarlo mc = run_relative_monte_carlo(false);
  const int dof = 3 * static_cast<int>(mc.nis_count);
  const double nis_hi = chi_square_quantile(0.975, dof) / mc.nis_count;
  std::printf("relative, attitude error ignored: ANIS %.3f (upper %.4f), final ANEES %.2f\n",
              mc.anis, nis_hi, mc.anees.back());
  EXPECT_GT(mc.anis, nis_hi);
}

}  // namespace
}  // namespace rvd

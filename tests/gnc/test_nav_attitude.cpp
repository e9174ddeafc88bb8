// Attitude MEKF (gnc/nav/attitude.h): kinematics, error-state transition,
// coasting covariance, convergence, quaternion sign, outlier gate, and NEES /
// NIS consistency over seeded Monte Carlo runs against a truth simulated here
// (rigid body at constant rate, gyro with angle and rate random walk, star
// tracker noise).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/rng.h"
#include "common/rotation.h"
#include "gnc/nav/attitude.h"
#include "gnc/nav/kalman.h"

namespace rvd {
namespace {

using Mat6x6 = AttitudeEkf::Mat6x6;

// Truth attitude at constant body rate: q(t) = q0 (x) exp(omega t / 2), via
// Eigen's angle-axis (independent of the filter's exponential map).
Quat truth_attitude(const Quat& q0, const Vec3& omega_B, double t) {
  const double angle = omega_B.norm() * t;
  if (angle == 0.0) return q0;
  return (q0 * Quat(Eigen::AngleAxisd(angle, omega_B.normalized()))).normalized();
}

Vec3 normal3(Rng& rng) {
  return Vec3(rng.normal(), rng.normal(), rng.normal());
}

// Error of an estimate with respect to the truth, in the filter's convention:
// q_true = q_est (x) dq(dtheta), b_true = b_est + db.
Vec6 estimation_error(const AttitudeEkf& f, const Quat& q_true, const Vec3& b_true) {
  Vec6 e;
  e << rotation_vector(f.q_NB().conjugate() * q_true), b_true - f.gyro_bias_B();
  return e;
}

TEST(AttitudeEkf, PropagationIntegratesConstantRateExactly) {
  const Quat q0 = Quat(Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()));
  const Vec3 omega(0.01, -0.03, 0.02), bias(2e-4, -1e-4, 5e-5);
  AttitudeEkf f;
  f.initialize(0.0, q0, bias, 1e-3, 1e-5);
  const double dt = 0.01;
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(f.propagate(omega + bias, dt));
  const Quat q_true = truth_attitude(q0, omega, 100.0);
  EXPECT_LT(rotation_angle(f.q_NB().conjugate() * q_true), 1e-11);
  EXPECT_LT((f.omega_BN_B() - omega).norm(), 1e-15);
}

TEST(AttitudeEkf, TransitionMatchesPerturbedPropagation) {
  // Propagate a reference and a perturbed state with the same gyro reading;
  // the error after dt must be Phi times the error before, to second order.
  // A fast rate (0.35 rad/s, dt = 1 s) exercises the closed-form terms.
  const Quat q0 = Quat(Eigen::AngleAxisd(1.1, Vec3(0.3, 0.4, -0.8).normalized()));
  const Vec3 omega_meas(0.2, -0.25, 0.12), b0(1e-3, -2e-3, 5e-4);
  const double dt = 1.0;
  const Vec3 dtheta0(2e-6, -1e-6, 3e-6), db0(-1e-7, 2e-7, 1.5e-7);
  AttitudeEkf ref, pert;
  ref.initialize(0.0, q0, b0, 1e-3, 1e-5);
  pert.initialize(0.0, q0 * quat_from_rotation_vector(dtheta0), b0 + db0, 1e-3, 1e-5);
  ref.propagate(omega_meas, dt);
  pert.propagate(omega_meas, dt);
  Vec6 e1;
  e1 << rotation_vector(ref.q_NB().conjugate() * pert.q_NB()),
      pert.gyro_bias_B() - ref.gyro_bias_B();
  Vec6 e0;
  e0 << dtheta0, db0;
  const Vec6 predicted = AttitudeEkf::transition(omega_meas - b0, dt) * e0;
  // Second-order terms are ~|e|^2 ~ 1e-11 against |e| ~ 4e-6.
  EXPECT_LT((e1 - predicted).norm(), 1e-5 * predicted.norm());
  // Both branches (series below |w| dt = 0.1, closed form above) against
  // Phi = e^(F dt) summed as a power series here in long double.
  for (double w : {0.0, 1e-7, 1e-4, 0.0999, 0.1001, 0.35, 1.5}) {
    const Vec3 omega = w * Vec3(0.48, -0.6, 0.64);
    Eigen::Matrix<long double, 6, 6> F = Eigen::Matrix<long double, 6, 6>::Zero();
    F.topLeftCorner<3, 3>() = -skew(omega).cast<long double>();
    F.topRightCorner<3, 3>() = -Eigen::Matrix<long double, 3, 3>::Identity();
    Eigen::Matrix<long double, 6, 6> term = Eigen::Matrix<long double, 6, 6>::Identity(),
                                     sum = term;
    for (int n = 1; n < 40; ++n) {
      term = term * F * (dt / n);
      sum += term;
    }
    const Mat6x6 Phi = AttitudeEkf::transition(omega, dt);
    EXPECT_LT((Phi - sum.cast<double>()).cwiseAbs().maxCoeff(), 1e-15) << "w " << w;
  }
}

TEST(AttitudeEkf, CoastingCovarianceGrowsAsTheRandomWalks) {
  // At zero rate the error model is linear and time-invariant: from P0 =
  // diag(p_a I, p_b I), after T
  //   P11 = p_a + p_b T^2 + sigma_v^2 T + sigma_u^2 T^3 / 3
  //   P12 = -p_b T - sigma_u^2 T^2 / 2,   P22 = p_b + sigma_u^2 T
  AttitudeEkfParams params;
  params.gyro_arw_rad_sqrt_s = 3e-5;
  params.gyro_rrw_rad_s_sqrt_s = 4e-7;
  AttitudeEkf f(params);
  const double p_a = 1e-8, p_b = 1e-10;
  f.initialize(0.0, Quat::Identity(), Vec3::Zero(), std::sqrt(p_a), std::sqrt(p_b));
  double previous = f.covariance()(0, 0);
  const double dt = 0.1;
  const int steps = 6000;
  for (int k = 0; k < steps; ++k) {
    f.propagate(Vec3::Zero(), dt);
    ASSERT_GT(f.covariance()(0, 0), previous);
    previous = f.covariance()(0, 0);
  }
  const double T = steps * dt, v2 = 9e-10, u2 = 1.6e-13;
  const double p11 = p_a + p_b * T * T + v2 * T + u2 * T * T * T / 3.0;
  const double p12 = -p_b * T - u2 * T * T / 2.0;
  const double p22 = p_b + u2 * T;
  const Mat6x6& P = f.covariance();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(P(i, i), p11, 1e-11 * p11);
    EXPECT_NEAR(P(i, i + 3), p12, 1e-11 * std::abs(p12));
    EXPECT_NEAR(P(i + 3, i + 3), p22, 1e-11 * p22);
  }
  EXPECT_NEAR(P(0, 1), 0.0, 1e-25);
}

// Gyro per Crassidis & Junkins §7.2: over [t_k, t_k + dt] the reading is the
// true rate plus the mean of the bias end points plus white noise of
// variance sigma_v^2 / dt + sigma_u^2 dt / 12 (the angle's exact variance
// given the end points of the bias walk).
struct Gyro {
  double sigma_v, sigma_u, dt;
  Vec3 bias;
  Vec3 read(const Vec3& omega, Rng& rng) {
    const Vec3 b_next = bias + sigma_u * std::sqrt(dt) * normal3(rng);
    const double s = std::sqrt(sigma_v * sigma_v / dt + sigma_u * sigma_u * dt / 12.0);
    const Vec3 out = omega + 0.5 * (bias + b_next) + s * normal3(rng);
    bias = b_next;
    return out;
  }
};

// Star tracker: the true attitude times a small body-frame rotation v ~ N(0, R_B).
AttitudeMeasurement star_tracker(double t, const Quat& q_true, const Mat3& R_B, Rng& rng) {
  AttitudeMeasurement m;
  m.valid = true;
  m.time_s = t;
  m.R_B = R_B;
  const Mat3 L = R_B.llt().matrixL();
  m.q_NB = q_true * quat_from_rotation_vector(L * normal3(rng));
  return m;
}

// Star tracker with 10 arcsec cross-boresight and 40 arcsec about its
// boresight, mounted with the boresight along body -y rotated by 20 deg.
Mat3 star_tracker_cov_B() {
  const double cross = 10.0 / 206264.8, about = 40.0 / 206264.8;
  const Mat3 R_S = Vec3(cross * cross, cross * cross, about * about).asDiagonal();
  const Mat3 dcm_BS = dcm_from_quat(Quat(Eigen::AngleAxisd(0.35, Vec3::UnitX())) *
                                    Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX())));
  return dcm_BS * R_S * dcm_BS.transpose();
}

TEST(AttitudeEkf, ConvergesFromALargeInitialError) {
  Rng rng(21, "att.converge");
  AttitudeEkfParams params;
  params.gyro_arw_rad_sqrt_s = 1e-5;
  params.gyro_rrw_rad_s_sqrt_s = 1e-8;
  Gyro gyro{params.gyro_arw_rad_sqrt_s, params.gyro_rrw_rad_s_sqrt_s, 0.1, Vec3(3e-4, -5e-4, 2e-4)};
  const Quat q0 = Quat(Eigen::AngleAxisd(2.0, Vec3(1, 1, 1).normalized()));
  const Vec3 omega(0.0, -1.1e-3, 0.002);
  // 10 deg and 0.06 deg/s wrong, with a covariance that admits it.
  AttitudeEkf f(params);
  f.initialize(0.0, q0 * quat_from_rotation_vector(Vec3(0.1, -0.12, 0.08)), Vec3::Zero(),
               10.0 * kDegToRad, 2e-3);
  const Mat3 R_B = star_tracker_cov_B();
  Vec6 e;
  for (int k = 1; k <= 3000; ++k) {
    f.propagate(gyro.read(omega, rng), 0.1);
    const Quat q_true = truth_attitude(q0, omega, 0.1 * k);
    if (k % 10 == 0) {
      ASSERT_TRUE(f.update(star_tracker(f.time_s(), q_true, R_B, rng)).applied()) << "k " << k;
    }
    e = estimation_error(f, q_true, gyro.bias);
  }
  // After 300 s: inside 3 sigma of a covariance that has shrunk to ~ the
  // star tracker's noise (the attitude sigma below 20 arcsec on every axis).
  const Vec6 sigma = f.covariance().diagonal().cwiseSqrt();
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(e[i]), 3.0 * sigma[i]) << i;
  EXPECT_LT(f.attitude_sigma_rad().maxCoeff(), 20.0 / 206264.8);
  EXPECT_LT(f.bias_sigma_rad_s().maxCoeff(), 1e-6);
  std::printf("converge: |dtheta| %.2e rad (sigma %.2e), |db| %.2e rad/s (sigma %.2e)\n",
              e.head<3>().norm(), f.attitude_sigma_rad().maxCoeff(), e.tail<3>().norm(),
              f.bias_sigma_rad_s().maxCoeff());
}

TEST(AttitudeEkf, QuaternionSignDoesNotMatterAndOutliersAreGated) {
  Rng rng(22, "att.sign");
  AttitudeEkf a, b;
  const Quat q0 = Quat(Eigen::AngleAxisd(-2.5, Vec3(0.2, -1, 0.3).normalized()));
  a.initialize(0.0, q0, Vec3::Zero(), 1e-3, 1e-5);
  b.initialize(0.0, q0, Vec3::Zero(), 1e-3, 1e-5);
  const Mat3 R_B = star_tracker_cov_B();
  for (int k = 0; k < 20; ++k) {
    AttitudeMeasurement m = star_tracker(k + 1.0, q0, R_B, rng);
    AttitudeMeasurement m_neg = m;
    m_neg.q_NB.coeffs() *= -1.0;  // the same rotation
    a.propagate(Vec3::Zero(), 1.0);
    b.propagate(Vec3::Zero(), 1.0);
    ASSERT_TRUE(a.update(m).applied());
    ASSERT_TRUE(b.update(m_neg).applied());
  }
  EXPECT_LT((a.q_NB().coeffs() - b.q_NB().coeffs()).norm(), 1e-14);
  EXPECT_LT((a.covariance() - b.covariance()).norm(), 1e-14 * a.covariance().norm());

  // An outlier: 0.05 deg off, ~20 sigma of the converged filter.
  const Quat q_before = a.q_NB();
  const Mat6x6 P_before = a.covariance();
  AttitudeMeasurement bad = star_tracker(a.time_s(), q0, R_B, rng);
  bad.q_NB = bad.q_NB * quat_from_rotation_vector(Vec3(0.05 * kDegToRad, 0, 0));
  const UpdateResult r = a.update(bad);
  EXPECT_EQ(r.status, UpdateStatus::kRejectedGate);
  EXPECT_GT(r.nis, chi_square_quantile(0.9999, 3));
  EXPECT_EQ(a.outliers_rejected(), 1u);
  EXPECT_EQ(a.q_NB().coeffs(), q_before.coeffs());
  EXPECT_EQ(a.covariance(), P_before);
  // Invalid measurements are ignored, good ones accepted again.
  AttitudeMeasurement invalid = star_tracker(a.time_s(), q0, R_B, rng);
  invalid.valid = false;
  EXPECT_EQ(a.update(invalid).status, UpdateStatus::kInvalid);
  EXPECT_TRUE(a.update(star_tracker(a.time_s(), q0, R_B, rng)).applied());
  EXPECT_EQ(a.updates_applied(), 21u);
}

TEST(AttitudeEkf, DelayedMeasurementEqualsTheRealTimeUpdate) {
  // Filter A takes each star-tracker measurement when it is valid; filter B
  // gets it later (0.1 s, and 0.0537 s: inside a gyro step) and replays. The
  // two must end identical, also after a second delayed measurement.
  Rng rng(24, "att.delay");
  AttitudeEkfParams params;
  params.gyro_arw_rad_sqrt_s = 3e-5;
  params.gyro_rrw_rad_s_sqrt_s = 1e-7;
  params.gate_probability = 1.0;  // measurements made up, not drawn from a truth
  AttitudeEkf a(params), b(params);
  const Quat q0 = quat_from_rotation_vector(Vec3(0.3, -1.0, 2.0));
  a.initialize(10.0, q0, Vec3(1e-4, 0, -1e-4), 1e-2, 1e-4);
  b.initialize(10.0, q0, Vec3(1e-4, 0, -1e-4), 1e-2, 1e-4);
  const Mat3 R_B = star_tracker_cov_B();
  std::vector<Vec3> gyro;
  for (int k = 0; k < 40; ++k) gyro.push_back(Vec3(0.02, -0.01, 0.03) + 1e-4 * normal3(rng));
  const Quat q_meas1 = q0 * quat_from_rotation_vector(Vec3(1e-3, 2e-3, -1e-3));
  const Quat q_meas2 = q0 * quat_from_rotation_vector(Vec3(0.02, 0.015, 0.028));
  const AttitudeMeasurement m1{true, 10.05, q_meas1, R_B};    // at a step boundary
  const AttitudeMeasurement m2{true, 10.1537, q_meas2, R_B};  // inside a step
  for (int k = 0; k < 40; ++k) {
    const double t0 = 10.0 + 0.01 * k;
    if (std::abs(t0 - m1.time_s) < 1e-9) {
      ASSERT_TRUE(a.update(m1).applied());
    }
    if (t0 < m2.time_s && m2.time_s < t0 + 0.01) {
      a.propagate(gyro[k], m2.time_s - t0);
      ASSERT_TRUE(a.update(m2).applied());
      a.propagate(gyro[k], t0 + 0.01 - m2.time_s);
    } else {
      a.propagate(gyro[k], 0.01);
    }
    b.propagate(gyro[k], 0.01);
    if (k == 14) {
      ASSERT_TRUE(b.update(m1).applied());  // at 10.15 s: 0.1 s late
    }
    if (k == 20) {
      ASSERT_TRUE(b.update(m2).applied());  // at 10.21 s
    }
  }
  EXPECT_NEAR(a.time_s(), b.time_s(), 1e-12);
  EXPECT_LT(rotation_angle(a.q_NB().conjugate() * b.q_NB()), 1e-13);
  EXPECT_LT((a.gyro_bias_B() - b.gyro_bias_B()).norm(), 1e-15);
  EXPECT_LT((a.covariance() - b.covariance()).norm(), 1e-12 * a.covariance().norm());
  EXPECT_LT((a.omega_BN_B() - b.omega_BN_B()).norm(), 1e-15);
  // Refused: older than the last applied one, older than the window, later
  // than the filter.
  AttitudeMeasurement m = m1;
  m.time_s = 10.12;
  EXPECT_EQ(b.update(m).status, UpdateStatus::kRejectedTime);
  m.time_s = b.time_s() - 0.6;
  EXPECT_EQ(b.update(m).status, UpdateStatus::kRejectedTime);
  m.time_s = b.time_s() + 0.01;
  EXPECT_EQ(b.update(m).status, UpdateStatus::kRejectedTime);
  EXPECT_EQ(b.updates_applied(), 2u);
}

// Seeded Monte Carlo: 50 runs of 600 s, gyro at 10 Hz, star tracker at
// 1 Hz delivered 0.1 s after its time of validity (applied with replay), the
// initial errors drawn from the filter's own P0, a random attitude and rate
// per run. The filter is told the star tracker's covariance times
// r_scale (1: the truth).
struct MonteCarlo {
  std::vector<int> checkpoints = {600, 1800, 3000, 4200, 6000};  // gyro steps
  std::vector<double> anees;  // NEES averaged over the runs at each checkpoint
  double anis = 0.0;          // NIS averaged over runs and updates
  long nis_count = 0;
};
constexpr int kRuns = 50;
constexpr double kDt = 0.1;

MonteCarlo run_monte_carlo(double r_scale) {
  const int steps = 6000, st_every = 10;
  AttitudeEkfParams params;
  params.gyro_arw_rad_sqrt_s = 2e-5;
  params.gyro_rrw_rad_s_sqrt_s = 2e-7;
  // No gate: it would truncate the NIS distribution (and reject 1e-4 of the
  // 30 000 good measurements, three by chance).
  params.gate_probability = 1.0;
  const double sigma_att0 = 0.5 * kDegToRad, sigma_b0 = 1e-4;
  const Mat3 R_B = star_tracker_cov_B();
  MonteCarlo mc;
  mc.anees.assign(mc.checkpoints.size(), 0.0);
  double nis_sum = 0.0;
  Rng rng(23, "att.monte_carlo");
  for (int run = 0; run < kRuns; ++run) {
    const Quat q0 = quat_from_rotation_vector(2.0 * normal3(rng));
    const Vec3 omega = 0.01 * normal3(rng);
    Gyro gyro{params.gyro_arw_rad_sqrt_s, params.gyro_rrw_rad_s_sqrt_s, kDt,
              sigma_b0 * normal3(rng)};
    AttitudeEkf f(params);
    // Estimate = truth (x) dq(-e): the truth is then the estimate (x) dq(e)
    // with e ~ N(0, P0).
    f.initialize(0.0, q0 * quat_from_rotation_vector(-sigma_att0 * normal3(rng)), Vec3::Zero(),
                 sigma_att0, sigma_b0);
    std::size_t next = 0;
    for (int k = 1; k <= steps; ++k) {
      f.propagate(gyro.read(omega, rng), kDt);
      const Quat q_true = truth_attitude(q0, omega, kDt * k);
      if (k % st_every == 0) {
        // Taken one gyro step (0.1 s, the star tracker's output delay) ago.
        const double t_meas = kDt * (k - 1);
        AttitudeMeasurement m = star_tracker(t_meas, truth_attitude(q0, omega, t_meas), R_B, rng);
        m.R_B *= r_scale;
        const UpdateResult r = f.update(m);
        EXPECT_TRUE(r.applied()) << "run " << run << " k " << k << " nis " << r.nis;
        nis_sum += r.nis;
        ++mc.nis_count;
      }
      if (next < mc.checkpoints.size() && k == mc.checkpoints[next]) {
        const Vec6 e = estimation_error(f, q_true, gyro.bias);
        mc.anees[next] += e.dot(f.covariance().ldlt().solve(e)) / kRuns;
        ++next;
      }
    }
  }
  mc.anis = nis_sum / mc.nis_count;
  return mc;
}

TEST(AttitudeEkf, MonteCarloNeesAndNisAreConsistent) {
  // For a consistent filter the NEES at a given time, summed over the runs,
  // is chi-square with 6 x 50 dof; the NIS summed over the runs and all
  // update epochs is chi-square with 3 x 50 x 600 dof (the innovations of a
  // consistent filter are white). Two-sided 95 % bounds; for the NEES at 5
  // checkpoints each is at 1 - 0.05 / 5 (Bonferroni) so that the NEES test
  // as a whole has 95 % confidence.
  const MonteCarlo mc = run_monte_carlo(1.0);
  const double alpha = 0.05 / mc.checkpoints.size();
  const double lo = chi_square_quantile(alpha / 2, 6 * kRuns) / kRuns;
  const double hi = chi_square_quantile(1 - alpha / 2, 6 * kRuns) / kRuns;
  for (std::size_t i = 0; i < mc.checkpoints.size(); ++i) {
    std::printf("attitude ANEES at t = %5.0f s: %.3f  (bounds [%.3f, %.3f], 6 dof)\n",
                mc.checkpoints[i] * kDt, mc.anees[i], lo, hi);
    EXPECT_GT(mc.anees[i], lo);
    EXPECT_LT(mc.anees[i], hi);
  }
  const int nis_dof = 3 * static_cast<int>(mc.nis_count);
  const double nis_lo = chi_square_quantile(0.025, nis_dof) / mc.nis_count;
  const double nis_hi = chi_square_quantile(0.975, nis_dof) / mc.nis_count;
  std::printf("attitude ANIS over %ld updates: %.4f  (95 %% bounds [%.4f, %.4f], 3 dof)\n",
              mc.nis_count, mc.anis, nis_lo, nis_hi);
  EXPECT_GT(mc.anis, nis_lo);
  EXPECT_LT(mc.anis, nis_hi);
}

TEST(AttitudeEkf, MonteCarloDetectsAnOverconfidentStarTracker) {
  // The same runs with the filter told half the star tracker's noise sigma:
  // the test above must then fail (its power, not only its size).
  const MonteCarlo mc = run_monte_carlo(0.25);
  const int nis_dof = 3 * static_cast<int>(mc.nis_count);
  const double nis_hi = chi_square_quantile(0.975, nis_dof) / mc.nis_count;
  const double hi = chi_square_quantile(1 - 0.005, 6 * kRuns) / kRuns;
  std::printf("overconfident: ANIS %.3f (upper bound %.4f), final ANEES %.2f (upper %.3f)\n",
              mc.anis, nis_hi, mc.anees.back(), hi);
  EXPECT_GT(mc.anis, nis_hi);
  EXPECT_GT(mc.anees.back(), hi);
}

}  // namespace
}  // namespace rvd

// PD tracking of the leg's reference (gnc/guidance/pd_tracking.h): the error
// flown on the CW model follows the closed-loop CW error dynamics
// e' = (A - B K) e, K = [omega_n^2 I, 2 zeta omega_n I].
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "common/cw.h"
#include "common/error.h"
#include "gnc/guidance/lqr.h"
#include "gnc/guidance/pd_tracking.h"
#include "support/test_support.h"

namespace rvd {
namespace {

using test::kW;
using test::state;
const double kT = 2.0 * kPi / kW;

using CMat6 = Eigen::Matrix<std::complex<double>, 6, 6>;

// A - B K of the CW model with the PD gains.
Mat6 closed_loop(double w, const PdTrackingParams& p) {
  Mat6 a = cw_state_matrix(w);
  a.block<3, 3>(3, 0) -= pd_tracking_kp(p) * Mat3::Identity();
  a.block<3, 3>(3, 3) -= pd_tracking_kd(p) * Mat3::Identity();
  return a;
}

// The analytic continuous response exp((A - B K) t) e0 (modal form).
struct ClosedLoop {
  Eigen::EigenSolver<Mat6> eig;
  CMat6 v, v_inv;
  explicit ClosedLoop(const Mat6& a) : eig(a) {
    v = eig.eigenvectors();
    v_inv = v.inverse();
  }
  Vec6 response(const Vec6& e0, double t) const {
    const Eigen::Matrix<std::complex<double>, 6, 1> l = (eig.eigenvalues() * t).array().exp();
    return (v * l.asDiagonal() * v_inv * e0.cast<std::complex<double>>()).real();
  }
  double slowest_decay() const { return -eig.eigenvalues().real().maxCoeff(); }
};

// A hold at rest on V-bar: the reference is the hold point, no thrust.
ReferenceLeg hold_at(const Vec3& r) {
  ReferenceLeg leg;
  leg.start = state(r, Vec3::Zero());
  return leg;
}

TEST(PdTracking, GainsAndTheCommandAboutTheReference) {
  PdTrackingParams p;
  p.natural_frequency_rad_s = 0.02;
  p.damping_ratio = 0.5;
  EXPECT_DOUBLE_EQ(pd_tracking_kp(p), 4e-4);
  EXPECT_DOUBLE_EQ(pd_tracking_kd(p), 0.02);
  const Vec6 ref = state(Vec3(-500, 0, 0), Vec3(0.1, 0, 0));
  const Vec3 a_ref(1e-4, 0, -2e-5);
  EXPECT_EQ(pd_tracking_accel(ref, ref, a_ref, p), a_ref);  // on the reference: the feed-forward
  const Vec6 x = ref + state(Vec3(1, -2, 3), Vec3(0.01, 0, -0.02));
  const Vec3 a = pd_tracking_accel(x, ref, a_ref, p);
  EXPECT_NEAR(a.x(), 1e-4 - 4e-4 * 1 - 0.02 * 0.01, 1e-15);
  EXPECT_NEAR(a.y(), 0 + 4e-4 * 2, 1e-15);
  EXPECT_NEAR(a.z(), -2e-5 - 4e-4 * 3 + 0.02 * 0.02, 1e-15);
  p.max_accel_mps2 = 1e-4;
  EXPECT_EQ(pd_tracking_accel(x, ref, a_ref, p).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PdTracking, RefusesGainsThatAreNotPositive) {
  const ReferenceLeg leg = hold_at(Vec3(-100, 0, 0));
  PdTrackingParams p;
  p.natural_frequency_rad_s = 0.0;
  EXPECT_THROW(pd_tracking_accel(leg.start, leg, kW, 0.0, p), RuntimeError);
  p = {};
  p.damping_ratio = -1.0;
  EXPECT_THROW(pd_tracking_accel(leg.start, leg, kW, 0.0, p), RuntimeError);
}

// The in-plane polynomial p(s) (p(s) - 3 w^2) + 4 w^2 s^2 is Hurwitz iff
// Kp > 3 w^2 (for Kd > 0): just below omega_n = sqrt(3) w the radial error
// diverges, just above it every mode decays.
TEST(PdTracking, InPlaneStableIffKpAboveThreeWSquared) {
  PdTrackingParams p;
  p.damping_ratio = 0.8;
  p.natural_frequency_rad_s = 0.98 * std::sqrt(3.0) * kW;
  EXPECT_LT(ClosedLoop(closed_loop(kW, p)).slowest_decay(), 0.0);
  p.natural_frequency_rad_s = 1.02 * std::sqrt(3.0) * kW;
  EXPECT_GT(ClosedLoop(closed_loop(kW, p)).slowest_decay(), 0.0);
}

// A pure-feedback hold from an offset, flown on the CW model with the
// command held over 1 s: the error is the analytic closed-loop CW response
// exp((A - B K) t) e0 to 0.3 % of the initial offset over 1500 s (the
// sampling's half-period delay, omega_n dt / 2 = 0.5 %, is the bound), while
// the per-axis second-order response without the CW coupling is off by
// more than 5 % of it; and it settles at the closed-loop rate.
TEST(PdTracking, HoldErrorFollowsTheClosedLoopCwDynamics) {
  const PdTrackingParams p;  // omega_n = 0.01 rad/s, zeta = 0.8
  const ReferenceLeg leg = hold_at(Vec3(-100, 0, 0));
  const Vec6 e0 = state(Vec3(20, 5, -10), Vec3(0.02, -0.01, 0.01));
  const double scale = e0.head<3>().norm();
  const ClosedLoop cw(closed_loop(kW, p));
  const ClosedLoop uncoupled(closed_loop(0.0, p));  // s^2 + Kd s + Kp per axis
  double worst = 0.0, worst_uncoupled = 0.0;
  const Vec6 x0 = leg.start + e0;
  const test::CwFlight f = test::fly_cw(
      x0, 1500.0,
      [&](const Vec6& x, double t) {
        const Vec6 e = x - leg.start;
        worst = std::max(worst, (e - cw.response(e0, t)).head<3>().norm());
        worst_uncoupled =
            std::max(worst_uncoupled, (e - uncoupled.response(e0, t)).head<3>().norm());
        return pd_tracking_accel(x, leg, kW, t, p);
      },
      kW);
  EXPECT_LT(worst, 3e-3 * scale);
  EXPECT_GT(worst_uncoupled, 5e-2 * scale);
  // The slowest mode decays at 6.56e-3 1/s: -zeta omega_n = -8e-3 1/s moved
  // 18 % by the CW coupling (the uncoupled estimate would be wrong). After 6
  // of its time constants the error is below 1 % of the offset; at the end
  // (9.8 time constants) below 1e-4 of it.
  const double sigma = cw.slowest_decay();
  EXPECT_NEAR(sigma, 6.556e-3, 1e-5);
  const test::CwFlight settled = test::fly_cw(
      x0, 6.0 / sigma, [&](const Vec6& x, double t) { return pd_tracking_accel(x, leg, kW, t, p); },
      kW);
  EXPECT_LT((settled.end - leg.start).head<3>().norm(), 1e-2 * scale);
  EXPECT_LT((f.end - leg.start).head<3>().norm(), 1e-4 * scale);
  std::printf(
      "PD hold: worst |e - e_cw| %.3e m, |e - e_uncoupled| %.3e m (|e0| %.2f m), "
      "sigma %.4e 1/s, |e(6/sigma)| %.3e m, |e(1500 s)| %.3e m, dV %.4f m/s\n",
      worst, worst_uncoupled, scale, sigma, (settled.end - leg.start).head<3>().norm(),
      (f.end - leg.start).head<3>().norm(), f.dv);
}

// Out of plane the error is the damped second-order response at
// omega_y = sqrt(omega_n^2 + w^2), damping Kd / (2 omega_y), in closed form.
TEST(PdTracking, OutOfPlaneIsTheSecondOrderAtSqrtKpPlusWSquared) {
  const PdTrackingParams p;
  const ReferenceLeg leg = hold_at(Vec3(-100, 0, 0));
  const double y0 = 10.0, vy0 = -0.05;
  const double sig = 0.5 * pd_tracking_kd(p);
  const double wd = std::sqrt(pd_tracking_kp(p) + kW * kW - sig * sig);
  double worst = 0.0;
  test::fly_cw(
      state(Vec3(-100, y0, 0), Vec3(0, vy0, 0)), 1000.0,
      [&](const Vec6& x, double t) {
        const double y =
            std::exp(-sig * t) * (y0 * std::cos(wd * t) + (vy0 + sig * y0) / wd * std::sin(wd * t));
        worst = std::max(worst, std::abs(x[1] - y));
        EXPECT_NEAR(x[0], -100.0, 1e-12);  // no coupling into the plane
        EXPECT_NEAR(x[2], 0.0, 1e-12);
        return pd_tracking_accel(x, leg, kW, t, p);
      },
      kW);
  EXPECT_LT(worst, 3e-3 * y0);
}

// The thesis' radial transfer S2 -> S3 (Eq. 3.14), started 20 m and 2 cm/s
// off its reference: the feedback takes the offset out within the leg and the
// feed-forward flies the rest; the leg ends on S3 at rest.
TEST(PdTracking, OffNominalRadialTransferEndsOnItsEndPoint) {
  ReferenceLeg leg;
  leg.start = state(Vec3(-3000, 0, 0), Vec3::Zero());
  leg.gamma = Vec3(0, 0, radial_transfer_gamma_z(kW, 2500.0));
  leg.duration_s = kT;
  const Vec6 x0 = leg.start + state(Vec3(20, 0, -20), Vec3(0.02, 0, 0));
  const test::CwFlight f = test::fly_cw(
      x0, kT, [&](const Vec6& x, double t) { return pd_tracking_accel(x, leg, kW, t); }, kW);
  EXPECT_LT((f.end.head<3>() - Vec3(-500, 0, 0)).norm(), 1e-3);
  EXPECT_LT(f.end.tail<3>().norm(), 1e-5);
  std::printf("PD S2+offset -> S3: end %.3e m, %.3e m/s, dV %.4f m/s\n",
              (f.end.head<3>() - Vec3(-500, 0, 0)).norm(), f.end.tail<3>().norm(), f.dv);
}

}  // namespace
}  // namespace rvd

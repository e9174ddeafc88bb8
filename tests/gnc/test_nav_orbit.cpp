// Absolute orbit EKF (gnc/nav/orbit.h): J2 gravity against its potential and
// the secular nodal regression, Kepler, the STM, Hill-frame outputs, the
// delayed GPS update against update-then-repropagate, convergence, gating,
// and NEES / NIS over seeded Monte Carlo runs against a truth simulated here
// (two-body + J2 + white acceleration, GPS white noise, random delays).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/rng.h"
#include "common/rotation.h"
#include "gnc/nav/kalman.h"
#include "gnc/nav/orbit.h"

namespace rvd {
namespace {

const EarthGravity kEarth;

Vec3 normal3(Rng& rng) {
  return Vec3(rng.normal(), rng.normal(), rng.normal());
}

// Gravitational potential with J2 (Vallado, Fundamentals of Astrodynamics,
// §8.6): U = mu / r - mu J2 Re^2 / (2 r^3) (3 z^2 / r^2 - 1).
double potential(const Vec3& r, double j2) {
  const double rn = r.norm(), s = r.z() / rn;
  return kEarth.mu_m3_s2 / rn - kEarth.mu_m3_s2 * j2 * kEarth.radius_m * kEarth.radius_m /
                                    (2.0 * rn * rn * rn) * (3.0 * s * s - 1.0);
}

// The truth's gravity, the gradient of U arranged differently from the
// flight code: a = -mu r / r^3 + (mu J2 Re^2 / 2) [(15 z^2 / r^7 - 3 / r^5) r - 6 z / r^5 e_z].
Vec3 truth_gravity(const Vec3& r) {
  const double rn = r.norm(), r5 = std::pow(rn, 5), r7 = std::pow(rn, 7);
  const double c = 0.5 * kEarth.mu_m3_s2 * kEarth.j2 * kEarth.radius_m * kEarth.radius_m;
  Vec3 a = -kEarth.mu_m3_s2 / (rn * rn * rn) * r + c * (15.0 * r.z() * r.z() / r7 - 3.0 / r5) * r;
  a.z() -= c * 6.0 * r.z() / r5;
  return a;
}

// Circular-speed state at radius a on an orbit of inclination i, RAAN raan,
// argument of latitude u.
Vec6 circular_state(double a, double i, double raan, double u) {
  const Mat3 dcm_NP = (dcm_axis_x(i) * dcm_axis_z(raan)).transpose();
  const double v = std::sqrt(kEarth.mu_m3_s2 / a);
  Vec6 x;
  x << dcm_NP * Vec3(a * std::cos(u), a * std::sin(u), 0.0),
      dcm_NP * Vec3(-v * std::sin(u), v * std::cos(u), 0.0);
  return x;
}

TEST(OrbitGravity, IsTheGradientOfThePotential) {
  Rng rng(31, "orbit.gradient");
  for (int k = 0; k < 20; ++k) {
    const Vec3 r = (6.6e6 + 6e5 * rng.uniform()) * normal3(rng).normalized();
    const double h = 1.0;
    Vec3 grad, grad_j2;
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = h * Vec3::Unit(j);
      grad[j] = (potential(r + e, kEarth.j2) - potential(r - e, kEarth.j2)) / (2 * h);
      grad_j2[j] = (potential(r + e, kEarth.j2) - potential(r + e, 0.0) -
                    potential(r - e, kEarth.j2) + potential(r - e, 0.0)) /
                   (2 * h);
    }
    const Vec3 a = gravity_accel(r, kEarth);
    EXPECT_LT((a - grad).norm(), 1e-8 * a.norm());
    // The J2 part alone (~1e-2 m/s^2) to 1e-6 of itself: a sign or factor
    // error would show at once.
    EarthGravity no_j2 = kEarth;
    no_j2.j2 = 0.0;
    const Vec3 a_j2 = a - gravity_accel(r, no_j2);
    EXPECT_LT((a_j2 - grad_j2).norm(), 1e-6 * a_j2.norm());
    EXPECT_LT((truth_gravity(r) - a).norm(), 1e-14 * a.norm());
  }
}

TEST(OrbitGravity, JacobianMatchesFiniteDifferences) {
  Rng rng(32, "orbit.jacobian");
  for (int k = 0; k < 20; ++k) {
    const Vec3 r = (6.6e6 + 6e5 * rng.uniform()) * normal3(rng).normalized();
    const double h = 10.0;
    Mat3 fd;
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = h * Vec3::Unit(j);
      fd.col(j) = (gravity_accel(r + e, kEarth) - gravity_accel(r - e, kEarth)) / (2 * h);
    }
    const Mat3 G = gravity_jacobian(r, kEarth);
    EXPECT_LT((G - fd).norm(), 1e-8 * G.norm());
    // The two-body part is the corrected form (docs/thesis-corrections.md) -mu/r^3 (I - 3 r r' /
    // r^2): trace zero (Laplace), symmetric.
    EXPECT_LT(std::abs(G.trace()), 1e-12 * G.norm());
    EXPECT_LT((G - G.transpose()).norm(), 1e-15 * G.norm());
  }
}

TEST(OrbitGravity, J2AboutATiltedPoleIsTheRotatedField) {
  // With the pole turned by R (pole = R z), the field at R r is R times the
  // field at r about z, and the Jacobian R G R'.
  const Mat3 R = (Eigen::AngleAxisd(0.0025, Vec3(1, -2, 0.5).normalized())).toRotationMatrix();
  EarthGravity tilted = kEarth;
  tilted.set_pole(R * Vec3::UnitZ());
  Rng rng(33, "orbit.pole");
  for (int k = 0; k < 20; ++k) {
    const Vec3 r = (6.6e6 + 6e5 * rng.uniform()) * normal3(rng).normalized();
    const Vec3 a = gravity_accel(r, kEarth);
    EXPECT_LT((gravity_accel(R * r, tilted) - R * a).norm(), 1e-14 * a.norm());
    const Mat3 G = gravity_jacobian(r, kEarth);
    EXPECT_LT((gravity_jacobian(R * r, tilted) - R * G * R.transpose()).norm(), 1e-13 * G.norm());
  }
  // A pole along z gives back the identity frame.
  EarthGravity z = kEarth;
  z.set_pole(Vec3(0, 0, 2));
  EXPECT_LT((z.dcm_PN - Mat3::Identity()).norm(), 1e-15);
}

TEST(OrbitGravity, TwoBodyPropagationFollowsKepler) {
  // Elliptic orbit (e = 0.1) without J2 against Kepler's equation solved here.
  EarthGravity g = kEarth;
  g.j2 = 0.0;
  const double a = 7.0e6, e = 0.1, mu = g.mu_m3_s2, n = std::sqrt(mu / (a * a * a));
  auto state_at = [&](double t) {  // perifocal frame, periapsis at t = 0
    double E = n * t;
    for (int i = 0; i < 50; ++i) E -= (E - e * std::sin(E) - n * t) / (1.0 - e * std::cos(E));
    const double b = a * std::sqrt(1.0 - e * e), rdot = n * a / (1.0 - e * std::cos(E));
    Vec6 x;
    x << a * (std::cos(E) - e), b * std::sin(E), 0.0, -rdot * std::sin(E),
        rdot * std::sqrt(1.0 - e * e) * std::cos(E), 0.0;
    return x;
  };
  const double T = 2.0 * kPi / n;
  double previous_error = 0.0;
  for (double step : {10.0, 5.0}) {
    const OrbitEkf::Flow f = OrbitEkf::flow(state_at(0.0), T, Vec3::Zero(), g, step);
    const Vec6 ref = state_at(T);
    const double dr = (f.x.head<3>() - ref.head<3>()).norm();
    const double dv = (f.x.tail<3>() - ref.tail<3>()).norm();
    std::printf("Kepler after one orbit with %.0f s RK4 steps: %.2e m, %.2e m/s\n", step, dr, dv);
    // A whole orbit of coasting stays below 1 % of the GPS noise (5 m, 5 cm/s).
    EXPECT_LT(dr, 0.05);
    EXPECT_LT(dv, 5e-4);
    // Fourth order: halving the step divides the error by ~16.
    if (previous_error > 0.0) {
      EXPECT_LT(dr, previous_error / 12.0);
    }
    previous_error = dr;
  }
}

TEST(OrbitGravity, J2ConservesEnergyAndPolarMomentumAndRegressesTheNode) {
  // The J2 field is axisymmetric and static: the energy v^2/2 - U and the
  // angular momentum about the pole are integrals of the motion. The node
  // drifts at the secular rate -3/2 n J2 (Re / p)^2 cos i per unit time
  // (Vallado §9.6), measured here between ascending-node crossings.
  const double a = 6871.0e3, inc = 51.6 * kDegToRad;
  Vec6 x = circular_state(a, inc, 0.3, 0.0);
  auto energy = [](const Vec6& s) {
    return 0.5 * s.tail<3>().squaredNorm() - potential(s.head<3>(), kEarth.j2);
  };
  auto hz = [](const Vec6& s) { return s.x() * s[4] - s.y() * s[3]; };
  const double E0 = energy(x), hz0 = hz(x);
  std::vector<double> node_lon, node_t;
  double t = 0.0;
  const double step = 5.0;
  for (int k = 0; k < 6 * 5700 / 5; ++k) {
    const Vec6 next = OrbitEkf::flow(x, step, Vec3::Zero(), kEarth, step).x;
    if (x.z() < 0.0 && next.z() >= 0.0) {
      // Newton on z(t) = 0 from the step's start.
      double dt = -x.z() / x[5];
      Vec6 c = x;
      for (int it = 0; it < 4; ++it) {
        c = OrbitEkf::flow(x, dt, Vec3::Zero(), kEarth, step).x;
        dt -= c.z() / c[5];
      }
      node_lon.push_back(std::atan2(c.y(), c.x()));
      node_t.push_back(t + dt);
    }
    x = next;
    t += step;
  }
  EXPECT_LT(std::abs(energy(x) - E0), 1e-10 * std::abs(E0));
  EXPECT_LT(std::abs(hz(x) - hz0), 1e-10 * std::abs(hz0));
  ASSERT_GE(node_lon.size(), 5u);
  const double rate = (node_lon.back() - node_lon.front()) / (node_t.back() - node_t.front());
  const double n = std::sqrt(kEarth.mu_m3_s2 / (a * a * a));
  const double secular = -1.5 * n * kEarth.j2 * std::pow(kEarth.radius_m / a, 2) * std::cos(inc);
  std::printf("node regression %.4f deg/day, secular theory %.4f deg/day\n",
              rate * 86400 * kRadToDeg, secular * 86400 * kRadToDeg);
  // Osculating initial elements stand for the mean ones: O(J2) ~ 0.1 %.
  EXPECT_NEAR(rate, secular, 0.01 * std::abs(secular));
}

TEST(OrbitGravity, StateTransitionMatchesFiniteDifferences) {
  const Vec6 x0 =
      circular_state(6871.0e3, 0.9, 0.2, 1.0) + (Vec6() << 3e3, -1e3, 2e3, 2, -1, 3).finished();
  const double dt = 600.0;
  const Mat6 Phi = OrbitEkf::flow(x0, dt, Vec3(1e-3, 0, 0), kEarth, 10.0).Phi;
  Mat6 fd;
  for (int j = 0; j < 6; ++j) {
    const double h = j < 3 ? 1.0 : 1e-3;
    Vec6 e = Vec6::Zero();
    e[j] = h;
    fd.col(j) = (OrbitEkf::flow(x0 + e, dt, Vec3(1e-3, 0, 0), kEarth, 10.0).x -
                 OrbitEkf::flow(x0 - e, dt, Vec3(1e-3, 0, 0), kEarth, 10.0).x) /
                (2 * h);
  }
  for (int j = 0; j < 6; ++j)
    EXPECT_LT((Phi.col(j) - fd.col(j)).norm(), 1e-7 * fd.col(j).norm()) << "column " << j;
}

TEST(OrbitEkf, HillFrameAndOrbitRate) {
  const double a = 6871.0e3, w = std::sqrt(kEarth.mu_m3_s2 / (a * a * a));
  const Vec6 xT = circular_state(a, 51.6 * kDegToRad, 0.4, 1.2);
  const Mat3 dcm_HN = dcm_hill_from_inertial(xT.head<3>(), xT.tail<3>());
  EXPECT_LT((dcm_HN * dcm_HN.transpose() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(dcm_HN.determinant(), 1.0, 1e-15);
  EXPECT_LT((dcm_HN * xT.head<3>() - Vec3(0, 0, -a)).norm(), 1e-8);     // R-bar to Earth
  EXPECT_LT((dcm_HN * xT.tail<3>() - Vec3(w * a, 0, 0)).norm(), 1e-9);  // V-bar
  EXPECT_NEAR(orbit_rate(xT.head<3>(), xT.tail<3>()), w, 1e-15);

  // Target's Hill frame from the chaser's state and the relative state:
  // chaser 30 km behind and 3 km below on its drift orbit.
  const Vec3 r_CT_H(-30000.0, 150.0, 3000.0), v_CT_H(1.5 * w * 3000.0, 0.1, -0.2);
  const Mat3 dcm_NH = dcm_HN.transpose();
  const Vec3 omega_HN_H(0, -w, 0);
  const Vec3 r_C = xT.head<3>() + dcm_NH * r_CT_H;
  const Vec3 v_C = xT.tail<3>() + dcm_NH * (v_CT_H + omega_HN_H.cross(r_CT_H));
  const TargetHill th = target_hill_from_chaser(r_C, v_C, r_CT_H, v_CT_H);
  EXPECT_LT(rotation_angle(Quat(th.dcm_HN * dcm_NH)), 1e-10);
  EXPECT_NEAR(th.orbit_rate_rad_s, w, 1e-12 * w);
  EXPECT_LT((th.r_TN_N - xT.head<3>()).norm(), 1e-6);
  // The chaser's own LVLH is off by ~|r_CT| / r: why the helper exists.
  const double own = rotation_angle(Quat(dcm_hill_from_inertial(r_C, v_C) * dcm_NH));
  EXPECT_GT(own, 3e-3);
  std::printf("chaser LVLH vs target Hill: %.3f deg\n", own * kRadToDeg);
}

OrbitEkfParams test_params(double q) {
  OrbitEkfParams p;
  p.accel_noise_psd_m2_s3 = q;
  p.max_step_s = 10.0;
  return p;
}

Mat6 gps_cov(double sigma_r, double sigma_v) {
  Mat6 R = Mat6::Zero();
  R.diagonal() << Vec3::Constant(sigma_r * sigma_r), Vec3::Constant(sigma_v * sigma_v);
  return R;
}

TEST(OrbitEkf, DelayedUpdateEqualsUpdateThenRepropagate) {
  // Without process noise, mapping the measurement to the filter time
  // through Phi is the same estimator as stopping at the measurement time,
  // updating there and propagating on: only second-order differences remain.
  const Vec6 x0 = circular_state(6871.0e3, 0.9, 0.2, 1.0);
  Mat6 P0 = gps_cov(50.0, 0.5);
  P0(0, 4) = P0(4, 0) = 2.0;  // some correlation
  Rng rng(33, "orbit.delay");
  for (double d : {-0.7, -1.0, 0.3}) {
    OrbitEkf now(test_params(0.0)), ref(test_params(0.0));
    now.initialize(100.0, x0, P0);
    ref.initialize(100.0, x0, P0);
    GpsMeasurement m;
    m.valid = true;
    m.R = gps_cov(5.0, 0.05);
    const OrbitEkf::Flow at_meas = OrbitEkf::flow(x0, 2.0 + d, Vec3::Zero(), kEarth, 10.0);
    m.time_s = 102.0 + d;
    m.r_N = at_meas.x.head<3>() + Vec3(30, -20, 10);
    m.v_N = at_meas.x.tail<3>() + Vec3(0.1, 0.2, -0.3);
    ASSERT_TRUE(now.propagate_to(102.0));
    ASSERT_TRUE(now.update(m).applied());
    // Reference: propagate to the measurement time and update there with no
    // offset. Compared at 102 s for a delayed measurement (the reference
    // propagated on), at 102 + d for one from the future (the filter
    // propagated on).
    ASSERT_TRUE(ref.propagate_to(m.time_s));
    ASSERT_TRUE(ref.update(m).applied());
    if (d < 0) {
      ASSERT_TRUE(ref.propagate_to(102.0));
    } else {
      ASSERT_TRUE(now.propagate_to(m.time_s));
    }
    EXPECT_LT((now.r_N() - ref.r_N()).norm(), 1e-5) << d;
    EXPECT_LT((now.v_N() - ref.v_N()).norm(), 1e-8) << d;
    EXPECT_LT((now.covariance() - ref.covariance()).norm(), 1e-8 * ref.covariance().norm()) << d;
  }
  // Beyond the window the measurement is refused.
  OrbitEkf f(test_params(0.0));
  f.initialize(100.0, x0, P0);
  GpsMeasurement late;
  late.valid = true;
  late.time_s = 98.4;  // 1.6 s before the filter time
  late.r_N = x0.head<3>();
  late.v_N = x0.tail<3>();
  EXPECT_EQ(f.update(late).status, UpdateStatus::kRejectedTime);
}

// Truth orbit: RK4 of truth_gravity plus a white acceleration of density q,
// realised as a constant N(0, q / h) acceleration per truth step h.
struct TruthOrbit {
  Vec6 x;
  double q;
  Vec6 deriv(const Vec6& s, const Vec3& w) const {
    Vec6 d;
    d << s.tail<3>(), truth_gravity(s.head<3>()) + w;
    return d;
  }
  void step(double h, Rng& rng) {
    const Vec3 w = std::sqrt(q / h) * normal3(rng);
    const Vec6 k1 = deriv(x, w), k2 = deriv(x + 0.5 * h * k1, w), k3 = deriv(x + 0.5 * h * k2, w),
               k4 = deriv(x + h * k3, w);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

GpsMeasurement gps(double t, const Vec6& x_true, const Mat6& R, Rng& rng) {
  GpsMeasurement m;
  m.valid = true;
  m.time_s = t;
  m.R = R;
  const Mat6 L = R.llt().matrixL();
  Vec6 n;
  for (int i = 0; i < 6; ++i) n[i] = rng.normal();
  const Vec6 z = x_true + L * n;
  m.r_N = z.head<3>();
  m.v_N = z.tail<3>();
  return m;
}

TEST(OrbitEkf, ConvergesFromAWrongStateAndGatesAnOutlier) {
  Rng rng(34, "orbit.converge");
  const Vec6 x_true0 = circular_state(6871.0e3, 51.6 * kDegToRad, 0.1, 2.0);
  TruthOrbit truth{x_true0, 0.0};
  OrbitEkf f(test_params(1e-8));
  Mat6 P0 = gps_cov(2000.0, 2.0);
  Vec6 wrong = x_true0;
  wrong.head<3>() += Vec3(1000, -700, 500);
  wrong.tail<3>() += Vec3(-1.0, 0.5, 0.8);
  f.initialize(0.0, wrong, P0);
  const Mat6 R = gps_cov(5.0, 0.05);
  for (int k = 1; k <= 300; ++k) {
    for (int i = 0; i < 10; ++i) truth.step(0.1, rng);
    ASSERT_TRUE(f.propagate_to(k));
    ASSERT_TRUE(f.update(gps(k, truth.x, R, rng)).applied()) << k;
  }
  const Vec6 e = truth.x - f.state();
  const Vec6 sigma = f.covariance().diagonal().cwiseSqrt();
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(e[i]), 3.0 * sigma[i]) << i;
  EXPECT_LT(sigma.head<3>().maxCoeff(), 2.0);   // m, from 2 km
  EXPECT_LT(sigma.tail<3>().maxCoeff(), 0.01);  // m/s, from 2 m/s
  std::printf("orbit converge: |dr| %.2f m (sigma %.2f), |dv| %.4f m/s (sigma %.4f)\n",
              e.head<3>().norm(), sigma.head<3>().maxCoeff(), e.tail<3>().norm(),
              sigma.tail<3>().maxCoeff());

  // A 200 m GPS jump (~40 sigma) is rejected and counted; the state is untouched.
  GpsMeasurement bad = gps(300.0, truth.x, R, rng);
  bad.r_N.x() += 200.0;
  const Vec6 before = f.state();
  const UpdateResult r = f.update(bad);
  EXPECT_EQ(r.status, UpdateStatus::kRejectedGate);
  EXPECT_EQ(f.outliers_rejected(), 1u);
  EXPECT_EQ(f.state(), before);
  GpsMeasurement invalid = gps(300.0, truth.x, R, rng);
  invalid.valid = false;
  EXPECT_EQ(f.update(invalid).status, UpdateStatus::kInvalid);
  EXPECT_FALSE(f.propagate_to(299.0));  // no going back
}

// Monte Carlo: 50 runs of 600 s; truth at 0.1 s with white acceleration of
// density q_truth; GPS at 1 Hz with a random delay 0..1 s in 0.1 s steps;
// the initial error drawn from P0. The filter assumes q_filter.
struct OrbitMonteCarlo {
  std::vector<int> checkpoints = {60, 180, 300, 420, 600};
  std::vector<double> anees;
  double anis = 0.0;
  long nis_count = 0;
};
constexpr int kOrbitRuns = 50;

OrbitMonteCarlo run_orbit_monte_carlo(double q_filter) {
  const double q_truth = 1e-6;
  OrbitEkfParams params = test_params(q_filter);
  params.gate_probability = 1.0;  // no truncation of the NIS distribution
  const Mat6 P0 = gps_cov(100.0, 0.1), R = gps_cov(5.0, 0.05);
  const Mat6 L0 = P0.llt().matrixL();
  OrbitMonteCarlo mc;
  mc.anees.assign(mc.checkpoints.size(), 0.0);
  double nis_sum = 0.0;
  Rng rng(35, "orbit.monte_carlo");
  for (int run = 0; run < kOrbitRuns; ++run) {
    const Vec6 x0 = circular_state(6771.0e3 + 2e5 * rng.uniform(), kPi * rng.uniform(),
                                   2 * kPi * rng.uniform(), 2 * kPi * rng.uniform());
    TruthOrbit truth{x0, q_truth};
    Vec6 n0;
    for (int i = 0; i < 6; ++i) n0[i] = rng.normal();
    OrbitEkf f(params);
    f.initialize(0.0, x0 - L0 * n0, P0);
    std::vector<Vec6> history = {truth.x};  // truth every 0.1 s
    std::size_t next = 0;
    for (int k = 1; k <= 600; ++k) {
      for (int i = 0; i < 10; ++i) {
        truth.step(0.1, rng);
        history.push_back(truth.x);
      }
      const int delay_ticks = static_cast<int>(11 * rng.uniform());  // 0..10
      const std::size_t idx = history.size() - 1 - delay_ticks;
      f.propagate_to(k);
      const UpdateResult r = f.update(gps(k - 0.1 * delay_ticks, history[idx], R, rng));
      EXPECT_TRUE(r.applied());
      nis_sum += r.nis;
      ++mc.nis_count;
      if (next < mc.checkpoints.size() && k == mc.checkpoints[next]) {
        const Vec6 e = truth.x - f.state();
        mc.anees[next] += e.dot(f.covariance().ldlt().solve(e)) / kOrbitRuns;
        ++next;
      }
    }
  }
  mc.anis = nis_sum / mc.nis_count;
  return mc;
}

TEST(OrbitEkf, MonteCarloNeesAndNisAreConsistent) {
  // Bounds as for the attitude filter: two-sided 95 %, the 5 NEES
  // checkpoints Bonferroni-corrected (each at 1 - 0.01), 6 x 50 dof; the NIS
  // pooled over 50 x 600 updates, 6 dof each.
  const OrbitMonteCarlo mc = run_orbit_monte_carlo(1e-6);
  const double alpha = 0.05 / mc.checkpoints.size();
  const double lo = chi_square_quantile(alpha / 2, 6 * kOrbitRuns) / kOrbitRuns;
  const double hi = chi_square_quantile(1 - alpha / 2, 6 * kOrbitRuns) / kOrbitRuns;
  for (std::size_t i = 0; i < mc.checkpoints.size(); ++i) {
    std::printf("orbit ANEES at t = %4d s: %.3f  (bounds [%.3f, %.3f], 6 dof)\n", mc.checkpoints[i],
                mc.anees[i], lo, hi);
    EXPECT_GT(mc.anees[i], lo);
    EXPECT_LT(mc.anees[i], hi);
  }
  const int dof = 6 * static_cast<int>(mc.nis_count);
  const double nis_lo = chi_square_quantile(0.025, dof) / mc.nis_count;
  const double nis_hi = chi_square_quantile(0.975, dof) / mc.nis_count;
  std::printf("orbit ANIS over %ld updates: %.4f  (95 %% bounds [%.4f, %.4f], 6 dof)\n",
              mc.nis_count, mc.anis, nis_lo, nis_hi);
  EXPECT_GT(mc.anis, nis_lo);
  EXPECT_LT(mc.anis, nis_hi);
}

TEST(OrbitEkf, MonteCarloDetectsTooLittleProcessNoise) {
  // The filter told 1/100 of the truth's unmodelled acceleration: the
  // consistency test must fail.
  const OrbitMonteCarlo mc = run_orbit_monte_carlo(1e-8);
  const double hi = chi_square_quantile(1 - 0.005, 6 * kOrbitRuns) / kOrbitRuns;
  const int dof = 6 * static_cast<int>(mc.nis_count);
  const double nis_hi = chi_square_quantile(0.975, dof) / mc.nis_count;
  std::printf("orbit, q too small: ANIS %.3f (upper %.4f), final ANEES %.2f (upper %.3f)\n",
              mc.anis, nis_hi, mc.anees.back(), hi);
  EXPECT_GT(mc.anis, nis_hi);
  EXPECT_GT(mc.anees.back(), hi);
}

}  // namespace
}  // namespace rvd

// Coast of the relative state on the estimated orbits (gnc/guidance/coast_prediction.h):
// against two Kepler orbits solved here on an eccentric target orbit, against
// the CW model where CW holds, and its RK4 step with J2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/cw.h"
#include "common/frames.h"
#include "gnc/guidance/coast_prediction.h"

namespace rvd {
namespace {

const EarthGravity kEarth;

// Inertial state on a Kepler orbit (a, e, i, RAAN 0, argument of perigee w)
// at mean anomaly M, by Kepler's equation and the perifocal frame.
Vec6 kepler_state(double a, double e, double inc, double argp, double M, double mu) {
  double E = M;
  for (int k = 0; k < 50; ++k) E -= (E - e * std::sin(E) - M) / (1.0 - e * std::cos(E));
  const double n = std::sqrt(mu / (a * a * a));
  const double b = a * std::sqrt(1.0 - e * e), edot = n / (1.0 - e * std::cos(E));
  const Vec3 r_pf(a * (std::cos(E) - e), b * std::sin(E), 0.0);
  const Vec3 v_pf(-a * std::sin(E) * edot, b * std::cos(E) * edot, 0.0);
  const Mat3 rot = (Eigen::AngleAxisd(inc, Vec3::UnitX()) * Eigen::AngleAxisd(argp, Vec3::UnitZ()))
                       .toRotationMatrix();
  Vec6 x;
  x << rot * r_pf, rot * v_pf;
  return x;
}

TEST(CoastPrediction, FollowsTwoKeplerOrbitsOnAnEllipse) {
  // Target on e = 5e-4; the chaser 3 km lower and 30 km behind on an orbit of
  // its own (the nominal S0). No J2: both states at any time from Kepler.
  EarthGravity g = kEarth;
  g.j2 = 0.0;
  const double mu = g.mu_m3_s2, a_T = 6871.0e3, e = 5e-4, inc = 0.9, argp = 0.5;
  const double a_C = a_T - 3000.0, e_C = 3e-4;
  const double n_T = std::sqrt(mu / std::pow(a_T, 3)), n_C = std::sqrt(mu / std::pow(a_C, 3));
  const double lag = 30000.0 / a_T;
  auto pair_at = [&](double t) {
    return std::pair{kepler_state(a_T, e, inc, argp, n_T * t, mu),
                     kepler_state(a_C, e_C, inc, argp, n_C * t - lag, mu)};
  };
  const auto [T0, C0] = pair_at(0.0);
  const Vec6 x0 = relative_state_hill(T0, C0, gravity_accel(T0.head<3>(), g));
  const double T = 2.0 * kPi / n_T;
  for (double dt : {0.25 * T, T}) {
    const auto [T1, C1] = pair_at(dt);
    const Vec6 exact = relative_state_hill(T1, C1, gravity_accel(T1.head<3>(), g));
    const Vec6 predicted = predict_coast_relative(T0, x0, dt, g, 30.0);
    const double dr = (predicted.head<3>() - exact.head<3>()).norm();
    const double dv = (predicted.tail<3>() - exact.tail<3>()).norm();
    // What CW on the mean motion predicts for the same coast.
    const Vec6 cw = cw_transition(n_T, dt) * x0;
    const double dr_cw = (cw.head<3>() - exact.head<3>()).norm();
    std::printf("coast %.0f s: %.2e m, %.2e m/s off Kepler; CW %.1f m off\n", dt, dr, dv, dr_cw);
    EXPECT_LT(dr, 0.01);
    EXPECT_LT(dv, 1e-5);
    EXPECT_GT(dr_cw, 100.0);  // why the guidance needs it
  }
}

TEST(CoastPrediction, IsTheCwMotionWhereCwHolds) {
  // 60 m from the target on a circular orbit without J2: the exact relative
  // motion differs from CW by terms of order |r_CT|^2 / r.
  EarthGravity g = kEarth;
  g.j2 = 0.0;
  const double r = 6871.0e3, w = std::sqrt(g.mu_m3_s2 / (r * r * r));
  Vec6 target;
  target << r, 0.0, 0.0, 0.0, w * r, 0.0;
  Vec6 x0;
  x0 << -50.0, 10.0, 30.0, 1.5 * w * 30.0 + 0.01, -0.005, 0.02;
  const double T = 2.0 * kPi / w;
  const Vec6 predicted = predict_coast_relative(target, x0, T, g, 30.0);
  const Vec6 cw = cw_transition(w, T) * x0;
  // 3 mm measured after one orbit; at 30 km CW is kilometres off (above).
  EXPECT_LT((predicted.head<3>() - cw.head<3>()).norm(), 1e-2);
  EXPECT_LT((predicted.tail<3>() - cw.tail<3>()).norm(), 1e-5);
}

TEST(CoastPrediction, ThirtySecondStepsAreConvergedWithJ2) {
  // The flight software's step against a 1 s step, one orbit at 30 km.
  const double mu = kEarth.mu_m3_s2;
  const Vec6 target = kepler_state(6871.0e3, 3e-4, 0.9, 0.5, 0.3, mu);
  Vec6 x0;
  x0 << -30000.0, 40.0, 3000.0, 4.99, 0.02, -0.01;
  const double T = 2.0 * kPi * std::sqrt(std::pow(6871.0e3, 3) / mu);
  const Vec6 coarse = predict_coast_relative(target, x0, T, kEarth, 30.0);
  const Vec6 fine = predict_coast_relative(target, x0, T, kEarth, 1.0);
  std::printf("30 s against 1 s steps: %.2e m, %.2e m/s\n", (coarse - fine).head<3>().norm(),
              (coarse - fine).tail<3>().norm());
  // 3.7 mm measured: far below the navigation's metres.
  EXPECT_LT((coarse - fine).head<3>().norm(), 1e-2);
  EXPECT_LT((coarse - fine).tail<3>().norm(), 1e-5);
}

TEST(CoastPrediction, ZeroTimeIsTheStartingState) {
  const Vec6 target = kepler_state(6871.0e3, 3e-4, 0.9, 0.5, 0.3, kEarth.mu_m3_s2);
  Vec6 x0;
  x0 << -30000.0, 40.0, 3000.0, 4.99, 0.02, -0.01;
  const Vec6 same = predict_coast_relative(target, x0, 0.0, kEarth);
  EXPECT_LT((same - x0).head<3>().norm(), 1e-6);
  EXPECT_LT((same - x0).tail<3>().norm(), 1e-9);
}

}  // namespace
}  // namespace rvd

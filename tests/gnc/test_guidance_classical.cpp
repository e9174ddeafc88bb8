// Augmented proportional navigation (thesis Eq. 2.1-2.4) and glideslope
// (Eq. 2.10-2.11) in the Hill frame with the CW model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/cw.h"
#include "common/error.h"
#include "gnc/guidance/classical.h"
#include "support/test_support.h"

namespace rvd {
namespace {

using test::kW;

using test::state;

TEST(Apn, PlanarCommandIsNVcTimesTheLosRate) {
  // Without the CW terms (w = 0) and in the x-y plane: chaser at the origin
  // of a LOS along +x to a point 100 m ahead, closing at 0.2 m/s with 0.01
  // m/s across. LOS rate lambda' = 0.01 / 100 (the point drifts to -y as
  // seen from the chaser moving +y), a = N Vc lambda' towards +y.
  const Vec3 target(100, 0, 0);
  const Vec6 x = state(Vec3::Zero(), Vec3(0.2, 0.01, 0.0));
  ApnParams p;
  const Vec3 a = apn_accel(x, target, 0.0, p);
  EXPECT_NEAR(a.x(), 0.0, 1e-18);
  EXPECT_NEAR(a.y(), -p.gain * 0.2 * 0.01 / 100.0, 1e-18);
  EXPECT_NEAR(a.z(), 0.0, 1e-18);
  // On a collision course nothing is commanded.
  EXPECT_EQ(apn_accel(state(Vec3::Zero(), Vec3(0.2, 0, 0)), target, 0.0, p), Vec3::Zero());
}

TEST(Apn, AugmentationIsHalfNTimesTheCwTermsAcrossTheLos) {
  // On a collision course along V-bar at altitude z: the LOS does not turn,
  // so the whole command is (N/2) (-g)_perp with g = (2 w z', -w^2 y,
  // 3 w^2 z - 2 w x'): here (N/2)(0, 0, -(3 w^2 z - 2 w x')).
  const double z = 0.0, v = 0.1;
  const Vec6 x = state(Vec3(-300, 0, z), Vec3(v, 0, 0));
  ApnParams p;
  const Vec3 a = apn_accel(x, Vec3(0, 0, z), kW, p);
  EXPECT_NEAR(a.x(), 0.0, 1e-18);
  EXPECT_NEAR(a.z(), 0.5 * p.gain * (2 * kW * v), 1e-18);
  p.augmented = false;
  EXPECT_EQ(apn_accel(x, Vec3(0, 0, z), kW, p), Vec3::Zero());
}

struct Intercept {
  double miss = std::numeric_limits<double>::infinity();
  double dv = 0.0;
  double max_accel = 0.0;
  double max_g_perp = 0.0;
  double time = 0.0;
  double speed = 0.0;
};

// 1 s steps with the command held; the closest approach is searched on a
// 10 ms grid inside each step; stops once the range grows again.
Intercept fly_apn(const Vec6& start, const Vec3& target, const ApnParams& p) {
  Intercept r;
  Vec6 x = start;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 a = apn_accel(x, target, kW, p);
    const Vec3 g = cw_derivative(x, kW, Vec3::Zero()).tail<3>();
    const Vec3 los = (target - x.head<3>()).normalized();
    r.max_g_perp = std::max(r.max_g_perp, (g - g.dot(los) * los).norm());
    r.dv += a.cwiseAbs().sum();
    r.max_accel = std::max(r.max_accel, a.cwiseAbs().maxCoeff());
    for (int j = 1; j <= 100; ++j) {
      const Vec6 y = cw_propagate(x, kW, 0.01 * j, a);
      const double d = (y.head<3>() - target).norm();
      if (d < r.miss) {
        r.miss = d;
        r.time = k + 0.01 * j;
        r.speed = y.tail<3>().norm();
      }
    }
    x = cw_propagate(x, kW, 1.0, a);
    if ((target - x.head<3>()).dot(x.tail<3>()) < 0.0) break;  // passed
  }
  return r;
}

TEST(Apn, InterceptsAPointFromALateralOffsetInCwMotion) {
  // 200 m behind, 5 m H-bar and 10 m R-bar off, closing at 0.2 m/s. Free
  // motion misses by 139 m (the 2 w x' R-bar term); true PN cannot follow
  // it. APN stops at t_go = min_t_go_s; over the last command's period and
  // the coast the CW terms across the LOS, never removed, move the chaser by
  // at most |g_perp|max (t_c + dt)^2 / 2: that bounds the miss.
  const Vec6 start = state(Vec3(-200, 5, -10), Vec3(0.2, 0, 0));
  const Vec3 target = Vec3::Zero();
  double free_miss = 1e9;
  Vec6 x = start;
  for (int k = 0; k < 3000; ++k) {
    x = cw_propagate(x, kW, 1.0);
    free_miss = std::min(free_miss, x.head<3>().norm());
  }
  ApnParams p;
  const Intercept apn = fly_apn(start, target, p);
  ApnParams pn = p;
  pn.augmented = false;
  const Intercept true_pn = fly_apn(start, target, pn);
  std::printf(
      "APN N=3: miss %.3e m at t = %.0f s, %.4f m/s, dV %.4f m/s; true PN miss %.1f m; "
      "free motion %.1f m\n",
      apn.miss, apn.time, apn.speed, apn.dv, true_pn.miss, free_miss);
  const double t_c = p.min_t_go_s + 1.0;
  EXPECT_LT(apn.miss, 0.5 * apn.max_g_perp * t_c * t_c);
  EXPECT_GT(free_miss, 100.0);
  EXPECT_GT(true_pn.miss, 100.0 * 0.5 * apn.max_g_perp * t_c * t_c);
  // An intercept, not a rendezvous: it arrives at about the closing speed.
  EXPECT_GT(apn.speed, 0.15);
}

TEST(Apn, SaturationAndNoCommandWhenOpening) {
  const Vec6 x = state(Vec3(-50, 5, -10), Vec3(0.2, 0.1, -0.05));
  ApnParams p;
  const Vec3 u = apn_accel(x, Vec3::Zero(), kW, p);
  p.max_accel_mps2 = 0.5 * u.cwiseAbs().maxCoeff();
  const Vec3 a = apn_accel(x, Vec3::Zero(), kW, p);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(a[i], std::clamp(u[i], -p.max_accel_mps2, p.max_accel_mps2));
  EXPECT_EQ(apn_accel(state(Vec3(-50, 5, -10), Vec3(-0.2, 0, 0)), Vec3::Zero(), kW, {}),
            Vec3::Zero());
  // t_go = 4 s < min_t_go_s: nothing.
  EXPECT_EQ(apn_accel(state(Vec3(-0.8, 0.1, 0), Vec3(0.2, 0, 0)), Vec3::Zero(), kW, {}),
            Vec3::Zero());
}

TEST(Glideslope, PlanFollowsEq210And211) {
  const Vec3 start(-500, 0, 0), end(-3.5, 0, 0);
  const GlideslopePlan g = plan_glideslope(start, end, 0.1, 0.03, 20);
  EXPECT_EQ(g.burns(), 21);
  EXPECT_NEAR(g.initial_range_m, 496.5, 1e-12);
  EXPECT_NEAR(g.slope_per_s, (-0.1 + 0.03) / 496.5, 1e-18);
  EXPECT_NEAR(g.duration_s, std::log(0.03 / 0.1) / g.slope_per_s, 1e-9);
  EXPECT_NEAR(g.range_at(0.0), 496.5, 1e-12);
  EXPECT_NEAR(g.range_at(g.duration_s), 0.0, 1e-9);
  EXPECT_NEAR(g.range_rate_at(g.duration_s), -0.03, 1e-15);
  for (double t : {0.0, 1000.0, 4000.0, 8000.0}) {
    // Eq. 2.10 along the solution, derivative by central difference.
    const double d = (g.range_at(t + 0.5) - g.range_at(t - 0.5)) / 1.0;
    EXPECT_NEAR(d, g.slope_per_s * g.range_at(t) + g.final_rate_mps, 1e-9) << t;
    EXPECT_NEAR(g.range_rate_at(t), g.slope_per_s * g.range_at(t) + g.final_rate_mps, 1e-15);
    // The line runs from the end point back towards the start (-x here).
    EXPECT_LT((g.point_at(t) - (end - g.range_at(t) * Vec3::UnitX())).norm(), 1e-12);
  }
  // Equal speeds: the a = 0 limit, constant speed.
  const GlideslopePlan c = plan_glideslope(start, end, 0.05, 0.05, 4);
  EXPECT_NEAR(c.duration_s, 496.5 / 0.05, 1e-9);
  EXPECT_NEAR(c.range_at(c.duration_s / 2), 496.5 / 2, 1e-9);
  EXPECT_THROW(plan_glideslope(start, end, 0.0, 0.03, 10), RuntimeError);
  EXPECT_THROW(plan_glideslope(start, end, 0.1, 0.03, 0), RuntimeError);
  EXPECT_THROW(plan_glideslope(start, start, 0.1, 0.03, 10), RuntimeError);
  EXPECT_THROW(glideslope_impulse(g, 22, state(start, Vec3::Zero()), kW, 0.0), RuntimeError);
}

struct Impulsive {
  Vec6 end;
  Vec3 dv_axes = Vec3::Zero();  // sum over burns of |dV| per axis
  double worst_point_miss = 0.0;
};

Impulsive fly_impulses(const GlideslopePlan& g, const Vec6& start, double w) {
  Impulsive r;
  Vec6 x = start;
  for (int k = 0; k <= g.segments; ++k) {
    r.worst_point_miss = std::max(r.worst_point_miss, (x.head<3>() - g.burn_point(k)).norm());
    const Vec3 dv = glideslope_impulse(g, k, x, w, g.burn_time(k));
    r.dv_axes += dv.cwiseAbs();
    x.tail<3>() += dv;
    if (k < g.segments) x = cw_propagate(x, w, g.burn_interval_s());
  }
  r.end = x;
  return r;
}

TEST(Glideslope, VbarApproachArrivesWithTheFinalSpeedAndTheDerivedDeltaV) {
  // S3 to a docking point 3.5 m behind the target, 0.1 m/s down to 0.03 m/s.
  // For a V-bar line the CW Lambert arcs are known in closed form (cw.h's
  // Phi, z rows): with th = w dt, arc m needs z'0 = 2 tan(th/2) x'0 and
  // x'0 = G vbar_m, G = th sin th / (8 (1 - cos th) - 3 th sin th), where
  // vbar_m = (rho_m - rho_m+1) / dt is the free-space speed of the arc; it
  // ends with x' = x'0 and z' = -z'0. So, from rest, summing |dV| per axis:
  //   x: 2 G vbar_0 - G vbar_N-1 + |v_T - G vbar_N-1|
  //   z: 4 tan(th/2) G L / dt = 4 w L (1 - cos th) / (8 (1 - cos th) - 3 th sin th)
  // The z sum tends to 2 w L (1 - th^2/4), the hold cost of forced V-bar
  // motion, as the burns get denser; with w -> 0 (G = 1 - th^2/3 + ...) the x
  // sum tends to 2 vbar_0 - v_T, the glideslope's free-space cost. (The
  // closed forms lose digits to 1 - cos th for th below ~1e-4, so the
  // free-space limit is taken at w = 1e-6, th >= 1e-4.)
  const Vec3 start(-500, 0, 0), end(-3.5, 0, 0);
  const double vt = 0.03, L = 496.5;
  for (int n : {5, 20, 80}) {
    const GlideslopePlan g = plan_glideslope(start, end, 0.1, vt, n);
    EXPECT_EQ(g.burns(), n + 1);
    const double dt = g.burn_interval_s();
    const double v0 = (g.range_at(0) - g.range_at(dt)) / dt;
    const double vl = (g.range_at(g.duration_s - dt) - g.range_at(g.duration_s)) / dt;
    for (double w : {kW, 1e-6}) {
      const Impulsive f = fly_impulses(g, state(start, Vec3::Zero()), w);
      EXPECT_LT(f.worst_point_miss, 1e-9) << n;
      EXPECT_LT((f.end.head<3>() - end).norm(), 1e-9) << n;
      EXPECT_LT((f.end.tail<3>() - Vec3(vt, 0, 0)).norm(), 1e-15) << n;
      EXPECT_EQ(f.dv_axes.y(), 0.0);
      const double th = w * dt;
      if (w == kW) {
        const double c = std::cos(th), sn = std::sin(th);
        const double G = th * sn / (8 * (1 - c) - 3 * th * sn);
        const double x_sum = 2 * G * v0 - G * vl + std::abs(vt - G * vl);
        const double z_sum = 4 * w * L * (1 - c) / (8 * (1 - c) - 3 * th * sn);
        std::printf(
            "glideslope %2d arcs of %6.1f s: dV x %.5f z %.5f m/s (derived %.5f, %.5f; "
            "2 w L %.5f; free-space x %.5f)\n",
            n, dt, f.dv_axes.x(), f.dv_axes.z(), x_sum, z_sum, 2 * w * L, 2 * v0 - vt);
        EXPECT_NEAR(f.dv_axes.x(), x_sum, 1e-9 * x_sum) << n;
        EXPECT_NEAR(f.dv_axes.z(), z_sum, 1e-9 * z_sum) << n;
        EXPECT_NEAR(z_sum, 2 * w * L * (1 - th * th / 4), 2 * w * L * std::pow(th, 4) / 8) << n;
      } else {
        EXPECT_NEAR(f.dv_axes.x(), 2 * v0 - vt, (th * th / 3 + 1e-7) * 2 * v0) << n;
      }
    }
  }
}

TEST(Glideslope, ArbitraryLineIsFlownThroughEveryPoint) {
  // Off the V-bar the arcs are general Lambert transfers: the check is that
  // each burn point is reached on time and the end speed is along the line.
  const Vec3 start(-300, 20, 50), end(-3.5, 0, 0);
  const GlideslopePlan g = plan_glideslope(start, end, 0.15, 0.02, 12);
  const Impulsive f = fly_impulses(g, state(start, Vec3(0.01, 0, -0.02)), kW);
  EXPECT_LT(f.worst_point_miss, 1e-9);
  EXPECT_LT((f.end.head<3>() - end).norm(), 1e-9);
  EXPECT_LT((f.end.tail<3>() - (-0.02) * g.direction).norm(), 1e-15);
}

TEST(Glideslope, SampledBurnsArriveWithinOnePeriodOfMotion) {
  // Flown by the guidance cycle: each burn is given in the first 1 s period
  // at or after its time, spread over it, and aimed from the actual state at
  // the next point; only the last burn, up to one period late and itself
  // spread, is not corrected: the end point is missed by at most the arrival
  // speed times that period and a half.
  const Vec3 start(-500, 0, 0), end(-3.5, 0, 0);
  const GlideslopePlan g = plan_glideslope(start, end, 0.1, 0.03, 20);
  Vec6 x = state(start, Vec3::Zero());
  double dv = 0.0, max_a = 0.0, t = 0.0;
  const double limit = 2.0 / 3000.0;
  for (; t < g.duration_s + 1.0; t += 1.0) {
    const Vec3 a = glideslope_accel(g, x, kW, t, 1.0);
    dv += a.cwiseAbs().sum();
    max_a = std::max(max_a, a.cwiseAbs().maxCoeff());
    x = cw_propagate(x, kW, 1.0, a);
  }
  const Impulsive ideal = fly_impulses(g, state(start, Vec3::Zero()), kW);
  const double v_arr = 0.05;  // above any speed on the last arc
  // Position at the end time, taken back along the final velocity.
  const Vec3 at_end = x.head<3>() - x.tail<3>() * (t - g.duration_s);
  std::printf(
      "glideslope sampled at 1 s: %.3e m from the end point at T, %.3e m/s off the final "
      "velocity, dV %.5f m/s (impulsive %.5f), max |a| %.3g m/s^2\n",
      (at_end - end).norm(), (x.tail<3>() - Vec3(0.03, 0, 0)).norm(), dv, ideal.dv_axes.sum(),
      max_a);
  EXPECT_LT((at_end - end).norm(), 1.5 * v_arr * 1.0);
  // The final burn starts in the period containing T and the flight ends up
  // to two periods later; on V-bar at v the CW terms then change the
  // velocity by 2 w v per second (the forced-motion hold nobody flies now).
  EXPECT_LT((x.tail<3>() - Vec3(0.03, 0, 0)).norm(), 2 * kW * v_arr * 2.0);
  EXPECT_NEAR(dv, ideal.dv_axes.sum(), 0.01 * ideal.dv_axes.sum());
  // The spread impulses exceed a thruster pair's 6.7e-4 m/s^2; the limit is
  // applied per axis.
  ASSERT_GT(max_a, limit);
  Vec6 y = state(start, Vec3::Zero());
  const Vec3 u = glideslope_accel(g, y, kW, 0.0, 1.0);
  const Vec3 a = glideslope_accel(g, y, kW, 0.0, 1.0, limit);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a[i], std::clamp(u[i], -limit, limit));
  // Between burns nothing is commanded.
  EXPECT_EQ(glideslope_accel(g, y, kW, 0.5 * g.burn_interval_s(), 1.0), Vec3::Zero());
}

}  // namespace
}  // namespace rvd

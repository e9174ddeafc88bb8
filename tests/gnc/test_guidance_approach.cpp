// The classical laws as final-approach laws (src/gnc/guidance/approach.h):
// ZEM/ZEV hops, APN with a closing-speed loop, the re-solved glideslope.
// Closed loop on the CW plant from S3 to the docking point, sampled at the
// guidance period (1 s, command held), saturated per axis at one thruster
// pair (2 N on 3000 kg), as the flight software flies them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "common/cw.h"
#include "gnc/guidance/approach.h"
#include "gnc/guidance/relative_lambert.h"
#include "gnc/guidance/zemzev.h"
#include "support/test_support.h"

namespace rvd {
namespace {

using test::kW;
constexpr double kPair = 2.0 / 3000.0;  // m/s^2
const Vec3 kDock(-3.5, 0.0, 0.0);       // chaser centre of mass at contact (nominal vehicles)

using test::state;

StraightLineParams profile() {
  return {};
}  // 0.1 m/s, then 0.03 m/s inside 50 m

struct Approach {
  bool arrived = false;
  Vec6 at = Vec6::Zero();  // state when the docking point's V-bar plane is crossed
  double time = 0.0;
  double dv = 0.0;               // sum over axes of |a| dt
  double corridor_margin = 1e9;  // least (allowed - lateral) inside 30 m
  double max_lateral = 0.0;
};

// Fly `law(x, t)` until x crosses the docking point's plane (interpolated
// linearly within the step) or t_max.
Approach fly(const std::function<Vec3(const Vec6&, double)>& law, Vec6 x, double t_max) {
  Approach out;
  const double dt = 1.0;
  for (double t = 0.0; t < t_max; t += dt) {
    const Vec3 a = law(x, t).cwiseMax(-kPair).cwiseMin(kPair);
    out.dv += a.cwiseAbs().sum() * dt;
    const Vec6 next = cw_propagate(x, kW, dt, a);
    const double axial = kDock.x() - x[0];
    const double lateral = Eigen::Vector2d(x[1], x[2]).norm();
    out.max_lateral = std::max(out.max_lateral, lateral);
    if (axial < 30.0) {
      // The truth's safety corridor: 0.5 m + axial tan 10 deg (config/nominal.yaml).
      out.corridor_margin =
          std::min(out.corridor_margin, 0.5 + axial * std::tan(10.0 * kDegToRad) - lateral);
    }
    if (next[0] >= kDock.x()) {
      const double f = (kDock.x() - x[0]) / (next[0] - x[0]);
      out.arrived = true;
      out.at = x + f * (next - x);
      out.time = t + f * dt;
      return out;
    }
    x = next;
  }
  return out;
}

const Vec6 kS3 = state(Vec3(-500.0, 0.3, 0.5), Vec3::Zero());  // S3 with a hold error

TEST(ZemZevApproach, HopTargetFollowsTheSpeedProfile) {
  const StraightLineParams p = profile();
  // Far out: a whole hop at the cruise speed.
  Vec6 t = zem_zev_hop_target(state(Vec3(-500, 1, 2), Vec3::Zero()), kDock, 200.0, p);
  EXPECT_NEAR(t[0], -500.0 + 0.1 * 200.0, 1e-12);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_EQ(t[2], 0.0);
  EXPECT_NEAR(t[3], 0.1, 1e-15);
  // Crossing the slow-down point 50 m out: 10 m at cruise (100 s), then
  // 100 s at the final speed.
  t = zem_zev_hop_target(state(Vec3(-63.5, 0, 0), Vec3::Zero()), kDock, 200.0, p);
  EXPECT_NEAR(t[0], -63.5 + 10.0 + 0.03 * 100.0, 1e-12);
  EXPECT_NEAR(t[3], 0.03, 1e-15);
  // Inside it, and past the port: the aim point is ahead of the port, so
  // contact comes before the hop's end with the law still steering.
  t = zem_zev_hop_target(state(Vec3(-5.5, 0, 0), Vec3::Zero()), kDock, 200.0, p);
  EXPECT_NEAR(t[0], -5.5 + 6.0, 1e-12);
  EXPECT_GT(t[0], kDock.x());
  EXPECT_NEAR(t[3], 0.03, 1e-15);
}

TEST(ZemZevApproach, HopsDockAtTheFinalSpeedInsideTheCorridor) {
  const ZemZevApproachParams zp;
  Vec6 target = Vec6::Zero();
  double hop_end = -1.0;
  auto law = [&](const Vec6& x, double t) {
    if (t >= hop_end) {
      target = zem_zev_hop_target(x, kDock, zp.hop_s, profile());
      hop_end = t + zp.hop_s;
    }
    ZemZevParams p;
    p.min_t_go_s = zp.min_t_go_s;
    return zem_zev_accel(x, target, kW, hop_end - t, p);
  };
  const Approach a = fly(law, kS3, 20000.0);
  ASSERT_TRUE(a.arrived);
  std::printf(
      "zemzev hops: contact t = %.1f s, v = (%.5f, %.2e, %.2e) m/s, lateral %.2e m, dV %.4f m/s\n",
      a.time, a.at[3], a.at[4], a.at[5], a.at.segment<2>(1).norm(), a.dv);
  EXPECT_NEAR(a.at[3], 0.03, 0.002);
  EXPECT_LT(a.at.segment<2>(1).norm(), 0.01);
  EXPECT_LT(a.at.tail<2>().norm(), 0.002);
  EXPECT_GT(a.corridor_margin, 0.0);
  EXPECT_LT(a.max_lateral, 1.0);
  // Forced V-bar motion costs 2 w L on R-bar whatever the speed; with the
  // acceleration to cruise speed and the slow-down, about 1.2-1.5 m/s.
  EXPECT_GT(a.dv, 2.0 * kW * 496.5);
  EXPECT_LT(a.dv, 1.5);
}

TEST(ApnApproach, FullCwCompensationFliesTheLineOfSightIntoThePort) {
  ApnApproachParams p;
  auto law = [&](const Vec6& x, double) { return apn_approach_accel(x, kDock, kW, p, profile()); };
  const Approach a = fly(law, kS3, 20000.0);
  ASSERT_TRUE(a.arrived);
  std::printf("apn: contact t = %.1f s, v = (%.5f, %.2e, %.2e) m/s, lateral %.2e m, dV %.4f m/s\n",
              a.time, a.at[3], a.at[4], a.at[5], a.at.segment<2>(1).norm(), a.dv);
  EXPECT_NEAR(a.at[3], 0.03, 0.001);
  EXPECT_LT(a.at.segment<2>(1).norm(), 0.01);
  EXPECT_LT(a.at.tail<2>().norm(), 0.001);
  // The LOS does not turn: the chaser never gets further off V-bar than it
  // started.
  EXPECT_LE(a.max_lateral, kS3.segment<2>(1).norm() + 1e-6);
  EXPECT_GT(a.corridor_margin, 0.0);
  EXPECT_LT(a.dv, 1.5);
}

TEST(ApnApproach, HalfNCompensationOfEq24DriftsOffVbar) {
  // Eq. 2.4's N/2 a_T over-corrects the Coriolis term (it depends on the
  // chaser's velocity, it is no constant target acceleration) and PN's
  // feedback, N Vc / range, is too slow to stop the drift at 500 m.
  ApnApproachParams p;
  p.target_accel_weight = 0.5 * p.gain;
  auto law = [&](const Vec6& x, double) { return apn_approach_accel(x, kDock, kW, p, profile()); };
  const Approach a = fly(law, kS3, 20000.0);
  std::printf("apn, N/2 weight: max lateral %.1f m, corridor margin %.2f m\n", a.max_lateral,
              a.corridor_margin);
  EXPECT_GT(a.max_lateral, 10.0);
  EXPECT_LT(a.corridor_margin, 0.0);
}

TEST(ApnApproach, ClosingSpeedLoopStartsFromRestAndBrakes) {
  // At rest on V-bar the PN term is nil; the speed loop accelerates along
  // the LOS towards the cruise speed, and inside the slow-down distance
  // brakes towards the final speed.
  ApnApproachParams p;
  const StraightLineParams prof = profile();
  Vec3 a = apn_approach_accel(state(Vec3(-500, 0, 0), Vec3::Zero()), kDock, kW, p, prof);
  EXPECT_NEAR(a.x(), prof.speed_gain_per_s * prof.cruise_speed_mps, 1e-15);
  EXPECT_NEAR(a.z(), 0.0, 1e-15);
  a = apn_approach_accel(state(Vec3(-40, 0, 0), Vec3(0.1, 0, 0)), kDock, kW, p, prof);
  EXPECT_NEAR(a.x(), prof.speed_gain_per_s * (0.03 - 0.1), 1e-15);
  // Across the LOS the Coriolis term of the V-bar motion is cancelled:
  // z'' = -2 w x' + a_z = 0.
  EXPECT_NEAR(a.z(), 2.0 * kW * 0.1, 1e-15);
}

TEST(GlideslopeApproach, ResolvedBurnsArriveAtTheDockingSpeedSaturated) {
  const GlideslopeApproachParams gp;
  const GlideslopePlan plan =
      plan_glideslope(kS3.head<3>(), kDock, gp.initial_speed_mps, gp.final_speed_mps, gp.segments);
  auto law = [&](const Vec6& x, double t) {
    return glideslope_approach_accel(plan, x, kW, t, 1.0, gp.min_t_go_s);
  };
  const Approach a = fly(law, kS3, plan.duration_s + 2000.0);
  ASSERT_TRUE(a.arrived);
  std::printf(
      "glideslope: T = %.1f s, contact t = %.1f s, v = (%.5f, %.2e, %.2e) m/s, lateral %.2e m, dV "
      "%.4f m/s\n",
      plan.duration_s, a.time, a.at[3], a.at[4], a.at[5], a.at.segment<2>(1).norm(), a.dv);
  // It arrives on time: the last arc ends at the docking point at T.
  EXPECT_NEAR(a.time, plan.duration_s, 5.0);
  EXPECT_LT(a.at.segment<2>(1).norm(), 0.01);
  // The arcs arrive with the line's speed, and bent: the R-bar speed of the
  // last arc, 2 tan(w dt / 2) x', stays far inside the 0.04 m/s envelope.
  EXPECT_NEAR(a.at[3], gp.final_speed_mps, 0.003);
  EXPECT_LT(std::abs(a.at[5]), 2.0 * std::tan(0.5 * kW * plan.burn_interval_s()) * 0.035);
  EXPECT_GT(a.corridor_margin, 0.0);
  EXPECT_LT(a.dv, 1.6);
}

TEST(GlideslopeApproach, NoDemandOnTheArcAndTheFinalVelocityAfterT) {
  const GlideslopePlan plan = plan_glideslope(Vec3(-500, 0, 0), kDock, 0.1, 0.03, 50);
  // Exactly on the arc to point 2 (the Lambert departure velocity from point 1
  // at its time): no impulse is asked for.
  const double t1 = plan.burn_time(1);
  const Vec3 v = relative_lambert(state(plan.burn_point(1), Vec3::Zero()), plan.burn_point(2), kW,
                                  plan.burn_time(2) - t1)
                     .departure_velocity;
  const Vec6 on_arc = state(plan.burn_point(1), v);
  EXPECT_LT(glideslope_approach_accel(plan, on_arc, kW, t1 + 1e-9, 1.0, 10.0).norm(), 1e-9);
  // Within min_t_go of the end: coast; after T: the final velocity along the line.
  const Vec6 near_end = state(kDock - Vec3(0.1, 0, 0), Vec3(0.03, 0, 0));
  EXPECT_EQ(glideslope_approach_accel(plan, near_end, kW, plan.duration_s - 5.0, 1.0, 10.0),
            Vec3::Zero());
  const Vec3 a = glideslope_approach_accel(plan, state(kDock, Vec3(0.02, 0, 0.001)), kW,
                                           plan.duration_s + 1.0, 1.0, 10.0);
  EXPECT_NEAR(a.x(), 0.01, 1e-12);
  EXPECT_NEAR(a.z(), -0.001, 1e-12);
}

}  // namespace
}  // namespace rvd

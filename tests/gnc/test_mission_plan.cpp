// The mission plan as data: the references the tracking laws fly about, the
// S1 rule of each transfer and the straight line to a point, against the
// closed forms of thesis §3.1.1.
#include <gtest/gtest.h>

#include <cmath>

#include "common/cw.h"
#include "gnc/flight_software.h"
#include "gnc/guidance/guidance.h"
#include "gnc/guidance/relative_lambert.h"
#include "gnc/guidance/zemzev.h"
#include "support/test_support.h"

namespace rvd {
namespace {

using test::kMu;
const double kW = test::kW_exact;  // sqrt(kMu / 6871 km^3)
const double kT = 2.0 * kPi / kW;

using test::state;

PlanPhase transfer(Maneuver m, const Vec3& to, double orbits) {
  PlanPhase p;
  p.maneuver = m;
  p.target_H_m = to;
  p.duration_orbits = orbits;
  return p;
}

TEST(MissionPlan, TangentialReferenceIsTheConstantThrustOfEq38AndEndsOnS2) {
  // Entered half a metre past S1 (one guidance cycle of drift), with an
  // H-bar offset: the reference starts on S1 in plane, keeps the offset out
  // of plane, and its thrust is Eq. 3.8, gamma_x = -w^2 dz / (4 pi).
  const PlanPhase raise = transfer(Maneuver::kTangentialTransfer, Vec3(-3000, 0, 0), 1.0);
  const Vec6 x = state(Vec3(-3000.0 - 1.5 * kPi * 3000.0 + 0.5, 12.0, 3000.0),
                       Vec3(1.5 * kW * 3000.0, 1e-3, 0.0));
  const ReferenceLeg ref = reference_for(raise, x, kW);
  EXPECT_NEAR(ref.start[0], -3000.0 - 1.5 * kPi * 3000.0, 1e-9);
  EXPECT_EQ(ref.start[1], 12.0);
  EXPECT_EQ(ref.start[4], 1e-3);
  EXPECT_NEAR(ref.duration_s, kT, 1e-9);
  const double gamma_x = orbit_raising_gamma_x(kW, -3000.0);
  EXPECT_NEAR(ref.gamma.x(), gamma_x, 1e-9 * std::abs(gamma_x));
  EXPECT_NEAR(ref.gamma.z(), 0.0, 1e-12);
  const Vec6 end = reference_state(ref, kW, kT);
  EXPECT_LT((end.head<3>() - Vec3(-3000, 12.0, 0)).norm(), 1e-6);  // y: a whole orbit later
  EXPECT_LT(Vec3(end[3], 0.0, end[5]).norm(), 1e-9);
}

TEST(MissionPlan, RadialReferenceIsTheConstantThrustOfEq314) {
  const PlanPhase radial = transfer(Maneuver::kRadialTransfer, Vec3(-500, 0, 0), 1.0);
  const Vec6 x = state(Vec3(-3001.0, 0.0, 0.3), Vec3(1e-3, 0.0, -1e-3));
  const ReferenceLeg ref = reference_for(radial, x, kW);
  // From rest on the end point's V-bar line where the chaser is.
  EXPECT_EQ(ref.start.head<3>(), Vec3(-3001.0, 0.0, 0.0));
  EXPECT_EQ(ref.start.tail<3>(), Vec3::Zero());
  const double gamma_z = radial_transfer_gamma_z(kW, 2501.0);
  EXPECT_NEAR(ref.gamma.z(), gamma_z, 1e-9 * std::abs(gamma_z));
  EXPECT_NEAR(ref.gamma.x(), 0.0, 1e-12);
  const Vec6 end = reference_state(ref, kW, kT);
  EXPECT_LT((end.head<3>() - Vec3(-500, 0, 0)).norm(), 1e-6);
  EXPECT_LT(end.tail<3>().norm(), 1e-9);
}

TEST(MissionPlan, HoldReferenceIsThePointAtRest) {
  PlanPhase hold;
  hold.maneuver = Maneuver::kHold;
  hold.target_H_m = Vec3(-500, 0, 0);
  const ReferenceLeg ref = reference_for(hold, state(Vec3(-510, 1, 2), Vec3::Zero()), kW);
  EXPECT_EQ(ref.start, state(Vec3(-500, 0, 0), Vec3::Zero()));
  EXPECT_EQ(ref.gamma, Vec3::Zero());
  EXPECT_EQ(reference_state(ref, kW, 1234.0), ref.start);  // an equilibrium of CW
}

TEST(MissionPlan, S1RuleOfEachTransfer) {
  double travel = 0.0;
  // Continuous tangential transfer over N orbits (Eq. 3.8-3.9): 3 pi / 2 N dz.
  ASSERT_TRUE(
      vbar_travel(transfer(Maneuver::kTangentialTransfer, Vec3::Zero(), 1.0), 3000.0, &travel));
  EXPECT_NEAR(travel, 14137.1669, 1e-4);
  // Hohmann-like leg (Eq. 3.6): from 3 pi / 4 dz behind, the relative Lambert
  // solution over half an orbit is the two tangential impulses of w dz / 4.
  const PlanPhase hohmann = transfer(Maneuver::kHohmann, Vec3(-3000, 0, 0), 0.5);
  ASSERT_TRUE(vbar_travel(hohmann, 3000.0, &travel));
  const Vec6 s1 = state(Vec3(-3000.0 - travel, 0, 3000), Vec3(1.5 * kW * 3000, 0, 0));
  const RelativeLambertSolution sol = relative_lambert(s1, Vec3(-3000, 0, 0), kW, kT / 2);
  EXPECT_NEAR(sol.departure_dv.x(), kW * 3000.0 / 4.0, 1e-9);
  EXPECT_NEAR(sol.departure_dv.z(), 0.0, 1e-9);
  EXPECT_NEAR(sol.arrival_dv.x(), kW * 3000.0 / 4.0, 1e-9);
  EXPECT_NEAR(sol.arrival_dv.z(), 0.0, 1e-9);
  // No rule for the others: a drift before them ends on time.
  EXPECT_FALSE(vbar_travel(transfer(Maneuver::kRadialTransfer, Vec3::Zero(), 1.0), 1.0, &travel));
  EXPECT_FALSE(vbar_travel(transfer(Maneuver::kFlyAround, Vec3::Zero(), 0.25), 1.0, &travel));
}

TEST(MissionPlan, StraightLineAlongRbarStopsOnItsEndPoint) {
  // Forced motion up the R-bar from 500 m below to 100 m below the target
  // (thesis §3.1.1, Eq. 3.15-3.17), on the CW plant at a 1 s guidance period:
  // the chaser stays on the axis and stops on the end point.
  StraightLineParams p;
  p.cruise_speed_mps = 0.1;
  p.final_speed_mps = 0.05;
  p.slow_distance_m = 50.0;
  const Vec3 start(0, 0, 500), end(0, 0, 100);
  Vec6 x = state(Vec3(0.5, -0.3, 500.0), Vec3::Zero());
  double max_offset = 0.0;
  for (int k = 0; k < 12000; ++k) {
    const Vec3 a = straight_line_to_point_accel(x, start, end, kW, p);
    x = cw_transition(kW, 1.0) * x + cw_step_response(kW, 1.0) * a;
    if (k > 600) max_offset = std::max(max_offset, Eigen::Vector2d(x[0], x[1]).norm());
    const double along = -x[5];
    EXPECT_LE(along, p.cruise_speed_mps + 1e-3) << k;
  }
  EXPECT_LT((x.head<3>() - end).norm(), 1e-3);
  EXPECT_LT(x.tail<3>().norm(), 1e-5);
  EXPECT_LT(max_offset, 0.05);
}

}  // namespace
}  // namespace rvd

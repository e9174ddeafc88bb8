// The flight manager alone: its phase rules on a scripted navigation state
// (no filters, no dynamics), and the events it reports.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gnc/manager/flight_manager.h"
#include "support/test_support.h"

namespace rvd {
namespace {

const double kW = test::kW;
const double kT = 2.0 * kPi / kW;
constexpr double kPeriod = 1.0;  // guidance period

PlanPhase phase(const std::string& name, Maneuver m, GuidanceLawId law, const Vec3& to) {
  PlanPhase p;
  p.name = name;
  p.maneuver = m;
  p.law = law;
  p.target_H_m = to;
  return p;
}

ManagerInput input(double t, const Vec6& x) {
  ManagerInput in;
  in.t = t;
  in.x = x;
  in.x_hill = x;
  in.w = kW;
  in.pair_accel = 2.0 * 50.0 / 3000.0;
  return in;
}

std::vector<std::string> texts(GncEventLog& log) {
  std::vector<std::string> out;
  for (const GncEvent& e : log.take()) out.push_back(e.text);
  return out;
}

TEST(FlightManager, DriftTransferHoldInOrder) {
  MissionPlan plan;
  PlanPhase drift = phase("drift", Maneuver::kFreeDrift, GuidanceLawId::kNone, Vec3::Zero());
  drift.min_duration_s = 100.0;
  PlanPhase move = phase("move", Maneuver::kCwTransfer, GuidanceLawId::kContinuousLambert,
                         Vec3(-200.0, 0.0, 0.0));
  move.duration_orbits = 0.25;
  PlanPhase hold = phase("hold", Maneuver::kHold, GuidanceLawId::kLqr, Vec3(-200.0, 0.0, 0.0));
  hold.hold_min_s = 50.0;
  hold.hold_max_s = 500.0;
  hold.position_tol_m = 1.0;
  hold.speed_tol_mps = 0.01;
  PlanPhase last =
      phase("last", Maneuver::kHold, GuidanceLawId::kContinuousLambert, Vec3(-200.0, 0.0, 0.0));
  last.hold_max_s = 10.0;
  plan.phases = {drift, move, hold, last};
  FlightManager m(plan, LawSetup{}, kPeriod);
  GncEventLog log;
  EXPECT_EQ(m.phase(), 0);

  const Vec6 far = test::state(Vec3(-1000.0, 0.0, 0.0), Vec3::Zero());
  // The drift lasts its minimum duration (no S1 rule before a CW transfer).
  m.update(input(99.0, far), log);
  EXPECT_EQ(m.phase(), 0);
  m.update(input(100.0, far), log);
  EXPECT_EQ(m.phase(), 1);
  EXPECT_EQ(texts(log), std::vector<std::string>{"phase drift -> move: drift time elapsed"});
  // The law of the new phase flies it.
  EXPECT_NE(m.guidance_accel(input(101.0, far)), Vec3::Zero());

  // The transfer lasts its duration in orbits.
  const double end = 100.0 + 0.25 * kT;
  m.update(input(end - 1.0, far), log);
  EXPECT_EQ(m.phase(), 1);
  m.update(input(end, far), log);
  EXPECT_EQ(m.phase(), 2);
  EXPECT_EQ(texts(log), std::vector<std::string>{"phase move -> hold: transfer time elapsed"});

  // The hold ends inside its tolerances after its minimum time ...
  const Vec6 near = test::state(Vec3(-200.5, 0.0, 0.0), Vec3(0.005, 0.0, 0.0));
  m.update(input(end + 49.0, near), log);
  EXPECT_EQ(m.phase(), 2);
  m.update(input(end + 50.0, far), log);  // outside: keeps holding
  EXPECT_EQ(m.phase(), 2);
  m.update(input(end + 51.0, near), log);
  EXPECT_EQ(m.phase(), 3);
  EXPECT_EQ(texts(log), std::vector<std::string>{"phase hold -> last: held inside tolerances"});

  // ... and the last phase is never left.
  m.update(input(end + 5000.0, far), log);
  EXPECT_EQ(m.phase(), 3);
  EXPECT_TRUE(texts(log).empty());
}

TEST(FlightManager, HoldTimesOut) {
  MissionPlan plan;
  PlanPhase hold =
      phase("hold", Maneuver::kHold, GuidanceLawId::kContinuousLambert, Vec3(-200.0, 0.0, 0.0));
  hold.hold_min_s = 10.0;
  hold.hold_max_s = 20.0;
  plan.phases = {hold, phase("next", Maneuver::kFreeDrift, GuidanceLawId::kNone, Vec3::Zero())};
  FlightManager m(plan, LawSetup{}, kPeriod);
  GncEventLog log;
  const Vec6 off = test::state(Vec3(-210.0, 0.0, 0.0), Vec3::Zero());
  m.update(input(19.0, off), log);
  EXPECT_EQ(m.phase(), 0);
  m.update(input(20.0, off), log);
  EXPECT_EQ(m.phase(), 1);
  EXPECT_EQ(texts(log),
            std::vector<std::string>{"phase hold -> next: hold time-out, tolerances not met"});
}

TEST(FlightManager, DriftEndsOnS1BeforeATangentialTransfer) {
  // S1 = x_end - 3 pi / 2 N dz (Eq. 3.8-3.9), from the current altitude.
  MissionPlan plan;
  plan.phases = {
      phase("drift", Maneuver::kFreeDrift, GuidanceLawId::kNone, Vec3::Zero()),
      phase("raise", Maneuver::kTangentialTransfer, GuidanceLawId::kContinuousLambert,
            Vec3(-10000.0, 0.0, 0.0)),
  };
  FlightManager m(plan, LawSetup{}, kPeriod);
  GncEventLog log;
  const double z = 1000.0;
  const double s1 = -10000.0 - 1.5 * kPi * 1.0 * z;
  m.update(input(1.0, test::state(Vec3(s1 - 1.0, 0.0, z), Vec3::Zero())), log);
  EXPECT_EQ(m.phase(), 0);
  EXPECT_DOUBLE_EQ(m.s1_x_m(), s1);
  m.update(input(2.0, test::state(Vec3(s1 + 0.5, 0.0, z), Vec3::Zero())), log);
  EXPECT_EQ(m.phase(), 1);
  EXPECT_EQ(texts(log), std::vector<std::string>{"phase drift -> raise: reached S1"});
}

TEST(FlightManager, DockingLineReportsTheApproachCone) {
  MissionPlan plan;
  PlanPhase dock = phase("dock", Maneuver::kStraightLine, GuidanceLawId::kZemZev, Vec3::Zero());
  dock.docking = true;
  plan.phases = {dock};
  LawSetup setup;
  setup.docking_point_H = Vec3(-3.0, 0.0, 0.0);
  FlightManager m(plan, setup, kPeriod);
  GncEventLog log;
  const Vec6 on_axis = test::state(Vec3(-50.0, 0.0, 0.0), Vec3(0.05, 0.0, 0.0));
  const Vec6 off_axis = test::state(Vec3(-50.0, 0.0, 20.0), Vec3(0.05, 0.0, 0.0));
  m.update(input(0.0, on_axis), log);
  EXPECT_TRUE(m.inside_cone());
  EXPECT_TRUE(texts(log).empty());
  m.update(input(1.0, off_axis), log);
  EXPECT_FALSE(m.inside_cone());
  EXPECT_EQ(texts(log), std::vector<std::string>{"outside the approach cone: V-bar advance held"});
  // Outside the cone the straight-line law flies (the cone rule of §3.1.2).
  EXPECT_EQ(m.guidance_accel(input(1.0, off_axis)),
            straight_line_accel(off_axis, setup.docking_point_H, kW, dock.approach));
  m.update(input(2.0, on_axis), log);
  EXPECT_TRUE(m.inside_cone());
  EXPECT_EQ(texts(log), std::vector<std::string>{"back inside the approach cone"});
}

}  // namespace
}  // namespace rvd

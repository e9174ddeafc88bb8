// Actuator management alone: desaturation with hysteresis, the thrusters'
// cycle from a force demand, and the mass estimate from the valves.
#include <gtest/gtest.h>

#include <array>

#include "gnc/control/actuator_management.h"

namespace rvd {
namespace {

// Thesis Table 3.16: 1X..4X, 1Y..4Y, 1Z..4Z.
VehicleModel vehicle() {
  VehicleModel v;
  const std::array<Vec3, 12> pos = {
      Vec3(-2.0, 0.8, 0.8), Vec3(-2.0, -0.8, 0.8), Vec3(-2.0, -0.8, -0.8), Vec3(-2.0, 0.8, -0.8),
      Vec3(-2.0, 0.8, 0.8), Vec3(-2.0, -0.8, 0.8), Vec3(-2.0, -0.8, -0.8), Vec3(-2.0, 0.8, -0.8),
      Vec3(-2.0, 0.8, 0.8), Vec3(-2.0, -0.8, 0.8), Vec3(-2.0, -0.8, -0.8), Vec3(-2.0, 0.8, -0.8)};
  const std::array<Vec3, 12> dir = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0),
                                    Vec3(0, -1, 0), Vec3(0, 1, 0),  Vec3(0, 1, 0), Vec3(0, -1, 0),
                                    Vec3(0, 0, -1), Vec3(0, 0, -1), Vec3(0, 0, 1), Vec3(0, 0, 1)};
  for (int i = 0; i < kThrusterCount; ++i) {
    v.thrusters.position_BG_m[i] = pos[i];
    v.thrusters.direction_B[i] = dir[i];
  }
  v.thrusters.thrust_N = 10.0;
  v.com_BG_m = Vec3(-2.0, 0.0, 0.0);
  return v;
}

PwmParams pwm() {
  PwmParams p;
  p.period_s = 1.0;
  p.min_on_s = 0.02;
  p.step_s = 0.01;
  return p;
}

TEST(ActuatorManager, DesaturationHasHysteresisAndReportsIt) {
  ActuatorManager a(vehicle(), pwm(), DesaturationParams{}, 0.01);
  GncEventLog log;
  WheelState w;
  w.momentum_B = Vec3(2.0, 0.0, 0.0);
  w.fastest = 0.85;  // above start_fraction 0.8
  a.start_cycle(0, Vec3::Zero(), w, log);
  EXPECT_TRUE(a.desaturating());
  w.fastest = 0.5;  // between the two: keeps unloading
  a.start_cycle(100, Vec3::Zero(), w, log);
  EXPECT_TRUE(a.desaturating());
  w.fastest = 0.1;  // below stop_fraction 0.2
  a.start_cycle(200, Vec3::Zero(), w, log);
  EXPECT_FALSE(a.desaturating());
  const std::vector<GncEvent> events = log.take();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].text, "wheel desaturation started");
  EXPECT_EQ(events[1].text, "wheel desaturation ended");
}

TEST(ActuatorManager, ForceCycleAndMassEstimateFromTheValves) {
  const VehicleModel v = vehicle();
  ActuatorManager a(v, pwm(), DesaturationParams{}, 0.01);
  GncEventLog log;
  // +x at 5 N mean: the +x pair (2 x 10 N) for a quarter of the period.
  a.start_cycle(0, Vec3(5.0, 0.0, 0.0), WheelState{}, log);
  int open_steps = 0;
  for (Ticks k = 0; k < 100; ++k) {
    const auto valves = a.valves(k);
    int n = 0;
    for (bool o : valves) n += o;
    if (n > 0) {
      ++open_steps;
      EXPECT_EQ(n, 2);
    }
    a.account(valves, 0.01);
    if (n > 0) EXPECT_EQ(a.last_force_B(), Vec3(20.0, 0.0, 0.0));
  }
  EXPECT_EQ(open_steps, 25);
  const double flow = 2.0 * v.thrusters.thrust_N / (v.isp_s * kStandardGravity);
  EXPECT_NEAR(a.mass_kg(), v.initial_mass_kg - flow * 0.25, 1e-9);
  EXPECT_EQ(a.last_force_B(), Vec3::Zero());  // the valves are shut again
}

TEST(ActuatorManager, ThePwmDropsPulsesBelowTheMinimumOnTime) {
  ActuatorManager a(vehicle(), pwm(), DesaturationParams{}, 0.01);
  GncEventLog log;
  // 0.1 N mean: 5 ms of the pair, below min_on_s = 20 ms (Eq. 2.77).
  a.start_cycle(0, Vec3(0.1, 0.0, 0.0), WheelState{}, log);
  for (bool o : a.valves(0)) EXPECT_FALSE(o);
}

TEST(ActuatorManager, WheelsTakeTheTorqueDemand) {
  VehicleModel v = vehicle();
  v.wheel_max_torque_Nm = 0.2;
  ActuatorManager a(v, pwm(), DesaturationParams{}, 0.01);
  a.distribute_torque(Vec3(0.05, -0.1, 0.5));
  // -Z tau = demand with Z = I (Eq. 3.40), clipped to the limit.
  EXPECT_DOUBLE_EQ(a.wheel_cmd()[0], -0.05);
  EXPECT_DOUBLE_EQ(a.wheel_cmd()[1], 0.1);
  EXPECT_DOUBLE_EQ(a.wheel_cmd()[2], -0.2);
}

}  // namespace
}  // namespace rvd

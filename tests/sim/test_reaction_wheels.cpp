// Reaction-wheel assembly (sim/actuators/reaction_wheels.h): torque saturation, speed
// saturation and the body-frame sum. The model is algebra on a few numbers,
// so expectations are exact or within a couple of ulps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/actuators/reaction_wheels.h"

namespace rvd {
namespace {

ReactionWheelParams params() {
  ReactionWheelParams p;
  p.inertia_kgm2 = 0.2;
  p.max_torque_Nm = 0.2;
  p.max_speed_rad_s = 600.0;  // h_max = 120 N m s
  return p;
}

TEST(ReactionWheelsTest, TorqueWithinLimitsPassesThrough) {
  const ReactionWheelParams p = params();
  const WheelVector out = applied_wheel_torque(p, {0.0, 10.0, -50.0}, {0.1, -0.15, 0.2});
  EXPECT_EQ(out[0], 0.1);
  EXPECT_EQ(out[1], -0.15);
  EXPECT_EQ(out[2], 0.2);
  const WheelVector zero = applied_wheel_torque(p, {0, 0, 0}, {0, 0, 0});
  for (double v : zero) EXPECT_EQ(v, 0.0);
}

TEST(ReactionWheelsTest, TorqueSaturation) {
  // Commands beyond the motor's limit are clipped to it, sign kept, each
  // wheel on its own.
  const ReactionWheelParams p = params();
  const WheelVector out = applied_wheel_torque(p, {0.0, 0.0, 0.0}, {0.5, -3.0, 0.2000001});
  EXPECT_EQ(out[0], 0.2);
  EXPECT_EQ(out[1], -0.2);
  EXPECT_EQ(out[2], 0.2);
}

TEST(ReactionWheelsTest, SpeedSaturationBlocksOnlyTheIncreasingDirection) {
  const ReactionWheelParams p = params();
  const double h_max = p.max_speed_rad_s * p.inertia_kgm2;
  // At +max speed: no further positive torque, braking allowed.
  for (double h : {h_max, h_max * 1.01}) {
    const WheelVector out = applied_wheel_torque(p, {h, h, h}, {0.1, -0.1, 0.5});
    EXPECT_EQ(out[0], 0.0) << h;
    EXPECT_EQ(out[1], -0.1) << h;
    EXPECT_EQ(out[2], 0.0) << h;
  }
  // At -max speed, mirrored.
  for (double h : {-h_max, -h_max * 1.01}) {
    const WheelVector out = applied_wheel_torque(p, {h, h, h}, {-0.1, 0.1, -0.5});
    EXPECT_EQ(out[0], 0.0) << h;
    EXPECT_EQ(out[1], 0.1) << h;
    EXPECT_EQ(out[2], 0.0) << h;
  }
  // Just below the limit the wheel still accelerates.
  const WheelVector below =
      applied_wheel_torque(p, {0.999 * h_max, -0.999 * h_max, 0}, {0.1, -0.1, 0});
  EXPECT_EQ(below[0], 0.1);
  EXPECT_EQ(below[1], -0.1);
  // One wheel saturated does not affect the others.
  const WheelVector mixed = applied_wheel_torque(p, {h_max, 0.0, -h_max}, {0.1, 0.1, 0.1});
  EXPECT_EQ(mixed[0], 0.0);
  EXPECT_EQ(mixed[1], 0.1);
  EXPECT_EQ(mixed[2], 0.1);
}

TEST(ReactionWheelsTest, SpinUpStopsAtMaxSpeed) {
  // Drive one wheel at full torque for longer than it takes to reach max
  // speed (h_max / tau_max = 600 s), at the 10 ms step with the torque held
  // over each step. The limit is checked at the start of a step, so the
  // wheel may overshoot by at most one step's worth, tau_max * dt; after
  // that it holds. Reversing the command brings it back down.
  const ReactionWheelParams p = params();
  const double h_max = p.max_speed_rad_s * p.inertia_kgm2, dt = 0.01;
  WheelVector h{0, 0, 0};
  double h_peak = 0;
  for (int k = 0; k < 70000; ++k) {  // 700 s
    const WheelVector tau = applied_wheel_torque(p, h, {1.0, 0, 0});
    h[0] += tau[0] * dt;
    h_peak = std::max(h_peak, h[0]);
  }
  EXPECT_GE(h_peak, h_max);
  EXPECT_LE(h_peak, h_max + p.max_torque_Nm * dt * (1 + 1e-12));
  EXPECT_EQ(h[0], h_peak);  // held at the limit, not oscillating
  const WheelVector brake = applied_wheel_torque(p, h, {-1.0, 0, 0});
  EXPECT_EQ(brake[0], -p.max_torque_Nm);
}

TEST(ReactionWheelsTest, WheelVectorInBodyFrame) {
  // Default assembly: one wheel per body axis, so the sum is the vector
  // itself.
  const ReactionWheelParams p = params();
  const Vec3 v = wheel_vector_B(p, {1.5, -2.0, 0.25});
  EXPECT_EQ(v, Vec3(1.5, -2.0, 0.25));
  // Tilted axes: sum of a_i s_i.
  ReactionWheelParams tilted = p;
  const Vec3 a0 = Vec3(1, 1, 0).normalized(), a1 = Vec3(0, 1, 1).normalized(),
             a2 = Vec3(1, 0, 1).normalized();
  tilted.axis_B = {a0, a1, a2};
  const Vec3 sum = wheel_vector_B(tilted, {2.0, -1.0, 3.0});
  const Vec3 want = 2.0 * a0 - 1.0 * a1 + 3.0 * a2;
  EXPECT_LT((sum - want).norm(), 4 * std::numeric_limits<double>::epsilon() * want.norm());
}

}  // namespace
}  // namespace rvd

// PID attitude law on the quaternion error (thesis Eq. 2.64-2.65).
#include <gtest/gtest.h>

#include <cmath>

#include "common/rotation.h"
#include "gnc/control/attitude_control.h"

namespace rvd {
namespace {

AttitudeLqrParams pid_params() {
  AttitudeLqrParams p;
  p.law = AttitudeLaw::kPid;
  p.J_B = Vec3(2000.0, 4500.0, 5000.0).asDiagonal();
  p.orbit_rate_rad_s = 0.0;  // an inertial hold: each axis is J theta'' = u
  p.pid_natural_freq_rad_s = 0.02;
  p.pid_damping = 0.9;
  p.pid_integral_time_s = 0.0;
  return p;
}

TEST(AttitudePid, GainsAreTheSecondOrderDesignOfEachAxis) {
  // u = -2 wn^2 J e - 2 zeta wn J omega, with e = sin(theta / 2) about the axis.
  const AttitudeLqrParams p = pid_params();
  const AttitudeLqr pid(p);
  const double theta = 0.01;
  for (int axis = 0; axis < 3; ++axis) {
    const Quat q = quat_from_rotation_vector(Vec3::Unit(axis) * theta);
    const Vec3 u = pid.torque(q, Vec3::Unit(axis) * 1e-3, Vec3::Zero());
    const double J = p.J_B(axis, axis);
    EXPECT_NEAR(u[axis], -2.0 * 4e-4 * J * std::sin(theta / 2) - 2.0 * 0.9 * 0.02 * J * 1e-3,
                1e-12);
  }
}

TEST(AttitudePid, StepResponseIsTheDampedSecondOrderOne) {
  // Small-angle single-axis loop theta'' + 2 zeta wn theta' + wn^2 theta = 0:
  // from 2 deg at rest the overshoot is exp(-pi zeta / sqrt(1 - zeta^2)) = 0.15 %
  // at t = pi / (wn sqrt(1 - zeta^2)) = 360 s, and after 5 / (zeta wn) = 278 s
  // the error is below 1 % of the step.
  const AttitudeLqrParams p = pid_params();
  const AttitudeLqr pid(p);
  const double J = p.J_B(1, 1);
  double theta = 2.0 * kDegToRad, rate = 0.0, min_theta = theta, at_278 = 0.0;
  const double dt = 0.01;
  for (int k = 0; k < 80000; ++k) {
    if (k == 27800) at_278 = theta;
    const Quat q = quat_from_rotation_vector(Vec3(0.0, theta, 0.0));
    const double u = pid.torque(q, Vec3(0.0, rate, 0.0), Vec3::Zero()).y();
    rate += u / J * dt;
    theta += rate * dt;
    min_theta = std::min(min_theta, theta);
  }
  const double overshoot = std::exp(-kPi * 0.9 / std::sqrt(1.0 - 0.81));
  EXPECT_NEAR(-min_theta / (2.0 * kDegToRad), overshoot, 5e-4);
  EXPECT_LT(std::abs(at_278), 0.01 * 2.0 * kDegToRad);
}

TEST(AttitudePid, IntegralIsClampedToItsTorqueLimit) {
  AttitudeLqrParams p = pid_params();
  p.pid_integral_time_s = 100.0;
  p.integral_max_torque_Nm = 0.01;
  AttitudeLqr pid(p);
  const Quat q = quat_from_rotation_vector(Vec3(0.1, 0.0, 0.0));
  for (int k = 0; k < 100000; ++k) pid.integrate(q, 0.1);
  const double kp = 2.0 * 4e-4 * 2000.0;
  const Vec3 u = pid.torque(Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(u.x(), -0.01, 1e-12);  // the integral's torque alone, at its limit
  EXPECT_GT(kp, 0.0);
}

}  // namespace
}  // namespace rvd

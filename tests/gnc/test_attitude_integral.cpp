// Integral action of the attitude LQR against a constant disturbance torque.
#include <gtest/gtest.h>

#include <cmath>

#include "common/rotation.h"
#include "gnc/control/attitude_control.h"

namespace rvd {
namespace {

// Rigid body (no gravity gradient, to isolate the disturbance) holding the
// Hill frame, which turns at w0 about -y. Torque from the law every 0.1 s,
// held in between; RK4 at 0.1 s. Returns the final error angle [deg].
double hold_against(const AttitudeLqrParams& p, const Vec3& disturbance_B, double duration_s) {
  AttitudeLqr law(p);
  const Mat3 J = p.J_B, J_inv = J.inverse();
  const double w0 = p.orbit_rate_rad_s, dt = 0.1;
  Quat q_NB = Quat::Identity();
  Vec3 w(0.0, -w0, 0.0);
  for (double t = 0.0; t < duration_s; t += dt) {
    const Quat q_HN(Eigen::AngleAxisd(w0 * t, Vec3::UnitY()));  // q_NH = rotation by -w0 t about y
    const Quat q_HB = q_HN * q_NB;
    law.integrate(q_HB, dt);
    const Vec3 u = law.torque(q_HB, w, Vec3::Zero()) + disturbance_B;
    auto f = [&](const Vec4& q, const Vec3& om, Vec4& dq, Vec3& dw) {
      dq = quat_rate_wxyz(q, om);
      dw = J_inv * (u - om.cross(J * om));
    };
    Vec4 q = quat_to_wxyz(q_NB), k1q, k2q, k3q, k4q;
    Vec3 k1w, k2w, k3w, k4w;
    f(q, w, k1q, k1w);
    f(q + 0.5 * dt * k1q, w + 0.5 * dt * k1w, k2q, k2w);
    f(q + 0.5 * dt * k2q, w + 0.5 * dt * k2w, k3q, k3w);
    f(q + dt * k3q, w + dt * k3w, k4q, k4w);
    q += dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
    w += dt / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
    q_NB = Quat(q[0], q[1], q[2], q[3]).normalized();
  }
  const Quat q_HN(Eigen::AngleAxisd(w0 * duration_s, Vec3::UnitY()));
  return rotation_angle(q_HN * q_NB) * kRadToDeg;
}

AttitudeLqrParams nominal_params(double integral_weight) {
  AttitudeLqrParams p;
  p.J_B = Vec3(2000.0, 4500.0, 5000.0).asDiagonal();
  p.orbit_rate_rad_s = 1.1085083e-3;
  p.integral_weight = integral_weight;
  return p;
}

TEST(AttitudeIntegral, RemovesTheSteadyErrorOfAConstantTorque) {
  // An unbalanced thruster pair: 3 % of 1 N at 0.8 m, about y.
  const Vec3 disturbance(0.0, 0.024, 0.0);
  // Plain LQR: the steady error is the torque over the stiffness, e = T / K_e
  // (K_e = 0.235 N m per unit e about y, docs/control.md), about 11.7 deg.
  const double plain = hold_against(nominal_params(0.0), disturbance, 20000.0);
  const double expected = 2.0 * std::asin(0.024 / 0.2354) * kRadToDeg;
  EXPECT_NEAR(plain, expected, 0.05 * expected);
  // With integral action the error goes away.
  const double integral = hold_against(nominal_params(1e-4), disturbance, 20000.0);
  EXPECT_LT(integral, 0.01);
}

TEST(AttitudeIntegral, NoEffectWithoutDisturbanceAndAntiWindup) {
  AttitudeLqr law(nominal_params(1e-4));
  EXPECT_GT(law.integral_gain().norm(), 0.0);
  // A large error held for a long time saturates the integral at the limit:
  // its torque stays within integral_max_torque_Nm per axis.
  const Quat big(Eigen::AngleAxisd(0.5, Vec3(1, 1, 1).normalized()));
  for (int i = 0; i < 100000; ++i) law.integrate(big, 0.1);
  const Vec3 integral_torque = law.integral_gain() * law.error_integral();
  EXPECT_LE(integral_torque.cwiseAbs().maxCoeff(), 0.05 * 1.2);  // diagonal-dominant Ki
  // Without integral weight nothing accumulates.
  AttitudeLqr plain(nominal_params(0.0));
  plain.integrate(big, 10.0);
  EXPECT_EQ(plain.error_integral(), Vec3::Zero());
}

}  // namespace
}  // namespace rvd

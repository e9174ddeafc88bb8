// Curvilinear relative coordinates against exact orbit geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "gnc/guidance/curvilinear.h"
#include "support/test_support.h"

namespace rvd {
namespace {

constexpr double kR = 6871.0e3;
using test::kMu;

using test::state;

// A chaser on a coplanar circular orbit h below the target, theta ahead:
// its Hill-frame state from the exact inertial geometry (independent of the
// code under test). Hill frame of the target at angle 0; the frame turns at
// w0 about -y.
Vec6 circular_chaser(double h, double theta) {
  const double r = kR - h;
  const double w0 = std::sqrt(kMu / (kR * kR * kR));
  const double wc = std::sqrt(kMu / (r * r * r));
  // Position from the Earth's centre in H axes: r [sin theta, 0, -cos theta].
  const Vec3 rho(r * std::sin(theta), 0.0, -r * std::cos(theta));
  // Inertial velocity of the chaser in H axes, minus the frame's transport
  // velocity omega x rho with omega_HN_H = [0, -w0, 0]; the target's origin
  // is at rest in H.
  const Vec3 v_inertial = r * wc * Vec3(std::cos(theta), 0.0, std::sin(theta));
  const Vec3 omega(0.0, -w0, 0.0);
  const Vec3 v_rel = v_inertial - omega.cross(rho);
  return state(rho + Vec3(0, 0, kR), v_rel);
}

TEST(Curvilinear, CircularOrbitHasConstantAltitudeAndArcRate) {
  const double w0 = std::sqrt(kMu / (kR * kR * kR));
  for (double h : {-3000.0, 500.0, 3000.0}) {
    const double r = kR - h;
    const double wc = std::sqrt(kMu / (r * r * r));
    for (double arc : {-30000.0, -17137.0, 0.0, 5000.0}) {
      const Vec6 c = curvilinear_from_rectilinear(circular_chaser(h, arc / kR), kR);
      EXPECT_NEAR(c[0], arc, 1e-6) << h << " " << arc;
      EXPECT_NEAR(c[2], h, 1e-6);
      EXPECT_NEAR(c[5], 0.0, 1e-9);  // no radial rate on a circle
      // Arc rate: R (wc - w0), which CW approximates as 1.5 w0 h.
      EXPECT_NEAR(c[3], kR * (wc - w0), 1e-9);
      EXPECT_NEAR(c[3], 1.5 * w0 * h, 1.5 * w0 * h * h / kR * 2.0 + 1e-12);
    }
  }
}

TEST(Curvilinear, RectilinearCoordinatesSeeTheCurvature) {
  // The same chaser, 17 km behind on the target's orbit: rectilinear z is
  // x^2 / (2R) below the V-bar tangent; curvilinear z is zero.
  const Vec6 s = circular_chaser(0.0, -17137.0 / kR);
  EXPECT_NEAR(s[2], 17137.0 * 17137.0 / (2.0 * kR), 0.01);
  EXPECT_NEAR(curvilinear_from_rectilinear(s, kR)[2], 0.0, 1e-6);
}

TEST(Curvilinear, RoundTripAndSmallSeparations) {
  const Vec6 s = state(Vec3(-4000.0, 35.0, 1200.0), Vec3(0.8, -0.02, -0.3));
  const Vec6 back = rectilinear_from_curvilinear(curvilinear_from_rectilinear(s, kR), kR);
  EXPECT_LT((back - s).head<3>().norm(), 1e-8);
  EXPECT_LT((back - s).tail<3>().norm(), 1e-11);
  // Near the target the two coincide up to terms of order separation / R:
  // position d^2 / (2R), velocity d v / R (the radial rate of a V-bar motion
  // seen from the Earth's centre).
  const Vec6 near = state(Vec3(-3.5, 0.01, 0.02), Vec3(0.03, 0.0, 0.0));
  const Vec6 c = curvilinear_from_rectilinear(near, kR);
  const double d = near.head<3>().norm(), v = near.tail<3>().norm();
  EXPECT_LT((c - near).head<3>().norm(), d * d / kR);
  EXPECT_LT((c - near).tail<3>().norm(), 2.0 * d * v / kR);
  EXPECT_GT((c - near).tail<3>().norm(), 0.5 * d * v / kR);  // and the term is there
}

TEST(Curvilinear, AccelerationAxes) {
  // At the origin the curvilinear axes are the Hill axes.
  const Vec6 origin = Vec6::Zero();
  const Vec3 a(1.0, 2.0, 3.0);
  EXPECT_LT((hill_accel_from_curvilinear(a, origin, kR) - a).norm(), 1e-12);
  // Ahead by theta on the orbit: along-track is the V-bar turned by theta
  // towards the Earth, down points at the Earth's centre.
  const double theta = 0.01;
  const Vec6 s = circular_chaser(0.0, theta);
  const Vec3 along = hill_accel_from_curvilinear(Vec3::UnitX(), s, kR);
  const Vec3 down = hill_accel_from_curvilinear(Vec3::UnitZ(), s, kR);
  const Vec3 cross = hill_accel_from_curvilinear(Vec3::UnitY(), s, kR);
  EXPECT_LT((along - Vec3(std::cos(theta), 0, std::sin(theta))).norm(), 1e-12);
  EXPECT_LT((down - Vec3(-std::sin(theta), 0, std::cos(theta))).norm(), 1e-12);
  EXPECT_LT((cross - Vec3::UnitY()).norm(), 1e-12);
  // And the rate of the curvilinear state follows: an along-track velocity
  // maps to a pure arc rate.
  const Vec6 moving = state(s.head<3>(), 0.2 * along);
  const Vec6 c = curvilinear_from_rectilinear(moving, kR);
  EXPECT_NEAR(c[3], 0.2, 1e-12);
  EXPECT_NEAR(c[5], 0.0, 1e-12);
}

}  // namespace
}  // namespace rvd

// Guidance laws against the closed-form maneuvers of thesis §3.1.1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/cw.h"
#include "gnc/guidance/guidance.h"
#include "support/test_support.h"

namespace rvd {
namespace {

using test::kMu;
const double kW = test::kW_exact;  // sqrt(kMu / 6871 km^3)
const double kT = 2.0 * kPi / kW;

using test::state;

// S1 at the drift speed of its altitude, S2 at rest (thesis Table 3.1).
const Vec6 kS1 = state(Vec3(-3000.0 - 1.5 * kPi * 3000.0, 0, 3000), Vec3(1.5 * kW * 3000, 0, 0));
const Vec6 kS2 = state(Vec3(-3000, 0, 0), Vec3::Zero());
const Vec6 kS3 = state(Vec3(-500, 0, 0), Vec3::Zero());

TEST(ContinuousLambert, OrbitRaisingIsTheConstantThrustOfEq38) {
  // gamma_x = -w^2 dz / (4 pi) with dz = 0 - 3000 m.
  const double gamma_x = kW * kW * 3000.0 / (4.0 * kPi);
  // Least energy over 16 pieces chooses the same profile: the constant
  // tangential thrust is the minimum-energy raise over one orbit.
  for (int segments : {1, 2, 16}) {
    const Vec3 a = continuous_lambert_accel(kS1, kS2, kW, kT, segments);
    EXPECT_NEAR(a.x(), gamma_x, 1e-9 * gamma_x) << segments;
    EXPECT_NEAR(a.y(), 0.0, 1e-12);
    EXPECT_NEAR(a.z(), 0.0, 1e-9 * gamma_x) << segments;
  }
  // 3000 kg times gamma_x is the thesis' ideal force, 0.8801 N.
  EXPECT_NEAR(3000.0 * gamma_x, 0.8801, 1e-4);
}

TEST(ContinuousLambert, RadialTransferIsTheConstantThrustOfEq314) {
  const double gamma_z = kW * kW * 2500.0 / (4.0 * kPi);
  for (int segments : {1, 2}) {
    const Vec3 a = continuous_lambert_accel(kS2, kS3, kW, kT, segments);
    EXPECT_NEAR(a.x(), 0.0, 1e-9 * gamma_z) << segments;
    EXPECT_NEAR(a.z(), gamma_z, 1e-9 * gamma_z) << segments;
  }
  EXPECT_NEAR(3000.0 * gamma_z, 0.7334, 1e-4);
}

TEST(ContinuousLambert, ExactTargetsAreHitInOpenLoop) {
  // Whatever the geometry, the two-segment solution flown open loop (first
  // half, then the re-solved second half) lands on the target: it solves the
  // four in-plane conditions exactly.
  const Vec6 start = state(Vec3(-4000, 0, 800), Vec3(0.3, 0, -0.2));
  const Vec6 target = state(Vec3(-1000, 0, 0), Vec3::Zero());
  const double t_go = 3000.0;
  const Vec3 a1 = continuous_lambert_accel(start, target, kW, t_go, 2, 1e9);
  const Vec6 mid = cw_propagate(start, kW, t_go / 2, a1);
  const Vec3 a2 = continuous_lambert_accel(mid, target, kW, t_go / 2, 2, 1e9);
  const Vec6 end = cw_propagate(mid, kW, t_go / 2, a2);
  EXPECT_LT((end.head<3>() - target.head<3>()).norm(), 1e-6);
  EXPECT_LT((end.tail<3>() - target.tail<3>()).norm(), 1e-9);
}

// Closed loop on the CW plant with the law re-evaluated every second, the
// acceleration held in between (as the flight software does).
Vec6 fly(const Vec6& start, const Vec6& target, double duration, int segments) {
  Vec6 x = start;
  const double step = 1.0;
  for (double t = 0.0; t < duration - 5.0; t += step) {
    const Vec3 a = continuous_lambert_accel(x, target, kW, duration - t, segments);
    x = cw_propagate(x, kW, step, a);
  }
  // Coast the last seconds.
  return cw_propagate(x, kW, duration - std::floor((duration - 5.0) / step + 1.0) * step);
}

TEST(ContinuousLambert, ClosedLoopFromAnOffNominalStart) {
  // 20 m and 2 cm/s off the nominal S1: the two-segment law still arrives on
  // S2 at rest; the single-segment least squares cannot null all four
  // conditions with two unknowns and ends metres away.
  Vec6 start = kS1;
  start.head<3>() += Vec3(20.0, 0.0, -15.0);
  start.tail<3>() += Vec3(0.02, 0.0, 0.01);
  const Vec6 two = fly(start, kS2, kT, 2);
  EXPECT_LT((two.head<3>() - kS2.head<3>()).norm(), 0.05);
  EXPECT_LT(two.tail<3>().norm(), 1e-3);
  const Vec6 one = fly(start, kS2, kT, 1);
  EXPECT_GT((one.head<3>() - kS2.head<3>()).norm(), (two.head<3>() - kS2.head<3>()).norm());
}

// Delta-V of the closed loop above (sum over the cycles of |a| dt, per axis).
struct Flown {
  Vec6 end;
  double delta_v_mps = 0.0;
};
Flown fly_counting(const Vec6& start, const Vec6& target, double duration, int segments) {
  Flown f;
  Vec6 x = start;
  for (double t = 0.0; t < duration - 5.0; t += 1.0) {
    const Vec3 a = continuous_lambert_accel(x, target, kW, duration - t, segments);
    f.delta_v_mps += a.cwiseAbs().sum();
    x = cw_propagate(x, kW, 1.0, a);
  }
  f.end = cw_propagate(x, kW, duration - std::floor((duration - 5.0) + 1.0));
  return f;
}

TEST(ContinuousLambert, LeastEnergyRemovesAnUnplannedOscillationCheaply) {
  // S1 with a 200 m in-plane oscillation on top of the drift (what an
  // eccentric target orbit leaves at S1): the drift speed 10 cm/s short of
  // that of its altitude, the centre of the oscillation 200 m higher.
  Vec6 start = kS1;
  start[3] -= 0.1;
  // In CW terms the oscillation is about z_c = 4 z - 2 x' / w (181 m above
  // S1) with amplitude A = |z - z_c|. The cheapest way known: the constant
  // raise from z_c and two V-bar impulses of w A / 4 each for the
  // oscillation.
  const double z_c = 4.0 * start[2] - 2.0 * start[3] / kW;
  const double amplitude = std::abs(start[2] - z_c);
  const double ideal = kW * kW * z_c / (4.0 * kPi) * kT + 0.5 * kW * amplitude;
  const Flown halves = fly_counting(start, kS2, kT, 2);
  const Flown least = fly_counting(start, kS2, kT, 16);
  for (const Flown* f : {&halves, &least}) {
    EXPECT_LT((f->end.head<3>() - kS2.head<3>()).norm(), 0.5);
    EXPECT_LT(f->end.tail<3>().norm(), 3e-3);
  }
  // The two halves answer with a constant R-bar thrust; least energy mostly
  // with V-bar thrust, twice as effective on the oscillation.
  EXPECT_LT(least.delta_v_mps, 1.03 * ideal);
  EXPECT_GT(halves.delta_v_mps, least.delta_v_mps + 0.1);
  std::printf("ideal %.4f m/s, least energy %.4f, two halves %.4f\n", ideal, least.delta_v_mps,
              halves.delta_v_mps);
}

TEST(ContinuousLambert, LeastEnergyAboutTheDesignKeepsTheRadialTransfer) {
  // Over one orbit a V-bar displacement is cheaper with V-bar thrust (a
  // drift): plain least energy would turn the thesis' radial transfer into
  // another maneuver. The flight software passes the leg's design thrust.
  const Vec3 a = continuous_lambert_accel(kS2, kS3, kW, kT, 16);
  EXPECT_GT(std::abs(a.x()), 0.1 * std::abs(a.z()));
  // About the design thrust of Eq. 3.14 the profile is that design.
  const double gamma_z = kW * kW * 2500.0 / (4.0 * kPi);
  const Vec3 b = continuous_lambert_accel(kS2, kS3, kW, kT, 16, 400.0, Vec3(0, 0, gamma_z));
  EXPECT_NEAR(b.x(), 0.0, 1e-9 * gamma_z);
  EXPECT_NEAR(b.z(), gamma_z, 1e-9 * gamma_z);
}

TEST(ContinuousLambert, CoastOfTheCwModelGivesTheCwLaw) {
  const Vec6 start = state(Vec3(-4000, 5, 800), Vec3(0.3, 0.01, -0.2));
  const Vec6 target = state(Vec3(-1000, 0, 0), Vec3::Zero());
  for (int segments : {1, 2, 8}) {
    const Vec3 a = continuous_lambert_accel(start, target, kW, 3000.0, segments);
    const Vec3 b = continuous_lambert_accel_from_coast(start, cw_transition(kW, 3000.0) * start,
                                                       target, kW, 3000.0, segments);
    EXPECT_EQ(a, b) << segments;
  }
}

TEST(ContinuousLambert, OutOfPlaneOffsetIsRemoved) {
  // A constant H-bar thrust over one full orbit moves nothing (y_p(T) = 0), so
  // the two-segment law holds H-bar on a rolling horizon instead: a 10 m
  // offset is removed during the transfer.
  Vec6 start = kS2;
  start[1] = 10.0;
  const Vec6 end = fly(start, kS3, kT, 2);
  EXPECT_LT(std::abs(end[1]), 0.05);
  EXPECT_LT(std::abs(end[4]), 1e-3);
}

TEST(ContinuousLambert, NoTimeLeftMeansNoThrust) {
  EXPECT_EQ(continuous_lambert_accel(kS1, kS2, kW, 0.0, 2), Vec3::Zero());
  EXPECT_EQ(continuous_lambert_accel(kS1, kS2, kW, -3.0, 1), Vec3::Zero());
}

TEST(StraightLine, HoldsVbarWithTheFeedforwardOfForcedMotion) {
  // On the V-bar at the cruise speed, the law must command exactly the
  // R-bar acceleration 2 w v that forced straight-line motion needs, and
  // nothing else (thesis §3.1.1; the cost is 2 w L).
  StraightLineParams p;
  const Vec3 dock(-3.5, 0, 0);
  const Vec6 x = state(Vec3(-400, 0, 0), Vec3(p.cruise_speed_mps, 0, 0));
  const Vec3 a = straight_line_accel(x, dock, kW, p);
  EXPECT_NEAR(a.x(), 0.0, 1e-15);
  EXPECT_NEAR(a.y(), 0.0, 1e-15);
  EXPECT_NEAR(a.z(), 2.0 * kW * p.cruise_speed_mps, 1e-15);
}

TEST(StraightLine, FliesTheSpeedProfileAndArrivesOnTheAxis) {
  StraightLineParams p;
  const Vec3 dock(-3.5, 0, 0);
  Vec6 x = state(Vec3(-500, 2.0, -3.0), Vec3::Zero());
  double t = 0.0, dv = 0.0;
  bool slowed = false;
  while (x[0] < dock.x() && t < 20000.0) {
    const Vec3 a = straight_line_accel(x, dock, kW, p);
    dv += a.cwiseAbs().sum() * 1.0;
    x = cw_propagate(x, kW, 1.0, a);
    t += 1.0;
    const double d = dock.x() - x[0];
    if (d > p.slow_distance_m + 5.0 && t > 1500.0) {
      EXPECT_NEAR(x[3], p.cruise_speed_mps, 2e-3);
    }
    if (d < p.slow_distance_m - 20.0) {
      EXPECT_NEAR(x[3], p.final_speed_mps, 2e-3);
      slowed = true;
    }
  }
  EXPECT_TRUE(slowed);
  EXPECT_LT(std::hypot(x[1], x[2]), 0.01);
  EXPECT_NEAR(x[3], p.final_speed_mps, 1e-3);
  // Propellant-equivalent delta-V close to the plan: 2 w L for the hold,
  // 0.1 to start, 0.07 to slow, plus the lateral correction.
  EXPECT_NEAR(dv, 2.0 * kW * 496.5 + 0.17, 0.03);
}

TEST(StraightLine, OutsideTheConeTheAdvanceStops) {
  StraightLineParams p;
  const Vec3 dock(-3.5, 0, 0);
  // 100 m out the cone allows 0.2 + 96.5 tan 10 deg = 17.2 m; 25 m is outside.
  EXPECT_FALSE(inside_approach_cone(96.5, 25.0, p));
  EXPECT_TRUE(inside_approach_cone(96.5, 15.0, p));
  const Vec6 x = state(Vec3(-100, 0, -25), Vec3(p.cruise_speed_mps, 0, 0));
  const Vec3 a = straight_line_accel(x, dock, kW, p);
  // Braking towards zero V-bar speed (the CW coupling term is zero here: z' = 0).
  EXPECT_NEAR(a.x(), -p.speed_gain_per_s * p.cruise_speed_mps, 1e-12);
}

}  // namespace
}  // namespace rvd

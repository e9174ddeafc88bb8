// The guidance-law registry: one table of names, ids and legs, and the laws
// it builds fly the CW model on their own (no flight software around them).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/cw.h"
#include "gnc/guidance/guidance.h"
#include "gnc/guidance/law_registry.h"
#include "support/test_support.h"

namespace rvd {
namespace {

const double kW = test::kW;
const double kT = 2.0 * kPi / kW;

std::vector<std::string> names(unsigned legs) {
  std::vector<std::string> out;
  for (const char* n : guidance_law_names(legs)) out.emplace_back(n);
  return out;
}

TEST(LawRegistry, NamesAndIdsRoundTrip) {
  ASSERT_EQ(guidance_laws().size(), 9u);
  for (const GuidanceLawEntry& e : guidance_laws()) {
    ASSERT_NE(find_guidance_law(e.name), nullptr) << e.name;
    EXPECT_EQ(find_guidance_law(e.name)->id, e.id);
    EXPECT_EQ(find_guidance_law(e.id), &e);
    EXPECT_STREQ(guidance_law_name(e.id), e.name);
    EXPECT_NE(e.legs, 0u) << e.name;
  }
  EXPECT_EQ(find_guidance_law("no_such_law"), nullptr);
  EXPECT_EQ(find_guidance_law(GuidanceLawId::kNone), nullptr);
  EXPECT_STREQ(guidance_law_name(GuidanceLawId::kNone), "none");
}

TEST(LawRegistry, ListsPerLegAreTheScenarioReadersInOrder) {
  // The scenario reader's error messages list these, in this order.
  using V = std::vector<std::string>;
  EXPECT_EQ(names(kTransferLegs),
            (V{"continuous_lambert", "modified_zemzev", "lqr", "relative_lambert", "pd_tracking"}));
  EXPECT_EQ(names(kHoldLegs), (V{"continuous_lambert", "modified_zemzev", "lqr", "pd_tracking"}));
  EXPECT_EQ(names(kLineLegs), (V{"straight_line"}));
  EXPECT_EQ(names(kDockingLegs), (V{"straight_line", "zemzev", "apn", "glideslope"}));
}

TEST(LawRegistry, LegsOfAPhase) {
  PlanPhase p;
  p.maneuver = Maneuver::kFreeDrift;
  EXPECT_EQ(legs_of(p), kTransferLegs);
  p.maneuver = Maneuver::kHohmann;
  EXPECT_EQ(legs_of(p), kTransferLegs);
  p.maneuver = Maneuver::kHold;
  EXPECT_EQ(legs_of(p), kHoldLegs);
  p.maneuver = Maneuver::kStraightLine;
  EXPECT_EQ(legs_of(p), kLineLegs);
  p.docking = true;
  EXPECT_EQ(legs_of(p), kDockingLegs);
}

GuidanceContext context(double t, const Vec6& x) {
  GuidanceContext c;
  c.t = t;
  c.x = x;
  c.x_hill = x;
  c.w = kW;
  c.pair_accel = 2.0 * 50.0 / 3000.0;
  c.leg_end_s = 0.5 * kT;
  return c;
}

TEST(LawRegistry, LawsThatDoNotApplyToTheLegFlyNoThrust) {
  LawSetup s;
  s.phase.maneuver = Maneuver::kHold;
  s.phase.law = GuidanceLawId::kRelativeLambert;  // not a hold law
  const Vec6 x = test::state(Vec3(-100.0, 0.0, 5.0), Vec3(0.1, 0.0, 0.0));
  EXPECT_EQ(make_guidance_law(s)->accel(context(0.0, x)), Vec3::Zero());
  s.phase.maneuver = Maneuver::kFreeDrift;
  s.phase.law = GuidanceLawId::kNone;
  EXPECT_EQ(make_guidance_law(s)->accel(context(0.0, x)), Vec3::Zero());
}

TEST(LawRegistry, ALineToAPointIsFlownByTheStraightLineLaw) {
  LawSetup s;
  s.phase.maneuver = Maneuver::kStraightLine;
  s.phase.target_H_m = Vec3(-100.0, 0.0, 0.0);
  s.phase.law = GuidanceLawId::kStraightLine;
  const Vec6 x0 = test::state(Vec3(-300.0, 0.0, 0.0), Vec3::Zero());
  const Vec6 x = test::state(Vec3(-250.0, 0.5, 1.0), Vec3(0.1, 0.0, 0.0));
  auto law = make_guidance_law(s);
  GncEventLog events;
  double end = 0.0;
  law->enter(context(0.0, x0), &end, events);
  EXPECT_EQ(
      law->accel(context(10.0, x)),
      straight_line_to_point_accel(x, x0.head<3>(), s.phase.target_H_m, kW, s.phase.approach));
}

// The thesis' tangential transfer (Eq. 3.8: from a drift orbit 1 km above
// to rest on V-bar in one orbit, starting on S1) flown by a law built
// through the registry, in closed loop on the CW model: it ends on its end
// point at rest. The last seconds coast (a Lambert-type law re-solved with
// a vanishing time-to-go asks for unbounded thrust).
void expect_transfer_ends_at_rest(GuidanceLawId id, double tol_m, double tol_mps) {
  LawSetup s;
  s.phase.maneuver = Maneuver::kTangentialTransfer;
  s.phase.law = id;
  s.phase.target_H_m = Vec3(-10000.0, 0.0, 0.0);
  s.phase.duration_orbits = 1.0;
  s.phase.coast_s = 2.0;
  std::unique_ptr<GuidanceLaw> law = make_guidance_law(s);
  const double z0 = 1000.0;
  const Vec6 start =
      test::state(Vec3(-10000.0 - 1.5 * kPi * z0, 0.0, z0), Vec3(1.5 * kW * z0, 0.0, 0.0));
  GncEventLog events;
  double end_s = s.phase.duration_orbits * kT;
  GuidanceContext c0 = context(0.0, start);
  c0.leg_end_s = end_s;
  law->enter(c0, &end_s, events);
  const test::CwFlight f = test::fly_cw(
      start, end_s,
      [&](const Vec6& x, double t) {
        GuidanceContext c = context(t, x);
        c.leg_end_s = end_s;
        law->update(c, events);
        return law->accel(c);
      },
      kW);
  EXPECT_LT((f.end.head<3>() - s.phase.target_H_m).norm(), tol_m) << guidance_law_name(id);
  EXPECT_LT(f.end.tail<3>().norm(), tol_mps) << guidance_law_name(id);
  EXPECT_GT(f.dv, 0.0);
}

TEST(LawRegistry, ContinuousLambertFliesACwTransfer) {
  expect_transfer_ends_at_rest(GuidanceLawId::kContinuousLambert, 0.01, 1e-3);
}

TEST(LawRegistry, ModifiedZemZevFliesACwTransfer) {
  expect_transfer_ends_at_rest(GuidanceLawId::kModifiedZemZev, 0.1, 0.01);
}

TEST(LawRegistry, LqrFliesACwTransfer) {
  expect_transfer_ends_at_rest(GuidanceLawId::kLqr, 0.01, 1e-4);
}

TEST(LawRegistry, PdTrackingFliesACwTransfer) {
  expect_transfer_ends_at_rest(GuidanceLawId::kPdTracking, 0.01, 1e-4);
}

}  // namespace
}  // namespace rvd

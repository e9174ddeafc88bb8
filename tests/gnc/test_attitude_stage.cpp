// The attitude stage alone: its reference (the Hill frame; the target's axes
// from the camera on the docking line) and the torque about it.
#include <gtest/gtest.h>

#include "common/rotation.h"
#include "gnc/control/attitude_stage.h"

namespace rvd {
namespace {

AttitudeInput input(const NavSolution& nav, double range_m, bool docking) {
  AttitudeInput in;
  in.nav = &nav;
  in.r_est_H = Vec3(-range_m, 0.0, 0.0);
  in.range_m = range_m;
  in.docking = docking;
  return in;
}

TEST(AttitudeStage, HoldsTheHillFrameWithoutTheCamera) {
  AttitudeStage s(AttitudeLqrParams{}, AttitudeReferenceParams{}, RangeBearingSensorModel{},
                  Vec3::Zero(), 0.1, false);
  GncEventLog log;
  NavSolution nav;
  nav.valid = true;
  EXPECT_TRUE(s.update(input(nav, 100.0, false), log).allFinite());
  EXPECT_TRUE(s.q_HR().isApprox(Quat::Identity()));
  EXPECT_FALSE(s.aligned_on_target());
}

TEST(AttitudeStage, AlignsOnTheTargetAxesInsideTheCameraRange) {
  AttitudeReferenceParams ref;
  ref.camera_alignment = true;
  ref.max_range_m = 10.0;
  AttitudeStage s(AttitudeLqrParams{}, ref, RangeBearingSensorModel{}, Vec3::Zero(), 0.1, false);
  GncEventLog log;
  NavSolution nav;
  nav.valid = true;
  nav.camera_attitude_valid = true;
  const Vec3 tilt(0.0, 0.0, 0.01);  // the target turned 0.01 rad about R-bar
  nav.q_BT = quat_from_rotation_vector(tilt);
  s.update(input(nav, 20.0, true), log);  // too far
  EXPECT_FALSE(s.aligned_on_target());
  s.update(input(nav, 5.0, false), log);  // not the docking line
  EXPECT_FALSE(s.aligned_on_target());
  s.update(input(nav, 5.0, true), log);  // the first measurement is taken whole
  EXPECT_TRUE(s.aligned_on_target());
  EXPECT_NEAR(rotation_vector(s.q_HR()).z(), 0.01, 1e-12);
  const std::vector<GncEvent> events = log.take();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].text, "attitude reference: target axes from the camera");
}

}  // namespace
}  // namespace rvd

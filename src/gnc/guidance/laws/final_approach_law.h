// What the final-approach laws of the docking line share (docs/guidance.md,
// "Final-approach laws"): they plan from where the chaser is, at the start
// of the line and again when it comes back inside the approach cone; outside
// the cone they hand over to the straight-line law, which holds the V-bar
// advance and drives the chaser back onto the axis (the cone rule of §3.1.2).
#pragma once

#include "gnc/guidance/law.h"

namespace rvd {

class FinalApproachLaw : public GuidanceLaw {
 public:
  explicit FinalApproachLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) final;
  void update(const GuidanceContext& c, GncEventLog& events) final;
  Vec3 accel(const GuidanceContext& c) const final;

 protected:
  // Plan the approach from the chaser's estimate (Hill frame) at time t.
  virtual void start(double t, const Vec6& x_hill) = 0;
  // Every cycle after the restart check.
  virtual void advance(const GuidanceContext& /*c*/) {}
  // Inside the cone.
  virtual Vec3 approach_accel(const GuidanceContext& c) const = 0;

  LawSetup setup_;

 private:
  bool started_ = false;
};

}  // namespace rvd

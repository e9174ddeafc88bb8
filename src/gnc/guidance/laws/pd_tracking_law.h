// PD tracking of the leg's constant-thrust reference (gnc/guidance/pd_tracking.h).
#pragma once

#include "gnc/guidance/law.h"

namespace rvd {

class PdTrackingLaw final : public GuidanceLaw {
 public:
  explicit PdTrackingLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) override;
  Vec3 accel(const GuidanceContext& c) const override;

 private:
  LawSetup setup_;
  ReferenceLeg reference_;  // built at the start of the leg (reference_for)
  double w_ = 0.0;          // orbital rate at the start of the leg (the reference's)
};

}  // namespace rvd

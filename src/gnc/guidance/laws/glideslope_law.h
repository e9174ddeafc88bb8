// Hablani's glideslope onto the docking point (thesis Eq. 2.10-2.11,
// gnc/guidance/classical.h, gnc/guidance/approach.h).
#pragma once

#include "gnc/guidance/laws/final_approach_law.h"

namespace rvd {

class GlideslopeLaw final : public FinalApproachLaw {
 public:
  using FinalApproachLaw::FinalApproachLaw;

 private:
  void start(double t, const Vec6& x_hill) override;
  Vec3 approach_accel(const GuidanceContext& c) const override;

  double start_s_ = 0.0;
  GlideslopePlan plan_;
};

}  // namespace rvd

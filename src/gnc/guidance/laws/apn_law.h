// Augmented proportional navigation onto the docking point with a
// closing-speed loop (thesis Eq. 2.1-2.4, gnc/guidance/approach.h).
#pragma once

#include "gnc/guidance/laws/final_approach_law.h"

namespace rvd {

class ApnLaw final : public FinalApproachLaw {
 public:
  using FinalApproachLaw::FinalApproachLaw;

 private:
  void start(double, const Vec6&) override {}  // nothing to plan
  Vec3 approach_accel(const GuidanceContext& c) const override;
};

}  // namespace rvd

// Classical ZEM/ZEV guidance in fixed-time hops towards the docking point
// (thesis Eq. 2.5-2.9, gnc/guidance/approach.h).
#pragma once

#include "gnc/guidance/laws/final_approach_law.h"

namespace rvd {

class ZemZevHopLaw final : public FinalApproachLaw {
 public:
  using FinalApproachLaw::FinalApproachLaw;

 private:
  void start(double t, const Vec6& x_hill) override;
  void advance(const GuidanceContext& c) override;
  Vec3 approach_accel(const GuidanceContext& c) const override;

  double hop_end_s_ = 0.0;
  Vec6 hop_target_ = Vec6::Zero();
};

}  // namespace rvd

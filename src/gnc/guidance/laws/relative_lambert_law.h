// Relative Lambert guidance: the two-impulse CW transfer (thesis
// Eq. 2.32-2.40) flown as two finite burns, re-solved every period
// (gnc/guidance/relative_lambert.h).
#pragma once

#include "gnc/guidance/law.h"

namespace rvd {

class RelativeLambertLaw final : public GuidanceLaw {
 public:
  explicit RelativeLambertLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) override;
  void update(const GuidanceContext& c, GncEventLog& events) override;
  Vec3 accel(const GuidanceContext& c) const override;

 private:
  LawSetup setup_;
  Vec6 target_ = Vec6::Zero();  // the end point at rest
  FiniteBurnTransfer plan_;     // the finite-burn arcs of the leg
  int stage_ = 0;               // 0 departure, 1 coast, 2 arrival arc
  Vec3 accel_ = Vec3::Zero();   // this cycle's command
};

}  // namespace rvd

// Forced straight-line motion (thesis §3.1.1-3.1.2, gnc/guidance/guidance.h):
// along V-bar into contact on the docking line, or from where the leg starts
// to a stop on its end point.
#pragma once

#include "gnc/guidance/law.h"

namespace rvd {

class StraightLineLaw final : public GuidanceLaw {
 public:
  explicit StraightLineLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) override;
  Vec3 accel(const GuidanceContext& c) const override;

 private:
  LawSetup setup_;
  Vec3 line_start_H_ = Vec3::Zero();  // to a point: where the line starts
};

}  // namespace rvd

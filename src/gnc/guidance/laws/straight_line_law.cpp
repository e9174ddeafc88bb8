#include "gnc/guidance/laws/straight_line_law.h"

namespace rvd {

void StraightLineLaw::enter(const GuidanceContext& c, double*, GncEventLog&) {
  line_start_H_ = c.x_hill.head<3>();
}

Vec3 StraightLineLaw::accel(const GuidanceContext& c) const {
  const PlanPhase& ph = setup_.phase;
  if (!ph.docking) {
    return straight_line_to_point_accel(c.x_hill, line_start_H_, ph.target_H_m, c.w, ph.approach);
  }
  return straight_line_accel(c.x_hill, setup_.docking_point_H, c.w, ph.approach);
}

}  // namespace rvd

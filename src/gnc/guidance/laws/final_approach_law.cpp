#include "gnc/guidance/laws/final_approach_law.h"

namespace rvd {

void FinalApproachLaw::enter(const GuidanceContext& c, double*, GncEventLog&) {
  started_ = true;
  start(c.t, c.x_hill);
}

void FinalApproachLaw::update(const GuidanceContext& c, GncEventLog&) {
  if (!started_ || (c.inside_cone && !c.was_inside_cone)) {
    started_ = true;
    start(c.t, c.x_hill);
  }
  advance(c);
}

Vec3 FinalApproachLaw::accel(const GuidanceContext& c) const {
  if (!c.inside_cone) {
    return straight_line_accel(c.x_hill, setup_.docking_point_H, c.w, setup_.phase.approach);
  }
  return approach_accel(c);
}

}  // namespace rvd

#include "gnc/guidance/laws/lqr_law.h"

namespace rvd {

void LqrLaw::enter(const GuidanceContext& c, double*, GncEventLog&) {
  // The reference of Eq. 2.15-2.20, and the gain solved for the current
  // orbital rate (the thesis' off-line gain, once per leg).
  reference_ = reference_for(setup_.phase, c.x, c.w);
  lqr_.emplace(c.w, setup_.laws.lqr);
}

Vec3 LqrLaw::accel(const GuidanceContext& c) const {
  return lqr_->accel(c.x, reference_, c.t - c.phase_start_s);
}

}  // namespace rvd

#include "gnc/guidance/laws/pd_tracking_law.h"

#include "gnc/guidance/pd_tracking.h"

namespace rvd {

void PdTrackingLaw::enter(const GuidanceContext& c, double*, GncEventLog&) {
  // The reference of Eq. 2.15-2.20, as the other tracking laws build it.
  reference_ = reference_for(setup_.phase, c.x, c.w);
  w_ = c.w;
}

Vec3 PdTrackingLaw::accel(const GuidanceContext& c) const {
  return pd_tracking_accel(c.x, reference_, w_, c.t - c.phase_start_s, setup_.laws.pd_tracking);
}

}  // namespace rvd

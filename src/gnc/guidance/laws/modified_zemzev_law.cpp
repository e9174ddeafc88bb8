#include "gnc/guidance/laws/modified_zemzev_law.h"

namespace rvd {

void ModifiedZemZevLaw::enter(const GuidanceContext& c, double*, GncEventLog&) {
  // The tracking laws fly about a reference built now (Eq. 2.15-2.20).
  reference_ = reference_for(setup_.phase, c.x, c.w);
}

Vec3 ModifiedZemZevLaw::accel(const GuidanceContext& c) const {
  return modified_zem_zev_accel(c.x, reference_, c.w, c.t - c.phase_start_s, setup_.laws.zemzev);
}

}  // namespace rvd

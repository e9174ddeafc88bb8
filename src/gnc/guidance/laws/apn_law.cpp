#include "gnc/guidance/laws/apn_law.h"

namespace rvd {

Vec3 ApnLaw::approach_accel(const GuidanceContext& c) const {
  return apn_approach_accel(c.x_hill, setup_.docking_point_H, c.w, setup_.laws.apn,
                            setup_.phase.approach);
}

}  // namespace rvd

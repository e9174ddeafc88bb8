#include "gnc/guidance/laws/glideslope_law.h"

namespace rvd {

void GlideslopeLaw::start(double t, const Vec6& x_hill) {
  const GlideslopeApproachParams& g = setup_.laws.glideslope;
  start_s_ = t;
  plan_ = plan_glideslope(x_hill.head<3>(), setup_.docking_point_H, g.initial_speed_mps,
                          g.final_speed_mps, g.segments);
}

Vec3 GlideslopeLaw::approach_accel(const GuidanceContext& c) const {
  return glideslope_approach_accel(plan_, c.x_hill, c.w, c.t - start_s_, setup_.pwm_period_s,
                                   setup_.laws.glideslope.min_t_go_s);
}

}  // namespace rvd

#include "gnc/guidance/laws/zemzev_hop_law.h"

namespace rvd {

void ZemZevHopLaw::start(double t, const Vec6& x_hill) {
  const double hop_s = setup_.laws.zemzev_approach.hop_s;
  hop_target_ = zem_zev_hop_target(x_hill, setup_.docking_point_H, hop_s, setup_.phase.approach);
  hop_end_s_ = t + hop_s;
}

void ZemZevHopLaw::advance(const GuidanceContext& c) {
  // The next hop once this one's time is up.
  if (c.t >= hop_end_s_ - 1e-9) start(c.t, c.x_hill);
}

Vec3 ZemZevHopLaw::approach_accel(const GuidanceContext& c) const {
  ZemZevParams zp;
  zp.min_t_go_s = setup_.laws.zemzev_approach.min_t_go_s;
  return zem_zev_accel(c.x_hill, hop_target_, c.w, hop_end_s_ - c.t, zp);
}

}  // namespace rvd

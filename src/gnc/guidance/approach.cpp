#include "gnc/guidance/approach.h"

#include <algorithm>
#include <cmath>

#include "common/cw.h"

namespace rvd {

Vec6 zem_zev_hop_target(const Vec6& x, const Vec3& dock, double hop_s,
                        const StraightLineParams& p) {
  // V-bar distance still to fly at the cruise speed before the slow-down point.
  const double cruise_left = dock.x() - x[0] - p.slow_distance_m;
  double advance = 0.0;
  double speed = 0.0;
  if (cruise_left >= p.cruise_speed_mps * hop_s) {
    advance = p.cruise_speed_mps * hop_s;
    speed = p.cruise_speed_mps;
  } else {
    // The hop crosses the slow-down point (or starts inside it): the rest of
    // the hop at the final speed, through the port if need be.
    const double at_cruise = std::max(cruise_left, 0.0);
    advance = at_cruise + p.final_speed_mps * (hop_s - at_cruise / p.cruise_speed_mps);
    speed = p.final_speed_mps;
  }
  Vec6 target;
  target << x[0] + advance, dock.y(), dock.z(), speed, 0.0, 0.0;
  return target;
}

Vec3 apn_approach_accel(const Vec6& x, const Vec3& dock, double w, const ApnApproachParams& p,
                        const StraightLineParams& profile) {
  const Vec3 r = dock - x.head<3>();  // LOS from the chaser to the docking point
  const double range = r.norm();
  if (!(range > 0.0)) return Vec3::Zero();
  const Vec3 r_hat = r / range;
  // Across the LOS: true PN, Eq. 2.1 (apn_accel without its N/2 term) ...
  ApnParams pn;
  pn.gain = p.gain;
  pn.min_t_go_s = p.min_t_go_s;
  pn.augmented = false;
  Vec3 a = apn_accel(x, dock, w, pn);
  // ... plus the weighted "target acceleration" a_T = -g_CW across the LOS
  // (the point is fixed in the Hill frame: r'' = -g_CW - a). Applied also
  // when PN itself is off (not closing yet, or the last t_go seconds), since
  // it is what keeps the LOS from turning.
  const Vec3 g = cw_derivative(x, w, Vec3::Zero()).tail<3>();
  a -= p.target_accel_weight * (g - g.dot(r_hat) * r_hat);
  // Along the LOS: cancel the CW term and follow the approach profile's
  // closing speed (what PN leaves free: it neither starts nor brakes).
  const double closing = x.tail<3>().dot(r_hat);
  const double v_des = straight_line_speed(range, profile);
  a += (-g.dot(r_hat) + profile.speed_gain_per_s * (v_des - closing)) * r_hat;
  return a;
}

Vec3 glideslope_approach_accel(const GlideslopePlan& plan, const Vec6& x, double w, double t,
                               double period_s, double min_t_go_s) {
  const double dt = plan.burn_interval_s();
  // The next burn point at least min_t_go_s ahead (point 0 is the start).
  const int next = std::max(1, static_cast<int>(std::ceil((t + min_t_go_s) / dt - 1e-9)));
  if (next <= plan.segments) {
    // Burn next - 1: the Lambert arc to burn point `next` over the time left
    // to it, re-solved from the current state (Eq. 2.32-2.37 via cw.h).
    return glideslope_impulse(plan, next - 1, x, w, t) / period_s;
  }
  // Within min_t_go_s of the end point: coast on the last arc, then the last
  // burn, the final velocity rho'_T along the line, held until contact.
  if (t < plan.duration_s) return Vec3::Zero();
  return glideslope_impulse(plan, plan.segments, x, w, t) / period_s;
}

}  // namespace rvd

// Classical terminal guidance laws reviewed by the thesis (§2.2.1): augmented
// proportional navigation (Eq. 2.1-2.4) and the glideslope (Eq. 2.10-2.11),
// both in the Hill frame with the CW model. See docs/guidance.md.
#pragma once

#include <limits>

#include "common/types.h"

namespace rvd {

struct ApnParams {
  double gain = 3.0;  // N of Eq. 2.1 (3 is the LQ-optimal value the thesis quotes)
  // Below this time-to-go (range / closing speed) the law commands nothing:
  // the LOS rate is then ill-defined and the command grows as 1/t_go.
  double min_t_go_s = 5.0;
  // Include the CW terms as the target acceleration (augmented PN); false
  // gives true PN, Eq. 2.1.
  bool augmented = true;
  double max_accel_mps2 = std::numeric_limits<double>::infinity();
};

// Augmented proportional navigation towards a point fixed in the Hill frame:
//   a = N Vc (Omega x r_hat) + (N/2) a_T,perp
// with r = target - chaser (the LOS), Omega = r x r' / |r|^2 (LOS rate),
// Vc = -r . r' / |r| (closing speed), and a_T = -g_CW(x), the acceleration of
// the target point seen from a chaser in free CW motion (Coriolis and tidal
// terms), taken perpendicular to the LOS. Zero when the chaser is not
// closing or t_go = |r| / Vc is below min_t_go_s. An intercept law: it hits the
// point at about the closing speed, it does not brake.
Vec3 apn_accel(const Vec6& state, const Vec3& target_point, double w, const ApnParams& params = {});

// Glideslope (Hablani; thesis Eq. 2.10-2.11): the range rho to the end point
// along the straight line from the start follows rho' = a rho + rho'_T, with
// a = (rho'_0 - rho'_T) / rho_0, so rho(t) = rho_0 e^{at} + rho'_T / a
// (e^{at} - 1), reaching rho = 0 at T = ln(rho'_T / rho'_0) / a. The line is
// flown as `segments` free CW arcs of equal duration dt = T / segments between
// successive points rho(k dt) of that profile, joined by impulses; burn k
// (k = 0 .. segments - 1) starts arc k, burn `segments` sets the final
// velocity rho'_T along the line.
struct GlideslopePlan {
  Vec3 end_point = Vec3::Zero();
  Vec3 direction = Vec3::UnitX();  // unit vector from the end point towards the start
  double initial_range_m = 0.0;    // rho_0
  double initial_rate_mps = 0.0;   // rho'_0 < 0 (closing)
  double final_rate_mps = 0.0;     // rho'_T < 0
  double slope_per_s = 0.0;        // a
  double duration_s = 0.0;         // T
  int segments = 0;

  double burn_interval_s() const { return duration_s / segments; }
  int burns() const { return segments + 1; }
  double burn_time(int k) const { return k * burn_interval_s(); }
  double range_at(double t) const;       // Eq. 2.11
  double range_rate_at(double t) const;  // rho' = rho'_0 e^{at}
  Vec3 point_at(double t) const { return end_point + range_at(t) * direction; }
  Vec3 burn_point(int k) const { return point_at(burn_time(k)); }
};

// Plan from start to end with closing speeds |rho'_0| = initial_speed_mps and
// |rho'_T| = final_speed_mps. Throws RuntimeError unless both speeds are > 0,
// segments >= 1 and start != end.
GlideslopePlan plan_glideslope(const Vec3& start, const Vec3& end, double initial_speed_mps,
                               double final_speed_mps, int segments);

// Impulse of burn k given at time t (since the plan's start) in `state`: for
// k < segments, the relative Lambert departure impulse from the current
// position to burn point k + 1, arriving at burn_time(k + 1); for
// k == segments, the change to the final velocity rho'_T along the line.
// Throws RuntimeError for k outside [0, segments] or a Lambert failure.
Vec3 glideslope_impulse(const GlideslopePlan& plan, int k, const Vec6& state, double w, double t);

// Closed-loop use with a guidance period: the impulse of the burn due in
// [t, t + period_s) spread over the period (dV / period), zero between
// burns; saturated per axis. t is the time since the plan's start.
Vec3 glideslope_accel(const GlideslopePlan& plan, const Vec6& state, double w, double t,
                      double period_s,
                      double max_accel_mps2 = std::numeric_limits<double>::infinity());

}  // namespace rvd

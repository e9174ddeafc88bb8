#include "gnc/guidance/classical.h"

#include <cmath>
#include <string>

#include "common/cw.h"
#include "common/error.h"
#include "gnc/guidance/relative_lambert.h"

namespace rvd {

Vec3 apn_accel(const Vec6& x, const Vec3& target, double w, const ApnParams& p) {
  const Vec3 r = target - x.head<3>();  // LOS from the chaser to the target point
  const Vec3 rdot = -x.tail<3>();       // the point is fixed in the Hill frame
  const double range = r.norm();
  if (!(range > 0.0)) return Vec3::Zero();
  const Vec3 r_hat = r / range;
  const double vc = -r.dot(rdot) / range;
  if (!(vc > 0.0) || range / vc < p.min_t_go_s) return Vec3::Zero();
  // Eq. 2.1 in vector form: N Vc lambda' normal to the LOS is N Vc (Omega x r_hat).
  const Vec3 omega = r.cross(rdot) / (range * range);
  Vec3 a = p.gain * vc * omega.cross(r_hat);
  if (p.augmented) {
    // Eq. 2.3-2.4 with the target acceleration in the ZEM, ZEM = r + r' t_go +
    // a_T t_go^2 / 2, give the extra N/2 a_T,perp. In the Hill frame the
    // "target acceleration" is minus the CW acceleration the chaser feels in
    // free motion (r'' = -g_CW - a): the law's choice of what "gravity" is.
    const Vec3 g = cw_derivative(x, w, Vec3::Zero()).tail<3>();
    const Vec3 a_t = -g;
    a += 0.5 * p.gain * (a_t - a_t.dot(r_hat) * r_hat);
  }
  return a.cwiseMax(-p.max_accel_mps2).cwiseMin(p.max_accel_mps2);
}

double GlideslopePlan::range_at(double t) const {
  // Eq. 2.11; a = 0 (equal speeds) is the limit of constant speed.
  if (std::abs(slope_per_s * t) < 1e-12) return initial_range_m + initial_rate_mps * t;
  const double e = std::exp(slope_per_s * t);
  return initial_range_m * e + final_rate_mps / slope_per_s * (e - 1.0);
}

double GlideslopePlan::range_rate_at(double t) const {
  return initial_rate_mps * std::exp(slope_per_s * t);
}

GlideslopePlan plan_glideslope(const Vec3& start, const Vec3& end, double v0, double vt,
                               int segments) {
  if (!(v0 > 0.0) || !(vt > 0.0))
    throw RuntimeError("glideslope: initial and final closing speeds must be > 0");
  if (segments < 1) throw RuntimeError("glideslope: segments must be >= 1");
  const Vec3 d = start - end;
  if (!(d.norm() > 0.0)) throw RuntimeError("glideslope: start and end points coincide");
  GlideslopePlan p;
  p.end_point = end;
  p.direction = d.normalized();
  p.initial_range_m = d.norm();
  p.initial_rate_mps = -v0;  // closing: the range decreases
  p.final_rate_mps = -vt;
  p.slope_per_s = (p.initial_rate_mps - p.final_rate_mps) / p.initial_range_m;
  // T = ln(rho'_T / rho'_0) / a, or rho_0 / |rho'| at constant speed.
  p.duration_s = std::abs(p.slope_per_s) * p.initial_range_m < 1e-12 * v0
                     ? p.initial_range_m / v0
                     : std::log(p.final_rate_mps / p.initial_rate_mps) / p.slope_per_s;
  p.segments = segments;
  return p;
}

Vec3 glideslope_impulse(const GlideslopePlan& plan, int k, const Vec6& x, double w, double t) {
  if (k < 0 || k > plan.segments)
    throw RuntimeError("glideslope: burn " + std::to_string(k) + " outside [0, " +
                       std::to_string(plan.segments) + "]");
  if (k == plan.segments) return plan.final_rate_mps * plan.direction - x.tail<3>();
  // Hablani's arcs: free CW motion between successive points of the profile,
  // each solved as a relative Lambert transfer over the time left to the next
  // burn (the burn may be given later than planned when sampled).
  return relative_lambert(x, plan.burn_point(k + 1), w, plan.burn_time(k + 1) - t).departure_dv;
}

Vec3 glideslope_accel(const GlideslopePlan& plan, const Vec6& x, double w, double t,
                      double period_s, double max_accel_mps2) {
  // First burn due at or after t (a small tolerance absorbs rounding of t).
  const double dt = plan.burn_interval_s();
  const int k = static_cast<int>(std::ceil(t / dt - 1e-9));
  if (k < 0 || k > plan.segments || plan.burn_time(k) >= t + period_s) return Vec3::Zero();
  const Vec3 a = glideslope_impulse(plan, k, x, w, t) / period_s;
  return a.cwiseMax(-max_accel_mps2).cwiseMin(max_accel_mps2);
}

}  // namespace rvd

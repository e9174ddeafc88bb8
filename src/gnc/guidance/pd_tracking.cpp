#include "gnc/guidance/pd_tracking.h"

#include "common/error.h"

namespace rvd {

double pd_tracking_kp(const PdTrackingParams& p) {
  return p.natural_frequency_rad_s * p.natural_frequency_rad_s;
}

double pd_tracking_kd(const PdTrackingParams& p) {
  return 2.0 * p.damping_ratio * p.natural_frequency_rad_s;
}

Vec3 pd_tracking_accel(const Vec6& x, const Vec6& reference, const Vec3& reference_accel,
                       const PdTrackingParams& p) {
  const Vec6 e = x - reference;
  const Vec3 a =
      reference_accel - pd_tracking_kp(p) * e.head<3>() - pd_tracking_kd(p) * e.tail<3>();
  return a.cwiseMax(-p.max_accel_mps2).cwiseMin(p.max_accel_mps2);
}

Vec3 pd_tracking_accel(const Vec6& x, const ReferenceLeg& leg, double w, double t_leg,
                       const PdTrackingParams& p) {
  if (!(p.natural_frequency_rad_s > 0.0)) {
    throw RuntimeError("PD tracking: natural_frequency_rad_s must be > 0");
  }
  if (!(p.damping_ratio > 0.0)) throw RuntimeError("PD tracking: damping_ratio must be > 0");
  return pd_tracking_accel(x, reference_state(leg, w, t_leg), reference_accel(leg, t_leg), p);
}

}  // namespace rvd

#include "sim/sensors/range_bearing.h"

#include <cmath>
#include <string>

namespace rvd {
namespace {}  // namespace

Vec3 point_in_sensor_frame(const Vec3& r_PC_B_m, const Vec3& r_com_BG_m, const Vec3& sensor_BG_m,
                           const Quat& q_SB) {
  // Body and body-geometric axes coincide (thesis Eq. 3.89: DCM_BG,B = I).
  const Vec3 sensor_from_com_B = sensor_BG_m - r_com_BG_m;
  return q_SB * (r_PC_B_m - sensor_from_com_B);
}

RangeBearingValues line_of_sight(const Vec3& r) {
  const double rho = std::hypot(r.x(), r.y());
  return {r.norm(), std::atan2(r.y(), r.x()), std::atan2(-r.z(), rho)};
}

double off_boresight_angle(const Vec3& r) {
  return std::atan2(std::hypot(r.y(), r.z()), r.x());
}

RangeBearingValues range_bearing_bias_sigma(const RangeBearingParams& p, double R) {
  const auto& a = p.bias_sigma_at_min_range;
  const auto& b = p.bias_sigma_at_max_range;
  return {linear_in_range(R, p.min_range_m, p.max_range_m, a.range_m, b.range_m),
          linear_in_range(R, p.min_range_m, p.max_range_m, a.azimuth_rad, b.azimuth_rad),
          linear_in_range(R, p.min_range_m, p.max_range_m, a.elevation_rad, b.elevation_rad)};
}

RangeBearingValues range_bearing_noise_sigma(const RangeBearingParams& p, double R) {
  const auto& a = p.noise_sigma_at_min_range;
  const auto& b = p.noise_sigma_at_max_range;
  return {linear_in_range(R, p.min_range_m, p.max_range_m, a.range_m, b.range_m),
          linear_in_range(R, p.min_range_m, p.max_range_m, a.azimuth_rad, b.azimuth_rad),
          linear_in_range(R, p.min_range_m, p.max_range_m, a.elevation_rad, b.elevation_rad)};
}

RangeBearingState range_bearing_init(const RangeBearingParams& p, Rng& rng) {
  validate(p);
  RangeBearingState s;
  for (int i = 0; i < 3; ++i) s.bias_unit[i] = rng.normal();
  return s;
}

RangeBearingMessage range_bearing_measure(const RangeBearingParams& p, const RangeBearingState& s,
                                          const RangeBearingTruth& truth, bool bias_step_active,
                                          Rng& rng) {
  Vec3 n;
  for (int i = 0; i < 3; ++i) n[i] = rng.normal();
  const Vec3 r_S = point_in_sensor_frame(truth.r_PC_B_m, truth.r_com_BG_m, p.position_BG_m, p.q_SB);
  const RangeBearingValues t = line_of_sight(r_S);
  RangeBearingMessage m;
  if (t.range_m < p.min_range_m || t.range_m > p.max_range_m ||
      off_boresight_angle(r_S) > p.fov_half_angle_rad) {
    m.status = SensorStatus::kNacq;
    return m;
  }
  const RangeBearingValues b = range_bearing_bias_sigma(p, t.range_m);
  const RangeBearingValues w = range_bearing_noise_sigma(p, t.range_m);
  m.status = SensorStatus::kAcq;
  m.range_m = t.range_m + b.range_m * s.bias_unit[0] + w.range_m * n[0];
  m.azimuth_rad = t.azimuth_rad + b.azimuth_rad * s.bias_unit[1] + w.azimuth_rad * n[1];
  m.elevation_rad = t.elevation_rad + b.elevation_rad * s.bias_unit[2] + w.elevation_rad * n[2];
  if (bias_step_active) {
    m.range_m += p.bias_step.range_m;
    m.azimuth_rad += p.bias_step.azimuth_rad;
    m.elevation_rad += p.bias_step.elevation_rad;
  }
  m.azimuth_rad = wrap_pi(m.azimuth_rad);
  return m;
}

double wrap_pi(double a) {
  const double w = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return w <= -kPi ? w + 2.0 * kPi : w;
}

}  // namespace rvd

#include "sim/sensors/range_bearing.h"

#include <cmath>
#include <string>

namespace rvd {
namespace {

RangeBearingValues rb(double r, double az, double el) {
  return {r, az, el};
}

void check_values(const RangeBearingValues& v, const std::string& what) {
  if (!(v.range_m >= 0.0) || !(v.azimuth_rad >= 0.0) || !(v.elevation_rad >= 0.0)) {
    throw RuntimeError(what + " must be >= 0");
  }
}

}  // namespace

RangeBearingParams suggested_radio_finder_params(double base_step_s) {
  RangeBearingParams p;
  p.timing = make_sensor_timing(base_step_s, 1.0, 0.0, 0.1);
  p.position_BG_m = Vec3(0.0, -0.5, -0.5);  // on the docking face, boresight along +x body
  p.min_range_m = 100.0;
  p.max_range_m = 40000.0;
  p.fov_half_angle_rad = 30.0 * kDegToRad;
  p.bias_sigma_at_min_range = rb(0.1, 0.03 * kDegToRad, 0.03 * kDegToRad);
  p.bias_sigma_at_max_range = rb(2.0, 0.2 * kDegToRad, 0.2 * kDegToRad);
  p.noise_sigma_at_min_range = rb(0.05, 0.05 * kDegToRad, 0.05 * kDegToRad);
  p.noise_sigma_at_max_range = rb(1.0, 0.3 * kDegToRad, 0.3 * kDegToRad);
  return p;
}

RangeBearingParams suggested_lidar_params(double base_step_s) {
  RangeBearingParams p;
  p.timing = make_sensor_timing(base_step_s, 1.0, 0.0, 0.1);
  p.position_BG_m = Vec3(0.0, 0.5, -0.5);
  p.min_range_m = 1.0;
  p.max_range_m = 5000.0;
  p.fov_half_angle_rad = 20.0 * kDegToRad;
  p.bias_sigma_at_min_range = rb(0.005, 0.002 * kDegToRad, 0.002 * kDegToRad);
  p.bias_sigma_at_max_range = rb(0.05, 0.01 * kDegToRad, 0.01 * kDegToRad);
  p.noise_sigma_at_min_range = rb(0.01, 0.005 * kDegToRad, 0.005 * kDegToRad);
  p.noise_sigma_at_max_range = rb(0.1, 0.02 * kDegToRad, 0.02 * kDegToRad);
  return p;
}

void validate(const RangeBearingParams& p, const char* name) {
  const std::string n(name);
  validate_sensor_timing(p.timing);
  if (std::abs(p.q_SB.norm() - 1.0) > 1e-9)
    throw RuntimeError(n + ".q_SB must be a unit quaternion");
  if (!(p.min_range_m > 0.0)) throw RuntimeError(n + ".min_range_m must be > 0");
  if (!(p.max_range_m > p.min_range_m) || !std::isfinite(p.max_range_m)) {
    throw RuntimeError(n + ".max_range_m must be finite and > min_range_m");
  }
  if (!(p.fov_half_angle_rad > 0.0) || !(p.fov_half_angle_rad <= kPi)) {
    throw RuntimeError(n + ".fov_half_angle must be in (0, 180] deg");
  }
  check_values(p.bias_sigma_at_min_range, n + ".bias_sigma_at_min_range");
  check_values(p.bias_sigma_at_max_range, n + ".bias_sigma_at_max_range");
  check_values(p.noise_sigma_at_min_range, n + ".noise_sigma_at_min_range");
  check_values(p.noise_sigma_at_max_range, n + ".noise_sigma_at_max_range");
}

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

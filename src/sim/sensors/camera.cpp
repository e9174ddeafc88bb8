#include "sim/sensors/camera.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/rotation.h"

namespace rvd {
namespace {

AttitudeAngles linear_angles(double R, double r0, double r1, const AttitudeAngles& a,
                             const AttitudeAngles& b) {
  return {linear_in_range(R, r0, r1, a.roll_rad, b.roll_rad),
          linear_in_range(R, r0, r1, a.pitch_rad, b.pitch_rad),
          linear_in_range(R, r0, r1, a.yaw_rad, b.yaw_rad)};
}

AttitudeAngles camera_attitude_bias_sigma(const CameraParams& p, double R) {
  return linear_angles(R, p.min_range_m, p.max_attitude_range_m, p.attitude_bias_sigma_at_min_range,
                       p.attitude_bias_sigma_at_max_range);
}

RangeBearingValues camera_position_bias_sigma(const CameraParams& p, double R) {
  const auto& a = p.position_bias_sigma_at_min_range;
  const auto& b = p.position_bias_sigma_at_max_range;
  const double r0 = p.min_range_m, r1 = p.max_position_range_m;
  return {linear_in_range(R, r0, r1, a.range_m, b.range_m),
          linear_in_range(R, r0, r1, a.azimuth_rad, b.azimuth_rad),
          linear_in_range(R, r0, r1, a.elevation_rad, b.elevation_rad)};
}

}  // namespace

CameraState camera_init(const CameraParams& p, Rng& rng) {
  validate(p);
  CameraState s;
  for (int i = 0; i < 3; ++i) s.position_bias_unit[i] = rng.normal();
  for (int i = 0; i < 3; ++i) s.attitude_bias_unit[i] = rng.normal();
  return s;
}

RangeBearingValues camera_position_noise_sigma(const CameraParams& p, double R) {
  const auto& a = p.position_noise_sigma_at_min_range;
  const auto& b = p.position_noise_sigma_at_max_range;
  const double r0 = p.min_range_m, r1 = p.max_position_range_m;
  return {linear_in_range(R, r0, r1, a.range_m, b.range_m),
          linear_in_range(R, r0, r1, a.azimuth_rad, b.azimuth_rad),
          linear_in_range(R, r0, r1, a.elevation_rad, b.elevation_rad)};
}

AttitudeAngles camera_attitude_noise_sigma(const CameraParams& p, double R) {
  return linear_angles(R, p.min_range_m, p.max_attitude_range_m,
                       p.attitude_noise_sigma_at_min_range, p.attitude_noise_sigma_at_max_range);
}

CameraMessage camera_measure(const CameraParams& p, const CameraState& s, const CameraTruth& truth,
                             bool bias_step_active, Rng& rng) {
  double n[6];
  for (double& v : n) v = rng.normal();
  CameraMessage m;
  // Eq. 3.97 (offset sign fixed as for the radio finder), Eq. 3.91-3.93.
  const Vec3 r_C = point_in_sensor_frame(truth.r_PC_B_m, truth.r_com_BG_m, p.position_BG_m, p.q_CB);
  const RangeBearingValues t = line_of_sight(r_C);
  if (t.range_m < p.min_range_m || t.range_m > p.max_position_range_m ||
      off_boresight_angle(r_C) > p.fov_half_angle_rad) {
    m.status = SensorStatus::kNacq;
    return m;
  }
  // Eq. 3.98.
  const RangeBearingValues pb = camera_position_bias_sigma(p, t.range_m);
  const RangeBearingValues pw = camera_position_noise_sigma(p, t.range_m);
  m.status = SensorStatus::kAcq;
  m.range_m = t.range_m + pb.range_m * s.position_bias_unit[0] + pw.range_m * n[0];
  m.azimuth_rad = t.azimuth_rad + pb.azimuth_rad * s.position_bias_unit[1] + pw.azimuth_rad * n[1];
  m.elevation_rad =
      t.elevation_rad + pb.elevation_rad * s.position_bias_unit[2] + pw.elevation_rad * n[2];
  if (bias_step_active) {
    m.range_m += p.position_bias_step.range_m;
    m.azimuth_rad += p.position_bias_step.azimuth_rad;
    m.elevation_rad += p.position_bias_step.elevation_rad;
  }
  m.azimuth_rad = wrap_pi(m.azimuth_rad);
  if (t.range_m > p.max_attitude_range_m) return m;

  // Eq. 3.104 and 3.105 (docs/thesis-corrections.md: from the target's attitude in the camera
  // frame).
  const Mat3 dcm_CT = dcm_from_quat(p.q_CB) * dcm_from_quat(truth.q_BT);
  const Vec3 e = euler321_from_dcm(dcm_CT);  // common/rotation.h
  const AttitudeAngles a{e.x(), e.y(), e.z()};
  // Eq. 3.106-3.108.
  const AttitudeAngles ab = camera_attitude_bias_sigma(p, t.range_m);
  const AttitudeAngles aw = camera_attitude_noise_sigma(p, t.range_m);
  m.status = SensorStatus::kCamAcq;
  m.roll_rad = a.roll_rad + ab.roll_rad * s.attitude_bias_unit[0] + aw.roll_rad * n[3];
  m.pitch_rad = a.pitch_rad + ab.pitch_rad * s.attitude_bias_unit[1] + aw.pitch_rad * n[4];
  m.yaw_rad = a.yaw_rad + ab.yaw_rad * s.attitude_bias_unit[2] + aw.yaw_rad * n[5];
  if (bias_step_active) {
    m.roll_rad += p.attitude_bias_step.roll_rad;
    m.pitch_rad += p.attitude_bias_step.pitch_rad;
    m.yaw_rad += p.attitude_bias_step.yaw_rad;
  }
  m.roll_rad = wrap_pi(m.roll_rad);
  m.yaw_rad = wrap_pi(m.yaw_rad);
  return m;
}

double lvlh_phase_angle(const Vec3& r_H_m, double hill_radius_m) {
  return std::atan2(r_H_m.x(), hill_radius_m - r_H_m.z());
}

Mat3 dcm_chaser_lvlh_target_lvlh(double phi_rel_rad) {
  return dcm_axis_y(phi_rel_rad);
}

}  // namespace rvd

// Camera (thesis §3.3.5 "Camera Sensor", Eq. 3.97-3.108, Table 3.15): line
// of sight to the target like the radio finder and lidar (Eq. 3.97-3.98,
// same geometry and conventions as sensor_range_bearing.h, sign of the
// offsets fixed), and the relative attitude of the target (Eq. 3.103-3.108).
//
// Relative attitude. The input is q_BT, the target body frame T relative to
// the chaser body (the caller builds it from the truth, e.g. q_BN q_NT, or
// through the LVLH frames with lvlh_phase_angle / dcm_chaser_lvlh_target_lvlh
// below). Then
//   dcm_CT = dcm_CB dcm_BT                                  (Eq. 3.104)
// and the angles are read from dcm_CT (docs/thesis-corrections.md Eq. 3.105: the thesis reads
// them from the constant mounting matrix DCM_CAM,B):
//   yaw = atan2(D12, D11), pitch = asin(-D13), roll = atan2(D23, D33)
// i.e. dcm_CT = R_x(roll) R_y(pitch) R_z(yaw) with the passive elementary
// rotations of common/rotation.h. They are the 3-2-1 attitude of the camera
// frame relative to the target frame, the convention of the truth log's
// body-to-LVLH roll/pitch/yaw: all zero when the camera axes are the
// target's (docked, with q_CB = identity); a target yawed by +e about the
// camera's z reads yaw = -e. Errors (Eq. 3.106-3.108): bias + noise per
// angle, linear in range between min_range and max_attitude_range.
//
// Status: NACQ outside [min_range, max_position_range] or the field of view
// (half-cone about +x_C); ACQ with the line of sight only; CAMACQ with the
// attitude as well when the range is at most max_attitude_range.
#pragma once

#include "common/rng.h"
#include "common/sensor_params.h"
#include "common/types.h"
#include "link/sensor_messages.h"
#include "sim/sensors/common.h"
#include "sim/sensors/range_bearing.h"

namespace rvd {

struct CameraState {
  Vec3 position_bias_unit = Vec3::Zero();  // standard normals: range, azimuth, elevation
  Vec3 attitude_bias_unit = Vec3::Zero();  // standard normals: roll, pitch, yaw
};

struct CameraTruth {
  Vec3 r_PC_B_m = Vec3::Zero();    // tracked point (markers) from the chaser CoM, chaser body axes
  Vec3 r_com_BG_m = Vec3::Zero();  // chaser centre of mass, body-geometric frame
  Quat q_BT = Quat::Identity();    // target body -> chaser body
};

// Draws the bias directions (6 normals).
CameraState camera_init(const CameraParams& p, Rng& rng);

RangeBearingValues camera_position_noise_sigma(const CameraParams& p, double range_m);
AttitudeAngles camera_attitude_noise_sigma(const CameraParams& p, double range_m);

// One measurement: NACQ, ACQ or CAMACQ. Draws exactly 6 normals.
CameraMessage camera_measure(const CameraParams& p, const CameraState& s, const CameraTruth& truth,
                             bool bias_step_active, Rng& rng);

// Phase angle along the orbit of a point of the Hill frame (Eq. 3.101-3.102),
// exactly atan2(x, r_hill - z) (the thesis' x / (r_hill - z) is its tangent;
// they differ by 1e-9 rad at 300 m).
double lvlh_phase_angle(const Vec3& r_H_m, double hill_radius_m);

// Chaser LVLH <- target LVLH (Eq. 3.99, docs/thesis-corrections.md: a rotation about y by
// phi_rel = phi_trg - phi_chs, Eq. 3.100; identity at phi_rel = 0). The
// chaser's LVLH frame is the target's turned about the orbit normal (-y) by
// phi_chs - phi_trg, i.e. about +y by phi_rel: dcm_axis_y(phi_rel).
Mat3 dcm_chaser_lvlh_target_lvlh(double phi_rel_rad);

}  // namespace rvd

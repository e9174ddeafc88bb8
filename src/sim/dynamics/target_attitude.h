// The target's attitude: an imposed three-axis oscillation about its LVLH
// (Hill) frame (thesis §3.2.3 "Target Attitude Dynamics", Table 3.8; §3.3.2:
// the target is an active spacecraft holding its attitude, so its motion is
// prescribed rather than integrated).
//
//   roll  phi(t)   = A_x sin(f_x t + p_x)   about the target x axis
//   pitch theta(t) = A_y sin(f_y t + p_y)   about the intermediate y axis
//   yaw   psi(t)   = A_z sin(f_z t + p_z)   about the Hill z axis
//
// Rotation sequence 3-2-1 (yaw, then pitch, then roll), the thesis' body-
// to-LVLH convention (§3.3.1, Eq. 3.23-3.24 with the pitch matrix of the
// docs/thesis-corrections.md):
//   dcm_TH = dcm_x(phi) dcm_y(theta) dcm_z(psi)    (passive, rotation.h)
//   q_HT   = q_z(psi) (x) q_y(theta) (x) q_x(phi)  (q_a(a) = [cos a/2, sin a/2 e_a])
// Rate of the target frame T relative to H, in T axes, from the Euler rates
// (the kinematic matrix of the 3-2-1 sequence):
//   omega_TH_T = [ phi' - psi' sin(theta),
//                  theta' cos(phi) + psi' sin(phi) cos(theta),
//                 -theta' sin(phi) + psi' cos(phi) cos(theta) ]
// so that dq_HT/dt = 1/2 q_HT (x) [0, omega_TH_T].
//
// The thesis gives no amplitudes or frequencies: the defaults (zero) keep
// the target on its LVLH attitude; the scenario sets them.
#pragma once

#include "common/types.h"

namespace rvd {

struct TargetAttitudeParams {
  Vec3 amplitude_rad = Vec3::Zero();    // [roll, pitch, yaw] amplitudes A_i
  Vec3 frequency_rad_s = Vec3::Zero();  // angular frequencies f_i
  Vec3 phase_rad = Vec3::Zero();        // phases p_i (optional)
};

struct TargetAttitude {
  Quat q_HT = Quat::Identity();          // target body -> Hill
  Vec3 omega_TH_T = Vec3::Zero();        // rate of T relative to H, T axes [rad/s]
  Vec3 euler_rad = Vec3::Zero();         // [roll, pitch, yaw]
  Vec3 euler_rate_rad_s = Vec3::Zero();  // their time derivatives
};

TargetAttitude target_attitude_at(const TargetAttitudeParams& params, double t_s);

// The target's inertial rate in its own axes: omega_TN_T = omega_TH_T +
// dcm_TH omega_HN_H (omega_HN_H = [0, -w0, 0] on a circular orbit).
Vec3 target_inertial_rate_T(const TargetAttitude& attitude, const Vec3& omega_HN_H);

}  // namespace rvd

// Rotation conventions, in one place. Tests in tests/common pin them.
//
// q_AB (Hamilton, scalar first) rotates vectors from B to A; dcm_AB is the
// matching direction cosine matrix, v_A = dcm_AB v_B. Composition:
// q_AC = q_AB * q_BC. Kinematics (thesis Eq. 3.41, which is this same
// convention with q = q_NB): dq_NB/dt = 1/2 q_NB (x) [0, omega_BN_B].
#pragma once

#include "common/types.h"

namespace rvd {

inline Mat3 dcm_from_quat(const Quat& q_AB) {
  return q_AB.normalized().toRotationMatrix();
}

// Quaternion from scalar-first components.
inline Quat quat_from_wxyz(double w, double x, double y, double z) {
  return Quat(w, x, y, z);
}
inline Vec4 quat_to_wxyz(const Quat& q) {
  return Vec4(q.w(), q.x(), q.y(), q.z());
}

// Time derivative of q_NB for body rate omega_BN_B (Eq. 3.41), as 4 components wxyz.
Vec4 quat_rate_wxyz(const Vec4& q_NB_wxyz, const Vec3& omega_BN_B);

// Rotation vector (axis * angle, |angle| <= pi) of q, picking the short way round.
Vec3 rotation_vector(const Quat& q);

// Unit quaternion of the rotation vector phi (axis * angle): [cos(|phi|/2),
// sin(|phi|/2) phi/|phi|], exact for any angle (series below 1e-6 rad).
Quat quat_from_rotation_vector(const Vec3& phi);

// Principal rotation angle of q in [0, pi].
double rotation_angle(const Quat& q);

// Elementary frame rotations: dcm of a frame rotated by +angle about the axis,
// mapping vectors of the original frame into the rotated one (passive).
Mat3 dcm_axis_x(double angle_rad);
Mat3 dcm_axis_y(double angle_rad);
Mat3 dcm_axis_z(double angle_rad);

// 3-2-1 angles (roll, pitch, yaw) of frame A relative to frame B:
// dcm_AB = dcm_axis_x(roll) dcm_axis_y(pitch) dcm_axis_z(yaw) (thesis Eq. 3.105
// form); pitch in [-pi/2, pi/2].
Vec3 euler321_from_dcm(const Mat3& dcm_AB);
Mat3 dcm_from_euler321(double roll_rad, double pitch_rad, double yaw_rad);

inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace rvd

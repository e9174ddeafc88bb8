#include "common/rotation.h"

#include <algorithm>
#include <cmath>

namespace rvd {

Vec4 quat_rate_wxyz(const Vec4& q, const Vec3& w) {
  // 1/2 q (x) [0, w] written out (thesis Eq. 3.41).
  return 0.5 * Vec4(-q[1] * w.x() - q[2] * w.y() - q[3] * w.z(),
                    q[0] * w.x() + q[2] * w.z() - q[3] * w.y(),
                    q[0] * w.y() - q[1] * w.z() + q[3] * w.x(),
                    q[0] * w.z() + q[1] * w.y() - q[2] * w.x());
}

Vec3 rotation_vector(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(s, q.w());
  return q.vec() * (angle / s);
}

double rotation_angle(const Quat& q) {
  return rotation_vector(q).norm();
}

Mat3 dcm_axis_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}
Mat3 dcm_axis_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}
Mat3 dcm_axis_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

Vec3 euler321_from_dcm(const Mat3& D) {
  // Eq. 3.105 with the thesis' 1-based indices.
  return Vec3(std::atan2(D(1, 2), D(2, 2)), std::asin(std::clamp(-D(0, 2), -1.0, 1.0)),
              std::atan2(D(0, 1), D(0, 0)));
}

Mat3 dcm_from_euler321(double roll_rad, double pitch_rad, double yaw_rad) {
  return dcm_axis_x(roll_rad) * dcm_axis_y(pitch_rad) * dcm_axis_z(yaw_rad);
}

Quat quat_from_rotation_vector(const Vec3& phi) {
  const double angle = phi.norm();
  // sin(a/2)/a -> 1/2 - a^2/48 for small a (series keeps full precision).
  const double k = angle < 1e-6 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  Quat q(std::cos(0.5 * angle), k * phi.x(), k * phi.y(), k * phi.z());
  return q.normalized();
}

}  // namespace rvd

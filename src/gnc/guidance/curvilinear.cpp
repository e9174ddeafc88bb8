#include "gnc/guidance/curvilinear.h"

#include <cmath>

namespace rvd {

Vec6 curvilinear_from_rectilinear(const Vec6& s, double R) {
  const double x = s[0], y = s[1], z = s[2];
  const double vx = s[3], vy = s[4], vz = s[5];
  const Vec3 rho(x, y, z - R);
  const double r = rho.norm();
  const double b = R - z;  // along the local vertical, towards the chaser's radius
  const double theta = std::atan2(x, b);
  const double phi = std::asin(y / r);
  const double r_dot = rho.dot(Vec3(vx, vy, vz)) / r;
  const double theta_dot = (vx * b + x * vz) / (x * x + b * b);
  const double phi_dot = (vy / r - y * r_dot / (r * r)) / std::cos(phi);
  Vec6 c;
  c << R * theta, R * phi, R - r, R * theta_dot, R * phi_dot, -r_dot;
  return c;
}

Vec6 rectilinear_from_curvilinear(const Vec6& c, double R) {
  const double theta = c[0] / R, phi = c[1] / R, r = R - c[2];
  const double theta_dot = c[3] / R, phi_dot = c[4] / R, r_dot = -c[5];
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(phi), sp = std::sin(phi);
  // rho = r [cos(phi) sin(theta), sin(phi), -cos(phi) cos(theta)], position = rho + [0, 0, R]
  const Vec3 u(cp * st, sp, -cp * ct);
  const Vec3 du_dtheta(cp * ct, 0.0, cp * st);
  const Vec3 du_dphi(-sp * st, cp, sp * ct);
  const Vec3 pos = r * u + Vec3(0.0, 0.0, R);
  const Vec3 vel = r_dot * u + r * (theta_dot * du_dtheta + phi_dot * du_dphi);
  Vec6 s;
  s << pos, vel;
  return s;
}

Vec3 hill_accel_from_curvilinear(const Vec3& a_c, const Vec6& s, double R) {
  const Vec3 rho(s[0], s[1], s[2] - R);
  const Vec3 up = rho.normalized();
  const double theta = std::atan2(s[0], R - s[2]);
  // Along-track: the direction of increasing theta, horizontal at the chaser.
  const Vec3 along = (Vec3(std::cos(theta), 0.0, std::sin(theta)) -
                      up * up.dot(Vec3(std::cos(theta), 0.0, std::sin(theta))))
                         .normalized();
  const Vec3 cross = along.cross(up);  // H-bar-like: (along, cross, down) right-handed
  return a_c.x() * along + a_c.y() * cross - a_c.z() * up;
}

}  // namespace rvd

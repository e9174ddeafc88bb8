#include "sim/dynamics/target_attitude.h"

#include <cmath>

namespace rvd {

TargetAttitude target_attitude_at(const TargetAttitudeParams& params, double t_s) {
  TargetAttitude out;
  for (int i = 0; i < 3; ++i) {
    const double arg = params.frequency_rad_s[i] * t_s + params.phase_rad[i];
    out.euler_rad[i] = params.amplitude_rad[i] * std::sin(arg);
    out.euler_rate_rad_s[i] = params.amplitude_rad[i] * params.frequency_rad_s[i] * std::cos(arg);
  }
  const double phi = out.euler_rad.x(), theta = out.euler_rad.y(), psi = out.euler_rad.z();
  const double dphi = out.euler_rate_rad_s.x(), dtheta = out.euler_rate_rad_s.y(),
               dpsi = out.euler_rate_rad_s.z();

  // q_HT = q_z(psi) q_y(theta) q_x(phi): the target axes are the Hill axes
  // turned by yaw about z, then pitch about the new y, then roll about the
  // new x (intrinsic 3-2-1).
  const Quat qz(std::cos(psi / 2), 0.0, 0.0, std::sin(psi / 2));
  const Quat qy(std::cos(theta / 2), 0.0, std::sin(theta / 2), 0.0);
  const Quat qx(std::cos(phi / 2), std::sin(phi / 2), 0.0, 0.0);
  out.q_HT = qz * qy * qx;

  // omega = phi' x_T + theta' y' + psi' z_H, each axis written in T axes:
  // x_T = e_x; y' = dcm_x(phi) e_y; z_H = dcm_x(phi) dcm_y(theta) e_z.
  const double sphi = std::sin(phi), cphi = std::cos(phi);
  const double sth = std::sin(theta), cth = std::cos(theta);
  out.omega_TH_T = Vec3(dphi - dpsi * sth, dtheta * cphi + dpsi * sphi * cth,
                        -dtheta * sphi + dpsi * cphi * cth);
  return out;
}

Vec3 target_inertial_rate_T(const TargetAttitude& attitude, const Vec3& omega_HN_H) {
  return attitude.omega_TH_T + attitude.q_HT.conjugate() * omega_HN_H;
}

}  // namespace rvd

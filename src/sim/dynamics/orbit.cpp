#include "sim/dynamics/orbit.h"

#include <cmath>

#include "common/error.h"
#include "common/frames.h"
#include "common/rotation.h"

namespace rvd {

double CircularOrbitParams::rate_rad_s() const {
  return std::sqrt(mu_m3_s2 / (radius_m * radius_m * radius_m));
}

double CircularOrbitParams::period_s() const {
  return 2.0 * kPi / rate_rad_s();
}

HillFrame hill_frame_at(const CircularOrbitParams& orbit, double t_s) {
  const double w = orbit.rate_rad_s();
  const double u = orbit.arg_latitude0_rad + w * t_s;
  // Perifocal-like frame of the circular orbit: position along (cos u, sin u, 0),
  // rotated by inclination about the node line and by RAAN about the pole.
  const Mat3 dcm_NP = (dcm_axis_x(orbit.inclination_rad) * dcm_axis_z(orbit.raan_rad)).transpose();
  const Vec3 r_P(std::cos(u), std::sin(u), 0.0);
  const Vec3 v_P(-std::sin(u), std::cos(u), 0.0);
  HillFrame h;
  h.r_TN_N = dcm_NP * (orbit.radius_m * r_P);
  h.v_TN_N = dcm_NP * (orbit.radius_m * w * v_P);
  h.dcm_HN = dcm_hill_from_inertial(h.r_TN_N, h.v_TN_N);
  h.omega_HN_H = Vec3(0.0, -w, 0.0);
  return h;
}

HillFrame hill_frame_on_ellipse(const CircularOrbitParams& orbit, double eccentricity,
                                double arg_perigee_rad) {
  if (eccentricity == 0.0) return hill_frame_at(orbit, 0.0);
  if (!(eccentricity > 0.0 && eccentricity < 1.0)) {
    throw RuntimeError("orbit: eccentricity must be in [0, 1)");
  }
  const double u = orbit.arg_latitude0_rad;
  const double nu = u - arg_perigee_rad;
  const double p = orbit.radius_m * (1.0 - eccentricity * eccentricity);
  const double r = p / (1.0 + eccentricity * std::cos(nu));
  const double sqrt_mu_p = std::sqrt(orbit.mu_m3_s2 / p);
  const double v_radial = sqrt_mu_p * eccentricity * std::sin(nu);
  const double v_along = sqrt_mu_p * (1.0 + eccentricity * std::cos(nu));
  const Mat3 dcm_NP = (dcm_axis_x(orbit.inclination_rad) * dcm_axis_z(orbit.raan_rad)).transpose();
  const Vec3 radial_P(std::cos(u), std::sin(u), 0.0);
  const Vec3 along_P(-std::sin(u), std::cos(u), 0.0);
  HillFrame h;
  h.r_TN_N = dcm_NP * (r * radial_P);
  h.v_TN_N = dcm_NP * (v_radial * radial_P + v_along * along_P);
  h.dcm_HN = dcm_hill_from_inertial(h.r_TN_N, h.v_TN_N);
  h.omega_HN_H = hill_angular_velocity_H(h.r_TN_N, h.v_TN_N);
  return h;
}

}  // namespace rvd

#include "sim/environment/solar.h"

#include <erfa.h>

#include <cmath>

namespace rvd {

// ---------------------------------------------------------------------------
// Sun ephemeris

Vec3 sun_position_gcrs_m(double tt_jd1, double tt_jd2) {
  // eraEpv00 takes TDB; TT differs by < 2 ms (periodic), immaterial here.
  // Its status (+1 outside 1900-2100) only flags reduced accuracy.
  double pvh[2][3], pvb[2][3];
  eraEpv00(tt_jd1, tt_jd2, pvh, pvb);
  // Heliocentric Earth position in au, BCRS axes; the GCRS axes are the
  // BCRS axes (no rotation between them by construction, IAU 2000 B1.3).
  return -kAstronomicalUnit_m * Vec3(pvh[0][0], pvh[0][1], pvh[0][2]);
}

Vec3 sun_direction_gcrs(double tt_jd1, double tt_jd2) {
  return sun_position_gcrs_m(tt_jd1, tt_jd2).normalized();
}

// ---------------------------------------------------------------------------
// Eclipse

bool in_cylindrical_shadow(const Vec3& r_N, const Vec3& sun_dir_N, double earth_radius_m) {
  const double along = r_N.dot(sun_dir_N);
  if (along >= 0.0) return false;
  // Distance from the Earth-Sun line, squared: |r|^2 - (r . s)^2.
  const double perp2 = (r_N - along * sun_dir_N).squaredNorm();
  return perp2 < earth_radius_m * earth_radius_m;
}

double cylindrical_shadow_half_angle_rad(double orbit_radius_m, double beta_rad,
                                         double earth_radius_m) {
  // Behind the Earth, at angle a from the anti-Sun point, the distance from
  // the Earth-Sun line is r sqrt(1 - cos^2(beta) cos^2(a)); it equals R_e at
  // cos(a) = sqrt(1 - (R_e/r)^2) / cos(beta).
  const double x = earth_radius_m / orbit_radius_m;
  const double c = std::sqrt(1.0 - x * x) / std::cos(beta_rad);
  if (c >= 1.0) return 0.0;
  if (beta_rad == 0.0) return std::asin(x);  // the same value, better conditioned
  return std::acos(c);
}

double thesis_half_eclipse_angle_rad(double orbit_radius_m, double earth_radius_m) {
  // Eq. 3.49. pi/2 - acos(x) = asin(x) for x in [-1, 1].
  return kPi / 2.0 - std::acos(earth_radius_m / orbit_radius_m);
}

bool thesis_sunlit(double phase_from_eclipse_exit_rad, double orbit_radius_m,
                   double earth_radius_m) {
  // Eq. 3.50, Theta_sun = 2 pi - 2 beta.
  double phi = std::fmod(phase_from_eclipse_exit_rad, 2.0 * kPi);
  if (phi < 0.0) phi += 2.0 * kPi;
  const double theta_sun =
      2.0 * kPi - 2.0 * thesis_half_eclipse_angle_rad(orbit_radius_m, earth_radius_m);
  return phi <= theta_sun;
}

// ---------------------------------------------------------------------------
// Thesis solar torque

double ThesisSolarTorqueParams::reference_length_m() const {
  return 0.5 * std::sqrt(area_m2);
}

double ThesisSolarTorqueParams::torque_scale_Nm() const {
  return pressure_N_m2 * area_m2 * reference_length_m();
}

Vec3 thesis_solar_torque_N(const ThesisSolarTorqueParams& params, Rng& rng) {
  // Eq. 3.47: the thesis models the solar force along X_ECI, hence a torque
  // about Y_ECI and Z_ECI only, of random size within p A l.
  const double u = rng.uniform(-1.0, 1.0);
  const double m = u * params.torque_scale_Nm();
  return Vec3(0.0, m, m);
}

Vec3 thesis_solar_torque_B(const ThesisSolarTorqueParams& params, const Quat& q_NB,
                           double phase_from_eclipse_exit_rad, double orbit_radius_m,
                           double earth_radius_m, Rng& rng) {
  const Vec3 m_N = thesis_solar_torque_N(params, rng);
  if (!thesis_sunlit(phase_from_eclipse_exit_rad, orbit_radius_m, earth_radius_m)) {
    return Vec3::Zero();
  }
  // Eq. 3.48: M_B = DCM_BE M_ECI, DCM_BE = dcm_NB^T.
  return q_NB.normalized().conjugate() * m_N;
}

// ---------------------------------------------------------------------------
// Physical solar radiation pressure

double solar_pressure_N_m2(double sun_distance_m, double pressure_1au_N_m2) {
  const double ratio = kAstronomicalUnit_m / sun_distance_m;
  return pressure_1au_N_m2 * ratio * ratio;
}

SunAtSpacecraft sun_at_spacecraft(const Vec3& r_N, const Vec3& r_sun_N, double earth_radius_m,
                                  double pressure_1au_N_m2) {
  SunAtSpacecraft s;
  const Vec3 to_sun = r_sun_N - r_N;
  s.distance_m = to_sun.norm();
  s.dir_N = to_sun / s.distance_m;
  s.sunlit = !in_cylindrical_shadow(r_N, r_sun_N.normalized(), earth_radius_m);
  s.pressure_N_m2 = s.sunlit ? solar_pressure_N_m2(s.distance_m, pressure_1au_N_m2) : 0.0;
  return s;
}

SrpForceTorque srp_cannonball(const CannonballSrpParams& params, const Vec3& sun_dir_B,
                              double pressure_N_m2, const Vec3& com_BG_m) {
  SrpForceTorque out;
  out.force_B = -pressure_N_m2 * params.reflectivity_cr * params.area_m2 * sun_dir_B;
  out.torque_B = (params.centre_of_pressure_BG_m - com_BG_m).cross(out.force_B);
  return out;
}

SrpForceTorque srp_plates(std::span<const SrpPlate> plates, const Vec3& sun_dir_B,
                          double pressure_N_m2, const Vec3& com_BG_m) {
  SrpForceTorque out;
  for (const SrpPlate& p : plates) {
    const double c = p.normal_B.dot(sun_dir_B);
    if (c <= 0.0) continue;  // the plate faces away from the Sun
    const Vec3 f =
        -pressure_N_m2 * p.area_m2 * c *
        ((1.0 - p.specular) * sun_dir_B + 2.0 * (p.specular * c + p.diffuse / 3.0) * p.normal_B);
    out.force_B += f;
    out.torque_B += (p.centroid_BG_m - com_BG_m).cross(f);
  }
  return out;
}

}  // namespace rvd

// Reference frames of the orbital simulation (thesis §3.3.1) and the maps
// between them.
//
//   N  ECI: the GCRS, treated as inertial (the thesis' ECI). Its axes do
//      not rotate (kinematically); the Earth's own acceleration around the
//      Sun, i.e. third-body tides, is not modelled.
//   E  ECEF: the ITRS with polar motion set to zero, so E's z axis is the
//      Celestial Intermediate Pole (CIP), the Earth's rotation axis.
//   O  orbital plane (thesis Eq. 3.18-3.19): x to the ascending node, z along
//      the orbit normal.
//   H  Hill/LVLH of a vehicle: x V-bar, y H-bar (minus the orbit normal),
//      z R-bar (towards the Earth's centre).
//
// ECI -> ECEF is ERFA's IAU 2006/2000A CIO-based transformation (eraC2t06a:
// precession-nutation, Earth rotation angle, polar motion zero), with
// TT and UT1 from common/time.h (UT1 = UTC at the epoch, advanced with t).
// The thesis' Eq. 3.15-3.16 (one rotation about z by a sidereal angle) is the
// same up to precession-nutation, which tilts the pole by 0.14 deg in 2025.
//
// The co-rotating atmosphere and the ECEF velocity use the rotation rate
// vector omega_EN = w_E k, with k the CIP (E's z axis) in N and
// w_E = 2 pi 1.00273781191135448 / 86400 rad/s, the rate of the Earth rotation
// angle (IERS Conventions 2010, Eq. 5.15). This leaves out the motion of the
// pole itself (precession-nutation), 4.4e-12 rad/s in 2025 and below 1e-11
// (7e-5 m/s at LEO radius).
#pragma once

#include "common/time.h"
#include "common/types.h"

namespace rvd {

// WGS84 ellipsoid (NIMA TR8350.2) and the Earth rotation rate used here.
inline constexpr double kWgs84A_m = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;
inline constexpr double kWgs84B_m = kWgs84A_m * (1.0 - kWgs84F);
inline constexpr double kEarthRotationRate_rad_s =
    2.0 * kPi * 1.00273781191135448 / 86400.0;  // ERA rate, 7.2921151e-5

// ---------------------------------------------------------------- ECI/ECEF

// ECI -> ECEF rotation at epoch + t_s (ERFA eraC2t06a, xp = yp = 0).
// 40-60 us a call (the nutation series): for per-sample use (sensors,
// logging), not inside a derivative; there use EarthRotation.
Mat3 dcm_ecef_from_eci(const Epoch& epoch, double t_s);

// The Earth's rotation as a constant-rate spin about the pole fixed at the
// epoch: dcm_EN(t) = R_z(w_E t) dcm_EN0. Cheap enough for a derivative.
// Against the full ERFA rotation it drifts by the pole's motion only,
// 3.8e-7 rad over a day in 2025 (tests/common/test_frames.cpp; bound
// 1e-11 rad/s * 1 day = 8.6e-7 rad): 2.6 m at LEO radius after a day.
// Default-constructed: ECEF = ECI at t = 0, pole along N's z.
struct EarthRotation {
  Mat3 dcm_EN0 = Mat3::Identity();  // ECI -> ECEF at t = 0
  double rate_rad_s = kEarthRotationRate_rad_s;

  // The rotation axis (CIP) in ECI: E's z axis.
  Vec3 pole_N() const { return dcm_EN0.row(2).transpose(); }
  Vec3 omega_EN_N() const { return rate_rad_s * pole_N(); }
  Mat3 dcm_EN(double t_s) const;
};

// EarthRotation whose dcm_EN0 is the full ERFA rotation at the epoch.
EarthRotation earth_rotation_at(const Epoch& epoch);

// dcm_ecef_from_eci for a clock that moves forward: the full ERFA rotation
// (precession, nutation, Earth rotation angle, polar motion left out as in
// dcm_ecef_from_eci) once per refresh_s, spun at the Earth's rate about its
// axis in between. Over 60 s precession and nutation move the pole by
// ~1e-9 rad (7 mm at GPS orbit radius, 2 mm at LEO), far below any GPS
// error. A clock that goes back refreshes.
class CachedEarthRotation {
 public:
  explicit CachedEarthRotation(double refresh_s = 60.0) : refresh_s_(refresh_s) {}
  Mat3 dcm_EN(const Epoch& epoch, double t_s);

 private:
  double refresh_s_;
  bool have_ = false;
  double ref_time_s_ = 0.0;
  Mat3 ref_dcm_EN_ = Mat3::Identity();
};

// ECEF position and velocity from ECI ones: r_E = dcm_EN r_N,
// v_E = dcm_EN (v_N - omega_EN_N x r_N) (thesis Eq. 3.67, 3.69).
Vec6 ecef_state_from_eci(const Mat3& dcm_EN, const Vec3& omega_EN_N, const Vec6& rv_N);
Vec6 eci_state_from_ecef(const Mat3& dcm_EN, const Vec3& omega_EN_N, const Vec6& rv_E);

// ---------------------------------------------------------------- geodetic

struct Geodetic {
  double latitude_rad = 0.0;   // geodetic, WGS84
  double longitude_rad = 0.0;  // east of Greenwich, (-pi, pi]
  double altitude_m = 0.0;     // along the ellipsoid normal
};

// Exact WGS84 conversions (GeographicLib::Geocentric).
Geodetic geodetic_from_ecef(const Vec3& r_E);
Vec3 ecef_from_geodetic(const Geodetic& g);

// Geodetic altitude from the position's components along the Earth's axis
// (axial_m) and perpendicular to it (equatorial_m >= 0): one Bowring step
// (Bowring 1976, Survey Review 23(181)), no trigonometric calls. Against
// GeographicLib it agrees to 3.5e-9 m from -10 to 2000 km altitude, all
// latitudes (test_frames.cpp). Not defined at the Earth's centre.
double geodetic_altitude_m(double axial_m, double equatorial_m);

// The same for an ECI position and the pole direction k_N (unit): the
// altitude does not depend on the Earth's rotation angle.
double geodetic_altitude_m(const Vec3& r_N, const Vec3& pole_N);

// ------------------------------------------------------------ orbit frames

// Orbital-plane frame O (thesis Eq. 3.19): dcm_ON = R_x(i) R_z(RAAN).
Mat3 dcm_orbital_plane_from_inertial(double inclination_rad, double raan_rad);

// The same from a position/velocity pair: x_O towards the ascending node of
// the orbit on N's equator (for an equatorial orbit, where the node is
// undefined, x_O = x_N), z_O along r x v.
Mat3 dcm_orbital_plane_from_inertial(const Vec3& r_N, const Vec3& v_N);

// Hill/LVLH frame of a vehicle at (r_N, v_N): z_H = -r/|r|,
// y_H = -(r x v)/|r x v|, x_H = y_H x z_H (thesis §3.3.1, Eq. 3.20-3.22 for
// the circular case). Rows of the result are the H axes in N.
Mat3 dcm_hill_from_inertial(const Vec3& r_N, const Vec3& v_N);

// Angular velocity of that Hill frame relative to N, Hill axes, for any
// orbit. With h = r x v, the frame turns about the orbit normal at |h|/r^2
// and, if the acceleration a_N has a component out of the orbit plane, about
// the radius at r (a . h_hat) / |h| (the orbit plane turning):
//   omega_HN_H = [0, -|h|/r^2, -r (a . h_hat)/|h|].
// On a circular orbit with no out-of-plane acceleration: [0, -w0, 0].
Vec3 hill_angular_velocity_H(const Vec3& r_N, const Vec3& v_N, const Vec3& a_N = Vec3::Zero());

// Relative state of a chaser C in the Hill frame of a target T (thesis
// Eq. 3.35-3.39): r_CT_H = dcm_HN (r_C - r_T),
// v_CT_H = dcm_HN (v_C - v_T) - omega_HN_H x r_CT_H. a_T_N is the target's
// inertial acceleration (only its out-of-plane part matters, see above).
// States are [r; v].
Vec6 relative_state_hill(const Vec6& rv_TN_N, const Vec6& rv_CN_N,
                         const Vec3& a_T_N = Vec3::Zero());

// The inverse: the chaser's inertial state from its relative state.
Vec6 inertial_state_from_hill(const Vec6& rv_TN_N, const Vec6& rv_CT_H,
                              const Vec3& a_T_N = Vec3::Zero());

}  // namespace rvd

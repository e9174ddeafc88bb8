// The target's reference orbit in the first-cut truth model: circular, with
// the Hill/LVLH frame built from the target's inertial position and velocity
// (z_H = -r/|r| towards Earth, y_H = -h/|h| opposite the orbit normal,
// x_H = y_H x z_H along the velocity). N is the Earth-centred inertial frame.
#pragma once

#include "common/frames.h"  // dcm_hill_from_inertial, hill_angular_velocity_H
#include "common/types.h"

namespace rvd {

struct CircularOrbitParams {
  double radius_m = 6871.0e3;
  double mu_m3_s2 = 3.986004418e14;
  double inclination_rad = 0.0;
  double raan_rad = 0.0;
  double arg_latitude0_rad = 0.0;  // argument of latitude at t = 0

  double rate_rad_s() const;
  double period_s() const;
};

struct HillFrame {
  Vec3 r_TN_N;      // target position, inertial
  Vec3 v_TN_N;      // target velocity, inertial
  Mat3 dcm_HN;      // inertial -> Hill
  Vec3 omega_HN_H;  // Hill frame rate, Hill axes ([0, -w0, 0] on a circular orbit)
};

HillFrame hill_frame_at(const CircularOrbitParams& orbit, double t_s);

// The target's state and Hill frame at t = 0 on a Keplerian ellipse in the
// same plane: semi-major axis orbit.radius_m, eccentricity e, argument of
// perigee arg_perigee_rad, and the argument of latitude orbit.arg_latitude0_rad
// (so the target starts in the same direction as on the circular orbit).
// With p = a (1 - e^2) and true anomaly nu = u - omega (Vallado, Fundamentals
// of Astrodynamics, the perifocal state):
//   r = p / (1 + e cos nu),  v = sqrt(mu / p) [e sin nu, 1 + e cos nu]
// (radial and along-track components). e = 0 gives hill_frame_at(orbit, 0).
HillFrame hill_frame_on_ellipse(const CircularOrbitParams& orbit, double eccentricity,
                                double arg_perigee_rad);

// The Hill frame of any inertial position/velocity pair and its rate for a
// general orbit are in common/frames.h (dcm_hill_from_inertial,
// hill_angular_velocity_H).

}  // namespace rvd

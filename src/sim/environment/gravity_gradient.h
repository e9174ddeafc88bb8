// Gravity-gradient torque on a rigid body in a central inverse-square field
// (thesis Eq. 3.46; Wertz, Spacecraft Attitude Determination and Control,
// §17.2):
//
//   M_B = 3 mu / R^3  n_B x (J_B n_B)
//
// with R = |r|, n_B the unit vector along the local vertical in body axes and
// J_B the inertia about the centre of mass, body axes. The thesis takes the
// nadir n = -r/|r|; the torque is quadratic in n, so nadir or zenith give the
// same value. It is the first (quadrupole) term of the expansion of the
// exact torque in size/R; the next term is smaller by O(size/R) (1.5e-6 for
// a 10 m vehicle at 6871 km).
#pragma once

#include "common/types.h"

namespace rvd {

// r_B: position of the centre of mass from the Earth's centre, body axes [m].
Vec3 gravity_gradient_torque_B(double mu_m3_s2, const Vec3& r_B, const Mat3& J_B);

// The same with the position in inertial axes and the body attitude q_NB
// (body -> inertial): r_B = q_NB^-1 r_N.
Vec3 gravity_gradient_torque_B(double mu_m3_s2, const Vec3& r_N, const Quat& q_NB, const Mat3& J_B);

}  // namespace rvd

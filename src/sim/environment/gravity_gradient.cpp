#include "sim/environment/gravity_gradient.h"

#include <cmath>

namespace rvd {

Vec3 gravity_gradient_torque_B(double mu_m3_s2, const Vec3& r_B, const Mat3& J_B) {
  // Eq. 3.46 written as 3 mu / R^5 r x (J r): the unit vector is never formed,
  // and the sign of r drops out (quadratic).
  const double R2 = r_B.squaredNorm();
  const double R = std::sqrt(R2);
  return (3.0 * mu_m3_s2 / (R2 * R2 * R)) * r_B.cross(J_B * r_B);
}

Vec3 gravity_gradient_torque_B(double mu_m3_s2, const Vec3& r_N, const Quat& q_NB,
                               const Mat3& J_B) {
  return gravity_gradient_torque_B(mu_m3_s2, q_NB.normalized().conjugate() * r_N, J_B);
}

}  // namespace rvd

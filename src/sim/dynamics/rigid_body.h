// Rigid-body attitude dynamics with reaction-wheel momentum, thesis Eq. 3.40:
//   J w' = M_ext + M_thr - dH_rw/dt - w x (J w + H_rw)
// with w = omega_BN_B and H_rw the wheels' spin momentum in the body frame.
// Kinematics (Eq. 3.41) are in common/rotation.h.
#pragma once

#include "common/types.h"

namespace rvd {

struct InertiaProperties {
  Mat3 J_B = Mat3::Identity();      // about the centre of mass, body axes [kg m^2]
  Mat3 J_inv_B = Mat3::Identity();  // kept alongside: inverted once, not per step
  static InertiaProperties from(const Mat3& J);
};

// Angular acceleration of the body [rad/s^2].
Vec3 angular_acceleration(const InertiaProperties& inertia, const Vec3& omega_BN_B,
                          const Vec3& torque_external_B, const Vec3& wheel_momentum_B,
                          const Vec3& wheel_momentum_rate_B);

}  // namespace rvd

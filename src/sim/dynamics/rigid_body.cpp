#include "sim/dynamics/rigid_body.h"

namespace rvd {

InertiaProperties InertiaProperties::from(const Mat3& J) {
  InertiaProperties p;
  p.J_B = J;
  p.J_inv_B = J.inverse();
  return p;
}

Vec3 angular_acceleration(const InertiaProperties& inertia, const Vec3& w, const Vec3& torque_B,
                          const Vec3& h_rw_B, const Vec3& h_rw_dot_B) {
  return inertia.J_inv_B * (torque_B - h_rw_dot_B - w.cross(inertia.J_B * w + h_rw_B));
}

}  // namespace rvd

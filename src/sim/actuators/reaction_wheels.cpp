#include "sim/actuators/reaction_wheels.h"

#include <algorithm>

namespace rvd {

WheelVector applied_wheel_torque(const ReactionWheelParams& p, const WheelVector& h,
                                 const WheelVector& cmd) {
  WheelVector out{};
  const double h_max = p.max_speed_rad_s * p.inertia_kgm2;
  for (int i = 0; i < kWheelCount; ++i) {
    double tau = std::clamp(cmd[i], -p.max_torque_Nm, p.max_torque_Nm);
    if ((h[i] >= h_max && tau > 0.0) || (h[i] <= -h_max && tau < 0.0)) tau = 0.0;
    out[i] = tau;
  }
  return out;
}

Vec3 wheel_vector_B(const ReactionWheelParams& p, const WheelVector& s) {
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < kWheelCount; ++i) v += p.axis_B[i] * s[i];
  return v;
}

}  // namespace rvd

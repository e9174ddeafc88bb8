// Reaction-wheel assembly: one wheel per axis unit vector a_i (body frame).
// Each wheel's spin momentum h_i about its axis changes at the applied motor
// torque tau_i; the body feels -tau_i a_i (the -dH_rw/dt term of Eq. 3.40).
// Saturation: |tau_i| <= max_torque, and no torque that drives |h_i / I_w|
// past max_speed.
#pragma once

#include <array>

#include "common/types.h"
#include "link/frames.h"

namespace rvd {

struct ReactionWheelParams {
  std::array<Vec3, kWheelCount> axis_B{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  double inertia_kgm2 = 0.2;  // spin-axis inertia of one wheel
  double max_torque_Nm = 0.2;
  double max_speed_rad_s = 600.0;
};

using WheelVector = std::array<double, kWheelCount>;

// Motor torques actually applied, after torque and speed saturation.
WheelVector applied_wheel_torque(const ReactionWheelParams& p, const WheelVector& momentum_Nms,
                                 const WheelVector& commanded_Nm);

// Sum of a_i s_i in the body frame (momentum or torque).
Vec3 wheel_vector_B(const ReactionWheelParams& p, const WheelVector& per_wheel);

}  // namespace rvd

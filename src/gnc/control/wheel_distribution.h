// Distribution of a body torque demand to N >= 3 reaction wheels with the
// Moore-Penrose pseudo-inverse of the nominal orientation matrix Z (thesis
// Eq. 3.65: the wheels' momentum rate in body axes is Z tau). The flight
// software knows only the nominal Z; it is passed in as a matrix so that gnc
// stays independent of the simulator.
//
// The body feels -Z tau (reaction of the motor torques), so a demand T_B is
// met by tau = -Z^+ T_B, Z^+ = Z^T (Z Z^T)^-1: of all tau with -Z tau = T_B
// it is the one of least Euclidean norm (it has no component in the null
// space of Z, which would only trade momentum between wheels).
#pragma once

#include <Eigen/Core>

#include "common/types.h"

namespace rvd {

class WheelDistribution {
 public:
  // axes_B: 3 x N, unit spin axes as columns, body axes. Throws RuntimeError
  // for N < 3, a non-unit or non-finite axis, or axes that do not span 3-D
  // (smallest singular value of Z below 1e-3).
  explicit WheelDistribution(const Eigen::Matrix3Xd& axes_B);

  int count() const { return static_cast<int>(pinv_.rows()); }
  const Eigen::Matrix3Xd& axes_B() const { return axes_B_; }
  const Eigen::MatrixX3d& pseudo_inverse() const { return pinv_; }  // Z^+, N x 3

  // Motor torques tau [N m] whose reaction on the body is torque_B: -Z tau = torque_B.
  // No saturation here: the caller clips (and may rescale) per wheel.
  Eigen::VectorXd wheel_torques_Nm(const Vec3& torque_B) const;

 private:
  Eigen::Matrix3Xd axes_B_;
  Eigen::MatrixX3d pinv_;
};

}  // namespace rvd

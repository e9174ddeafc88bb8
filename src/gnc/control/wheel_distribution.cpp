#include "gnc/control/wheel_distribution.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rvd {

WheelDistribution::WheelDistribution(const Eigen::Matrix3Xd& axes_B) : axes_B_(axes_B) {
  const Eigen::Index n = axes_B.cols();
  if (n < 3) {
    throw RuntimeError("wheel distribution: at least 3 wheels needed (got " + std::to_string(n) +
                       ")");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 a = axes_B.col(i);
    if (!a.allFinite() || std::abs(a.norm() - 1.0) > 1e-9) {
      throw RuntimeError("wheel distribution: axis " + std::to_string(i) +
                         " must be a unit vector");
    }
  }
  // Z Z^T is 3 x 3 symmetric; its eigenvalues are the squared singular values
  // of Z. A nearly singular Z would turn small torque demands into huge wheel
  // commands, so it is refused rather than inverted.
  const Mat3 zzt = axes_B * axes_B.transpose();
  const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(zzt).eigenvalues().minCoeff();
  if (!(smallest > 1e-6)) {
    throw RuntimeError("wheel distribution: the wheel axes must span three dimensions");
  }
  // Z^+ = Z^T (Z Z^T)^-1, computed once (Cholesky solve of the 3 x 3 system).
  pinv_ = zzt.llt().solve(axes_B).transpose();
}

Eigen::VectorXd WheelDistribution::wheel_torques_Nm(const Vec3& torque_B) const {
  return -(pinv_ * torque_B);
}

}  // namespace rvd

#include "gnc/guidance/lqr.h"

#include "gnc/control/riccati.h"

namespace rvd {

Mat6 cw_state_matrix(double w) {
  Mat6 a = Mat6::Zero();
  a(0, 3) = 1.0;
  a(1, 4) = 1.0;
  a(2, 5) = 1.0;
  a(3, 5) = 2.0 * w;  // x'' =  2 w z'
  a(4, 1) =
      -w * w;  // y'' = -w^2 y (the thesis prints +w^2: docs/thesis-corrections.md, Eq. 2.28 row 5)
  a(5, 2) = 3.0 * w * w;  // z'' =  3 w^2 z - 2 w x'
  a(5, 3) = -2.0 * w;
  return a;
}

LqrGuidance::LqrGuidance(double w, const LqrGuidanceParams& p) : w_(w), params_(p) {
  Eigen::Matrix<double, 6, 3> b = Eigen::Matrix<double, 6, 3>::Zero();
  b.bottomRows<3>().setIdentity();
  const Eigen::MatrixXd q = p.q_diag.asDiagonal().toDenseMatrix();
  const Eigen::MatrixXd r = p.r_diag.asDiagonal().toDenseMatrix();
  gain_ = solve_lqr(cw_state_matrix(w), b, q, r).K;
}

Vec3 LqrGuidance::accel(const Vec6& x, const Vec6& reference, const Vec3& reference_accel) const {
  // The error is actual minus reference. The thesis defines it the other way
  // round (Eq. 2.27, desired minus actual) and still writes u = -K x_hat
  // (Eq. 2.31), which would be positive feedback; with e = x - x_ref the error
  // obeys e' = A e + B (u - a_ref), so u = -K e + a_ref gives e' = (A - B K) e.
  Vec3 u = -gain_ * (x - reference);
  if (params_.feedforward) u += reference_accel;
  const double m = params_.max_accel_mps2;
  return u.cwiseMax(-m).cwiseMin(m);
}

Vec3 LqrGuidance::accel(const Vec6& x, const ReferenceLeg& leg, double t_leg) const {
  return accel(x, reference_state(leg, w_, t_leg), reference_accel(leg, t_leg));
}

}  // namespace rvd

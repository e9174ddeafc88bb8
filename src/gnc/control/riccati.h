// Continuous-time algebraic Riccati equation and LQR gains, solved with
// SLICOT SB02OD (generalised Schur method), never by hand:
//   A'P + P A - P B R^-1 B' P + Q = 0,   K = R^-1 B' P   (thesis Eq. 2.13-2.14)
#pragma once

#include <Eigen/Core>

namespace rvd {

struct RiccatiSolution {
  Eigen::MatrixXd P;   // stabilising solution, symmetric
  Eigen::MatrixXd K;   // optimal gain, u = -K x
  double rcond = 0.0;  // SLICOT's reciprocal condition estimate
};

// Throws RuntimeError with SLICOT's INFO code if no stabilising solution exists
// or the inputs have inconsistent sizes.
RiccatiSolution solve_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

// || A'P + P A - P B R^-1 B' P + Q ||_max, for checks.
double riccati_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const Eigen::MatrixXd& P);

}  // namespace rvd

// SLICOT-backed ARE/LQR (thesis Eq. 2.13-2.14) against closed forms, the
// Riccati residual and the closed-loop spectrum.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/error.h"
#include "gnc/control/riccati.h"

namespace {

using Eigen::MatrixXd;
using rvd::RuntimeError;
using rvd::solve_lqr;

// Residual scaled by the size of the terms that cancel in it, so that "1e-9"
// means nine good digits whatever the units.
double relative_residual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                         const MatrixXd& P) {
  const MatrixXd BtP = B.transpose() * P;
  const double scale = std::max({(A.transpose() * P).cwiseAbs().maxCoeff(),
                                 (BtP.transpose() * R.inverse() * BtP).cwiseAbs().maxCoeff(),
                                 Q.cwiseAbs().maxCoeff()});
  return rvd::riccati_residual(A, B, Q, R, P) / scale;
}

double max_real_eigenvalue(const MatrixXd& M) {
  const Eigen::EigenSolver<MatrixXd> es(M);
  return es.eigenvalues().real().maxCoeff();
}

TEST(Riccati, ScalarClosedForm) {
  // a x + b u, cost q x^2 + r u^2: p = (a + sqrt(a^2 + b^2 q / r)) r / b^2.
  for (double a : {-0.7, 0.0, 0.3, 2.5}) {
    const double b = 1.7, q = 0.4, r = 3.0;
    MatrixXd A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
    A << a;
    B << b;
    Q << q;
    R << r;
    const auto sol = solve_lqr(A, B, Q, R);
    const double p = (a + std::sqrt(a * a + b * b * q / r)) * r / (b * b);
    EXPECT_NEAR(sol.P(0, 0), p, 1e-12 * p) << "a = " << a;
    EXPECT_NEAR(sol.K(0, 0), b * p / r, 1e-12 * b * p / r);
    EXPECT_LT(a - b * sol.K(0, 0), 0.0);
    EXPECT_GT(sol.rcond, 0.0);
  }
}

TEST(Riccati, DoubleIntegratorClosedForm) {
  // x'' = u, Q = diag(q1, q2), R = r. Writing P = [a b; b c], the ARE gives
  // b = sqrt(q1 r), c = sqrt(r (q2 + 2 b)), a = b c / r; K = [b, c] / r.
  const double q1 = 2.0, q2 = 0.5, r = 0.25;
  MatrixXd A(2, 2), B(2, 1), Q = MatrixXd::Zero(2, 2), R(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Q(0, 0) = q1;
  Q(1, 1) = q2;
  R << r;
  const auto sol = solve_lqr(A, B, Q, R);
  const double b = std::sqrt(q1 * r), c = std::sqrt(r * (q2 + 2.0 * b)), a = b * c / r;
  EXPECT_NEAR(sol.P(0, 0), a, 1e-12 * a);
  EXPECT_NEAR(sol.P(0, 1), b, 1e-12 * b);
  EXPECT_NEAR(sol.P(1, 0), b, 1e-12 * b);
  EXPECT_NEAR(sol.P(1, 1), c, 1e-12 * c);
  EXPECT_NEAR(sol.K(0, 0), b / r, 1e-12 * b / r);
  EXPECT_NEAR(sol.K(0, 1), c / r, 1e-12 * c / r);
  EXPECT_LT(relative_residual(A, B, Q, R, sol.P), 1e-13);
}

TEST(Riccati, ClohessyWiltshireTranslationLqr) {
  // The flight software's translational model: CW with w0 of the reference
  // orbit, force input on a 3000 kg chaser, metres and N weighted so that the
  // problem is badly scaled (as real tunings are).
  const double w = 1.1085083e-3, mass = 3000.0;
  MatrixXd A = MatrixXd::Zero(6, 6), B = MatrixXd::Zero(6, 3);
  A.topRightCorner(3, 3).setIdentity();
  A(3, 5) = 2.0 * w;      // x'' =  2 w z'
  A(4, 1) = -w * w;       // y'' = -w^2 y
  A(5, 2) = 3.0 * w * w;  // z'' =  3 w^2 z - 2 w x'
  A(5, 3) = -2.0 * w;
  B.bottomRows(3) = MatrixXd::Identity(3, 3) / mass;
  MatrixXd Q = MatrixXd::Identity(6, 6);
  Q.bottomRightCorner(3, 3) *= 1e3;
  const MatrixXd R = 1e2 * MatrixXd::Identity(3, 3);

  const auto sol = solve_lqr(A, B, Q, R);
  const double rel = relative_residual(A, B, Q, R, sol.P);
  std::printf("CW LQR: |residual|max = %.3e, relative %.3e, rcond %.3e\n",
              rvd::riccati_residual(A, B, Q, R, sol.P), rel, sol.rcond);
  EXPECT_LT(rel, 1e-9);
  EXPECT_EQ((sol.P - sol.P.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(sol.P).eigenvalues().minCoeff(), 0.0);
  // K = R^-1 B' P, as the header promises.
  EXPECT_LT((sol.K - R.inverse() * B.transpose() * sol.P).cwiseAbs().maxCoeff(),
            1e-12 * sol.K.cwiseAbs().maxCoeff());
  const double re = max_real_eigenvalue(A - B * sol.K);
  std::printf("CW LQR: max Re(eig(A - B K)) = %.6e\n", re);
  EXPECT_LT(re, 0.0);
}

TEST(Riccati, UnstableCoupledSystemIsStabilised) {
  // Open loop with eigenvalues in the right half plane and cross-coupled inputs.
  MatrixXd A(3, 3), B(3, 2);
  A << 0.5, 1.0, 0.0, -1.0, 0.2, 0.3, 0.0, 0.4, 1.1;
  B << 1.0, 0.0, 0.2, 0.5, 0.0, 1.0;
  MatrixXd Q(3, 3);
  Q << 2.0, 0.1, 0.0, 0.1, 1.0, 0.2, 0.0, 0.2, 3.0;
  MatrixXd R(2, 2);
  R << 1.0, 0.3, 0.3, 2.0;
  ASSERT_GT(max_real_eigenvalue(A), 0.0);
  const auto sol = solve_lqr(A, B, Q, R);
  EXPECT_LT(relative_residual(A, B, Q, R, sol.P), 1e-12);
  EXPECT_LT(max_real_eigenvalue(A - B * sol.K), 0.0);
}

TEST(Riccati, BadSizesThrow) {
  const MatrixXd I2 = MatrixXd::Identity(2, 2), I1 = MatrixXd::Identity(1, 1);
  const MatrixXd B2 = MatrixXd::Ones(2, 1);
  EXPECT_THROW(solve_lqr(MatrixXd::Ones(2, 3), B2, I2, I1), RuntimeError);  // A not square
  EXPECT_THROW(solve_lqr(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), I1), RuntimeError);
  EXPECT_THROW(solve_lqr(I2, MatrixXd::Ones(3, 1), I2, I1), RuntimeError);        // B rows
  EXPECT_THROW(solve_lqr(I2, MatrixXd(2, 0), I2, MatrixXd(0, 0)), RuntimeError);  // no input
  EXPECT_THROW(solve_lqr(I2, B2, MatrixXd::Identity(3, 3), I1), RuntimeError);    // Q size
  EXPECT_THROW(solve_lqr(I2, B2, I2, I2), RuntimeError);                          // R size
  EXPECT_THROW(rvd::riccati_residual(I2, B2, I2, I1, MatrixXd::Identity(3, 3)), RuntimeError);
}

TEST(Riccati, BadWeightsThrow) {
  const MatrixXd A = MatrixXd::Identity(2, 2), B = MatrixXd::Identity(2, 2);
  MatrixXd Q_unsym(2, 2);
  Q_unsym << 1.0, 0.5, 0.0, 1.0;
  EXPECT_THROW(solve_lqr(A, B, Q_unsym, MatrixXd::Identity(2, 2)), RuntimeError);
  EXPECT_THROW(solve_lqr(A, B, MatrixXd::Identity(2, 2), -MatrixXd::Identity(2, 2)), RuntimeError);
  MatrixXd Q_nan = MatrixXd::Identity(2, 2);
  Q_nan(0, 0) = NAN;
  EXPECT_THROW(solve_lqr(A, B, Q_nan, MatrixXd::Identity(2, 2)), RuntimeError);
}

TEST(Riccati, NoStabilisingSolutionThrows) {
  // An unstable mode that the input cannot reach: no stabilising P exists.
  MatrixXd A(2, 2), B(2, 1);
  A << 1.0, 0.0, 0.0, -1.0;
  B << 0.0, 1.0;
  try {
    solve_lqr(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
    FAIL() << "expected RuntimeError";
  } catch (const RuntimeError& e) {
    std::printf("unstabilisable: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("solve_lqr"), std::string::npos);
  }
  // A stable-but-unobservable imaginary-axis mode (Q = 0 on an undamped
  // oscillator with no input on it) has no stabilising solution either.
  MatrixXd A2(2, 2), B2(2, 1);
  A2 << 0.0, 1.0, -1.0, 0.0;
  B2 << 0.0, 0.0;
  EXPECT_THROW(solve_lqr(A2, B2, MatrixXd::Zero(2, 2), MatrixXd::Identity(1, 1)), RuntimeError);
}

}  // namespace

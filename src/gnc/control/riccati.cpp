// Continuous-time ARE through SLICOT SB02OD (thesis Eq. 2.13-2.14). SB02OD is
// Fortran 77: every argument goes by address, matrices are column-major (the
// Eigen default), and gfortran appends one hidden length per CHARACTER
// argument, in order, after the visible ones.
#include "gnc/control/riccati.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

#include "common/error.h"

extern "C" {
// SLICOT 5.0 SB02OD, see its header comment for the meaning of each argument.
// LOGICAL is a 4-byte integer with gfortran; hidden lengths are size_t (gfortran >= 8).
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, const double* q,
             const int* ldq, const double* r, const int* ldr, const double* l, const int* ldl,
             double* rcond, double* x, const int* ldx, double* alfar, double* alfai, double* beta,
             double* s, const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info,
             std::size_t dico_len, std::size_t jobb_len, std::size_t fact_len, std::size_t uplo_len,
             std::size_t jobl_len, std::size_t sort_len);
}

namespace rvd {
namespace {

std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

bool all_finite(const Eigen::MatrixXd& m) {
  return m.allFinite();
}

// Symmetric within a relative tolerance: SB02OD reads only the upper triangle,
// so an unsymmetric Q or R would be silently replaced by something else.
bool is_symmetric(const Eigen::MatrixXd& m) {
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale;
}

void check_inputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                  const Eigen::MatrixXd& R) {
  const auto n = A.rows();
  if (n < 1 || A.cols() != n)
    throw RuntimeError("solve_lqr: A must be square and non-empty, got " + dims(A));
  if (B.rows() != n || B.cols() < 1)
    throw RuntimeError("solve_lqr: B must be " + std::to_string(n) + "xM with M >= 1, got " +
                       dims(B));
  if (Q.rows() != n || Q.cols() != n)
    throw RuntimeError("solve_lqr: Q must be " + std::to_string(n) + "x" + std::to_string(n) +
                       ", got " + dims(Q));
  const auto m = B.cols();
  if (R.rows() != m || R.cols() != m)
    throw RuntimeError("solve_lqr: R must be " + std::to_string(m) + "x" + std::to_string(m) +
                       ", got " + dims(R));
  if (!all_finite(A) || !all_finite(B) || !all_finite(Q) || !all_finite(R))
    throw RuntimeError("solve_lqr: A, B, Q and R must be finite");
  if (!is_symmetric(Q)) throw RuntimeError("solve_lqr: Q must be symmetric");
  if (!is_symmetric(R)) throw RuntimeError("solve_lqr: R must be symmetric");
}

}  // namespace

RiccatiSolution solve_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  check_inputs(A, B, Q, R);

  // K = R^-1 B' P needs R > 0; check it before calling SLICOT so the message
  // says what is wrong rather than an INFO code.
  const Eigen::LLT<Eigen::MatrixXd> r_chol(R);
  if (r_chol.info() != Eigen::Success)
    throw RuntimeError("solve_lqr: R must be symmetric positive definite");

  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int p = 0;  // only used when Q or R are given factored (FACT != 'N')
  const int n2 = 2 * n;
  const int lds = n2 + m;  // JOBB = 'B': the extended pencil has order 2N+M
  const int ldl = 1;       // JOBL = 'Z': L is not referenced
  const double l_dummy = 0.0;
  const double tol = 0.0;  // <= 0: SLICOT's default (machine epsilon)

  // Fortran may touch its inputs as scratch (Q and R are "restored on exit"),
  // so hand it private copies rather than the caller's matrices.
  Eigen::MatrixXd a = A, b = B, q = Q, r = R;
  Eigen::MatrixXd x(n, n);
  std::vector<double> alfar(n2), alfai(n2), beta(n2);
  std::vector<double> s(static_cast<std::size_t>(lds) * lds);
  std::vector<double> t(static_cast<std::size_t>(lds) * n2);
  std::vector<double> u(static_cast<std::size_t>(n2) * n2);
  std::vector<int> iwork(std::max({1, m, n2}));
  std::vector<int> bwork(n2);
  // Minimum LDWORK for JOBB = 'B' from the SB02OD documentation, times a
  // margin that lets the QZ/blocked LAPACK calls use their faster paths.
  const int ldwork_min = std::max({7 * (n2 + 1) + 16, 16 * n, n2 + m, 3 * m});
  const int ldwork = std::max(ldwork_min, 8 * lds * lds);
  std::vector<double> dwork(ldwork);
  double rcond = 0.0;
  int info = 0;

  // One call at a time in the process: libslicot keeps SAVEd Fortran locals
  // (MB01PD's FIRST/BIGNUM/SMLNUM, IB01*, BB01AD, BB02AD: `nm libslicot.a`),
  // so concurrent calls from Monte Carlo threads would race on them. The
  // call is microseconds and happens only when a gain is computed.
  static std::mutex slicot_mutex;
  std::lock_guard<std::mutex> slicot_lock(slicot_mutex);
  sb02od_("C", "B", "N", "U", "Z", "S", &n, &m, &p, a.data(), &n, b.data(), &n, q.data(), &n,
          r.data(), &m, &l_dummy, &ldl, &rcond, x.data(), &n, alfar.data(), alfai.data(),
          beta.data(), s.data(), &lds, t.data(), &lds, u.data(), &n2, &tol, iwork.data(),
          dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);

  if (info != 0) {
    static const char* const reasons[] = {
        "",
        "extended matrix pencil is singular",
        "QZ algorithm failed",
        "reordering of the generalised eigenvalues failed",
        "roundoff moved eigenvalues across the stability boundary",
        "computed dimension of the solution is not N (no stabilising solution)",
        "singular matrix while computing X"};
    const std::string why = (info >= 1 && info <= 6)
                                ? reasons[info]
                                : "illegal value of argument " + std::to_string(-info);
    throw RuntimeError("solve_lqr: SLICOT SB02OD failed, INFO = " + std::to_string(info) + " (" +
                       why + ")");
  }

  // With SORT = 'S' the first N generalised eigenvalues are the closed-loop
  // spectrum of A - B K. SB02OD can still return INFO = 0 when the Hamiltonian
  // has eigenvalues on the imaginary axis (unstabilisable or undetectable
  // modes); such an X is not stabilising, so refuse it here.
  for (int k = 0; k < n; ++k) {
    const bool stable = beta[k] != 0.0 && alfar[k] / beta[k] < 0.0;
    if (!stable)
      throw RuntimeError(
          "solve_lqr: SB02OD returned a solution that is not stabilising (closed-loop eigenvalue " +
          std::to_string(k) + ": alfar = " + std::to_string(alfar[k]) +
          ", beta = " + std::to_string(beta[k]) + ")");
  }
  if (!x.allFinite()) throw RuntimeError("solve_lqr: SB02OD returned a non-finite solution");

  RiccatiSolution sol;
  sol.P = 0.5 * (x + x.transpose());  // symmetric up to roundoff; make it exact
  sol.K = r_chol.solve(B.transpose() * sol.P);
  sol.rcond = rcond;
  return sol;
}

double riccati_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const Eigen::MatrixXd& P) {
  check_inputs(A, B, Q, R);
  if (P.rows() != A.rows() || P.cols() != A.cols())
    throw RuntimeError("riccati_residual: P must be " + dims(A) + ", got " + dims(P));
  const Eigen::LLT<Eigen::MatrixXd> r_chol(R);
  if (r_chol.info() != Eigen::Success)
    throw RuntimeError("riccati_residual: R must be symmetric positive definite");
  const Eigen::MatrixXd BtP = B.transpose() * P;
  const Eigen::MatrixXd res = A.transpose() * P + P * A - BtP.transpose() * r_chol.solve(BtP) + Q;
  return res.cwiseAbs().maxCoeff();
}

}  // namespace rvd

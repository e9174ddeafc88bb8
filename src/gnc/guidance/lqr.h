// LQR guidance tracking the constant-thrust reference of a leg (thesis §2.2.2,
// Eq. 2.26-2.31). The gain is computed once, at construction (the thesis'
// off-line gain), with solve_lqr (SLICOT). See docs/guidance.md.
#pragma once

#include <limits>

#include "common/types.h"
#include "gnc/guidance/zemzev.h"

namespace rvd {

// State matrix of the CW equations, x' = A x + B a with B = [0; I]: the
// thesis' Eq. 2.28 with row 5 corrected to y'' = -w^2 y (docs/thesis-corrections.md).
Mat6 cw_state_matrix(double w);

struct LqrGuidanceParams {
  // Diagonal of Q for [x y z x' y' z'] and of R for the acceleration, in SI
  // acceleration units (B = [0; I]: the thesis' 1/m_c of Eq. 2.29 is moved
  // into R, R_accel = m_c^2 R_force). Bryson's rule: 1/(10 m)^2 on position,
  // 1/(0.1 m/s)^2 on velocity, 1/(1e-3 m/s^2)^2 on the acceleration, giving a
  // closed-loop natural frequency near 0.01 rad/s.
  Vec6 q_diag = (Vec6() << 1e-2, 1e-2, 1e-2, 1e2, 1e2, 1e2).finished();
  Vec3 r_diag = Vec3::Constant(1e6);
  // Add the reference acceleration to the feedback (u = -K e + a_ref). The
  // thesis' law (Eq. 2.31) has no feedforward; without it the reference
  // thrust can only come from a standing tracking error.
  bool feedforward = true;
  double max_accel_mps2 = std::numeric_limits<double>::infinity();
};

class LqrGuidance {
 public:
  // Throws RuntimeError (from solve_lqr) if Q or R is not admissible.
  LqrGuidance(double w, const LqrGuidanceParams& params = {});

  // u = -K (x - x_ref(t_leg)) [+ a_ref(t_leg)], saturated per axis.
  Vec3 accel(const Vec6& state, const ReferenceLeg& leg, double t_leg) const;

  // Same law about an arbitrary reference state and acceleration.
  Vec3 accel(const Vec6& state, const Vec6& reference, const Vec3& reference_accel) const;

  const Eigen::Matrix<double, 3, 6>& gain() const { return gain_; }
  double orbital_rate() const { return w_; }
  const LqrGuidanceParams& params() const { return params_; }

 private:
  double w_;
  LqrGuidanceParams params_;
  Eigen::Matrix<double, 3, 6> gain_;
};

}  // namespace rvd

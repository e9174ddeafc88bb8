// PD tracking of the constant-thrust reference of a leg (the ReferenceLeg of
// Eq. 2.15-2.20 shared with the modified ZEM/ZEV and the LQR guidance), a law
// of our own next to the thesis' ones. See docs/guidance.md.
//
//   e = x - x_ref(t_leg),   a = a_ref(t_leg) - Kp e_r - Kd e_v,
//   Kp = omega_n^2,  Kd = 2 zeta omega_n   (the same on the three axes).
//
// The reference is a CW trajectory under its constant thrust, x_ref' = A x_ref
// + B a_ref, so with the feed-forward a_ref the error obeys e' = (A - B K) e
// (K = [Kp I, Kd I]): the CW terms are left in the error dynamics, as in the
// LQR law, not cancelled. Per axis (x along V-bar, y out of plane, z radial,
// the CW model of common/cw.h):
//
//   ex'' + Kd ex' + Kp ex         = 2 w ez'
//   ey'' + Kd ey' + (Kp + w^2) ey = 0
//   ez'' + Kd ez' + (Kp - 3 w^2) ez = -2 w ex'
//
// Out of plane: a second-order response at sqrt(Kp + w^2). In plane: with
// p(s) = s^2 + Kd s + Kp, the characteristic polynomial is
// p(s) (p(s) - 3 w^2) + 4 w^2 s^2 = 0, Hurwitz (Routh) if and only if Kd > 0
// and Kp > 3 w^2; for omega_n >> w the poles are those of p(s) moved by
// O(w / omega_n). The scenario reader requires omega_n > sqrt(3) w.
#pragma once

#include <limits>

#include "common/types.h"
#include "gnc/guidance/zemzev.h"

namespace rvd {

struct PdTrackingParams {
  // omega_n = 0.01 rad/s, zeta = 0.8: the slowest real part -zeta omega_n =
  // -8e-3 1/s, that of the default LQR gain (docs/guidance.md).
  double natural_frequency_rad_s = 0.01;
  double damping_ratio = 0.8;
  double max_accel_mps2 = std::numeric_limits<double>::infinity();  // per axis
};

// Kp = omega_n^2 [1/s^2], Kd = 2 zeta omega_n [1/s].
double pd_tracking_kp(const PdTrackingParams& p);
double pd_tracking_kd(const PdTrackingParams& p);

// a = a_ref - Kp (r - r_ref) - Kd (v - v_ref) about an arbitrary reference
// state and acceleration, saturated per axis.
Vec3 pd_tracking_accel(const Vec6& state, const Vec6& reference, const Vec3& reference_accel,
                       const PdTrackingParams& params);

// The same about the reference leg at leg time t_leg (orbital rate w).
// Throws RuntimeError if the natural frequency or the damping ratio is not > 0.
Vec3 pd_tracking_accel(const Vec6& state, const ReferenceLeg& leg, double w, double t_leg,
                       const PdTrackingParams& params = {});

}  // namespace rvd

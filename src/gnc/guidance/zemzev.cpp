#include "gnc/guidance/zemzev.h"

#include "common/cw.h"
#include "common/error.h"

namespace rvd {

namespace {

Vec3 saturate(const Vec3& a, double limit) {
  return a.cwiseMax(-limit).cwiseMin(limit);
}

}  // namespace

// The thesis writes the reference out as Eq. 2.15-2.20. Those are the same
// closed forms as cw_transition (free motion) plus cw_step_response (constant
// acceleration) of common/cw.h, so they are not written again here. Two
// details: cw.h carries the correction of Eq. 2.18 (the gamma_x term of x' is
// gamma_x (4/w sin wt - 3t), not 4/w sin(wt - 3t)); and the thrust is cut at
// the end of the leg (a pulse over [0, duration]) so that a reference read
// T_pred beyond the end of the leg stays on the final waypoint instead of
// running on with the leg's thrust.
Vec6 reference_state(const ReferenceLeg& leg, double w, double t) {
  return cw_transition(w, t) * leg.start + cw_pulse_response(w, t, 0.0, leg.duration_s) * leg.gamma;
}

Vec3 reference_accel(const ReferenceLeg& leg, double t) {
  return (t >= 0.0 && t < leg.duration_s) ? leg.gamma : Vec3::Zero();
}

double orbit_raising_gamma_x(double w, double dz) {
  return -w * w * dz / (4.0 * kPi);
}

double radial_transfer_gamma_z(double w, double dx) {
  return w * w * dx / (4.0 * kPi);
}

ZemZev zem_zev_errors(const Vec6& state, const Vec6& target, double w, double t_go) {
  // Eq. 2.8-2.9 in the CW field: the free-motion prediction is Phi(t_go) x.
  const Vec6 predicted = cw_transition(w, t_go) * state;
  ZemZev e;
  e.zem = target.head<3>() - predicted.head<3>();
  e.zev = target.tail<3>() - predicted.tail<3>();
  return e;
}

Vec3 zem_zev_command(const ZemZev& e, double t_go) {
  // Eq. 2.5: the energy-optimal command of a double integrator, which the CW
  // motion approaches when t_go is short compared with the orbit.
  return 6.0 / (t_go * t_go) * e.zem - 2.0 / t_go * e.zev;
}

Vec3 zem_zev_accel(const Vec6& state, const Vec6& target, double w, double t_go,
                   const ZemZevParams& p) {
  if (!(t_go > p.min_t_go_s) || !(t_go > 0.0)) return Vec3::Zero();
  return saturate(zem_zev_command(zem_zev_errors(state, target, w, t_go), t_go), p.max_accel_mps2);
}

Vec3 modified_zem_zev_accel(const Vec6& state, const ReferenceLeg& leg, double w, double t_leg,
                            const ModifiedZemZevParams& p) {
  const double tp = p.prediction_horizon_s;
  if (!(tp > 0.0)) throw RuntimeError("modified ZEM/ZEV: prediction_horizon_s must be > 0");
  // Eq. 2.21-2.23: desired state T_pred ahead on the reference.
  const Vec6 desired = reference_state(leg, w, t_leg + tp);
  // Eq. 2.24-2.25: free motion over T_pred from the current state; t_go = T_pred.
  return saturate(zem_zev_command(zem_zev_errors(state, desired, w, tp), tp), p.max_accel_mps2);
}

}  // namespace rvd

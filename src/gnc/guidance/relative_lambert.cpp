#include "gnc/guidance/relative_lambert.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "common/cw.h"
#include "common/error.h"

namespace rvd {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

Vec3 desired_arrival_velocity(LambertArrival arrival, double w, double z) {
  if (arrival == LambertArrival::kFreeDrift) return Vec3(1.5 * w * z, 0.0, 0.0);
  return Vec3::Zero();
}

[[noreturn]] void throw_singular(const char* block, double t, double w, double miss) {
  throw RuntimeError(std::string("relative Lambert: transfer time ") + fmt("%.6g", t) +
                     " s is singular for the " + block + " motion (w t = " + fmt("%.6g", w * t) +
                     " rad): the final position does not depend on the departure velocity "
                     "along one direction and is missed by " +
                     fmt("%.6g", miss) + " m; choose another transfer time");
}

// In-plane departure velocity change: solve (w Phi_rv) delta = w rhs exactly
// when the block is regular, else with the truncated pseudo-inverse (no change
// along the singular direction), checking that the final position is still
// reached.
Eigen::Vector2d in_plane_departure(const Eigen::Matrix2d& w_phi_rv, const Eigen::Vector2d& rhs,
                                   double w, double t, const RelativeLambertParams& p) {
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(w_phi_rv, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector2d s = svd.singularValues();  // sorted, largest first
  if (s[1] >= p.singular_rcond * s[0]) return svd.solve(w * rhs);
  Eigen::Vector2d inv_s = Eigen::Vector2d::Zero();
  if (s[0] > 0.0) inv_s[0] = 1.0 / s[0];
  const Eigen::Vector2d delta =
      svd.matrixV() * inv_s.asDiagonal() * svd.matrixU().transpose() * (w * rhs);
  const double miss = (w_phi_rv * delta - w * rhs).norm() / w;
  if (!(miss <= p.consistency_tol_m)) throw_singular("in-plane (V-bar/R-bar)", t, w, miss);
  return delta;
}

// Out-of-plane: y(t) = cos(wt) y0 + sin(wt)/w y0'. Singular where sin wt = 0
// (t = k T/2); the measure is scaled by min(wt, 1) so short transfers, where
// sin wt ~ wt, are not mistaken for singular ones.
double out_of_plane_departure(double w_phi_rv, double rhs, double w, double t,
                              const RelativeLambertParams& p) {
  if (std::abs(w_phi_rv) >= p.singular_rcond * std::min(w * t, 1.0)) return w * rhs / w_phi_rv;
  const double miss = std::abs(rhs);
  if (!(miss <= p.consistency_tol_m)) throw_singular("out-of-plane (H-bar)", t, w, miss);
  return 0.0;
}

}  // namespace

RelativeLambertSolution relative_lambert(const Vec6& x0, const Vec3& r_f, double w, double t,
                                         const RelativeLambertParams& p) {
  if (!(t > 0.0)) throw RuntimeError("relative Lambert: transfer time must be > 0");
  // Eq. 2.32-2.34 are this inversion written out by hand; docs/thesis-corrections.md lists
  // misplaced terms in them, so the blocks of the transition matrix (the same
  // closed forms as Eq. 2.15-2.20 without gamma) are inverted instead.
  const Mat6 phi = cw_transition(w, t);
  const Vec3 r0 = x0.head<3>(), v = x0.tail<3>();
  // Position shortfall at t_f if the current velocity were kept.
  const Vec3 rhs = r_f - phi.topLeftCorner<3, 3>() * r0 - phi.topRightCorner<3, 3>() * v;

  // In plane (x, z) and out of plane (y) are decoupled in the CW motion and
  // become singular at different times: treat them apart.
  Eigen::Matrix2d in;
  in << phi(0, 3), phi(0, 5), phi(2, 3), phi(2, 5);
  const Eigen::Vector2d d_in =
      in_plane_departure(w * in, Eigen::Vector2d(rhs.x(), rhs.z()), w, t, p);
  const double d_out = out_of_plane_departure(w * phi(1, 4), rhs.y(), w, t, p);

  RelativeLambertSolution s;
  s.departure_dv = Vec3(d_in[0], d_out, d_in[1]);
  s.departure_velocity = v + s.departure_dv;
  Vec6 start;
  start << r0, s.departure_velocity;
  const Vec6 end = phi * start;
  s.arrival_velocity = end.tail<3>();
  // Eq. 2.38-2.40 compute the drift at the reached altitude z(t_des); with an
  // exact solution that is the target's altitude.
  s.arrival_dv = desired_arrival_velocity(p.arrival, w, r_f.z()) - s.arrival_velocity;
  return s;
}

Vec3 relative_lambert_accel(const Vec6& x, const Vec3& r_f, double w, double t_go,
                            const RelativeLambertGuidanceParams& p) {
  Vec3 dv = Vec3::Zero();
  if (t_go <= 0.0) {
    dv = desired_arrival_velocity(p.lambert.arrival, w, x[2]) - x.tail<3>();
  } else if (t_go > p.min_t_go_s) {
    dv = relative_lambert(x, r_f, w, t_go, p.lambert).departure_dv;
  }
  const Vec3 a = dv / p.period_s;
  return a.cwiseMax(-p.max_accel_mps2).cwiseMin(p.max_accel_mps2);
}

namespace {

// Response at t_f to a unit velocity change spread evenly over an arc (the
// constant acceleration dV / length held over it): the columns of
// cw_pulse_response divided by the length. Solving for the arcs' delta-V
// rather than their accelerations keeps the columns of a one-period arc and
// of a 1500 s arc of the same size.
Eigen::Matrix<double, 6, 3> arc_response_per_dv(double w, double t_f, const BurnArc& arc) {
  const double length = arc.end_s - arc.start_s;
  return cw_pulse_response(w, t_f, arc.start_s, arc.end_s) / length;
}

Vec6 target_state(const Vec3& r_f, LambertArrival arrival, double w) {
  Vec6 x;
  x << r_f, desired_arrival_velocity(arrival, w, r_f.z());
  return x;
}

}  // namespace

void solve_two_arcs(const Vec6& x0, const Vec6& target, double w, BurnArc& a, BurnArc& b) {
  if (!(a.end_s > a.start_s) || !(b.end_s > b.start_s) || a.start_s < 0.0 || b.start_s < a.end_s) {
    throw RuntimeError("relative Lambert: burn arcs must be ordered, not overlap and last > 0 s");
  }
  const double t_f = b.end_s;
  // Shortfall at t_f of the free motion (Eq. 2.15-2.20 without gamma), to be
  // made up by the two arcs' forced responses (superposition: the CW
  // equations are linear).
  const Vec6 rhs = target - cw_transition(w, t_f) * x0;
  Mat6 m;
  m.leftCols<3>() = arc_response_per_dv(w, t_f, a);
  m.rightCols<3>() = arc_response_per_dv(w, t_f, b);
  // In plane the four conditions and four unknowns are independent for
  // separate arcs; out of plane (y, y') the two arcs' responses are parallel
  // when the arcs are alike and half an orbit apart (y is a pure oscillation
  // of period T), so the smallest-norm least-squares solution is taken.
  Eigen::JacobiSVD<Mat6> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-9);
  const Vec6 dv = svd.solve(rhs);
  a.accel = dv.head<3>() / (a.end_s - a.start_s);
  b.accel = dv.tail<3>() / (b.end_s - b.start_s);
}

FiniteBurnTransfer finite_burn_lambert(const Vec6& x0, const Vec3& r_f, double w, double t,
                                       double plan_accel, const RelativeLambertParams& p,
                                       double min_burn_s) {
  if (!(plan_accel > 0.0) || !std::isfinite(plan_accel)) {
    throw RuntimeError("relative Lambert: finite burns need a finite acceleration > 0");
  }
  FiniteBurnTransfer f;
  f.impulsive = relative_lambert(x0, r_f, w, t, p);
  f.impulse_separation_s = t;
  const Vec6 target = target_state(r_f, p.arrival, w);
  // First guess: each impulse burnt at the planned acceleration on its
  // largest axis (the thrusters act per body axis, one pair each).
  auto burn = [&](double dv) { return std::max(dv / plan_accel, min_burn_s); };
  double tau1 = burn(f.impulsive.departure_dv.cwiseAbs().maxCoeff());
  double tau2 = burn(f.impulsive.arrival_dv.cwiseAbs().maxCoeff());
  for (int it = 0; it < 200; ++it) {
    // Arcs centred on the impulse times tau_1 / 2 and tau_1 / 2 + t: they
    // must not overlap, i.e. (tau_1 + tau_2) / 2 < t.
    if (!(0.5 * (tau1 + tau2) < t)) {
      throw RuntimeError("relative Lambert: finite burns of " + fmt("%.0f", tau1) + " s and " +
                         fmt("%.0f", tau2) + " s at " + fmt("%.3g", plan_accel) +
                         " m/s^2 overlap in a transfer of " + fmt("%.0f", t) +
                         " s: not enough thrust");
    }
    const double duration = t + 0.5 * (tau1 + tau2);
    BurnArc dep{0.0, tau1, Vec3::Zero()};
    BurnArc arr{duration - tau2, duration, Vec3::Zero()};
    solve_two_arcs(x0, target, w, dep, arr);
    // The delta-V an arc delivers is |a| tau: lengthen or shorten it so that
    // its largest component is the planned acceleration.
    const double next1 = burn(tau1 * dep.accel.cwiseAbs().maxCoeff());
    const double next2 = burn(tau2 * arr.accel.cwiseAbs().maxCoeff());
    if (std::abs(next1 - tau1) < 1e-6 && std::abs(next2 - tau2) < 1e-6) {
      f.duration_s = duration;
      f.departure = dep;
      f.arrival = arr;
      return f;
    }
    tau1 = next1;
    tau2 = next2;
  }
  throw RuntimeError("relative Lambert: the finite-burn arcs did not settle");
}

Vec3 finite_burn_lambert_accel(const Vec6& x, const Vec3& r_f, double w,
                               const FiniteBurnTransfer& plan, double t_leg, double max_accel,
                               const RelativeLambertGuidanceParams& p) {
  const Vec6 target = target_state(r_f, p.lambert.arrival, w);
  const double dt = p.period_s;
  const double t_go = plan.duration_s - t_leg;
  Vec3 a = Vec3::Zero();
  if (t_go <= std::max(p.min_t_go_s, dt)) {
    // The last seconds: the arrival velocity, as the impulsive law does.
    a = (target.tail<3>() - x.tail<3>()) / dt;
  } else if (t_leg + dt <= plan.arrival.start_s) {
    // Departure arc, then coast: what is left of the departure arc (at least
    // one period: in the coast a correction impulse) and the planned arrival
    // arc, re-solved from the current state.
    const double left = plan.departure.end_s - t_leg;
    BurnArc dep{0.0, std::max(left, dt), Vec3::Zero()};
    BurnArc arr{plan.arrival.start_s - t_leg, t_go, Vec3::Zero()};
    solve_two_arcs(x, target, w, dep, arr);
    a = dep.accel;
    if (left < dt && (a * dt).cwiseAbs().maxCoeff() < p.correction_deadband_mps) a.setZero();
  } else {
    // Arrival arc: its remainder as two constant halves, exact in plane; on
    // the plan both halves are the planned arrival acceleration.
    BurnArc first{0.0, 0.5 * t_go, Vec3::Zero()};
    BurnArc second{0.5 * t_go, t_go, Vec3::Zero()};
    solve_two_arcs(x, target, w, first, second);
    a = first.accel;
  }
  return a.cwiseMax(-max_accel).cwiseMin(max_accel);
}

}  // namespace rvd

// Force and torque allocation to thruster pairs (thesis §2.4.2 and
// Table 3.16). The pairs are searched over all 66 two-thruster combinations
// of the flight software's geometry, so a changed layout or centre-of-mass
// estimate needs no new table.
#include "gnc/control/allocation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rvd {
namespace {

const char* const kAxisName[3] = {"x", "y", "z"};

std::string axis_label(int axis, int sign) {
  return std::string(sign > 0 ? "+" : "-") + kAxisName[axis];
}

// Norm of v without its component `axis`.
double cross_axis_norm(const Vec3& v, int axis) {
  Vec3 w = v;
  w[axis] = 0.0;
  return w.norm();
}

int sign_index(int sign) {
  return sign > 0 ? 0 : 1;
}

void check_axis(int axis, int sign, const char* who) {
  if (axis < 0 || axis > 2 || (sign != 1 && sign != -1))
    throw RuntimeError(std::string(who) + ": axis must be 0..2 and sign +1 or -1, got axis " +
                       std::to_string(axis) + ", sign " + std::to_string(sign));
}

}  // namespace

ThrusterAllocator::ThrusterAllocator(const ThrusterGeometry& geometry, const Vec3& com_BG_m) {
  const double F = geometry.thrust_N;
  if (!std::isfinite(F) || !(F > 0.0))
    throw RuntimeError("ThrusterAllocator: thrust_N must be finite and > 0");
  if (!com_BG_m.allFinite()) throw RuntimeError("ThrusterAllocator: centre of mass must be finite");

  std::array<Vec3, kThrusterCount> force, torque;
  double lever = 0.0;
  for (int i = 0; i < kThrusterCount; ++i) {
    const Vec3& d = geometry.direction_B[i];
    if (!d.allFinite() || !geometry.position_BG_m[i].allFinite() || std::abs(d.norm() - 1.0) > 1e-6)
      throw RuntimeError("ThrusterAllocator: thruster " + std::to_string(i) +
                         " needs a finite position and a unit direction");
    const Vec3 r = geometry.position_BG_m[i] - com_BG_m;  // lever arm about the CoM
    force[i] = F * d;
    torque[i] = r.cross(force[i]);
    lever = std::max(lever, r.norm());
  }
  // "Zero" is relative to what one thruster makes: rounding in the geometry
  // is ~1e-16 of it, a real parasitic term (a CoM a millimetre off) far more.
  const double tol_force = 1e-9 * F;
  const double tol_torque = 1e-9 * F * std::max(lever, 1.0);

  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      ThrusterPair best_force, best_torque;
      double best_parasitic = 0.0;
      for (int i = 0; i < kThrusterCount; ++i) {
        for (int j = i + 1; j < kThrusterCount; ++j) {
          const Vec3 f = force[i] + force[j];
          const Vec3 t = torque[i] + torque[j];

          // Force pair: force along +-axis only. Prefer the smallest torque
          // (zero = pure), then the largest force, then the lowest indices.
          const double f_along = sign * f[axis];
          if (f_along > tol_force && cross_axis_norm(f, axis) <= tol_force) {
            const double parasitic = t.norm();
            const bool better = best_force.first < 0 || parasitic < best_parasitic - tol_torque ||
                                (parasitic <= best_parasitic + tol_torque &&
                                 f_along > best_force.magnitude + tol_force);
            if (better) {
              best_force = {i, j, f_along, f, t};
              best_parasitic = parasitic;
            }
          }

          // Torque pair: no net force and torque along +-axis only. Two
          // opposite thrusters make a couple, which is the same about any
          // point, so these do not depend on the centre-of-mass estimate.
          const double t_along = sign * t[axis];
          if (f.norm() <= tol_force && t_along > tol_torque &&
              cross_axis_norm(t, axis) <= tol_torque) {
            if (best_torque.first < 0 || t_along > best_torque.magnitude + tol_torque)
              best_torque = {i, j, t_along, f, t};
          }
        }
      }
      if (best_force.first < 0)
        throw RuntimeError("ThrusterAllocator: no thruster pair makes a force along " +
                           axis_label(axis, sign));
      if (best_torque.first < 0)
        throw RuntimeError("ThrusterAllocator: no thruster pair makes a pure torque about " +
                           axis_label(axis, sign));
      force_pairs_[axis][sign_index(sign)] = best_force;
      torque_pairs_[axis][sign_index(sign)] = best_torque;
    }
  }
}

const ThrusterPair& ThrusterAllocator::force_pair(int axis, int sign) const {
  check_axis(axis, sign, "force_pair");
  return force_pairs_[axis][sign_index(sign)];
}

const ThrusterPair& ThrusterAllocator::torque_pair(int axis, int sign) const {
  check_axis(axis, sign, "torque_pair");
  return torque_pairs_[axis][sign_index(sign)];
}

std::array<double, kThrusterCount> ThrusterAllocator::on_times(const Vec3& force_B,
                                                               const Vec3& torque_B,
                                                               double period_s,
                                                               bool superpose) const {
  if (!std::isfinite(period_s) || !(period_s > 0.0))
    throw RuntimeError("ThrusterAllocator::on_times: period must be finite and > 0");
  if (!force_B.allFinite() || !torque_B.allFinite())
    throw RuntimeError("ThrusterAllocator::on_times: force and torque must be finite");

  std::array<double, kThrusterCount> t_on{};
  auto add = [&](const Vec3& request, const std::array<std::array<ThrusterPair, 2>, 3>& pairs) {
    for (int axis = 0; axis < 3; ++axis) {
      const double value = request[axis];
      if (value == 0.0) continue;
      const ThrusterPair& pair = pairs[axis][sign_index(value > 0.0 ? 1 : -1)];
      // Eq. 2.76 with the corrected period factor (docs/thesis-corrections.md): both thrusters of
      // the pair fire for the duty |request| / pair magnitude of the cycle. The minimum on-time of
      // Eq. 2.77 is the PWM's business, not applied here.
      const double t = period_s * std::abs(value) / pair.magnitude;
      t_on[pair.first] += t;
      t_on[pair.second] += t;
    }
  };
  // §2.4.2: while the thrusters make torque, translation waits (attitude has
  // priority), so any non-zero torque request switches the force off --
  // unless the caller asks to superpose: the mean force and torque of the
  // pairs then add, as long as no thruster runs out of cycle.
  const bool torque_mode = torque_B.cwiseAbs().maxCoeff() > 0.0;
  if (torque_mode) add(torque_B, torque_pairs_);
  if (!torque_mode || superpose) add(force_B, force_pairs_);
  // A thruster shared by two axes' pairs carries both requests; it cannot
  // fire longer than the cycle. Capping a single request too changes nothing
  // downstream (the PWM caps at the period) and keeps the output uniform.
  for (double& t : t_on) t = std::min(t, period_s);
  return t_on;
}

}  // namespace rvd

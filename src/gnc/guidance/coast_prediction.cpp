// Relative coast on the actual orbits (see coast_prediction.h).
#include "gnc/guidance/coast_prediction.h"

#include <algorithm>
#include <cmath>

#include "common/frames.h"

namespace rvd {

namespace {

Vec6 derivative(const Vec6& rv, const EarthGravity& g) {
  Vec6 d;
  d << rv.tail<3>(), gravity_accel(rv.head<3>(), g);
  return d;
}

int steps_for(double dt_s, double max_step_s) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(dt_s) / max_step_s)));
}

}  // namespace

Vec6 coast_inertial(const Vec6& rv_N, double dt_s, const EarthGravity& g, double max_step_s) {
  if (dt_s == 0.0) return rv_N;
  const int n = steps_for(dt_s, max_step_s);
  const double h = dt_s / n;
  Vec6 x = rv_N;
  for (int i = 0; i < n; ++i) {
    const Vec6 k1 = derivative(x, g);
    const Vec6 k2 = derivative(x + 0.5 * h * k1, g);
    const Vec6 k3 = derivative(x + 0.5 * h * k2, g);
    const Vec6 k4 = derivative(x + h * k3, g);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

Vec6 predict_coast_relative(const Vec6& rv_TN_N, const Vec6& x_CT_H, double dt_s,
                            const EarthGravity& g, double max_step_s) {
  // The Hill frame rolls about the radius with the target's out-of-plane
  // (J2) acceleration: the same acceleration in both directions of the map.
  const Vec3 a_T0 = gravity_accel(rv_TN_N.head<3>(), g);
  const Vec6 rv_CN_N = inertial_state_from_hill(rv_TN_N, x_CT_H, a_T0);
  // The same steps for both vehicles: their integration errors, nearly
  // equal on two orbits this close, cancel in the difference.
  const Vec6 end_T = coast_inertial(rv_TN_N, dt_s, g, max_step_s);
  const Vec6 end_C = coast_inertial(rv_CN_N, dt_s, g, max_step_s);
  return relative_state_hill(end_T, end_C, gravity_accel(end_T.head<3>(), g));
}

}  // namespace rvd

#include "gnc/guidance.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "common/cw.h"

namespace rvd {

namespace {

// Weighted least-squares constant acceleration over t_go (the thesis'
// pseudo-inverse, Eq. 2.54-2.55, with velocity rows weighted by t_go).
Vec3 single_segment(const Vec6& x, const Vec6& target, double w, double t_go) {
  const Vec6 residual = target - cw_transition(w, t_go) * x;
  Vec6 weight;
  weight << 1.0, 1.0, 1.0, t_go, t_go, t_go;
  const Eigen::Matrix<double, 6, 3> gamma = weight.asDiagonal() * cw_step_response(w, t_go);
  const Vec6 rhs = weight.asDiagonal() * residual;
  // QR rather than the normal equations: same solution, better conditioned.
  return gamma.colPivHouseholderQr().solve(rhs);
}

}  // namespace

Vec3 continuous_lambert_accel(const Vec6& x, const Vec6& target, double w, double t_go,
                              int segments, double out_of_plane_horizon_s) {
  if (!(t_go > 0.0)) return Vec3::Zero();
  if (segments != 2) return single_segment(x, target, w, t_go);

  // In plane (x, z, x', z'): two constant halves, [0, t_go/2] and
  // [t_go/2, t_go], give four unknowns for four conditions, solved exactly;
  // only the first half is flown before the law is evaluated again.
  const double mid = 0.5 * t_go;
  const Vec6 residual = target - cw_transition(w, t_go) * x;
  const Eigen::Matrix<double, 6, 3> first = cw_pulse_response(w, t_go, 0.0, mid);
  const Eigen::Matrix<double, 6, 3> second = cw_pulse_response(w, t_go, mid, t_go);
  const int rows[4] = {0, 2, 3, 5};
  Eigen::Matrix4d m;
  Eigen::Vector4d r;
  for (int i = 0; i < 4; ++i) {
    m.row(i) << first(rows[i], 0), first(rows[i], 2), second(rows[i], 0), second(rows[i], 2);
    r[i] = residual[rows[i]];
  }
  const Eigen::Vector4d u = m.colPivHouseholderQr().solve(r);

  // Out of plane the CW motion is a pure oscillation: a constant H-bar
  // acceleration held for a whole orbit moves nothing, so any constant-thrust
  // solution over t_go near one period is singular. H-bar is instead held on
  // its target with the least-squares law over a short rolling horizon.
  const double h = std::min(t_go, out_of_plane_horizon_s);
  const double ay = single_segment(x, target, w, h).y();
  return Vec3(u[0], ay, u[1]);
}

double straight_line_speed(double d, const StraightLineParams& p) {
  if (d <= 0.0) return p.final_speed_mps;
  return d > p.slow_distance_m ? p.cruise_speed_mps : p.final_speed_mps;
}

bool inside_approach_cone(double d, double lateral, const StraightLineParams& p) {
  const double allowed =
      p.cone_base_radius_m + std::max(d, 0.0) * std::tan(p.cone_half_angle_deg * kDegToRad);
  return lateral <= allowed;
}

Vec3 straight_line_accel(const Vec6& x, const Vec3& dock_H, double w, const StraightLineParams& p) {
  const Vec3 r = x.head<3>();
  const Vec3 v = x.tail<3>();
  const double distance_to_go = dock_H.x() - r.x();
  const double lateral = Eigen::Vector2d(r.y() - dock_H.y(), r.z() - dock_H.z()).norm();
  const double v_des = inside_approach_cone(distance_to_go, lateral, p)
                           ? straight_line_speed(distance_to_go, p)
                           : 0.0;
  const double wn = p.lateral_natural_freq_rad_s;
  const double kp = wn * wn;
  const double kd = 2.0 * p.lateral_damping * wn;
  Vec3 a;
  // Cancel the CW terms so each axis becomes a double integrator, then close
  // the loops: speed on V-bar, position on H-bar and R-bar.
  a.x() = -2.0 * w * v.z() + p.speed_gain_per_s * (v_des - v.x());
  a.y() = w * w * r.y() - kp * (r.y() - dock_H.y()) - kd * v.y();
  a.z() = -3.0 * w * w * r.z() + 2.0 * w * v.x() - kp * (r.z() - dock_H.z()) - kd * v.z();
  return a;
}

Vec3 straight_line_to_point_accel(const Vec6& x, const Vec3& start_H, const Vec3& end_H, double w,
                                  const StraightLineParams& p) {
  const Vec3 r = x.head<3>();
  const Vec3 v = x.tail<3>();
  const Vec3 line = end_H - start_H;
  const Vec3 u = line.norm() > 0.0 ? Vec3(line.normalized()) : Vec3::UnitX();
  const double d = (end_H - r).dot(u);  // distance to go along the line
  const Vec3 offset = (r - end_H) - (r - end_H).dot(u) * u;
  const double v_along = v.dot(u);
  const Vec3 v_across = v - v_along * u;
  const double k_stop = 0.25 * p.speed_gain_per_s;
  const double v_des = std::clamp(k_stop * d, -p.cruise_speed_mps, straight_line_speed(d, p));
  const double wn = p.lateral_natural_freq_rad_s;
  // Cancel the CW accelerations (x'' = 2 w z', y'' = -w^2 y, z'' = 3 w^2 z -
  // 2 w x'), then the speed loop along the line and the PD law across it.
  const Vec3 cw(2.0 * w * v.z(), -w * w * r.y(), 3.0 * w * w * r.z() - 2.0 * w * v.x());
  return -cw + p.speed_gain_per_s * (v_des - v_along) * u - wn * wn * offset -
         2.0 * p.lateral_damping * wn * v_across;
}

}  // namespace rvd

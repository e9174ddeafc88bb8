#include "gnc/guidance/guidance.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "common/cw.h"

namespace rvd {

namespace {

// Weighted least-squares constant acceleration over t_go (the thesis'
// pseudo-inverse, Eq. 2.54-2.55, with velocity rows weighted by t_go) that
// cancels `residual` = target - coast end state.
Vec3 least_squares_accel(const Vec6& residual, double w, double t_go) {
  Vec6 weight;
  weight << 1.0, 1.0, 1.0, t_go, t_go, t_go;
  const Eigen::Matrix<double, 6, 3> gamma = weight.asDiagonal() * cw_step_response(w, t_go);
  const Vec6 rhs = weight.asDiagonal() * residual;
  // QR rather than the normal equations: same solution, better conditioned.
  return gamma.colPivHouseholderQr().solve(rhs);
}

Vec3 single_segment(const Vec6& x, const Vec6& target, double w, double t_go) {
  return least_squares_accel(target - cw_transition(w, t_go) * x, w, t_go);
}

double rolling_out_of_plane(const Vec6& x, const Vec6& target, double w, double t_go,
                            double out_of_plane_horizon_s) {
  // Out of plane the CW motion is a pure oscillation: a constant H-bar
  // acceleration held for a whole orbit moves nothing, so any constant-thrust
  // solution over t_go near one period is singular. H-bar is instead held on
  // its target with the least-squares law over a short rolling horizon.
  const double h = std::min(t_go, out_of_plane_horizon_s);
  return single_segment(x, target, w, h).y();
}

Vec3 min_energy_segments(const Vec6& x, const Vec6& residual, const Vec6& target, double w,
                         double t_go, int segments, double out_of_plane_horizon_s,
                         const Vec3& design) {
  // In plane: `segments` equal pieces of constant (x, z) acceleration, 2N
  // unknowns for the four end conditions; of all the profiles that meet them,
  // the one closest to the leg's design thrust g (constant) in the sense of
  // sum |u_k - g|^2: u = g + M' (M M')^-1 (r - M g). The correction puts the
  // effort where it is most effective, e.g. an unplanned in-plane oscillation
  // is removed mostly by V-bar thrust, which changes it twice as much per m/s
  // as R-bar thrust; the design itself is kept (a radial transfer stays
  // radial). With g = 0 it is the least-energy profile.
  const int rows[4] = {0, 2, 3, 5};
  Eigen::Matrix<double, 4, Eigen::Dynamic> m(4, 2 * segments);
  for (int k = 0; k < segments; ++k) {
    const Eigen::Matrix<double, 6, 3> piece =
        cw_pulse_response(w, t_go, t_go * k / segments, t_go * (k + 1) / segments);
    for (int i = 0; i < 4; ++i) {
      m(i, 2 * k) = piece(rows[i], 0);
      m(i, 2 * k + 1) = piece(rows[i], 2);
    }
  }
  Eigen::VectorXd u_design(2 * segments);
  for (int k = 0; k < segments; ++k) u_design.segment<2>(2 * k) << design.x(), design.z();
  Eigen::Vector4d r;
  for (int i = 0; i < 4; ++i) r[i] = residual[rows[i]];
  r -= m * u_design;
  const Eigen::Matrix4d mmt = m * m.transpose();
  const Eigen::Vector4d lambda = mmt.ldlt().solve(r);
  const double ux = design.x() + m.col(0).dot(lambda);
  const double uz = design.z() + m.col(1).dot(lambda);
  return Vec3(ux, rolling_out_of_plane(x, target, w, t_go, out_of_plane_horizon_s), uz);
}

}  // namespace

Vec3 continuous_lambert_accel(const Vec6& x, const Vec6& target, double w, double t_go,
                              int segments, double out_of_plane_horizon_s,
                              const Vec3& design_accel) {
  if (!(t_go > 0.0)) return Vec3::Zero();
  return continuous_lambert_accel_from_coast(x, cw_transition(w, t_go) * x, target, w, t_go,
                                             segments, out_of_plane_horizon_s, design_accel);
}

Vec3 continuous_lambert_accel_from_coast(const Vec6& x, const Vec6& coast_end, const Vec6& target,
                                         double w, double t_go, int segments,
                                         double out_of_plane_horizon_s, const Vec3& design_accel) {
  if (!(t_go > 0.0)) return Vec3::Zero();
  const Vec6 residual = target - coast_end;
  if (segments == 1) return least_squares_accel(residual, w, t_go);
  if (segments > 2) {
    return min_energy_segments(x, residual, target, w, t_go, segments, out_of_plane_horizon_s,
                               design_accel);
  }

  // In plane (x, z, x', z'): two constant halves, [0, t_go/2] and
  // [t_go/2, t_go], give four unknowns for four conditions, solved exactly;
  // only the first half is flown before the law is evaluated again.
  const double mid = 0.5 * t_go;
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
  return Vec3(u[0], rolling_out_of_plane(x, target, w, t_go, out_of_plane_horizon_s), u[1]);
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

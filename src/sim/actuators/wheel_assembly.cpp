#include "sim/actuators/wheel_assembly.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rvd {
namespace {

// exp([v]x); exactly the identity for v = 0.
Mat3 rotation_from_vector(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw RuntimeError("wheel assembly: " + what);
}

}  // namespace

WheelAssemblyParams identical_wheels(const WheelAxes& axes_nominal_B, double inertia_kgm2,
                                     double max_torque_Nm, double max_speed_rad_s) {
  const Eigen::Index n = axes_nominal_B.cols();
  WheelAssemblyParams p;
  p.axes_nominal_B = axes_nominal_B;
  p.inertia_nominal_kgm2 = WheelValues::Constant(n, inertia_kgm2);
  p.max_torque_Nm = WheelValues::Constant(n, max_torque_Nm);
  p.max_speed_rad_s = WheelValues::Constant(n, max_speed_rad_s);
  return p;
}

WheelAxes pyramid_wheel_axes(double cant_angle_rad) {
  WheelAxes z(3, 4);
  const double s = std::sin(cant_angle_rad), c = std::cos(cant_angle_rad);
  for (int i = 0; i < 4; ++i) {
    const double azimuth = (45.0 + 90.0 * i) * kDegToRad;
    z.col(i) = Vec3(s * std::cos(azimuth), s * std::sin(azimuth), c);
  }
  return z;
}

WheelErrors draw_wheel_errors(int count, const WheelErrorSigmas& sigma, Rng& rng) {
  for (double v : {sigma.misalignment_rad, sigma.inertia_scale, sigma.torque_scale}) {
    require(std::isfinite(v) && v >= 0.0, "error sigmas must be finite and >= 0");
  }
  require(count >= 0, "wheel count must be >= 0");
  WheelErrors errors(static_cast<std::size_t>(count));
  for (WheelError& e : errors) {
    const double x = rng.normal();
    const double y = rng.normal();
    const double z = rng.normal();
    e.misalignment_B_rad = sigma.misalignment_rad * Vec3(x, y, z);
    e.inertia_scale = 1.0 + sigma.inertia_scale * rng.normal();
    e.torque_scale = 1.0 + sigma.torque_scale * rng.normal();
  }
  return errors;
}

WheelAssembly::WheelAssembly(const WheelAssemblyParams& params, const WheelErrors& errors)
    : params_(params), errors_(errors) {
  const Eigen::Index n = params.axes_nominal_B.cols();
  require(n >= 3 && n <= kMaxWheelAssemblyCount, "wheel count must be 3.." +
                                                     std::to_string(kMaxWheelAssemblyCount) +
                                                     " (got " + std::to_string(n) + ")");
  require(params.inertia_nominal_kgm2.size() == n && params.max_torque_Nm.size() == n &&
              params.max_speed_rad_s.size() == n,
          "one inertia, torque limit and speed limit per wheel");
  if (errors_.empty()) errors_.assign(static_cast<std::size_t>(n), WheelError{});
  require(static_cast<Eigen::Index>(errors_.size()) == n, "one error record per wheel");

  axes_B_.resize(3, n);
  inertia_kgm2_.resize(n);
  torque_scale_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string id = "wheel " + std::to_string(i) + ": ";
    const Vec3 a = params.axes_nominal_B.col(i);
    const WheelError& e = errors_[static_cast<std::size_t>(i)];
    require(a.allFinite() && std::abs(a.norm() - 1.0) < 1e-9, id + "axis must be a unit vector");
    require(std::isfinite(params.inertia_nominal_kgm2[i]) && params.inertia_nominal_kgm2[i] > 0.0,
            id + "inertia must be > 0");
    require(std::isfinite(params.max_torque_Nm[i]) && params.max_torque_Nm[i] >= 0.0,
            id + "torque limit must be >= 0");
    require(std::isfinite(params.max_speed_rad_s[i]) && params.max_speed_rad_s[i] > 0.0,
            id + "speed limit must be > 0");
    require(e.misalignment_B_rad.allFinite(), id + "misalignment must be finite");
    require(std::isfinite(e.inertia_scale) && e.inertia_scale > 0.0,
            id + "inertia scale must be > 0");
    require(std::isfinite(e.torque_scale) && e.torque_scale >= 0.0,
            id + "torque scale must be >= 0");
    axes_B_.col(i) = rotation_from_vector(e.misalignment_B_rad) * a;
    inertia_kgm2_[i] = e.inertia_scale * params.inertia_nominal_kgm2[i];
    torque_scale_[i] = e.torque_scale;
  }
  // Three independent axes are needed to make torque about every body axis:
  // the smallest eigenvalue of Z Z^T is the smallest squared singular value.
  const Mat3 zzt = params.axes_nominal_B * params.axes_nominal_B.transpose();
  const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(zzt).eigenvalues().minCoeff();
  require(smallest > 1e-6, "the wheel axes must span three dimensions");
}

void WheelAssembly::check_size(const WheelValues& v, const char* what) const {
  if (v.size() != count()) {
    throw RuntimeError(std::string("wheel assembly: ") + what + " has " + std::to_string(v.size()) +
                       " values for " + std::to_string(count()) + " wheels");
  }
}

WheelValues WheelAssembly::applied_torque(const WheelValues& cmd, const WheelValues& h,
                                          const Vec3& omega_BN_B) const {
  check_size(cmd, "torque command");
  check_size(h, "wheel momentum");
  WheelValues out(count());
  for (int i = 0; i < count(); ++i) {
    const double i_w = inertia_kgm2_[i];
    // The speed test is done on momenta, h - I a.omega against I Omega_max
    // (for omega = 0 and K = 1: |h| against I_nom Omega_max).
    const double h_rel = h[i] - i_w * axes_B_.col(i).dot(omega_BN_B);
    const double h_max = params_.max_speed_rad_s[i] * i_w;
    const double limit = params_.max_torque_Nm[i];
    double tau = torque_scale_[i] * std::clamp(cmd[i], -limit, limit);
    if ((h_rel >= h_max && tau > 0.0) || (h_rel <= -h_max && tau < 0.0)) tau = 0.0;
    out[i] = tau;
  }
  return out;
}

Vec3 WheelAssembly::body_torque_B(const WheelValues& tau) const {
  check_size(tau, "wheel torque");
  return -(axes_B_ * tau);
}

Vec3 WheelAssembly::momentum_rate_B(const WheelValues& tau) const {
  check_size(tau, "wheel torque");
  return axes_B_ * tau;
}

Vec3 WheelAssembly::momentum_B(const WheelValues& h) const {
  check_size(h, "wheel momentum");
  return axes_B_ * h;
}

WheelValues WheelAssembly::momentum_rate(const WheelValues& tau) const {
  check_size(tau, "wheel torque");
  return tau;
}

WheelValues WheelAssembly::speed_rad_s(const WheelValues& h, const Vec3& omega_BN_B) const {
  check_size(h, "wheel momentum");
  WheelValues speed(count());
  for (int i = 0; i < count(); ++i) {
    speed[i] = h[i] / inertia_kgm2_[i] - axes_B_.col(i).dot(omega_BN_B);
  }
  return speed;
}

WheelValues WheelAssembly::momentum_Nms(const WheelValues& speed, const Vec3& omega_BN_B) const {
  check_size(speed, "wheel speed");
  WheelValues h(count());
  for (int i = 0; i < count(); ++i) {
    h[i] = inertia_kgm2_[i] * (speed[i] + axes_B_.col(i).dot(omega_BN_B));
  }
  return h;
}

}  // namespace rvd

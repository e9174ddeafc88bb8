#include "gnc/config/vehicle_design_reader.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <string>
#include <vector>

#include "common/config_limits.h"
#include "link/frames.h"

namespace rvd {
namespace {

void check_inertia(const ConfigNode& node, const std::string& key, const Mat3& J) {
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-9 * J.cwiseAbs().maxCoeff()) {
    node.fail(key, "must be symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(J);
  const Vec3 p = eig.eigenvalues();
  if (p.minCoeff() <= 0.0) node.fail(key, "must be positive definite");
  if (p[0] + p[1] < p[2] * (1.0 - 1e-12))
    node.fail(key, "violates the triangle inequality of principal moments");
}

}  // namespace

void read_chaser_design(const ConfigNode& chaser, VehicleDesign& d) {
  d.mass_kg = chaser.number("mass_kg", limits::mass_kg());
  d.inertia_B = chaser.mat3("inertia_kgm2", limits::inertia_kgm2());
  check_inertia(chaser, "inertia_kgm2", d.inertia_B);
  d.com_BG_m = chaser.vec3("com_BG_m", limits::body_offset_m());
  d.chaser_port_BG_m = chaser.vec3("port_BG_m", limits::body_offset_m());
}

void read_target_design(const ConfigNode& target, VehicleDesign& d) {
  d.target_port_T_m = target.vec3("port_T_m", limits::body_offset_m());
}

void read_rcs_design(const ConfigNode& rcs, VehicleDesign& d) {
  d.thrust_N = rcs.number("thrust_N", limits::positive_force_N());
  d.isp_s = rcs.number("isp_s", Range::between(1.0, 1e5));
  d.thrusters = table_3_16_layout();
}

void read_wheel_design(const ConfigNode& wheels, VehicleDesign& d) {
  d.wheel_inertia_kgm2 =
      wheels.number("inertia_kgm2", Range::between(1e-9, limits::kMaxInertia_kgm2));
  d.wheel_max_torque_Nm = wheels.number("max_torque_Nm", limits::positive_force_N());
  d.wheel_max_speed_rad_s =
      wheels.number("max_speed_rpm", Range::between(1e-3, 1e6)) * 2.0 * kPi / 60.0;
  Eigen::Matrix3Xd axes = Eigen::Matrix3d::Identity();
  if (wheels.has("axes_B")) {
    const std::vector<ConfigNode> list = wheels.items("axes_B");
    if (list.size() < 3 || list.size() > static_cast<std::size_t>(kMaxWheels)) {
      wheels.fail("axes_B", "must list 3 to " + std::to_string(kMaxWheels) + " wheel axes");
    }
    axes.resize(3, static_cast<Eigen::Index>(list.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Vec3 a = list[i].as_vec3(Range::between(-1e6, 1e6));
      if (a.norm() < 1e-9) list[i].fail_here("must not be a zero vector");
      axes.col(static_cast<Eigen::Index>(i)) = a.normalized();
    }
    // The wheels must span the three body axes.
    if (Eigen::JacobiSVD<Eigen::Matrix3Xd>(axes).singularValues().minCoeff() < 1e-3) {
      wheels.fail("axes_B", "do not span three dimensions");
    }
  }
  d.wheel_axes_B = axes;
}

VehicleDesign read_vehicle_design(const ConfigNode& root) {
  VehicleDesign d;
  read_chaser_design(root.child("chaser"), d);
  read_target_design(root.child("target"), d);
  const ConfigNode actuators = root.child("actuators");
  read_rcs_design(actuators.child("rcs"), d);
  read_wheel_design(actuators.child("wheels"), d);
  return d;
}

}  // namespace rvd

// The chaser as designed: the facts about the vehicle that both the world
// (sim) and the flight software (gnc) start from, read once from the
// scenario (chaser, target.port_T_m, actuators). The world's parameters are
// this design plus the truth's errors and dispersions; the flight
// software's are this design plus its tunings. Plain values, no behaviour.
#pragma once

#include <Eigen/Core>
#include <array>

#include "common/types.h"

namespace rvd {

// Thesis Table 3.16: twelve thrusters (1X..4X, 1Y..4Y, 1Z..4Z). The link's
// command frame has one valve per thruster (link/frames.h kThrusterCount,
// the same number).
inline constexpr int kRcsThrusters = 12;

struct ThrusterLayout {
  std::array<Vec3, kRcsThrusters> position_BG_m;  // mounting points, body-geometric frame
  std::array<Vec3, kRcsThrusters> direction_B;    // unit firing directions (force on the vehicle)
};

// The geometry of Table 3.16: the thrusters of each axis at the four
// corners of the x = -2 m plane, directions as printed.
ThrusterLayout table_3_16_layout();

struct VehicleDesign {
  // chaser
  double mass_kg = 3000.0;  // wet mass at the start of the run
  Mat3 inertia_B = Mat3::Identity();
  Vec3 com_BG_m = Vec3(-2.0, 0.0, 0.0);
  Vec3 chaser_port_BG_m = Vec3::Zero();
  // target.port_T_m: the port the chaser docks to, target body frame
  Vec3 target_port_T_m = Vec3(-1.5, 0.0, 0.0);
  // actuators.rcs: one thrust and Isp for every thruster
  double thrust_N = 1.0;
  double isp_s = 67.0;
  ThrusterLayout thrusters = table_3_16_layout();
  // actuators.wheels: identical wheels, unit spin axes as columns (body axes)
  Eigen::Matrix3Xd wheel_axes_B = Eigen::Matrix3d::Identity();
  double wheel_inertia_kgm2 = 0.2;
  double wheel_max_torque_Nm = 0.2;
  double wheel_max_speed_rad_s = 600.0;
};

}  // namespace rvd

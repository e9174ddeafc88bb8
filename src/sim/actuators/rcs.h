// Reaction control system: 12 on/off thrusters (thesis Table 3.16), nominal
// model of this first cut (errors come with the full-fidelity actuator work).
// Each open valve gives thrust F along its unit direction at its mounting
// point; force and torque are summed about the current centre of mass, and
// mass flows at F / (Isp g0) per open thruster (Eq. 3.56).
#pragma once

#include <array>

#include "common/types.h"
#include "common/vehicle_design.h"
#include "link/frames.h"

namespace rvd {

struct ThrusterParams {
  Vec3 position_BG_m = Vec3::Zero();  // mounting point, body-geometric frame
  Vec3 direction_B = Vec3::UnitX();   // unit firing direction (force on the vehicle)
  double thrust_N = 1.0;
  double isp_s = 67.0;
};

using ThrusterSet = std::array<ThrusterParams, kThrusterCount>;

// The designed thrusters (common/vehicle_design.h), each with one thrust and Isp.
ThrusterSet thrusters_of(const ThrusterLayout& layout, double thrust_N, double isp_s);
// Table 3.16 geometry (1X..4X, 1Y..4Y, 1Z..4Z) with one thrust and Isp.
ThrusterSet table_3_16_thrusters(double thrust_N, double isp_s);

struct RcsOutput {
  Vec3 force_B = Vec3::Zero();
  Vec3 torque_B = Vec3::Zero();  // about the centre of mass
  double mass_flow_kg_s = 0.0;
  double thrust_sum_N = 0.0;  // sum of the open thrusters' magnitudes (what propellant pays for)
};

RcsOutput rcs_output(const ThrusterSet& thrusters, const std::array<bool, kThrusterCount>& open,
                     const Vec3& com_BG_m);

}  // namespace rvd

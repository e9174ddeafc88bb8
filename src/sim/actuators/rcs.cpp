#include "sim/actuators/rcs.h"

namespace rvd {

ThrusterSet table_3_16_thrusters(double thrust_N, double isp_s) {
  // Thruster k of axis a: positions cycle through the four corners of the
  // x = -2 m plane; directions as printed in Table 3.16.
  const Vec3 corner[4] = {
      {-2.0, 0.8, 0.8}, {-2.0, -0.8, 0.8}, {-2.0, -0.8, -0.8}, {-2.0, 0.8, -0.8}};
  const Vec3 dir[12] = {{1, 0, 0}, {-1, 0, 0}, {1, 0, 0},  {-1, 0, 0}, {0, -1, 0}, {0, 1, 0},
                        {0, 1, 0}, {0, -1, 0}, {0, 0, -1}, {0, 0, -1}, {0, 0, 1},  {0, 0, 1}};
  ThrusterSet set;
  for (int i = 0; i < kThrusterCount; ++i) {
    set[i].position_BG_m = corner[i % 4];
    set[i].direction_B = dir[i];
    set[i].thrust_N = thrust_N;
    set[i].isp_s = isp_s;
  }
  return set;
}

RcsOutput rcs_output(const ThrusterSet& thrusters, const std::array<bool, kThrusterCount>& open,
                     const Vec3& com_BG_m) {
  RcsOutput out;
  for (int i = 0; i < kThrusterCount; ++i) {
    if (!open[i]) continue;
    const ThrusterParams& t = thrusters[i];
    const Vec3 f = t.direction_B * t.thrust_N;
    out.force_B += f;
    out.torque_B += (t.position_BG_m - com_BG_m).cross(f);
    out.mass_flow_kg_s += t.thrust_N / (t.isp_s * kStandardGravity);
    out.thrust_sum_N += t.thrust_N;
  }
  return out;
}

}  // namespace rvd

#include "sim/actuators/rcs.h"

namespace rvd {

static_assert(kRcsThrusters == kThrusterCount, "one thruster model per designed thruster");

ThrusterSet thrusters_of(const ThrusterLayout& layout, double thrust_N, double isp_s) {
  ThrusterSet set;
  for (int i = 0; i < kThrusterCount; ++i) {
    set[i].position_BG_m = layout.position_BG_m[i];
    set[i].direction_B = layout.direction_B[i];
    set[i].thrust_N = thrust_N;
    set[i].isp_s = isp_s;
  }
  return set;
}

ThrusterSet table_3_16_thrusters(double thrust_N, double isp_s) {
  return thrusters_of(table_3_16_layout(), thrust_N, isp_s);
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

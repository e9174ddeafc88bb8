#include "common/vehicle_design.h"

namespace rvd {

ThrusterLayout table_3_16_layout() {
  // Thruster k of axis a: positions cycle through the four corners of the
  // x = -2 m plane; directions as printed in Table 3.16.
  const Vec3 corner[4] = {
      {-2.0, 0.8, 0.8}, {-2.0, -0.8, 0.8}, {-2.0, -0.8, -0.8}, {-2.0, 0.8, -0.8}};
  const Vec3 dir[kRcsThrusters] = {{1, 0, 0},  {-1, 0, 0}, {1, 0, 0}, {-1, 0, 0},
                                   {0, -1, 0}, {0, 1, 0},  {0, 1, 0}, {0, -1, 0},
                                   {0, 0, -1}, {0, 0, -1}, {0, 0, 1}, {0, 0, 1}};
  ThrusterLayout t;
  for (int i = 0; i < kRcsThrusters; ++i) {
    t.position_BG_m[i] = corner[i % 4];
    t.direction_B[i] = dir[i];
  }
  return t;
}

}  // namespace rvd

// Force and torque allocation to the 12 thrusters and the wheels (thesis
// §2.4.2). Thrusters work in pairs: two thrusters firing the same way give a
// pure force, two firing opposite ways a pure torque about the centre of
// mass. The pairs are found from the flight software's geometry model
// (positions, directions, centre-of-mass estimate), not hard-coded.
#pragma once

#include <array>
#include <utility>

#include "common/types.h"
#include "link/frames.h"

namespace rvd {

struct ThrusterGeometry {
  std::array<Vec3, kThrusterCount> position_BG_m;
  std::array<Vec3, kThrusterCount> direction_B;
  double thrust_N = 1.0;
};

struct ThrusterPair {
  int first = -1, second = -1;
  double magnitude = 0.0;  // force [N] or torque [N m] the pair makes along its axis
  // Net force [N] and torque about the centre-of-mass estimate [N m] of the
  // pair firing together, body frame. For a force pair torque_B is the
  // parasitic torque (zero when the centre of mass is in the thrusters' plane).
  Vec3 force_B = Vec3::Zero();
  Vec3 torque_B = Vec3::Zero();
};

class ThrusterAllocator {
 public:
  // Throws RuntimeError if some axis/sign has no pure torque pair, or no pair
  // whose force is along that axis only. Force pairs should be pure too; with
  // a centre of mass off the thrusters' plane some cannot be, and the pair
  // with the smallest parasitic torque is taken (see docs/control.md).
  ThrusterAllocator(const ThrusterGeometry& geometry, const Vec3& com_BG_m);

  // Pair for +axis (sign > 0) or -axis; axis 0..2 in the body frame.
  const ThrusterPair& force_pair(int axis, int sign) const;
  const ThrusterPair& torque_pair(int axis, int sign) const;

  // On-times [s] per thruster for one PWM cycle realising the mean body force
  // (and, when torque_B is non-zero, the mean torque) requested over it.
  // Force per axis goes to the matching force pair; each pair's on-time is
  // period * |F| / F_pair (Eq. 2.76). A thruster used by two axes gets the
  // sum; every on-time is capped at the period, the minimum on-time is left
  // to the PWM (Eq. 2.77). If torques are requested, forces are inhibited
  // (attitude has priority, §2.4.2).
  // superpose = true adds the force pairs' on-times to the torque pairs'
  // instead of inhibiting the force (the mean force and torque superpose
  // while no thruster is capped at the period).
  std::array<double, kThrusterCount> on_times(const Vec3& force_B, const Vec3& torque_B,
                                              double period_s, bool superpose = false) const;

 private:
  std::array<std::array<ThrusterPair, 2>, 3> force_pairs_;
  std::array<std::array<ThrusterPair, 2>, 3> torque_pairs_;
};

}  // namespace rvd

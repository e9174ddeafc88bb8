// sense() and step() share the chaser's drag at the current state (the
// IMU's specific force and the first RK4 stage): the truth must not depend
// on whether, or with which sensors, the world is sensed.
#include <gtest/gtest.h>

#include <cstring>

#include "mission/scenario.h"
#include "sim/world.h"

namespace rvd {
namespace {

const std::string kNominal = std::string(RVDSIM_SOURCE_DIR) + "/config/nominal.yaml";

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(SenseSharesDrag, TruthIsTheSameWithOrWithoutSensing) {
  Scenario on = load_scenario(kNominal, {});
  Scenario off = on;
  off.world.sensors.enabled = false;
  World sensed(on.world), sensed_off(off.world), unsensed(on.world);
  CommandFrame cmd;
  cmd.valve_open[0] = cmd.valve_open[2] = true;  // thrust, so the mass and drag change
  cmd.wheel_count = 3;
  cmd.wheel_torque_Nm[0] = 0.01;
  Vec3 specific_force_sum = Vec3::Zero();
  for (int k = 0; k < 3000; ++k) {
    if (k == 1500) cmd.valve_open[0] = cmd.valve_open[2] = false;
    specific_force_sum += sensed.sense().imu.specific_force_B_mps2;
    sensed_off.sense();
    for (World* w : {&sensed, &sensed_off, &unsensed}) {
      w->actuate(cmd);
      w->step();
    }
  }
  EXPECT_GT(specific_force_sum.norm(), 0.0);
  for (const World* w : {&sensed_off, &unsensed}) {
    const TruthState& a = sensed.truth();
    const TruthState& b = w->truth();
    EXPECT_TRUE(same_bits(a.rv_CN_N, b.rv_CN_N));
    EXPECT_TRUE(same_bits(a.rv_TN_N, b.rv_TN_N));
    EXPECT_TRUE(same_bits(a.q_NB.coeffs(), b.q_NB.coeffs()));
    EXPECT_TRUE(same_bits(a.omega_BN_B, b.omega_BN_B));
    EXPECT_EQ(a.mass_kg, b.mass_kg);
  }
  EXPECT_LT(sensed.truth().mass_kg, on.world.chaser.mass_kg);
}

}  // namespace
}  // namespace rvd

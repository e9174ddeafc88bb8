// The sensors' precomputed paths (sim/sensors/common.h AdcConverter,
// sim/sensors/imu.h ImuModel, sim/sensors/star_tracker.h StarTrackerModel):
// the constants worked out once must give the same numbers, bit for bit,
// and the same random draws as the models evaluated from their parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "common/rng.h"
#include "common/rotation.h"
#include "sim/sensors/common.h"
#include "sim/sensors/imu.h"
#include "sim/sensors/star_tracker.h"

namespace rvd {
namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

TEST(SensorPrecomputedTest, AdcConverterMatchesAdcConvert) {
  Rng rng(11, "adc");
  for (const AdcParams adc :
       {AdcParams{1.0, 24}, AdcParams{20.0 * kDegToRad, 24}, AdcParams{0.35, 2}, AdcParams{3.0, 53},
        AdcParams{0.5, 0}, AdcParams{}}) {
    const AdcConverter c = make_adc_converter(adc);
    for (int i = 0; i < 20000; ++i) {
      const double fs = std::isfinite(adc.full_scale) ? adc.full_scale : 1.0;
      const double x = rng.uniform(-1.5 * fs, 1.5 * fs);
      ASSERT_TRUE(same_bits(adc_convert(c, x), adc_convert(adc, x))) << x;
      if (adc.bits > 0) {  // exactly half an LSB from a code
        const double h = (std::floor(x / adc_lsb(adc)) + 0.5) * adc_lsb(adc);
        ASSERT_TRUE(same_bits(adc_convert(c, h), adc_convert(adc, h))) << h;
      }
    }
  }
}

TEST(SensorPrecomputedTest, ImuModelGivesTheSameMeasurementsAndDraws) {
  const ImuParams p = [] {
    ImuParams q = suggested_imu_params(0.01);
    q.accel.bias_step = Vec3(1e-3, 0.0, -2e-3);
    q.gyro.bias_step = Vec3(0.0, 1e-4, 0.0);
    return q;
  }();
  Rng init(3, "imu-init");
  const ImuState s0 = imu_init(p, init);
  ImuState a = s0, b = s0;
  const ImuModel model = make_imu_model(p, s0);
  Rng ra(5, "imu"), rb(5, "imu");
  Rng truth_rng(9, "truth");
  for (int k = 0; k < 5000; ++k) {
    ImuTruth t;
    for (int i = 0; i < 3; ++i) {
      t.a_ng_B_mps2[i] = truth_rng.normal(0.0, 1e-3);
      t.omega_BN_B_rad_s[i] = truth_rng.normal(0.0, 1e-2);
      t.omega_dot_BN_B_rad_s2[i] = truth_rng.normal(0.0, 1e-4);
    }
    t.r_com_BG_m = Vec3(-0.9, 0.01, 0.02);
    const bool step = k >= 2500;
    const ImuMessage ma = imu_measure(p, a, t, step, ra);
    const ImuMessage mb = imu_measure(p, model, b, t, step, rb);
    ASSERT_TRUE(same_bits(ma.specific_force_B_mps2, mb.specific_force_B_mps2)) << k;
    ASSERT_TRUE(same_bits(ma.omega_BN_B_rad_s, mb.omega_BN_B_rad_s)) << k;
    ASSERT_TRUE(same_bits(a.accel.bias_instability, b.accel.bias_instability)) << k;
    ASSERT_TRUE(same_bits(a.gyro.bias_instability, b.gyro.bias_instability)) << k;
  }
  EXPECT_EQ(ra.next_u64(), rb.next_u64());  // the same number of draws
}

TEST(SensorPrecomputedTest, StarTrackerModelGivesTheSameMeasurementsAndDraws) {
  StarTrackerParams p = suggested_star_tracker_params(0.01);
  p.bias_step_rad = Vec3(1e-4, -2e-4, 3e-5);
  Rng init(3, "st-init");
  const StarTrackerState s = star_tracker_init(p, init);
  const StarTrackerModel model = make_star_tracker_model(p, s);
  Rng ra(5, "st"), rb(5, "st");
  Rng truth_rng(9, "truth");
  for (int k = 0; k < 5000; ++k) {
    StarTrackerTruth t;
    const Vec3 theta(truth_rng.normal(), truth_rng.normal(), truth_rng.normal());
    t.q_NB = rotation_quat(theta);
    for (int i = 0; i < 3; ++i) t.omega_BN_B_rad_s[i] = truth_rng.normal(0.0, 0.03);
    const bool step = k % 2 == 1;
    const StarTrackerMessage ma = star_tracker_measure(p, s, t, step, ra);
    const StarTrackerMessage mb = star_tracker_measure_from_model(p, model, t, step, rb);
    ASSERT_EQ(ma.status, mb.status) << k;
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(same_bits(ma.q_NB.coeffs()[i], mb.q_NB.coeffs()[i]));
  }
  EXPECT_EQ(ra.next_u64(), rb.next_u64());
}

}  // namespace
}  // namespace rvd

// Inertial measurement unit (thesis §3.3.5 "Inertial Measurement Unit",
// Eq. 3.72-3.86, Table 3.11): three accelerometers and three gyros on the
// axes of one IMU box whose nominal orientation is the body frame.
//
// Signal chain of each triad (accelerometers shown; gyros alike on the
// inertial body rate, without the lever arm):
//   r      = r_IMU_BG - r_com_BG                                (Eq. 3.73)
//   f_B    = a_ng_B + omega' x r + omega x (omega x r)          (Eq. 3.72)
//   f_IMU  = dcm_IMU_B f_B        box misalignment              (Eq. 3.74)
//   f_s,i  = s_i . f_IMU          per-axis misalignment         (Eq. 3.75)
//   y_i    = (1 + SF_i) f_s,i + b_i + b_GM,i + n_i (+ bias step)  (Eq. 3.78-3.81)
//   out_i  = adc(y_i)             saturation, quantisation      (Eq. 3.83-3.86)
// a_ng_B is the non-gravitational acceleration of the centre of mass
// (thrust, drag, ...): an accelerometer senses specific force, not the
// relative acceleration in the Hill frame that the thesis' Table 3.11 lists
// as the input. n_i is white noise of 1-sigma VRW / sqrt(dt) (ARW / sqrt(dt)
// for the gyros) with dt the sample period: the sample is the average of a
// white-noise rate over one period. Outputs are sampled rates and specific
// forces, not increments.
#pragma once

#include <limits>

#include "common/rng.h"
#include "common/sensor_params.h"
#include "common/types.h"
#include "link/sensor_messages.h"
#include "sim/sensors/common.h"

namespace rvd {

// Per-run constants (drawn by imu_init, may be set directly) and the
// Gauss-Markov states of one triad.
struct InertialTriadState {
  Vec3 bias = Vec3::Zero();              // [u]
  Vec3 scale_factor = Vec3::Zero();      // dimensionless (1e-6 per ppm)
  Mat3 axis_tilt_rad = Mat3::Zero();     // (i, j): tilt of sensing axis i towards IMU axis j;
                                         // diagonal unused
  Vec3 bias_instability = Vec3::Zero();  // Gauss-Markov state [u]
};

struct ImuState {
  Vec3 box_misalignment_rad = Vec3::Zero();  // IMU axes = body axes turned by this rotation vector
  InertialTriadState accel;
  InertialTriadState gyro;
};

struct ImuTruth {
  Vec3 a_ng_B_mps2 = Vec3::Zero();       // non-gravitational acceleration of the CoM, body axes
  Vec3 omega_BN_B_rad_s = Vec3::Zero();  // inertial body rate
  Vec3 omega_dot_BN_B_rad_s2 = Vec3::Zero();  // its rate of change (body frame)
  Vec3 r_com_BG_m = Vec3::Zero();             // current centre of mass, body-geometric frame
};

// Draws the per-run constants (33 normals) and starts the Gauss-Markov
// states from their stationary distribution.
ImuState imu_init(const ImuParams& p, Rng& rng);

// Unit sensing axes (rows) of a triad with the given tilts: row i is
// normalise(e_i + sum_j tan(tilt_ij) e_j), so one tilt eps of axis i towards j
// gives cos(eps) e_i + sin(eps) e_j.
Mat3 sensing_axes(const Mat3& axis_tilt_rad);

// Specific force at the IMU location, body axes (Eq. 3.72-3.73).
Vec3 imu_specific_force_B(const ImuParams& p, const ImuTruth& truth);

// One measurement (status ACQ; the thesis models no IMU failure, use the
// drop-out fault). Advances the Gauss-Markov states by one sample period.
// Draws exactly 12 normals.
ImuMessage imu_measure(const ImuParams& p, ImuState& s, const ImuTruth& truth,
                       bool bias_step_active, Rng& rng);

// What imu_measure derives from the parameters and the per-run geometry of
// the state, worked out once: the box misalignment DCM, each triad's
// sensing axes, white-noise sigma, Gauss-Markov step and converter. It is
// valid while p and the state's box_misalignment_rad and axis_tilt_rad stay
// as they were (biases, scale factors and Gauss-Markov states are read from
// the state at each measurement).
struct InertialTriadModel {
  Mat3 sensing_axes = Mat3::Identity();  // rows: unit sensing axes in IMU axes
  double white_sigma = 0.0;              // random_walk / sqrt(sample period)
  GaussMarkovStep bias_instability;
  AdcConverter adc;
};
struct ImuModel {
  Mat3 dcm_IB = Mat3::Identity();  // body -> IMU axes
  InertialTriadModel accel;
  InertialTriadModel gyro;
};
ImuModel make_imu_model(const ImuParams& p, const ImuState& s);

// imu_measure with the model worked out beforehand: the same result, bit for
// bit, and the same 12 draws.
ImuMessage imu_measure(const ImuParams& p, const ImuModel& model, ImuState& s,
                       const ImuTruth& truth, bool bias_step_active, Rng& rng);

}  // namespace rvd

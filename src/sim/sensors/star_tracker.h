// Star tracker (thesis §3.3.5 "Star Tracker", Eq. 3.87, Table 3.13).
//
// In this project's naming (q_AB rotates B to A), Eq. 3.87 reads
//   q_S~N = q_rand (x) q_bias (x) q_SB (x) q_BN
// S the nominal sensor frame (mounting q_SB, known to the flight software),
// q_bias the mounting error drawn once per run (and the bias-step fault),
// q_rand a fresh random small rotation, both as rotation vectors in sensor
// axes. The message carries the body attitude the flight software would
// compute with the nominal mounting: q_BN,meas = q_BS (x) q_S~N, sent as
// q_NB,meas (scalar part >= 0).
//
// The random rotation vector has independent components of 1-sigma
//   sigma_i = sigma0_i + k_i |omega_BN|     (i = sensor axis; boresight +x)
// (the thesis: "the faster it is spinning, the greater is the error"), and
// above max_rate the tracker loses lock: status NACQ.
#pragma once

#include <limits>

#include "common/rng.h"
#include "common/sensor_params.h"
#include "common/types.h"
#include "link/sensor_messages.h"
#include "sim/sensors/common.h"

namespace rvd {

struct StarTrackerState {
  Vec3 mounting_error_rad = Vec3::Zero();  // q_bias as a rotation vector, sensor axes
};

struct StarTrackerTruth {
  Quat q_NB = Quat::Identity();          // true attitude, body -> inertial
  Vec3 omega_BN_B_rad_s = Vec3::Zero();  // inertial body rate
};

// Draws the mounting error (3 normals).
StarTrackerState star_tracker_init(const StarTrackerParams& p, Rng& rng);

// 1-sigma of the random rotation per sensor axis at body rate |omega|.
Vec3 star_tracker_noise_sigma(const StarTrackerParams& p, double rate_rad_s);

// One measurement. ACQ, or NACQ (identity quaternion) when |omega| is above
// max_rate. Draws exactly 3 normals.
StarTrackerMessage star_tracker_measure(const StarTrackerParams& p, const StarTrackerState& s,
                                        const StarTrackerTruth& truth, bool bias_step_active,
                                        Rng& rng);

// The per-run rotations of star_tracker_measure worked out once: q_bias
// without and with the bias step. Valid while p and s stay as they were.
struct StarTrackerModel {
  Quat q_bias = Quat::Identity();
  Quat q_bias_stepped = Quat::Identity();  // rotation_quat(bias_step_rad) * q_bias
};
StarTrackerModel make_star_tracker_model(const StarTrackerParams& p, const StarTrackerState& s);

// star_tracker_measure with the model worked out beforehand: the same
// result, bit for bit, and the same 3 draws.
StarTrackerMessage star_tracker_measure_from_model(const StarTrackerParams& p,
                                                   const StarTrackerModel& model,
                                                   const StarTrackerTruth& truth,
                                                   bool bias_step_active, Rng& rng);

}  // namespace rvd

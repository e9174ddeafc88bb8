// GPS receiver (thesis §3.3.5 "Global Positioning System", Eq. 3.67-3.71;
// inputs and outputs of Table 3.12 as corrected in docs/thesis-corrections.md). The receiver
// reports its ECEF position and velocity with Gaussian errors and GPS time
// with a Gaussian timing error. The ECI -> ECEF rotation and the Earth rate
// come from the caller (the frames module), so this model has no Earth model
// of its own.
//
// Frames: N inertial (ECI), E Earth-fixed (ECEF).
#pragma once

#include <cstdint>

#include "common/rng.h"
#include "common/sensor_params.h"
#include "common/time.h"
#include "common/types.h"
#include "link/sensor_messages.h"
#include "sim/sensors/common.h"

namespace rvd {

inline constexpr double kSecondsPerGpsWeek = 604800.0;

struct GpsTruth {
  Vec3 r_N_m = Vec3::Zero();             // spacecraft position, ECI
  Vec3 v_N_mps = Vec3::Zero();           // spacecraft velocity, ECI
  Mat3 dcm_EN = Mat3::Identity();        // ECI -> ECEF
  Vec3 omega_EN_N_rad_s = Vec3::Zero();  // Earth's rotation rate vector, ECI axes
  GpsWeekTime time;                      // true GPS time of the measurement (common/time.h)
};

// One measurement: r_E = dcm_EN r_N + e_r, v_E = dcm_EN (v_N - omega x r_N) + e_v,
// time of week + e_t, carried into the previous / next week when the error
// crosses a week boundary. Status ACQ (the thesis models no GPS outage; use
// the drop-out fault). Draws exactly 7 normals.
GpsMessage gps_measure(const GpsParams& p, const GpsTruth& truth, bool bias_step_active, Rng& rng);

}  // namespace rvd

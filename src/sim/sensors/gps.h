// GPS receiver (thesis §3.3.5 "Global Positioning System", Eq. 3.67-3.71;
// inputs and outputs of Table 3.12 as corrected in ERRATA). The receiver
// reports its ECEF position and velocity with Gaussian errors and GPS time
// with a Gaussian timing error. The ECI -> ECEF rotation and the Earth rate
// come from the caller (the frames module), so this model has no Earth model
// of its own.
//
// Frames: N inertial (ECI), E Earth-fixed (ECEF).
#pragma once

#include <cstdint>

#include "common/rng.h"
#include "common/time.h"
#include "common/types.h"
#include "link/sensor_messages.h"
#include "sim/sensors/common.h"

namespace rvd {

inline constexpr double kSecondsPerGpsWeek = 604800.0;

struct GpsParams {
  SensorTiming timing{0.01, 100, 0, 0};  // 1 Hz (thesis §4.1); delay: see docs/sensors.md
  double position_sigma_m = 0.0;         // white, per ECEF axis (Eq. 3.68)
  double velocity_sigma_mps = 0.0;       // white, per ECEF axis (Eq. 3.70)
  double time_sigma_s = 0.0;             // white, on the time of week (Eq. 3.71)
  // Bias-step fault (SensorFaults::bias_step_from_tick).
  Vec3 position_bias_step_m = Vec3::Zero();
  Vec3 velocity_bias_step_mps = Vec3::Zero();
  double time_bias_step_s = 0.0;
};

struct GpsTruth {
  Vec3 r_N_m = Vec3::Zero();             // spacecraft position, ECI
  Vec3 v_N_mps = Vec3::Zero();           // spacecraft velocity, ECI
  Mat3 dcm_EN = Mat3::Identity();        // ECI -> ECEF
  Vec3 omega_EN_N_rad_s = Vec3::Zero();  // Earth's rotation rate vector, ECI axes
  GpsWeekTime time;                      // true GPS time of the measurement (common/time.h)
};

// Suggested nominal values (docs/sensors.md says why).
GpsParams suggested_gps_params(double base_step_s);

// RuntimeError naming the bad field.
void validate(const GpsParams& p);

// One measurement: r_E = dcm_EN r_N + e_r, v_E = dcm_EN (v_N - omega x r_N) + e_v,
// time of week + e_t, carried into the previous / next week when the error
// crosses a week boundary. Status ACQ (the thesis models no GPS outage; use
// the drop-out fault). Draws exactly 7 normals.
GpsMessage gps_measure(const GpsParams& p, const GpsTruth& truth, bool bias_step_active, Rng& rng);

}  // namespace rvd

#include "sim/sensors/gps.h"

#include <cmath>

namespace rvd {

GpsMessage gps_measure(const GpsParams& p, const GpsTruth& truth, bool bias_step_active, Rng& rng) {
  // Seven deviates every time, whatever is switched on.
  Vec3 n_r, n_v;
  for (int i = 0; i < 3; ++i) n_r[i] = rng.normal();
  for (int i = 0; i < 3; ++i) n_v[i] = rng.normal();
  const double n_t = rng.normal();

  GpsMessage m;
  m.status = SensorStatus::kAcq;
  // Eq. 3.67-3.68.
  m.r_E_m = truth.dcm_EN * truth.r_N_m + p.position_sigma_m * n_r;
  // Eq. 3.69-3.70: the velocity seen from the rotating Earth is the inertial
  // velocity less the Earth's peripheral velocity omega x r, in ECEF axes.
  const Vec3 v_periph_N = truth.omega_EN_N_rad_s.cross(truth.r_N_m);
  m.v_E_mps = truth.dcm_EN * (truth.v_N_mps - v_periph_N) + p.velocity_sigma_mps * n_v;
  // Eq. 3.71.
  double tow = truth.time.time_of_week_s + p.time_sigma_s * n_t;
  if (bias_step_active) {
    m.r_E_m += p.position_bias_step_m;
    m.v_E_mps += p.velocity_bias_step_mps;
    tow += p.time_bias_step_s;
  }
  // Keep the time of week in [0, 604800) by carrying into the week number.
  const double weeks = std::floor(tow / kSecondsPerGpsWeek);
  m.week = truth.time.week + static_cast<std::int32_t>(weeks);
  m.time_of_week_s = tow - weeks * kSecondsPerGpsWeek;
  if (m.time_of_week_s >= kSecondsPerGpsWeek) {  // -tiny + 604800 can round up to 604800
    m.time_of_week_s -= kSecondsPerGpsWeek;
    ++m.week;
  }
  m.leap_seconds_s = truth.time.leap_seconds_s;
  return m;
}

}  // namespace rvd

#include "sim/sensors/star_tracker.h"

#include <cmath>

namespace rvd {

StarTrackerState star_tracker_init(const StarTrackerParams& p, Rng& rng) {
  validate(p);
  StarTrackerState s;
  for (int i = 0; i < 3; ++i) s.mounting_error_rad[i] = p.mounting_error_sigma_rad * rng.normal();
  return s;
}

Vec3 star_tracker_noise_sigma(const StarTrackerParams& p, double rate_rad_s) {
  return p.noise_sigma0_rad + p.noise_rate_gain_s * rate_rad_s;
}

StarTrackerModel make_star_tracker_model(const StarTrackerParams& p, const StarTrackerState& s) {
  StarTrackerModel m;
  m.q_bias = rotation_quat(s.mounting_error_rad);
  m.q_bias_stepped = rotation_quat(p.bias_step_rad) * m.q_bias;
  return m;
}

StarTrackerMessage star_tracker_measure(const StarTrackerParams& p, const StarTrackerState& s,
                                        const StarTrackerTruth& truth, bool bias_step_active,
                                        Rng& rng) {
  return star_tracker_measure_from_model(p, make_star_tracker_model(p, s), truth, bias_step_active,
                                         rng);
}

StarTrackerMessage star_tracker_measure_from_model(const StarTrackerParams& p,
                                                   const StarTrackerModel& model,
                                                   const StarTrackerTruth& truth,
                                                   bool bias_step_active, Rng& rng) {
  Vec3 n;
  for (int i = 0; i < 3; ++i) n[i] = rng.normal();
  StarTrackerMessage m;
  const double rate = truth.omega_BN_B_rad_s.norm();
  if (rate > p.max_rate_rad_s) {
    m.status = SensorStatus::kNacq;
    return m;
  }
  const Vec3 theta_rand = star_tracker_noise_sigma(p, rate).cwiseProduct(n);
  const Quat& q_bias = bias_step_active ? model.q_bias_stepped : model.q_bias;
  // Eq. 3.87, then back to the body with the nominal mounting.
  const Quat q_SmN = rotation_quat(theta_rand) * q_bias * p.q_SB * truth.q_NB.conjugate();
  Quat q_NB = (p.q_SB.conjugate() * q_SmN).conjugate().normalized();
  if (q_NB.w() < 0.0) q_NB.coeffs() *= -1.0;
  m.status = SensorStatus::kAcq;
  m.q_NB = q_NB;
  return m;
}

}  // namespace rvd

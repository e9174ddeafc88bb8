#include "sim/sensors/star_tracker.h"

#include <cmath>

namespace rvd {

StarTrackerParams suggested_star_tracker_params(double base_step_s) {
  StarTrackerParams p;
  p.timing = make_sensor_timing(base_step_s, 10.0, 0.0, 0.1);
  // Boresight (sensor +x) along body -z: the zenith in the LVLH hold, so the
  // Earth (68 deg half-angle from 500 km) never enters the field of view.
  // The sensor frame is the body frame turned by +90 deg about y (x to -z).
  p.q_SB = rotation_quat(Vec3(0.0, 0.5 * kPi, 0.0)).conjugate();
  p.mounting_error_sigma_rad = 50e-6;
  const double arcsec = kDegToRad / 3600.0;
  p.noise_sigma0_rad = Vec3(40.0 * arcsec, 5.0 * arcsec, 5.0 * arcsec);
  // The error doubles at 1 deg/s.
  p.noise_rate_gain_s = p.noise_sigma0_rad / kDegToRad;
  p.max_rate_rad_s = 3.0 * kDegToRad;
  return p;
}

void validate(const StarTrackerParams& p) {
  validate_sensor_timing(p.timing);
  if (std::abs(p.q_SB.norm() - 1.0) > 1e-9)
    throw RuntimeError("star_tracker.q_SB must be a unit quaternion");
  if (!(p.mounting_error_sigma_rad >= 0.0)) {
    throw RuntimeError("star_tracker.mounting_error_sigma_rad must be >= 0");
  }
  if (!(p.noise_sigma0_rad.minCoeff() >= 0.0)) {
    throw RuntimeError("star_tracker.noise_sigma0_rad must be >= 0");
  }
  if (!(p.noise_rate_gain_s.minCoeff() >= 0.0)) {
    throw RuntimeError("star_tracker.noise_rate_gain_s must be >= 0");
  }
  if (!(p.max_rate_rad_s > 0.0)) throw RuntimeError("star_tracker.max_rate_rad_s must be > 0");
}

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

#include "sim/sensors/imu.h"

#include <cmath>
#include <string>

namespace rvd {
namespace {

void init_triad(const InertialTriadParams& p, InertialTriadState& s, Rng& rng) {
  for (int i = 0; i < 3; ++i) s.bias[i] = p.bias_sigma * rng.normal();
  for (int i = 0; i < 3; ++i) s.scale_factor[i] = 1e-6 * p.scale_factor_sigma_ppm * rng.normal();
  s.axis_tilt_rad.setZero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) s.axis_tilt_rad(i, j) = p.axis_misalignment_sigma_rad * rng.normal();
    }
  }
  // Stationary start: the bias instability has been running long before t0.
  for (int i = 0; i < 3; ++i) s.bias_instability[i] = p.bias_instability_sigma * rng.normal();
}

InertialTriadModel make_triad_model(const InertialTriadParams& p, const InertialTriadState& s,
                                    double dt_s) {
  InertialTriadModel m;
  m.sensing_axes = sensing_axes(s.axis_tilt_rad);
  m.white_sigma = p.random_walk / std::sqrt(dt_s);
  m.bias_instability = gauss_markov_step(p.bias_instability_sigma, p.bias_instability_tau_s, dt_s);
  m.adc = make_adc_converter(p.adc);
  return m;
}

// Per-axis errors, then the converter (Eq. 3.78-3.79, 3.82-3.86).
Vec3 triad_output(const InertialTriadParams& p, const InertialTriadModel& model,
                  InertialTriadState& s, const Vec3& x_IMU, bool bias_step_active, Rng& rng) {
  Vec3 n_white, n_gm;
  for (int i = 0; i < 3; ++i) n_white[i] = rng.normal();
  for (int i = 0; i < 3; ++i) n_gm[i] = rng.normal();
  const Vec3 x_s = model.sensing_axes * x_IMU;  // Eq. 3.75 / 3.77
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    double y = (1.0 + s.scale_factor[i]) * x_s[i] + s.bias[i] + s.bias_instability[i] +
               model.white_sigma * n_white[i];
    if (bias_step_active) y += p.bias_step[i];
    out[i] = adc_convert(model.adc, y);
    s.bias_instability[i] =
        gauss_markov_next(model.bias_instability, s.bias_instability[i], n_gm[i]);
  }
  return out;
}

}  // namespace

ImuState imu_init(const ImuParams& p, Rng& rng) {
  validate(p);
  ImuState s;
  for (int i = 0; i < 3; ++i)
    s.box_misalignment_rad[i] = p.box_misalignment_sigma_rad * rng.normal();
  init_triad(p.accel, s.accel, rng);
  init_triad(p.gyro, s.gyro, rng);
  return s;
}

Mat3 sensing_axes(const Mat3& tilt) {
  Mat3 m;
  for (int i = 0; i < 3; ++i) {
    Vec3 s = Vec3::Unit(i);
    for (int j = 0; j < 3; ++j) {
      if (j != i) s[j] = std::tan(tilt(i, j));
    }
    m.row(i) = s.normalized().transpose();
  }
  return m;
}

Vec3 imu_specific_force_B(const ImuParams& p, const ImuTruth& t) {
  const Vec3 r = p.position_BG_m - t.r_com_BG_m;  // Eq. 3.73
  const Vec3& w = t.omega_BN_B_rad_s;
  // Eq. 3.72: acceleration of a point fixed in the body at r from the centre of mass.
  return t.a_ng_B_mps2 + t.omega_dot_BN_B_rad_s2.cross(r) + w.cross(w.cross(r));
}

ImuModel make_imu_model(const ImuParams& p, const ImuState& s) {
  const double dt = p.timing.period_s();
  ImuModel m;
  // Box misalignment (Eq. 3.74, 3.76): the IMU axes are the body axes turned
  // by the rotation vector, so components map with the transpose.
  m.dcm_IB = rotation_quat(s.box_misalignment_rad).toRotationMatrix().transpose();
  m.accel = make_triad_model(p.accel, s.accel, dt);
  m.gyro = make_triad_model(p.gyro, s.gyro, dt);
  return m;
}

ImuMessage imu_measure(const ImuParams& p, ImuState& s, const ImuTruth& truth,
                       bool bias_step_active, Rng& rng) {
  return imu_measure(p, make_imu_model(p, s), s, truth, bias_step_active, rng);
}

ImuMessage imu_measure(const ImuParams& p, const ImuModel& model, ImuState& s,
                       const ImuTruth& truth, bool bias_step_active, Rng& rng) {
  ImuMessage m;
  m.status = SensorStatus::kAcq;
  m.specific_force_B_mps2 =
      triad_output(p.accel, model.accel, s.accel, model.dcm_IB * imu_specific_force_B(p, truth),
                   bias_step_active, rng);
  m.omega_BN_B_rad_s = triad_output(p.gyro, model.gyro, s.gyro,
                                    model.dcm_IB * truth.omega_BN_B_rad_s, bias_step_active, rng);
  return m;
}

}  // namespace rvd

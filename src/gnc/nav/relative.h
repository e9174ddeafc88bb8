// Relative navigation: EKF on the chaser's position and velocity relative to
// the target in the target's Hill frame, x = [r_CT_H; v_CT_H] (the same
// quantities as the ideal navigation message), propagated with the exact CW
// transition plus the commanded/measured acceleration and updated with
// range/azimuth/elevation of the target from the relative sensors (radio
// finder, lidar, camera; thesis §1.5.2, §2.3.1, §3.3.5 Eq. 3.88-3.96).
//
// Measurement geometry. The target's CoM relative to the chaser's CoM is
// r_TC_H = -r_CT_H (thesis Eq. 3.88). In the sensor frame S, whose origin is
// the sensor, at lever_arm_B = r_sensor_BG - r_CoM_BG from the chaser's CoM
// (body-geometric and body axes are parallel, thesis Eq. 3.89):
//   p_S = dcm_SB (dcm_BH r_TC_H - lever_arm_B)
// (thesis Eq. 3.90 adds the lever arm with the opposite sign: the target as
// seen from the sensor is the target from the CoM minus the sensor from the
// CoM). With the boresight along +x_S:
//   range = |p_S|,  azimuth = atan2(y_S, x_S),
//   elevation = atan2(-z_S, sqrt(x_S^2 + y_S^2))
// so a target "above" the boresight (towards -z_S, e.g. away from Earth for a
// sensor aligned with the Hill axes) has positive elevation. This is the
// convention of sim/sensors/range_bearing.h and link/sensor_messages.h
// (thesis Eq. 3.93 uses +z_S).
//
// All measurements carry their time of validity; the filter keeps its own
// time, advanced by propagate_to().
#pragma once

#include <array>
#include <cstdint>

#include "common/types.h"
#include "gnc/nav/kalman.h"

namespace rvd {

// Where a sensor is and how the chaser is oriented when it measured.
struct SensorGeometry {
  Quat q_SB = Quat::Identity();     // mounting: rotates body vectors into sensor axes
  Vec3 lever_arm_B = Vec3::Zero();  // sensor origin minus chaser CoM, body axes [m]
  Quat q_HB = Quat::Identity();     // estimated chaser attitude, body -> Hill
  // Covariance of the attitude estimate's error (body-frame small angle, as
  // the attitude filter has it) [rad^2]. Added to the measurement noise
  // through the Jacobian of p_S with respect to that error; zero ignores it.
  Mat3 attitude_cov_B = Mat3::Zero();
};

// time_s is the measurement's time of validity on the filter's clock (the
// sensors deliver 0.1 s late); the geometry is that at the same time.
struct RangeBearingMeasurement {
  bool valid = false;
  double time_s = 0.0;
  double range_m = 0.0;
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
  Mat3 R = Mat3::Identity();  // noise covariance of [range, azimuth, elevation] [m^2, rad^2]
  SensorGeometry geometry;
};

// A relative position measured in the sensor frame (camera): the target's
// CoM relative to the sensor, p_S, with noise covariance R_S. For a
// measurement already in the Hill frame (r_CT_H), use p_S = -r_CT_H with the
// default geometry (identity rotations, no lever arm).
struct RelativePositionMeasurement {
  bool valid = false;
  double time_s = 0.0;
  Vec3 p_S = Vec3::Zero();
  Mat3 R_S = Mat3::Identity();  // [m^2]
  SensorGeometry geometry;
};

// The measurement model pieces, exposed for the tests and the sensor model.
Vec3 target_in_sensor(const Vec3& r_CT_H, const SensorGeometry& g);  // p_S
Vec3 range_azimuth_elevation(const Vec3& p_S);
// d [range, az, el] / d p_S; undefined on the boresight's normal axis z_S
// (x_S = y_S = 0, azimuth singular) and at p_S = 0.
Mat3 range_azimuth_elevation_jacobian(const Vec3& p_S);
// Inverse of range_azimuth_elevation: p_S from [range, az, el].
Vec3 sensor_vector_from_range_bearing(double range_m, double azimuth_rad, double elevation_rad);

struct RangeBearingPrediction {
  bool ok = false;  // false near the azimuth singularity or at zero range
  Vec3 p_S = Vec3::Zero();
  Vec3 h = Vec3::Zero();                                                // predicted [range, az, el]
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();  // d h / d x
  Mat3 R_attitude = Mat3::Zero();  // attitude uncertainty mapped to [range, az, el]
};
RangeBearingPrediction predict_range_bearing(const Vec6& x_H, const SensorGeometry& g);

// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

struct RelativeEkfParams {
  // Spectral density of the unmodelled relative acceleration, white, per
  // Hill axis [m^2/s^3] (thrust execution errors, CW model errors; see
  // docs/navigation.md).
  Vec3 accel_noise_psd_m2_s3 = Vec3::Constant(1.0e-9);
  double gate_probability = 0.9999;  // chi-square gate on the NIS (3 dof)
  // Range/bearing updates relinearise up to this many times (iterated EKF;
  // 1 = plain EKF). Converged passes stop early: normally two.
  int max_iterations = 5;
  // Measurements up to this old are mapped to the filter time through the
  // CW transition (the simulated radio finder and lidar deliver 0.1 s late,
  // the camera 0.5 s).
  double max_measurement_age_s = 1.0;
};

class RelativeEkf {
 public:
  explicit RelativeEkf(const RelativeEkfParams& params = {});

  void initialize(double t_s, const Vec6& x_H, const Mat6& P0);
  // Position from one range/bearing measurement (its noise mapped through
  // the inverse model), velocity and its covariance given; the filter time
  // is the measurement's. Returns false (nothing done) on an invalid or
  // singular measurement.
  bool initialize_from(const RangeBearingMeasurement& m, const Vec3& v_CT_H, const Mat3& P_v);
  bool initialized() const { return initialized_; }

  // Propagate to t_s with the CW model about an orbit of rate w and the
  // acceleration accel_H (chaser relative to target, Hill axes) held over the
  // interval: x <- Phi(dt) x + Gamma(dt) a, P <- Phi P Phi' + Qd(dt), Qd the
  // exact integral of the white acceleration noise through the CW dynamics
  // (Van Loan). extra_psd_m2_s3 is added to the configured density for this
  // interval (e.g. thrust execution errors that scale with the command; see
  // docs/navigation.md). Qd is linear in the density: the per-axis unit Qd
  // are cached for the last (w, dt). Returns false (nothing done) if not
  // initialized, t_s is before the filter time, w <= 0 or an input is not
  // finite or the density negative.
  bool propagate_to(double t_s, double w_rad_s, const Vec3& accel_H = Vec3::Zero(),
                    const Vec3& extra_psd_m2_s3 = Vec3::Zero());

  // Delayed measurements (time_s = t - d, 0 < d <= max_measurement_age_s):
  // the prediction is made from x(t - d) = Phi(-d) (x(t) - Gamma(d) a), with
  // the w and a of the last propagation, and the Jacobian carries Phi(-d);
  // the correction is applied at t. The CW model is linear, so this is the
  // update at t - d propagated to t except for the process noise over d,
  // neglected in the gain (q d^3 / 3 ~ 3e-12 m^2 for d = 0.1 s). Later than
  // the filter time, or older than the window: kRejectedTime.
  //
  // One sensor's range/azimuth/elevation; call once per sensor for
  // sequential fusion (each with its own noise). Iterated EKF update (see
  // nav_relative.cpp); the azimuth innovation is wrapped to (-pi, pi].
  // Innovations whose NIS (at the prior) exceeds the gate are rejected and
  // counted as outliers.
  UpdateResult update(const RangeBearingMeasurement& m);
  // A relative position in sensor axes (camera), linear in the state.
  UpdateResult update_position(const RelativePositionMeasurement& m);

  double time_s() const { return t_; }
  const Vec6& state() const { return x_; }
  Vec3 r_CT_H() const { return x_.head<3>(); }
  Vec3 v_CT_H() const { return x_.tail<3>(); }
  const Mat6& covariance() const { return P_; }

  std::uint64_t updates_applied() const { return n_applied_; }
  std::uint64_t outliers_rejected() const { return n_outliers_; }

  // Qd of the CW model for white acceleration density diag(q) over dt.
  static Mat6 process_noise(double w_rad_s, double dt_s, const Vec3& q_m2_s3);

 private:
  // The state at time_s from the current one, x_m = M x + c; false if the
  // time is outside the window or no propagation has fixed w yet.
  bool map_to(double time_s, Mat6& M, Vec6& c) const;

  RelativeEkfParams params_;
  double gate_nis_;
  bool initialized_ = false;
  double t_ = 0.0;
  Vec6 x_ = Vec6::Zero();
  Mat6 P_ = Mat6::Identity();
  double last_w_ = 0.0;  // of the last propagation (0: none yet)
  Vec3 last_accel_ = Vec3::Zero();
  // Qd cache: recomputed when dt changes by more than 1e-9 or w by more than
  // 1e-6 relative (dt from clock differences jitters at 1e-16; the flight
  // software's w estimate moves by much less than 1e-6 between steps, and
  // Qd's sensitivity to w is of order w dt).
  double cached_dt_ = -1.0;
  double cached_w_ = 0.0;
  std::array<Mat6, 3> cached_unit_Qd_{};  // Qd for a unit density on Hill axis i
  std::uint64_t n_applied_ = 0;
  std::uint64_t n_outliers_ = 0;
};

// Camera relative attitude, passed through without filtering: the target's
// attitude in the chaser's body frame, q_BT = q_SB^-1 (x) q_ST, from the
// camera's measured q_ST (target axes -> sensor axes) and its mounting.
struct RelativeAttitude {
  bool valid = false;
  double time_s = 0.0;
  Quat q_BT = Quat::Identity();
};
RelativeAttitude camera_relative_attitude(bool valid, double time_s, const Quat& q_ST,
                                          const Quat& q_SB);
// The same from the camera message's 3-2-1 angles of the camera frame
// relative to the target frame: dcm_ST = R_x(roll) R_y(pitch) R_z(yaw) with
// the passive elementary rotations of common/rotation.h (the convention of
// sim/sensors/camera.h: yaw = atan2(D12, D11), pitch = asin(-D13),
// roll = atan2(D23, D33) of dcm_ST).
RelativeAttitude camera_relative_attitude_321(bool valid, double time_s, double roll_rad,
                                              double pitch_rad, double yaw_rad, const Quat& q_SB);

}  // namespace rvd

// Absolute orbit navigation: EKF on the chaser's ECI position and velocity,
// propagated with two-body + J2 gravity and updated with GPS position and
// velocity that the caller has already rotated from ECEF to ECI (thesis
// §1.5.2, §2.3.1 Eq. 2.60-2.63, §3.3.5 GPS). It also gives the flight
// software the orbital rate and the LVLH/Hill frame.
//
// The gravity model is written here rather than taken from the simulator:
// the flight software must not depend on sim code. J2 acceleration (the
// corrected form (docs/thesis-corrections.md); thesis Eq. 3.45 is wrong), ECI, z along the Earth's
// axis:
//   a_J2 = -(3/2) J2 mu Re^2 / r^5 [x (1 - 5 z^2/r^2), y (1 - 5 z^2/r^2),
//                                    z (3 - 5 z^2/r^2)]
// and the two-body Jacobian (docs/thesis-corrections.md for thesis Eq. 3.29-3.31)
//   d a_i / d r_j = -mu/r^3 (delta_ij - 3 r_i r_j / r^2).
#pragma once

#include <cstdint>

#include "common/frames.h"
#include "common/types.h"
#include "gnc/nav/kalman.h"

namespace rvd {

struct EarthGravity {
  double mu_m3_s2 = 3.986004418e14;  // EGM2008 / WGS 84 GM
  double radius_m = 6378137.0;       // WGS 84 equatorial radius (J2's reference radius)
  double j2 = 1.08262668e-3;         // EGM2008: -sqrt(5) x normalised C20 (-4.841654e-4)
  // Axes of a frame whose z is the Earth's rotation axis, in ECI rows
  // (identity: the pole is ECI z). An ECI frame of J2000 axes has the pole
  // of a 2026 epoch 0.14 deg off its z: 2e-5 m/s^2 of J2 in the wrong
  // direction at LEO, 1 cm/s of velocity in 10 minutes.
  Mat3 dcm_PN = Mat3::Identity();
  void set_pole(const Vec3& pole_N);
};

// Two-body + J2 acceleration [m/s^2] at r_N (ECI, m) and its Jacobian d a / d r
// (J2 about the pole of g.dcm_PN).
Vec3 gravity_accel(const Vec3& r_N, const EarthGravity& g);
Mat3 gravity_jacobian(const Vec3& r_N, const EarthGravity& g);

// Orbital rate |r x v| / r^2 [rad/s]: the rate of the local-vertical frame
// about the orbit normal (exact for any orbit; the w of the CW model when
// evaluated on the target).
double orbit_rate(const Vec3& r_N, const Vec3& v_N);

// The target's Hill frame from the chaser's inertial state and the relative
// state of the chaser in the target's Hill frame (r_CT_H, v_CT_H as the
// relative filter has them; v_CT_H is the rate seen in the rotating frame).
// The chaser's own LVLH is rotated from the target's by about |r_CT| / r
// about H-bar (0.25 deg at 30 km): too much to use in its place for the
// bearing measurements. Solved by fixed-point iteration on
//   r_T = r_C - dcm_NH r_CT_H,  v_T = v_C - dcm_NH (v_CT_H + omega_HN_H x r_CT_H),
//   dcm_HN = hill(r_T, v_T),    omega_HN_H = [0, -orbit_rate(r_T, v_T), 0];
// each pass reduces the error by about |r_CT| / r.
struct TargetHill {
  Vec3 r_TN_N = Vec3::Zero();
  Vec3 v_TN_N = Vec3::Zero();
  Mat3 dcm_HN = Mat3::Identity();
  double orbit_rate_rad_s = 0.0;
};
TargetHill target_hill_from_chaser(const Vec3& r_CN_N, const Vec3& v_CN_N, const Vec3& r_CT_H,
                                   const Vec3& v_CT_H);

struct OrbitEkfParams {
  EarthGravity gravity;
  // Spectral density of the unmodelled acceleration, white, per ECI axis
  // [m^2/s^3] (see docs/navigation.md for the budget behind the default).
  double accel_noise_psd_m2_s3 = 1.0e-8;
  double max_step_s = 10.0;  // longest RK4 step of the propagation
  // GPS measurements are accepted up to this far from the filter time (in
  // either direction) and mapped to it through the state transition. The
  // simulated receiver delivers its fixes 1.0 s late; the margin covers its
  // time-tag error and the step at which the flight software sees them.
  double max_measurement_offset_s = 1.5;
  double gate_probability = 0.9999;  // chi-square gate on the 6-dof NIS
};

// GPS position and velocity in ECI at time_s (the message's time of
// validity on the filter's clock), with their 6x6 noise covariance.
struct GpsMeasurement {
  bool valid = false;
  double time_s = 0.0;
  Vec3 r_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();
  Mat6 R = Mat6::Identity();  // [m^2, m^2/s^2]
};

class OrbitEkf {
 public:
  explicit OrbitEkf(const OrbitEkfParams& params = {});

  // x_N = [r_N; v_N] at t_s, covariance P0.
  void initialize(double t_s, const Vec6& x_N, const Mat6& P0);
  bool initialized() const { return initialized_; }

  // Propagate to t_s (>= the filter time; earlier is ignored and returns
  // false) with a known non-gravitational acceleration accel_N (commanded
  // thrust / mass, ECI) held over the interval. RK4 on the state and the STM
  // in steps of at most max_step_s; per step P <- Phi P Phi' + Qd.
  // extra_psd_m2_s3 adds to the configured density for this interval (thrust
  // execution errors while firing).
  bool propagate_to(double t_s, const Vec3& accel_N = Vec3::Zero(), double extra_psd_m2_s3 = 0.0);

  // GPS update. The measurement, taken at m.time_s = t + d, |d| <=
  // max_measurement_offset_s, is compared with the estimate propagated from
  // the filter time t to t + d (backwards for a delayed measurement) and the
  // correction is applied at t through that transition Phi(t + d, t):
  //   nu = z - x_hat(t + d),  H = Phi(t + d, t).
  // The process noise between t and t + d is neglected in the gain (for
  // d = 1 s its position variance q d^3 / 3 is ~1e-9 of a GPS variance).
  // The filter stays at its time t. The acceleration accel_N is assumed over
  // the mapping interval as in propagate_to().
  UpdateResult update(const GpsMeasurement& m, const Vec3& accel_N = Vec3::Zero());

  double time_s() const { return t_; }
  const Vec6& state() const { return x_; }
  Vec3 r_N() const { return x_.head<3>(); }
  Vec3 v_N() const { return x_.tail<3>(); }
  const Mat6& covariance() const { return P_; }
  double orbit_rate_rad_s() const { return orbit_rate(r_N(), v_N()); }
  Mat3 dcm_HN() const { return dcm_hill_from_inertial(r_N(), v_N()); }  // the chaser's own LVLH

  std::uint64_t updates_applied() const { return n_applied_; }
  std::uint64_t outliers_rejected() const { return n_outliers_; }

  // One integration of the state and the STM over dt (dt may be negative),
  // in ceil(|dt| / max_step) equal RK4 steps, without process noise.
  struct Flow {
    Vec6 x;
    Mat6 Phi;
  };
  static Flow flow(const Vec6& x_N, double dt_s, const Vec3& accel_N, const EarthGravity& g,
                   double max_step_s);

 private:
  OrbitEkfParams params_;
  double gate_nis_;
  bool initialized_ = false;
  double t_ = 0.0;
  Vec6 x_ = Vec6::Zero();
  Mat6 P_ = Mat6::Identity();
  std::uint64_t n_applied_ = 0;
  std::uint64_t n_outliers_ = 0;
};

}  // namespace rvd

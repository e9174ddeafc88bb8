#include "gnc/control/attitude_stage.h"

#include <algorithm>
#include <cmath>

#include "common/rotation.h"

namespace rvd {

AttitudeStage::AttitudeStage(const AttitudeLqrParams& law, const AttitudeReferenceParams& reference,
                             const RangeBearingSensorModel& lidar, const Vec3& com_BG_m,
                             double control_period_s, bool plan_points_sensors)
    : law_(law),
      params_(reference),
      lidar_(lidar),
      com_BG_m_(com_BG_m),
      dt_(control_period_s),
      plan_points_sensors_(plan_points_sensors) {}

Vec3 AttitudeStage::update(const AttitudeInput& in, GncEventLog& events) {
  // Attitude reference: the Hill frame, or the target's axes measured by
  // the camera (low-passed) in the final approach.
  const NavSolution& nav = *in.nav;
  const AttitudeReferenceParams& ref = params_;
  if (ref.camera_alignment && in.docking && nav.camera_attitude_valid &&
      in.range_m < ref.max_range_m) {
    const Vec3 measured = rotation_vector(in.q_HB * nav.q_BT);  // q_HT
    const double gain = aligned_on_target_ ? std::min(1.0, dt_ / ref.time_constant_s)
                                           : 1.0;  // the first measurement starts the filter
    reference_rotation_H_ += gain * (measured - reference_rotation_H_);
    if (!aligned_on_target_) events.add("attitude reference: target axes from the camera");
    aligned_on_target_ = true;
  }
  q_HR_ = quat_from_rotation_vector(reference_rotation_H_);
  Vec3 reference_rate_R = Vec3::Zero();
  if (plan_points_sensors_) {
    update_pointing_reference(in);
    reference_rate_R = q_HR_.conjugate() * point_rate_;
    q_HR_ = (q_H_point_ * q_HR_).normalized();
  }
  const Quat q_RB = q_HR_.conjugate() * in.q_HB;
  law_.integrate(q_RB, dt_);
  return law_.torque(q_RB, in.omega_B, in.wheel_momentum_B, q_RB.conjugate() * reference_rate_R);
}

void AttitudeStage::update_pointing_reference(const AttitudeInput& in) {
  // The lidar (20 deg half-cone) and the radio finder (30 deg) look along
  // body +x. Held on the Hill frame, they lose the target wherever its line
  // of sight leaves V-bar by more than that: below V-bar on the R-bar line
  // (67 deg at 130 m) and during a fly-around. In the phases that ask for
  // it, the reference is the smallest rotation taking the boresight onto the
  // line of sight estimated by navigation (never the truth): the target seen
  // from the sensor, -r_CT_H minus the sensor's lever arm from the centre of
  // mass. Elsewhere it returns to the Hill frame. Translation is unaffected:
  // the guidance force is rotated into the body with the estimated attitude
  // before allocation, whatever the attitude.
  const RangeBearingSensorModel& lidar = lidar_;
  const AttitudeReferenceParams& ref = params_;
  Quat desired = Quat::Identity();
  const bool pointing = in.point_sensors;
  point_rate_.setZero();
  if (pointing && !in.nav->valid) return;  // no line of sight to point at: hold the reference
  if (pointing) {
    const Vec3 boresight_B = lidar.q_SB.conjugate() * Vec3::UnitX();
    const Vec3 lever_H = in.q_HB * (lidar.position_BG_m - com_BG_m_);
    const Vec3 los_H = -in.r_est_H - lever_H;
    if (los_H.norm() < 1.0) return;  // too close for a meaningful direction
    // With the boresight along +x this is a pitch (rotation about H-bar)
    // for a line of sight in the orbit plane.
    desired = Quat::FromTwoVectors(boresight_B, los_H);
  }
  // Move towards the desired reference along the great circle between them
  // (the relative rotation's axis): first-order, capped at the rate limit.
  Quat step = q_H_point_.conjugate() * desired;
  if (step.w() < 0.0) step.coeffs() *= -1.0;
  const Vec3 phi = rotation_vector(step);
  const double angle = phi.norm();
  if (angle <= 0.0) return;
  const double dt = dt_;
  const double move = std::min(angle * std::min(1.0, dt / ref.pointing_time_constant_s),
                               ref.pointing_max_rate_deg_s * kDegToRad * dt);
  q_H_point_ = (q_H_point_ * quat_from_rotation_vector(phi * (move / angle))).normalized();
  // The step is a rotation in the reference's own axes: its rate, fed
  // forward to the attitude law.
  point_rate_ = phi * (move / angle) / dt;
}

}  // namespace rvd

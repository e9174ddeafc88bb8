// Attitude control as a stage of the flight software: the attitude
// reference (the Hill frame; the target's axes from the camera in the final
// approach; the relative sensors turned onto the target in the phases that
// ask for it) and the attitude law about it (gnc/control/attitude_control.h),
// whose torque demand the actuator management shares between thrusters and
// wheels.
#pragma once

#include "common/types.h"
#include "gnc/control/attitude_control.h"
#include "gnc/events.h"
#include "gnc/nav/navigation.h"

namespace rvd {

// The attitude the controller holds: the target's Hill frame, or in the
// final approach, once the camera measures the target's attitude (CAMACQ,
// inside 30 m), the target's own axes, so that the ports meet aligned with
// the target as it oscillates about its LVLH attitude.
struct AttitudeReferenceParams {
  bool camera_alignment = false;
  // The camera's relative attitude is low-passed with this time constant
  // (its noise is 1 deg at 30 m, 0.2 deg at 5 m; the target turns with
  // periods of 600-1200 s).
  double time_constant_s = 20.0;
  // ... used inside this range only: the camera's attitude bias shrinks
  // linearly from 0.5 deg at 30 m to 0.02 deg at 0.5 m.
  double max_range_m = 10.0;
  // Target pointing (phases with point_sensors): the reference is the
  // smallest rotation from the Hill frame that puts the lidar's boresight on
  // the estimated line of sight to the target. The reference approaches it
  // with this time constant, never faster than the rate limit, so entering
  // and leaving a pointing phase is a gentle slew, not a step.
  double pointing_time_constant_s = 60.0;
  double pointing_max_rate_deg_s = 0.1;
};

// What one control cycle works on.
struct AttitudeInput {
  const NavSolution* nav = nullptr;
  Vec3 r_est_H = Vec3::Zero();   // estimated relative position
  double range_m = 0.0;          // its norm
  Quat q_HB = Quat::Identity();  // estimated attitude
  Vec3 omega_B = Vec3::Zero();   // estimated rate
  Vec3 wheel_momentum_B = Vec3::Zero();
  bool docking = false;        // in the docking phase
  bool point_sensors = false;  // the phase points the relative sensors at the target
};

class AttitudeStage {
 public:
  // lidar, com_BG_m: the boresight and lever arm the pointing reference
  // uses; plan_points_sensors: some phase of the plan points the sensors.
  AttitudeStage(const AttitudeLqrParams& law, const AttitudeReferenceParams& reference,
                const RangeBearingSensorModel& lidar, const Vec3& com_BG_m, double control_period_s,
                bool plan_points_sensors);

  // One control cycle: the reference, then the torque demand, body axes.
  Vec3 update(const AttitudeInput& in, GncEventLog& events);

  const Quat& q_HR() const { return q_HR_; }  // the reference, Hill frame
  bool aligned_on_target() const { return aligned_on_target_; }

 private:
  void update_pointing_reference(const AttitudeInput& in);

  AttitudeLqr law_;
  AttitudeReferenceParams params_;
  RangeBearingSensorModel lidar_;
  Vec3 com_BG_m_;
  double dt_;
  bool plan_points_sensors_;
  Quat q_HR_ = Quat::Identity();
  bool aligned_on_target_ = false;
  Vec3 reference_rotation_H_ = Vec3::Zero();  // filtered target attitude, rotation vector
  Quat q_H_point_ = Quat::Identity();         // target-pointing part of the reference
  Vec3 point_rate_ = Vec3::Zero();            // its rate relative to the Hill frame, its own axes
};

}  // namespace rvd

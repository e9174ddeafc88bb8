// The flight software: navigation (ideal or filters), flight manager through
// the phases S0..S4, guidance, attitude control, force/torque allocation and
// PWM. Its only input is the SensorFrame; its only output the CommandFrame.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/types.h"
#include "gnc/control/allocation.h"
#include "gnc/control/attitude_control.h"
#include "gnc/control/pwm.h"
#include "gnc/control/wheel_distribution.h"
#include "gnc/events.h"
#include "gnc/guidance/law_registry.h"
#include "gnc/manager/flight_manager.h"
#include "gnc/manager/mission_plan.h"
#include "gnc/nav/navigation.h"
#include "link/frames.h"

namespace rvd {

struct VehicleModel {  // what the flight software believes
  double initial_mass_kg = 3000.0;
  double isp_s = 67.0;
  Mat3 inertia_B = Mat3::Identity();
  Vec3 com_BG_m = Vec3(-2.0, 0.0, 0.0);
  ThrusterGeometry thrusters;
  Vec3 chaser_port_BG_m = Vec3::Zero();
  Vec3 target_port_H_m = Vec3(-1.5, 0.0, 0.0);  // target port, target frame = Hill here
  // Reaction wheels: unit spin axes as columns (body axes), one per wheel.
  Eigen::Matrix3Xd wheel_axes_B = Eigen::Matrix3d::Identity();
  double wheel_max_torque_Nm = 0.2;
  double wheel_inertia_kgm2 = 0.2;
  double wheel_max_speed_rad_s = 600.0;
};

struct DesaturationParams {
  double start_fraction = 0.8;  // start unloading a wheel above this fraction of max speed
  double stop_fraction = 0.2;   // ... down to this fraction
  double duty = 0.2;            // thruster torque-pair duty while unloading
  // The thesis inhibits translation while the thrusters make torque (§2.4.2);
  // true keeps guiding, the force pairs' on-times added to the couples'.
  bool translate_while_unloading = false;
};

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

struct GncParams {
  double step_s = 0.01;
  double mu_m3_s2 = 3.986004418e14;  // to find the orbit radius from the orbital rate
  GuidanceFrame guidance_frame = GuidanceFrame::kCurvilinear;
  double control_period_s = 0.1;
  VehicleModel vehicle;
  PwmParams pwm;
  AttitudeLqrParams attitude;
  AttitudeReferenceParams attitude_reference;
  DesaturationParams desaturation;
  MissionPlan plan;  // from the scenario (config/nominal.yaml: the thesis' plan)
  NavigationParams navigation;
};

// What the flight software reports about itself (for gnc.csv and events).
struct GncTelemetry {
  Ticks tick = 0;
  Phase phase = 0;  // index into MissionPlan::phases
  Vec3 r_est_H = Vec3::Zero();
  Vec3 v_est_H = Vec3::Zero();
  Vec3 accel_cmd_H = Vec3::Zero();  // guidance demand
  Vec3 force_cmd_B = Vec3::Zero();
  Vec3 torque_cmd_B = Vec3::Zero();  // attitude control demand
  double mass_est_kg = 0.0;
  double s1_x_m = 0.0;  // current S1 estimate
  bool desaturating = false;
  bool nav_valid = false;
  bool inside_cone = true;         // final approach: inside the approach cone
  bool aligned_on_target = false;  // attitude reference from the camera
  Quat q_HR = Quat::Identity();    // the attitude reference, Hill frame
  NavSolution nav;                 // the navigation solution this step
};

class FlightSoftware {
 public:
  explicit FlightSoftware(const GncParams& params);

  CommandFrame step(const SensorFrame& frame);

  const GncTelemetry& telemetry() const { return telemetry_; }
  const Navigation& navigation() const { return navigation_; }
  // Events since the last call.
  std::vector<GncEvent> take_events();

 private:
  double pair_accel() const;
  const PlanPhase& current() const { return manager_.current(); }
  void event(const std::string& text) { events_.add(text); }
  Vec3 docking_point_H() const;
  LawSetup law_setup() const;

  GncParams params_;
  AttitudeLqr attitude_;
  ThrusterAllocator allocator_;
  PwmModulator pwm_;
  Ticks pwm_period_ticks_;
  Ticks control_period_ticks_;

  GncTelemetry telemetry_;
  GncEventLog events_;
  double w_ = 0.0;
  FlightManager manager_;  // phases, their rules and the current guidance law
  Navigation navigation_;
  Vec3 last_force_B_ = Vec3::Zero();  // thrust the last valve command makes, body axes
  Vec6 x_est_ = Vec6::Zero();
  Quat q_HB_est_ = Quat::Identity();
  Vec3 omega_est_ = Vec3::Zero();
  WheelDistribution wheel_distribution_;
  std::array<double, kMaxWheels> wheel_cmd_{};
  bool unloading_ = false;
  Vec3 reference_rotation_H_ = Vec3::Zero();  // filtered target attitude, rotation vector
  bool plan_points_sensors_ = false;          // some phase has point_sensors
  Quat q_H_point_ = Quat::Identity();         // target-pointing part of the reference
  Vec3 point_rate_ = Vec3::Zero();            // its rate relative to the Hill frame, its own axes
  void update_pointing_reference(const NavSolution& nav);
};

}  // namespace rvd

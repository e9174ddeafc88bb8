// The flight software: navigation (ideal or filters), flight manager through
// the phases S0..S4, guidance, attitude control, force/torque allocation and
// PWM. Its only input is the SensorFrame; its only output the CommandFrame.
#pragma once

#include <string>
#include <vector>

#include "common/types.h"
#include "gnc/allocation.h"
#include "gnc/attitude_control.h"
#include "gnc/guidance.h"
#include "gnc/navigation.h"
#include "gnc/pwm.h"
#include "gnc/wheel_distribution.h"
#include "link/frames.h"

namespace rvd {

enum class Phase {
  kFreeDrift = 0,  // S0 -> S1
  kOrbitRaising,   // S1 -> S2, continuous tangential thrust
  kStationKeepingS2,
  kRadialTransfer,  // S2 -> S3, continuous radial thrust
  kStationKeepingS3,
  kFinalApproach,  // S3 -> S4, forced straight line on V-bar
  kCount
};
const char* phase_name(Phase p);

// The reference plan (thesis Table 3.1) and the transition criteria.
struct MissionPlan {
  Vec3 s2_H_m = Vec3(-3000.0, 0.0, 0.0);
  Vec3 s3_H_m = Vec3(-500.0, 0.0, 0.0);
  double transfer_orbits = 1.0;    // duration of each continuous transfer [orbits]
  double transfer_coast_s = 20.0;  // stop guiding this long before a transfer ends
  int lambert_segments = 1;        // 1: thesis least squares; 2: two-segment exact
  // Free drift: S1 is recomputed every cycle from the current altitude, x_S1 =
  // x_S2 - 3 pi / 2 (z - z_S2) (thesis §2.2.3, Eq. 3.9); the raise starts
  // when the chaser reaches it.
  double min_drift_s = 60.0;  // filters/sensors settle before the raise can start
  // Station keeping at S2 and S3: hold at least hold_s, then move on once
  // inside the tolerances (or after max_hold_s regardless, with an event).
  double hold_s = 600.0;
  double max_hold_s = 3000.0;
  double hold_position_tol_m = 10.0;
  double hold_speed_tol_mps = 0.01;
  double hold_horizon_s = 400.0;  // rolling horizon of the hold law
  StraightLineParams approach;
};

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
};

// Coordinates the transfers and holds are guided in (docs/gnc.md).
enum class GuidanceFrame { kRectilinear, kCurvilinear };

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
  MissionPlan plan;
  NavigationParams navigation;
};

// What the flight software reports about itself (for gnc.csv and events).
struct GncTelemetry {
  Ticks tick = 0;
  Phase phase = Phase::kFreeDrift;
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

struct GncEvent {
  Ticks tick = 0;
  std::string text;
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
  // x: state in the guidance coordinates; x_hill: the rectilinear estimate.
  void update_flight_manager(double t, const Vec6& x, const Vec6& x_hill);
  Vec3 guidance_accel(double t, const Vec6& x, const Vec6& x_hill) const;
  void enter(Phase p, double t, const std::string& why);
  void event(const std::string& text);
  Vec3 docking_point_H() const;

  GncParams params_;
  AttitudeLqr attitude_;
  ThrusterAllocator allocator_;
  PwmModulator pwm_;
  Ticks pwm_period_ticks_;
  Ticks control_period_ticks_;

  GncTelemetry telemetry_;
  std::vector<GncEvent> events_;
  double w_ = 0.0;
  double phase_start_s_ = 0.0;
  double transfer_end_s_ = 0.0;
  Vec6 transfer_target_ = Vec6::Zero();
  Navigation navigation_;
  Vec3 last_force_B_ = Vec3::Zero();  // thrust the last valve command makes, body axes
  Vec6 x_est_ = Vec6::Zero();
  Quat q_HB_est_ = Quat::Identity();
  Vec3 omega_est_ = Vec3::Zero();
  WheelDistribution wheel_distribution_;
  std::array<double, kMaxWheels> wheel_cmd_{};
  bool unloading_ = false;
  Vec3 reference_rotation_H_ = Vec3::Zero();  // filtered target attitude, rotation vector
};

}  // namespace rvd

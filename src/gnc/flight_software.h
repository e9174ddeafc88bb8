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
#include "gnc/guidance/approach.h"
#include "gnc/guidance/classical.h"
#include "gnc/guidance/guidance.h"
#include "gnc/guidance/lqr.h"
#include "gnc/guidance/relative_lambert.h"
#include "gnc/guidance/zemzev.h"
#include "gnc/nav/navigation.h"
#include "link/frames.h"

namespace rvd {

// The mission plan as data (thesis §3.1.1-3.1.2): a list of legs between
// waypoints, each a maneuver of §3.1.1 flown with a guidance law of §2.2,
// optionally followed by a station-keeping hold at its end point. The
// scenario loader flattens the legs into phases (a leg, then its hold); the
// flight manager steps through them in order. Phase numbers (the index into
// MissionPlan::phases) are what the telemetry and the link carry.
using Phase = int;
constexpr int kMaxPlanPhases = 32;  // the link carries the phase as one byte

enum class Maneuver {
  kFreeDrift,           // no thrust; ends at the next leg's start point (S1 rule) or on time
  kTangentialTransfer,  // continuous V-bar thrust, drift orbit -> rest (Eq. 3.8), N orbits
  kRadialTransfer,      // continuous R-bar thrust, rest -> rest along V-bar (Eq. 3.14), N orbits
  kHohmann,             // two tangential impulses half an orbit apart (Eq. 3.6-3.7)
  kRadialBoost,         // two radial impulses half an orbit apart (Eq. 3.10)
  kFlyAround,           // timed transfer to a point at about the same range (§3.1.1)
  kCwTransfer,          // timed CW transfer to any point
  kStraightLine,        // forced straight-line motion along V-bar or R-bar (§3.1.1, Eq. 3.15-3.17)
  kHold,                // station keeping on a point (the hold after a leg)
};
const char* maneuver_name(Maneuver m);

enum class GuidanceLaw {
  kNone,
  kContinuousLambert,  // Eq. 2.41-2.57
  kModifiedZemZev,     // Eq. 2.15-2.25
  kLqr,                // Eq. 2.26-2.31
  kRelativeLambert,    // Eq. 2.32-2.40
  kStraightLine,       // forced straight line (feedback-linearised CW, §3.1.2)
  // Final-approach laws (docking leg only, docs/guidance.md):
  kZemZev,      // classical ZEM/ZEV in fixed-time hops, Eq. 2.5-2.9
  kApn,         // augmented proportional navigation with a closing-speed loop, Eq. 2.1-2.4
  kGlideslope,  // Hablani's glideslope, Eq. 2.10-2.11
};
const char* guidance_law_name(GuidanceLaw law);

struct PlanPhase {
  std::string name;      // as in events.log, gnc.csv and summary.json
  std::string waypoint;  // name of the end point ("S2"), "" if none
  int leg = 0;           // the leg of gnc.plan.legs this phase comes from
  Maneuver maneuver = Maneuver::kFreeDrift;
  GuidanceLaw law = GuidanceLaw::kNone;
  Vec3 target_H_m = Vec3::Zero();  // end point (at rest), or the hold point
  // Transfers: duration in orbits of the target (Hohmann and radial boost:
  // half an orbit); stop guiding this long before the end (continuous laws).
  double duration_orbits = 1.0;
  double coast_s = 0.0;
  // Continuous Lambert-type pieces for this leg (0: the plan's
  // lambert_segments): 1 least squares, 2 exact halves, more: least energy.
  int lambert_segments = 0;
  // Free drift: at least this long; a drift followed by a tangential or
  // Hohmann transfer ends where that transfer must start (S1, recomputed every
  // cycle from the current altitude), any other drift after min_duration_s.
  double min_duration_s = 0.0;
  // Holds: at least min_s, then on once inside the tolerances, or after max_s
  // regardless (with an event). Straight lines to a point (not docking) end
  // inside the same tolerances of their end point.
  double hold_min_s = 0.0;
  double hold_max_s = 0.0;
  double position_tol_m = 1.0;
  double speed_tol_mps = 0.01;
  // Straight lines: along V-bar ending in contact (docking = true), or along
  // the axis from the start to target_H_m, ending at rest there.
  bool docking = false;
  StraightLineParams approach;
  // Attitude reference in this phase: the Hill frame, or (true) the
  // relative sensors' boresight turned onto the target (a leg's setting
  // applies to its hold too).
  bool point_sensors = false;
};

// Tunings of the laws (shared by all the legs that use them).
// How the continuous Lambert-type transfers predict the coast to the leg's
// end: the CW model (the thesis), or both vehicles on their estimated orbits
// (gnc/guidance/coast_prediction.h; needs the filter navigation's inertial states,
// CW otherwise).
enum class CoastPrediction { kCw, kOrbit };

struct PlanLawParams {
  int lambert_segments = 1;  // continuous Lambert: 1 thesis least squares; 2 two halves
  CoastPrediction coast_prediction = CoastPrediction::kCw;
  double hold_horizon_s = 400.0;  // rolling horizon of the Lambert-type hold (and of H-bar)
  ModifiedZemZevParams zemzev;
  LqrGuidanceParams lqr;
  RelativeLambertGuidanceParams relative_lambert;
  ZemZevApproachParams zemzev_approach;
  ApnApproachParams apn;
  GlideslopeApproachParams glideslope;
};

struct MissionPlan {
  std::vector<PlanPhase> phases;
  PlanLawParams laws;
  // The docking phase (straight line ending in contact), or -1.
  int docking_phase() const;
  std::vector<std::string> phase_names() const;
};

// The constant-thrust reference a leg is flown about by the tracking laws
// (modified ZEM/ZEV, LQR), built at the start of the leg from the estimated
// state x there (guidance coordinates): for the thesis' continuous
// transfers, the waypoint-to-waypoint profile of Eq. 2.15-2.20, starting at
// the ideal start point (the altitude reached, the position the transfer
// must start from) with the constant acceleration of Eq. 3.8 / 3.14; for the
// other maneuvers, from x with the least-squares constant acceleration of the
// continuous Lambert-type law. Holds: the hold point at rest, no thrust.
ReferenceLeg reference_for(const PlanPhase& phase, const Vec6& x, double w);

// How far along V-bar a transfer that changes the altitude by dz = z_start -
// z_end travels (the S1 rule of a preceding free drift): 3 pi / 2 N dz for a
// continuous tangential transfer of N orbits (Eq. 3.8-3.9), 3 pi / 4 dz for
// the Hohmann-like leg (Eq. 3.6). Other maneuvers: no such rule (returns false).
bool vbar_travel(const PlanPhase& next, double dz, double* travel_m);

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
  // Where the estimated state coasts to in t_go on the estimated orbits, in
  // the guidance coordinates (CoastPrediction::kOrbit).
  Vec6 orbit_coast_end(double t, double t_go, const Vec6& x_hill) const;
  // RK4 step of that coast: the relative end state is within 4 mm of a 1 s
  // step over one orbit at 30 km (test_coast_prediction.cpp).
  static constexpr double kCoastStepS = 30.0;
  // x: state in the guidance coordinates; x_hill: the rectilinear estimate.
  void update_flight_manager(double t, const Vec6& x, const Vec6& x_hill);
  Vec3 guidance_accel(double t, const Vec6& x, const Vec6& x_hill) const;
  void enter(Phase p, double t, const std::string& why);
  double pair_accel() const;
  void plan_relative_lambert(double t);
  void update_relative_lambert(double t, const Vec6& x);
  const PlanPhase& current() const { return params_.plan.phases[telemetry_.phase]; }
  void event(const std::string& text);
  Vec3 docking_point_H() const;
  void start_approach(double t, const Vec6& x_hill);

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
  ReferenceLeg reference_;             // tracking laws: the current leg's reference
  std::optional<LqrGuidance> lqr_;     // LQR guidance: gain for the current orbital rate
  Vec6 x_guidance_ = Vec6::Zero();     // the state of the current cycle, guidance coordinates
  Vec3 line_start_H_ = Vec3::Zero();   // straight lines to a point: where the line starts
  FiniteBurnTransfer lambert_plan_;    // relative Lambert: the finite-burn arcs of the leg
  int lambert_stage_ = 0;              // relative Lambert: 0 departure, 1 coast, 2 arrival arc
  Vec3 lambert_accel_ = Vec3::Zero();  // relative Lambert: this cycle's command
  // Final-approach laws: the current ZEM/ZEV hop and the glideslope plan,
  // both (re)made at the start of the approach and on re-entering the cone.
  bool approach_started_ = false;
  double approach_start_s_ = 0.0;
  double hop_end_s_ = 0.0;
  Vec6 hop_target_ = Vec6::Zero();
  GlideslopePlan glideslope_;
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

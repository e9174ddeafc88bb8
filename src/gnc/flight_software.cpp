#include "gnc/flight_software.h"

#include <algorithm>
#include <cmath>

#include "common/cw.h"
#include "common/error.h"
#include "common/rotation.h"
#include "gnc/curvilinear.h"

namespace rvd {
namespace {

Ticks ticks_of(double seconds, double step_s, const char* what) {
  const double n = seconds / step_s;
  const Ticks t = static_cast<Ticks>(std::llround(n));
  if (t <= 0 || std::abs(n - static_cast<double>(t)) > 1e-6) {
    throw RuntimeError(std::string("gnc: ") + what + " must be a positive whole number of steps");
  }
  return t;
}

Vec6 stack(const Vec3& r, const Vec3& v) {
  Vec6 x;
  x << r, v;
  return x;
}

}  // namespace

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::kFreeDrift:
      return "free_drift";
    case Phase::kOrbitRaising:
      return "orbit_raising";
    case Phase::kStationKeepingS2:
      return "station_keeping_s2";
    case Phase::kRadialTransfer:
      return "radial_transfer";
    case Phase::kStationKeepingS3:
      return "station_keeping_s3";
    case Phase::kFinalApproach:
      return "final_approach";
    case Phase::kCount:
      break;
  }
  return "unknown";
}

FlightSoftware::FlightSoftware(const GncParams& params)
    : params_(params),
      attitude_(params.attitude),
      allocator_(params.vehicle.thrusters, params.vehicle.com_BG_m),
      pwm_(params.pwm),
      pwm_period_ticks_(ticks_of(params.pwm.period_s, params.step_s, "pwm.period_s")),
      control_period_ticks_(ticks_of(params.control_period_s, params.step_s, "control period")),
      navigation_(params.navigation),
      wheel_distribution_(params.vehicle.wheel_axes_B) {
  if (wheel_distribution_.count() > kMaxWheels) {
    throw RuntimeError("gnc: more reaction wheels than the link carries");
  }
  telemetry_.mass_est_kg = params.vehicle.initial_mass_kg;
  telemetry_.phase = Phase::kFreeDrift;
}

std::vector<GncEvent> FlightSoftware::take_events() {
  std::vector<GncEvent> out;
  out.swap(events_);
  return out;
}

void FlightSoftware::event(const std::string& text) {
  events_.push_back({telemetry_.tick, text});
}

void FlightSoftware::enter(Phase p, double t, const std::string& why) {
  event(std::string("phase ") + phase_name(telemetry_.phase) + " -> " + phase_name(p) + ": " + why);
  telemetry_.phase = p;
  phase_start_s_ = t;
  const double period = 2.0 * kPi / w_;
  if (p == Phase::kOrbitRaising) {
    transfer_end_s_ = t + params_.plan.transfer_orbits * period;
    transfer_target_ = stack(params_.plan.s2_H_m, Vec3::Zero());
  } else if (p == Phase::kRadialTransfer) {
    transfer_end_s_ = t + params_.plan.transfer_orbits * period;
    transfer_target_ = stack(params_.plan.s3_H_m, Vec3::Zero());
  }
}

Vec3 FlightSoftware::docking_point_H() const {
  // Where the chaser's centre of mass is when the ports touch, with the body
  // held on the Hill frame.
  const VehicleModel& v = params_.vehicle;
  return v.target_port_H_m - (v.chaser_port_BG_m - v.com_BG_m);
}

void FlightSoftware::update_flight_manager(double t, const Vec6& x, const Vec6& x_hill) {
  const MissionPlan& plan = params_.plan;
  const double in_phase = t - phase_start_s_;
  auto held = [&](const Vec3& wp) {
    return (x.head<3>() - wp).norm() < plan.hold_position_tol_m &&
           x.tail<3>().norm() < plan.hold_speed_tol_mps;
  };
  switch (telemetry_.phase) {
    case Phase::kFreeDrift: {
      // Continuous-thrust raise over one orbit travels 3 pi / 2 times the
      // altitude change along V-bar (Eq. 3.9 with Eq. 3.8).
      const double dz = x[2] - plan.s2_H_m.z();
      telemetry_.s1_x_m = plan.s2_H_m.x() - 1.5 * kPi * plan.transfer_orbits * dz;
      if (in_phase >= plan.min_drift_s && x[0] >= telemetry_.s1_x_m) {
        enter(Phase::kOrbitRaising, t, "reached S1");
      }
      break;
    }
    case Phase::kOrbitRaising:
      if (t >= transfer_end_s_) enter(Phase::kStationKeepingS2, t, "transfer time elapsed");
      break;
    case Phase::kStationKeepingS2:
    case Phase::kStationKeepingS3: {
      const bool at_s2 = telemetry_.phase == Phase::kStationKeepingS2;
      const Vec3& wp = at_s2 ? plan.s2_H_m : plan.s3_H_m;
      const Phase next = at_s2 ? Phase::kRadialTransfer : Phase::kFinalApproach;
      if (in_phase >= plan.hold_s && held(wp)) {
        enter(next, t, "held inside tolerances");
      } else if (in_phase >= plan.max_hold_s) {
        enter(next, t, "hold time-out, tolerances not met");
      }
      break;
    }
    case Phase::kRadialTransfer:
      if (t >= transfer_end_s_) enter(Phase::kStationKeepingS3, t, "transfer time elapsed");
      break;
    case Phase::kFinalApproach: {
      const Vec3 dock = docking_point_H();
      const double d = dock.x() - x_hill[0];
      const double lateral = Eigen::Vector2d(x_hill[1] - dock.y(), x_hill[2] - dock.z()).norm();
      const bool inside = inside_approach_cone(d, lateral, plan.approach);
      if (inside != telemetry_.inside_cone) {
        event(inside ? "back inside the approach cone"
                     : "outside the approach cone: V-bar advance held");
      }
      telemetry_.inside_cone = inside;
      break;
    }
    case Phase::kCount:
      break;
  }
}

Vec3 FlightSoftware::guidance_accel(double t, const Vec6& x, const Vec6& x_hill) const {
  const MissionPlan& plan = params_.plan;
  switch (telemetry_.phase) {
    case Phase::kFreeDrift:
      return Vec3::Zero();
    case Phase::kOrbitRaising:
    case Phase::kRadialTransfer: {
      const double t_go = transfer_end_s_ - t;
      if (t_go <= plan.transfer_coast_s) return Vec3::Zero();
      return continuous_lambert_accel(x, transfer_target_, w_, t_go, plan.lambert_segments,
                                      plan.hold_horizon_s);
    }
    case Phase::kStationKeepingS2:
    case Phase::kStationKeepingS3: {
      const Vec3& wp = telemetry_.phase == Phase::kStationKeepingS2 ? plan.s2_H_m : plan.s3_H_m;
      return continuous_lambert_accel(x, stack(wp, Vec3::Zero()), w_, plan.hold_horizon_s);
    }
    case Phase::kFinalApproach:
      return straight_line_accel(x_hill, docking_point_H(), w_, plan.approach);
    case Phase::kCount:
      break;
  }
  return Vec3::Zero();
}

CommandFrame FlightSoftware::step(const SensorFrame& frame) {
  const Ticks tick = frame.tick;
  const double t = frame.time_s;
  telemetry_.tick = tick;
  const VehicleModel& vehicle = params_.vehicle;

  // Navigation: the estimates guidance and control work on.
  Navigation::Inputs nav_in;
  nav_in.force_B_N = last_force_B_;
  nav_in.mass_kg = telemetry_.mass_est_kg;
  nav_in.accel_cmd_H = telemetry_.accel_cmd_H;
  const NavSolution& nav = navigation_.update(frame, nav_in);
  const NavStepReport& report = navigation_.last_report();
  if (report.relative_initialized) event("navigation: relative filter started");
  if (report.relative_reset) event("navigation: relative filter restarted (measurements gated)");
  if (report.source_changed) {
    event(std::string("navigation: relative sensor ") + to_string(nav.relative_source));
  }
  const bool have_nav = nav.valid;
  if (have_nav) {
    w_ = nav.orbit_rate_rad_s;
    x_est_ = nav.x_CT_H;
    q_HB_est_ = nav.q_HB;
    omega_est_ = nav.omega_BN_B;
  }
  telemetry_.nav = nav;
  telemetry_.nav_valid = have_nav;
  telemetry_.r_est_H = x_est_.head<3>();
  telemetry_.v_est_H = x_est_.tail<3>();

  CommandFrame cmd;
  cmd.tick = tick;
  if (!have_nav) return cmd;  // nothing to act on yet

  // Stored wheel momentum in body axes, H = Z h (thesis Eq. 3.66).
  const int n_wheels = wheel_distribution_.count();
  Vec3 wheel_momentum_B = Vec3::Zero();
  double fastest = 0.0;  // largest wheel speed as a fraction of its limit
  for (int i = 0; i < std::min<int>(n_wheels, frame.wheels.count); ++i) {
    wheel_momentum_B += vehicle.wheel_axes_B.col(i) * frame.wheels.momentum_Nms[i];
    fastest =
        std::max(fastest, std::abs(frame.wheels.speed_rad_s[i]) / vehicle.wheel_max_speed_rad_s);
  }

  // Guidance, allocation and PWM at the start of each modulation cycle.
  if (tick % pwm_period_ticks_ == 0) {
    // Transfers and holds are guided in curvilinear coordinates (where the
    // CW model holds over tens of km); the final approach in the Hill frame.
    const bool curved = params_.guidance_frame == GuidanceFrame::kCurvilinear;
    const double radius = std::cbrt(params_.mu_m3_s2 / (w_ * w_));
    const Vec6 x_guidance = curved ? curvilinear_from_rectilinear(x_est_, radius) : x_est_;
    update_flight_manager(t, x_guidance, x_est_);
    const Vec3 a = guidance_accel(t, x_guidance, x_est_);
    telemetry_.accel_cmd_H = (curved && telemetry_.phase != Phase::kFinalApproach)
                                 ? hill_accel_from_curvilinear(a, x_est_, radius)
                                 : a;
    const Vec3 force_H = telemetry_.mass_est_kg * telemetry_.accel_cmd_H;
    telemetry_.force_cmd_B = q_HB_est_.conjugate() * force_H;

    // Wheel unloading with hysteresis on the fastest wheel: thruster couples
    // against the stored momentum, so that holding the attitude spins the
    // wheels down (the wheels take the difference, below).
    const bool was_unloading = unloading_;
    if (fastest > params_.desaturation.start_fraction) unloading_ = true;
    if (fastest < params_.desaturation.stop_fraction) unloading_ = false;
    Vec3 unload_torque_B = Vec3::Zero();
    if (unloading_) {
      const double h_scale = wheel_momentum_B.cwiseAbs().maxCoeff();
      for (int axis = 0; axis < 3; ++axis) {
        // Unload each body axis that holds a significant share of the momentum.
        if (std::abs(wheel_momentum_B[axis]) < 0.1 * h_scale) continue;
        const int sign = wheel_momentum_B[axis] > 0 ? -1 : 1;
        const ThrusterPair& pair = allocator_.torque_pair(axis, sign);
        unload_torque_B[axis] = sign * pair.magnitude * params_.desaturation.duty;
      }
    }
    if (unloading_ != was_unloading) {
      event(unloading_ ? "wheel desaturation started" : "wheel desaturation ended");
    }
    telemetry_.desaturating = unloading_;

    std::array<double, kThrusterCount> on =
        allocator_.on_times(telemetry_.force_cmd_B, unload_torque_B, params_.pwm.period_s,
                            params_.desaturation.translate_while_unloading);
    for (double& t_on : on) t_on = pwm_on_time(t_on, params_.pwm.period_s, params_.pwm);
    pwm_.start_cycle(tick, on);
  }

  // Attitude control at its own rate; wheels take the torque demand.
  if (tick % control_period_ticks_ == 0) {
    // Attitude reference: the Hill frame, or the target's axes measured by
    // the camera (low-passed) in the final approach.
    const AttitudeReferenceParams& ref = params_.attitude_reference;
    if (ref.camera_alignment && telemetry_.phase == Phase::kFinalApproach &&
        nav.camera_attitude_valid && x_est_.head<3>().norm() < ref.max_range_m) {
      const Vec3 measured = rotation_vector(q_HB_est_ * nav.q_BT);  // q_HT
      const double gain = telemetry_.aligned_on_target
                              ? std::min(1.0, params_.control_period_s / ref.time_constant_s)
                              : 1.0;  // the first measurement starts the filter
      reference_rotation_H_ += gain * (measured - reference_rotation_H_);
      if (!telemetry_.aligned_on_target) event("attitude reference: target axes from the camera");
      telemetry_.aligned_on_target = true;
    }
    telemetry_.q_HR = quat_from_rotation_vector(reference_rotation_H_);
    const Quat q_RB = telemetry_.q_HR.conjugate() * q_HB_est_;
    attitude_.integrate(q_RB, params_.control_period_s);
    telemetry_.torque_cmd_B = attitude_.torque(q_RB, omega_est_, wheel_momentum_B);
    // The mean torque the thrusters make this cycle is known from the
    // on-times; the wheels make the rest (Eq. 3.40: the body feels -tau).
    Vec3 thruster_torque_B = Vec3::Zero();
    const auto& steps = pwm_.on_steps();
    for (int i = 0; i < kThrusterCount; ++i) {
      const Vec3 f = vehicle.thrusters.direction_B[i] * vehicle.thrusters.thrust_N;
      thruster_torque_B += (vehicle.thrusters.position_BG_m[i] - vehicle.com_BG_m).cross(f) *
                           (static_cast<double>(steps[i]) / static_cast<double>(pwm_period_ticks_));
    }
    // Wheels make the rest: motor torques tau with -Z tau = demand (Eq. 3.40,
    // 3.65), minimum-norm over the wheels, each clipped to its limit.
    const Eigen::VectorXd tau =
        wheel_distribution_.wheel_torques_Nm(telemetry_.torque_cmd_B - thruster_torque_B);
    for (int i = 0; i < n_wheels; ++i) {
      wheel_cmd_[i] = std::clamp(tau[i], -vehicle.wheel_max_torque_Nm, vehicle.wheel_max_torque_Nm);
    }
  }
  cmd.wheel_count = static_cast<std::uint8_t>(n_wheels);
  cmd.wheel_torque_Nm = wheel_cmd_;
  cmd.valve_open = pwm_.valves(tick);

  // The flight software keeps its own mass estimate from the valve times.
  double flow = 0.0;
  last_force_B_.setZero();
  for (int i = 0; i < kThrusterCount; ++i) {
    if (!cmd.valve_open[i]) continue;
    flow += vehicle.thrusters.thrust_N / (vehicle.isp_s * kStandardGravity);
    last_force_B_ += vehicle.thrusters.direction_B[i] * vehicle.thrusters.thrust_N;
  }
  telemetry_.mass_est_kg -= flow * params_.step_s;
  return cmd;
}

}  // namespace rvd

#include "gnc/flight_software.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/cw.h"
#include "common/error.h"
#include "common/rotation.h"
#include "gnc/guidance/curvilinear.h"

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

}  // namespace

FlightSoftware::FlightSoftware(const GncParams& params)
    : params_(params),
      attitude_(params.attitude),
      allocator_(params.vehicle.thrusters, params.vehicle.com_BG_m),
      pwm_(params.pwm),
      pwm_period_ticks_(ticks_of(params.pwm.period_s, params.step_s, "pwm.period_s")),
      control_period_ticks_(ticks_of(params.control_period_s, params.step_s, "control period")),
      manager_(params.plan, law_setup(), params.pwm.period_s),
      navigation_(params.navigation),
      wheel_distribution_(params.vehicle.wheel_axes_B) {
  if (wheel_distribution_.count() > kMaxWheels) {
    throw RuntimeError("gnc: more reaction wheels than the link carries");
  }
  telemetry_.mass_est_kg = params.vehicle.initial_mass_kg;
  if (params.plan.phases.empty()) throw RuntimeError("gnc: the mission plan has no phases");
  if (static_cast<int>(params.plan.phases.size()) > kMaxPlanPhases) {
    throw RuntimeError("gnc: the mission plan has more than " + std::to_string(kMaxPlanPhases) +
                       " phases");
  }
  telemetry_.phase = 0;
  for (const PlanPhase& ph : params.plan.phases) plan_points_sensors_ |= ph.point_sensors;
}

std::vector<GncEvent> FlightSoftware::take_events() {
  return events_.take();
}

LawSetup FlightSoftware::law_setup() const {
  LawSetup s;
  s.laws = params_.plan.laws;
  s.docking_point_H = docking_point_H();
  s.pwm_period_s = params_.pwm.period_s;
  s.gravity = params_.navigation.filter.orbit.gravity;
  s.frame = params_.guidance_frame;
  s.mu_m3_s2 = params_.mu_m3_s2;
  return s;
}

Vec3 FlightSoftware::docking_point_H() const {
  // Where the chaser's centre of mass is when the ports touch, with the body
  // held on the Hill frame.
  const VehicleModel& v = params_.vehicle;
  return v.target_port_H_m - (v.chaser_port_BG_m - v.com_BG_m);
}

double FlightSoftware::pair_accel() const {
  // One thruster pair per axis: what each impulse is flown with.
  return 2.0 * params_.vehicle.thrusters.thrust_N / telemetry_.mass_est_kg;
}

void FlightSoftware::update_pointing_reference(const NavSolution& nav) {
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
  const RangeBearingSensorModel& lidar = params_.navigation.filter.lidar;
  const AttitudeReferenceParams& ref = params_.attitude_reference;
  Quat desired = Quat::Identity();
  const bool pointing = current().point_sensors;
  point_rate_.setZero();
  if (pointing && !nav.valid) return;  // no line of sight to point at: hold the reference
  if (pointing) {
    const Vec3 boresight_B = lidar.q_SB.conjugate() * Vec3::UnitX();
    const Vec3 lever_H = q_HB_est_ * (lidar.position_BG_m - params_.vehicle.com_BG_m);
    const Vec3 los_H = -x_est_.head<3>() - lever_H;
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
  const double dt = params_.control_period_s;
  const double move = std::min(angle * std::min(1.0, dt / ref.pointing_time_constant_s),
                               ref.pointing_max_rate_deg_s * kDegToRad * dt);
  q_H_point_ = (q_H_point_ * quat_from_rotation_vector(phi * (move / angle))).normalized();
  // The step is a rotation in the reference's own axes: its rate, fed
  // forward to the attitude law.
  point_rate_ = phi * (move / angle) / dt;
}

CommandFrame FlightSoftware::step(const SensorFrame& frame) {
  const Ticks tick = frame.tick;
  const double t = frame.time_s;
  telemetry_.tick = tick;
  events_.set_tick(tick);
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
    ManagerInput in;
    in.t = t;
    in.x = x_guidance;
    in.x_hill = x_est_;
    in.w = w_;
    in.pair_accel = pair_accel();
    in.nav = &telemetry_.nav;
    manager_.update(in, events_);
    telemetry_.phase = manager_.phase();
    telemetry_.s1_x_m = manager_.s1_x_m();
    telemetry_.inside_cone = manager_.inside_cone();
    const Vec3 a = manager_.guidance_accel(in);
    const bool in_hill = current().maneuver == Maneuver::kStraightLine;
    telemetry_.accel_cmd_H =
        (curved && !in_hill) ? hill_accel_from_curvilinear(a, x_est_, radius) : a;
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
    if (ref.camera_alignment && telemetry_.phase == params_.plan.docking_phase() &&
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
    Vec3 reference_rate_R = Vec3::Zero();
    if (plan_points_sensors_) {
      update_pointing_reference(nav);
      reference_rate_R = telemetry_.q_HR.conjugate() * point_rate_;
      telemetry_.q_HR = (q_H_point_ * telemetry_.q_HR).normalized();
    }
    const Quat q_RB = telemetry_.q_HR.conjugate() * q_HB_est_;
    attitude_.integrate(q_RB, params_.control_period_s);
    telemetry_.torque_cmd_B =
        attitude_.torque(q_RB, omega_est_, wheel_momentum_B, q_RB.conjugate() * reference_rate_R);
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

#include "gnc/flight_software.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/cw.h"
#include "common/error.h"
#include "common/rotation.h"
#include "gnc/guidance/coast_prediction.h"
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

Vec6 stack(const Vec3& r, const Vec3& v) {
  Vec6 x;
  x << r, v;
  return x;
}

}  // namespace

const char* maneuver_name(Maneuver m) {
  switch (m) {
    case Maneuver::kFreeDrift:
      return "free_drift";
    case Maneuver::kTangentialTransfer:
      return "tangential_transfer";
    case Maneuver::kRadialTransfer:
      return "radial_transfer";
    case Maneuver::kHohmann:
      return "hohmann";
    case Maneuver::kRadialBoost:
      return "radial_boost";
    case Maneuver::kFlyAround:
      return "fly_around";
    case Maneuver::kCwTransfer:
      return "cw_transfer";
    case Maneuver::kStraightLine:
      return "straight_line";
    case Maneuver::kHold:
      return "hold";
  }
  return "unknown";
}

const char* guidance_law_name(GuidanceLaw law) {
  switch (law) {
    case GuidanceLaw::kNone:
      return "none";
    case GuidanceLaw::kContinuousLambert:
      return "continuous_lambert";
    case GuidanceLaw::kModifiedZemZev:
      return "modified_zemzev";
    case GuidanceLaw::kLqr:
      return "lqr";
    case GuidanceLaw::kRelativeLambert:
      return "relative_lambert";
    case GuidanceLaw::kStraightLine:
      return "straight_line";
    case GuidanceLaw::kZemZev:
      return "zemzev";
    case GuidanceLaw::kApn:
      return "apn";
    case GuidanceLaw::kGlideslope:
      return "glideslope";
  }
  return "unknown";
}

int MissionPlan::docking_phase() const {
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].maneuver == Maneuver::kStraightLine && phases[i].docking) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::vector<std::string> MissionPlan::phase_names() const {
  std::vector<std::string> names;
  for (const PlanPhase& p : phases) names.push_back(p.name);
  return names;
}

bool vbar_travel(const PlanPhase& next, double dz, double* travel_m) {
  switch (next.maneuver) {
    case Maneuver::kTangentialTransfer:
      // Constant V-bar thrust over N orbits from a drift orbit to rest
      // (Eq. 3.8): 3 pi / 2 N dz along V-bar (Eq. 3.9 with the drift).
      *travel_m = 1.5 * kPi * next.duration_orbits * dz;
      return true;
    case Maneuver::kHohmann:
      // Half an orbit on the transfer ellipse (Eq. 3.6-3.7): 3 pi / 4 dz.
      *travel_m = 0.75 * kPi * dz;
      return true;
    default:
      return false;
  }
}

ReferenceLeg reference_for(const PlanPhase& ph, const Vec6& x, double w) {
  ReferenceLeg leg;
  const Vec6 target = stack(ph.target_H_m, Vec3::Zero());
  if (ph.maneuver == Maneuver::kHold) {
    leg.start = target;  // the hold point at rest, no thrust
    return leg;
  }
  const Vec3& r_f = ph.target_H_m;
  switch (ph.maneuver) {
    case Maneuver::kTangentialTransfer: {
      // From the drift orbit at the altitude reached, 3 pi / 2 N dz behind
      // the end point (the waypoint S1 of the thesis' plan).
      const double z0 = x[2];
      leg.start << r_f.x() - 1.5 * kPi * ph.duration_orbits * (z0 - r_f.z()), r_f.y(), z0,
          1.5 * w * z0, 0.0, 0.0;
      break;
    }
    case Maneuver::kRadialTransfer:
      // From rest on the end point's V-bar line, where the chaser is.
      leg.start << x[0], r_f.y(), r_f.z(), 0.0, 0.0, 0.0;
      break;
    default:
      leg.start = x;
      break;
  }
  // Out of plane the reference keeps the chaser's own motion: a constant
  // H-bar thrust over whole orbits moves nothing (the block is singular), so
  // an H-bar offset at the start of a transfer is left to the hold after it.
  leg.start[1] = x[1];
  leg.start[4] = x[4];
  leg.duration_s = ph.duration_orbits * 2.0 * kPi / w;
  // The constant acceleration that takes the start to the end point at rest:
  // exact for the thesis' legs (it is Eq. 3.8 / 3.14 there, see the tests),
  // least squares otherwise (Eq. 2.54).
  leg.gamma = continuous_lambert_accel(leg.start, target, w, leg.duration_s, 1);
  return leg;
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
  if (params.plan.phases.empty()) throw RuntimeError("gnc: the mission plan has no phases");
  if (static_cast<int>(params.plan.phases.size()) > kMaxPlanPhases) {
    throw RuntimeError("gnc: the mission plan has more than " + std::to_string(kMaxPlanPhases) +
                       " phases");
  }
  telemetry_.phase = 0;
  for (const PlanPhase& ph : params.plan.phases) plan_points_sensors_ |= ph.point_sensors;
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
  const MissionPlan& plan = params_.plan;
  event(std::string("phase ") + current().name + " -> " + plan.phases[p].name + ": " + why);
  telemetry_.phase = p;
  phase_start_s_ = t;
  const PlanPhase& ph = current();
  const double period = 2.0 * kPi / w_;
  transfer_end_s_ = t + ph.duration_orbits * period;
  transfer_target_ = stack(ph.target_H_m, Vec3::Zero());
  line_start_H_ = x_est_.head<3>();
  lambert_accel_.setZero();
  if (ph.law == GuidanceLaw::kRelativeLambert && ph.maneuver != Maneuver::kHold) {
    plan_relative_lambert(t);
  }
  // The tracking laws fly about a reference built now (Eq. 2.15-2.20); the
  // LQR gain is solved for the current orbital rate (the thesis' off-line
  // gain, once per leg). The Lambert-type law in pieces keeps its design
  // thrust (Eq. 3.8 / 3.14) from the same reference.
  if (ph.law == GuidanceLaw::kModifiedZemZev || ph.law == GuidanceLaw::kLqr ||
      ph.law == GuidanceLaw::kContinuousLambert) {
    reference_ = reference_for(ph, x_guidance_, w_);
  }
  if (ph.law == GuidanceLaw::kLqr) lqr_.emplace(w_, plan.laws.lqr);
  approach_started_ = false;
  if (ph.docking && ph.law != GuidanceLaw::kStraightLine) start_approach(t, x_est_);
}

void FlightSoftware::start_approach(double t, const Vec6& x_hill) {
  // The final-approach laws plan from where the chaser is: at the start of
  // the docking leg, and again when it comes back inside the approach cone
  // (outside it the straight-line law holds the advance and brings it back).
  const PlanLawParams& laws = params_.plan.laws;
  const PlanPhase& ph = current();
  const Vec3 dock = docking_point_H();
  approach_started_ = true;
  approach_start_s_ = t;
  hop_target_ = zem_zev_hop_target(x_hill, dock, laws.zemzev_approach.hop_s, ph.approach);
  hop_end_s_ = t + laws.zemzev_approach.hop_s;
  if (ph.law == GuidanceLaw::kGlideslope) {
    glideslope_ = plan_glideslope(x_hill.head<3>(), dock, laws.glideslope.initial_speed_mps,
                                  laws.glideslope.final_speed_mps, laws.glideslope.segments);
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
  const PlanPhase& ph = current();
  const int next = telemetry_.phase + 1;
  const bool has_next = next < static_cast<int>(plan.phases.size());
  const double in_phase = t - phase_start_s_;
  auto inside = [&](const Vec6& s) {
    return (s.head<3>() - ph.target_H_m).norm() < ph.position_tol_m &&
           s.tail<3>().norm() < ph.speed_tol_mps;
  };
  switch (ph.maneuver) {
    case Maneuver::kFreeDrift: {
      if (!has_next) break;
      // S1 is where the next transfer must start, recomputed every cycle
      // from the current altitude (thesis §2.2.3).
      const PlanPhase& to = plan.phases[next];
      double travel = 0.0;
      if (vbar_travel(to, x[2] - to.target_H_m.z(), &travel)) {
        telemetry_.s1_x_m = to.target_H_m.x() - travel;
        if (to.law == GuidanceLaw::kRelativeLambert) {
          // The finite departure arc is centred on the impulse point: start
          // it half its length early, that much drift (1.5 w z per second)
          // before S1. Its length: the impulse w dz / 4 of Eq. 3.6 at the
          // planned acceleration (on this leg the solved arc has that length
          // in the CW model; the re-solved arcs absorb any difference).
          const double a = plan.laws.relative_lambert.plan_accel_fraction * pair_accel();
          const double tau1 = 0.25 * w_ * std::abs(x[2] - to.target_H_m.z()) / a;
          telemetry_.s1_x_m -= 1.5 * w_ * x[2] * 0.5 * tau1;
        }
        if (in_phase >= ph.min_duration_s && x[0] >= telemetry_.s1_x_m) {
          enter(next, t, "reached S1");
        }
      } else if (in_phase >= ph.min_duration_s) {
        enter(next, t, "drift time elapsed");
      }
      break;
    }
    case Maneuver::kTangentialTransfer:
    case Maneuver::kRadialTransfer:
    case Maneuver::kHohmann:
    case Maneuver::kRadialBoost:
    case Maneuver::kFlyAround:
    case Maneuver::kCwTransfer: {
      // The relative Lambert law's finite burns, re-solved every period.
      if (ph.law == GuidanceLaw::kRelativeLambert) update_relative_lambert(t, x);
      if (!has_next || t < transfer_end_s_) break;
      if (ph.law != GuidanceLaw::kRelativeLambert) {
        enter(next, t, "transfer time elapsed");
      } else if (x.tail<3>().cwiseAbs().maxCoeff() < pair_accel() * params_.pwm.period_s) {
        // The arrival impulse is flown to rest (within one period's thrust).
        enter(next, t, "arrival impulse flown");
      } else if (t >= transfer_end_s_ + 0.25 * 2.0 * kPi / w_) {
        enter(next, t, "arrival impulse time-out, not at rest");
      }
      break;
    }
    case Maneuver::kHold:
      if (!has_next) break;
      if (in_phase >= ph.hold_min_s && inside(x)) {
        enter(next, t, "held inside tolerances");
      } else if (in_phase >= ph.hold_max_s) {
        enter(next, t, "hold time-out, tolerances not met");
      }
      break;
    case Maneuver::kStraightLine: {
      if (!ph.docking) {
        if (has_next && inside(x_hill)) enter(next, t, "end of the line reached");
        break;
      }
      const Vec3 dock = docking_point_H();
      const double d = dock.x() - x_hill[0];
      const double lateral = Eigen::Vector2d(x_hill[1] - dock.y(), x_hill[2] - dock.z()).norm();
      const bool in_cone = inside_approach_cone(d, lateral, ph.approach);
      if (in_cone != telemetry_.inside_cone) {
        event(in_cone ? "back inside the approach cone"
                      : "outside the approach cone: V-bar advance held");
      }
      if (ph.law != GuidanceLaw::kStraightLine) {
        if (!approach_started_ || (in_cone && !telemetry_.inside_cone)) start_approach(t, x_hill);
        // ZEM/ZEV: the next hop once this one's time is up.
        const double hop_s = plan.laws.zemzev_approach.hop_s;
        if (ph.law == GuidanceLaw::kZemZev && t >= hop_end_s_ - 1e-9) {
          hop_target_ = zem_zev_hop_target(x_hill, dock, hop_s, ph.approach);
          hop_end_s_ = t + hop_s;
        }
      }
      telemetry_.inside_cone = in_cone;
      break;
    }
  }
}

double FlightSoftware::pair_accel() const {
  // One thruster pair per axis: what each impulse is flown with.
  return 2.0 * params_.vehicle.thrusters.thrust_N / telemetry_.mass_est_kg;
}

void FlightSoftware::plan_relative_lambert(double t) {
  // The two impulses of Eq. 2.32-2.40 need 1000-1600 s each with one
  // thruster pair (0.7-0.8 m/s at 6.7e-4 m/s^2), a third to a half of the
  // half-orbit transfer: flown as stretched impulses the transfer misses by
  // kilometres. They are planned instead as two constant-thrust arcs centred
  // on the impulse times, at a fraction of the pair's thrust
  // (finite_burn_lambert); the leg lasts the impulse separation plus half of
  // each arc. In plane only: H-bar is held apart (guidance_accel).
  const RelativeLambertGuidanceParams& p = params_.plan.laws.relative_lambert;
  const PlanPhase& ph = current();
  Vec6 in_plane = x_guidance_;
  in_plane[1] = 0.0;
  in_plane[4] = 0.0;
  Vec3 r_f = ph.target_H_m;
  r_f.y() = 0.0;
  const double separation = ph.duration_orbits * 2.0 * kPi / w_;
  lambert_plan_ = finite_burn_lambert(in_plane, r_f, w_, separation,
                                      p.plan_accel_fraction * pair_accel(), p.lambert);
  lambert_stage_ = 0;
  transfer_end_s_ = t + lambert_plan_.duration_s;
  const double tau2 = lambert_plan_.arrival.end_s - lambert_plan_.arrival.start_s;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "relative Lambert: finite burns of %.0f s and %.0f s, transfer %.0f s",
                lambert_plan_.departure.end_s, tau2, lambert_plan_.duration_s);
  event(buf);
}

void FlightSoftware::update_relative_lambert(double t, const Vec6& x) {
  // Re-solved every period from the current estimate (in plane) with the
  // time left (finite_burn_lambert_accel); the flight manager ends the leg
  // once the arrival velocity is reached after the transfer time.
  const RelativeLambertGuidanceParams& p = params_.plan.laws.relative_lambert;
  const double t_leg = t - phase_start_s_;
  const int stage = t_leg < lambert_plan_.departure.end_s   ? 0
                    : t_leg < lambert_plan_.arrival.start_s ? 1
                                                            : 2;
  if (stage != lambert_stage_) {
    event(stage == 1 ? "relative Lambert: departure burn ended, coasting"
                     : "relative Lambert: arrival burn started");
    lambert_stage_ = stage;
  }
  Vec6 in_plane = x;
  in_plane[1] = 0.0;  // H-bar: see guidance_accel
  in_plane[4] = 0.0;
  Vec3 r_f = current().target_H_m;
  r_f.y() = 0.0;
  lambert_accel_ =
      finite_burn_lambert_accel(in_plane, r_f, w_, lambert_plan_, t_leg, pair_accel(), p);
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

Vec6 FlightSoftware::orbit_coast_end(double t, double t_go, const Vec6& x_hill) const {
  const NavSolution& nav = telemetry_.nav;
  const EarthGravity& gravity = params_.navigation.filter.orbit.gravity;
  // The target's estimate is that of the last frame rebuild (at most one
  // filter period old): brought to now, then both coast to the leg's end.
  const Vec6 rv_T = coast_inertial(nav.rv_TN_N, t - nav.target_time_s, gravity, kCoastStepS);
  const Vec6 end_H = predict_coast_relative(rv_T, x_hill, t_go, gravity, kCoastStepS);
  if (params_.guidance_frame != GuidanceFrame::kCurvilinear) return end_H;
  // The same radius as the state's own conversion: target, state and coast
  // in one set of coordinates.
  return curvilinear_from_rectilinear(end_H, std::cbrt(params_.mu_m3_s2 / (w_ * w_)));
}

Vec3 FlightSoftware::guidance_accel(double t, const Vec6& x, const Vec6& x_hill) const {
  const MissionPlan& plan = params_.plan;
  const PlanLawParams& laws = plan.laws;
  const PlanPhase& ph = current();
  const double t_leg = t - phase_start_s_;
  if (ph.maneuver == Maneuver::kStraightLine) {
    if (!ph.docking) {
      return straight_line_to_point_accel(x_hill, line_start_H_, ph.target_H_m, w_, ph.approach);
    }
    const Vec3 dock = docking_point_H();
    // Outside the approach cone every final-approach law hands over to the
    // straight-line law, which holds the V-bar advance and drives the chaser
    // back onto the axis (the cone rule of §3.1.2).
    if (ph.law == GuidanceLaw::kStraightLine || !telemetry_.inside_cone) {
      return straight_line_accel(x_hill, dock, w_, ph.approach);
    }
    switch (ph.law) {
      case GuidanceLaw::kZemZev: {
        ZemZevParams zp;
        zp.min_t_go_s = laws.zemzev_approach.min_t_go_s;
        return zem_zev_accel(x_hill, hop_target_, w_, hop_end_s_ - t, zp);
      }
      case GuidanceLaw::kApn:
        return apn_approach_accel(x_hill, dock, w_, laws.apn, ph.approach);
      case GuidanceLaw::kGlideslope:
        return glideslope_approach_accel(glideslope_, x_hill, w_, t - approach_start_s_,
                                         params_.pwm.period_s, laws.glideslope.min_t_go_s);
      default:
        return Vec3::Zero();
    }
  }
  const bool hold = ph.maneuver == Maneuver::kHold;
  switch (ph.law) {
    case GuidanceLaw::kNone:
    case GuidanceLaw::kStraightLine:
    case GuidanceLaw::kZemZev:
    case GuidanceLaw::kApn:
    case GuidanceLaw::kGlideslope:
      return Vec3::Zero();
    case GuidanceLaw::kContinuousLambert: {
      if (hold) return continuous_lambert_accel(x, transfer_target_, w_, laws.hold_horizon_s);
      const double t_go = transfer_end_s_ - t;
      if (t_go <= ph.coast_s) return Vec3::Zero();
      const int segments = ph.lambert_segments > 0 ? ph.lambert_segments : laws.lambert_segments;
      const NavSolution& nav = telemetry_.nav;
      if (laws.coast_prediction == CoastPrediction::kOrbit && nav.target_inertial_valid) {
        return continuous_lambert_accel_from_coast(x, orbit_coast_end(t, t_go, x_hill),
                                                   transfer_target_, w_, t_go, segments,
                                                   laws.hold_horizon_s, reference_.gamma);
      }
      return continuous_lambert_accel(x, transfer_target_, w_, t_go, segments, laws.hold_horizon_s,
                                      reference_.gamma);
    }
    case GuidanceLaw::kModifiedZemZev:
      return modified_zem_zev_accel(x, reference_, w_, t_leg, laws.zemzev);
    case GuidanceLaw::kLqr:
      return lqr_->accel(x, reference_, t_leg);
    case GuidanceLaw::kRelativeLambert: {
      // In plane: the two-impulse CW transfer re-solved every period
      // (Eq. 2.32-2.40). H-bar is held by the Lambert-type law over the hold
      // horizon instead: at half an orbit the out-of-plane block is singular
      // (y(T/2) = -y0 whatever y'0), so a navigation error in y could not be
      // corrected by the departure impulse.
      // This cycle's impulse (update_relative_lambert), flown over one period.
      Vec3 a = lambert_accel_;
      a.y() = continuous_lambert_accel(x, transfer_target_, w_, laws.hold_horizon_s).y();
      return a;
    }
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
    x_guidance_ = x_guidance;
    update_flight_manager(t, x_guidance, x_est_);
    const Vec3 a = guidance_accel(t, x_guidance, x_est_);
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

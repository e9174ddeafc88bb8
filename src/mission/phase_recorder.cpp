#include "mission/phase_recorder.h"

#include <algorithm>
#include <cmath>

#include "common/rotation.h"
#include "mission/run_end.h"

namespace rvd {
namespace {

// The navigation error of one step: estimate minus truth.
struct NavError {
  Vec3 dr_H = Vec3::Zero();
  Vec3 dv_H = Vec3::Zero();
  double attitude_deg = 0.0;
};
NavError nav_error(const NavSolution& nav, const TruthState& t) {
  NavError e;
  e.dr_H = nav.x_CT_H.head<3>() - t.r_CT_H;
  e.dv_H = nav.x_CT_H.tail<3>() - t.v_CT_H;
  e.attitude_deg = rotation_angle(t.q_HB.conjugate() * nav.q_HB) * kRadToDeg;
  return e;
}

}  // namespace

void NavErrorStats::add(double dr, double dv, double da) {
  ++samples;
  position_rms_m += dr * dr;
  velocity_rms_mps += dv * dv;
  attitude_rms_deg += da * da;
  position_max_m = std::max(position_max_m, dr);
  velocity_max_mps = std::max(velocity_max_mps, dv);
  attitude_max_deg = std::max(attitude_max_deg, da);
}

void NavErrorStats::finish() {
  if (samples == 0) return;
  const double n = static_cast<double>(samples);
  position_rms_m = std::sqrt(position_rms_m / n);
  velocity_rms_mps = std::sqrt(velocity_rms_mps / n);
  attitude_rms_deg = std::sqrt(attitude_rms_deg / n);
}

PhaseRecorder::PhaseRecorder(const Scenario& s, const RunOptions& options, const World& world,
                             RunResult& result)
    : s_(s),
      world_(world),
      result_(result),
      dt_(s.world.step_s),
      trajectory_every_(options.trajectory_period_s > 0.0
                            ? std::max<Ticks>(1, static_cast<Ticks>(std::llround(
                                                     options.trajectory_period_s / dt_)))
                            : 0),
      phase_names_(s.gnc.plan.phase_names()),
      before_docking_(s.gnc.plan.docking_phase() - 1),
      phase_start_mass_(s.world.chaser.mass_kg) {
  current_.name = phase_names_.at(0);
}

void PhaseRecorder::start(const World&) {
  result_.end_reason = "timeout";
  result_.waypoints_H_m.emplace_back("S0", s_.world.r0_CT_H_m);
}

void PhaseRecorder::sample(const TruthState& t) {
  result_.trajectory.push_back({t.time_s, t.r_CT_H, t.v_CT_H, s_.world.chaser.mass_kg - t.mass_kg});
}

void PhaseRecorder::step(const StepRecord& r) {
  RunResult& result = result_;
  result.max_wheel_momentum_Nms = std::max(
      result.max_wheel_momentum_Nms, r.world.truth().wheel_momentum_Nms.cwiseAbs().maxCoeff());
  const TruthState& truth_k = r.truth;
  const GncTelemetry& g = r.answer.telemetry;
  if (g.nav.valid) {
    // The estimate of this step against the truth it was made for.
    const NavError e = nav_error(g.nav, truth_k);
    current_.nav.add(e.dr_H.norm(), e.dv_H.norm(), e.attitude_deg);
    if (g.phase != phase_ && phase_ == before_docking_) {
      result.nav_at_s3.add(e.dr_H.norm(), e.dv_H.norm(), e.attitude_deg);
    }
    if (r.end && r.end->contact.happened) {
      result.nav_at_contact.add(e.dr_H.norm(), e.dv_H.norm(), e.attitude_deg);
      result.nav_position_error_at_contact_H_m = e.dr_H;
    }
  }
  if (g.phase != phase_) {
    current_.end_s = r.frame.time_s;
    current_.propellant_kg = phase_start_mass_ - truth_k.mass_kg;
    current_.end_r_CT_H_m = truth_k.r_CT_H;
    current_.end_v_CT_H_mps = truth_k.v_CT_H;
    result.phases.push_back(current_);
    phase_ = g.phase;
    // S1: where the first leg after an initial free drift began.
    if (phase_ == 1 && s_.gnc.plan.phases[0].maneuver == Maneuver::kFreeDrift) {
      result.waypoints_H_m.emplace_back("S1", truth_k.r_CT_H);
    }
    current_ = PhaseRecord{};
    current_.name = phase_names_.at(static_cast<std::size_t>(phase_));
    current_.start_s = r.frame.time_s;
    phase_start_mass_ = truth_k.mass_kg;
  }
  if (trajectory_every_ > 0 && r.k % trajectory_every_ == 0) sample(truth_k);

  // Delta-V: propellant-equivalent (each thruster's |F_i| / m, what the
  // ideal plan of thesis §3.1.1 counts axis by axis) and net (|sum F| / m).
  const double m = truth_k.mass_kg;
  const double dv = r.effort.rcs.thrust_sum_N / m * dt_;
  const double dv_net = r.effort.rcs.force_B.norm() / m * dt_;
  current_.delta_v_mps += dv;
  current_.delta_v_net_mps += dv_net;
  result.delta_v_mps += dv;
  result.delta_v_net_mps += dv_net;
}

void PhaseRecorder::close_flight() {
  if (flight_closed_) return;
  flight_closed_ = true;
  const TruthState& t_end = world_.truth();
  current_.end_s = t_end.time_s;
  current_.propellant_kg = phase_start_mass_ - t_end.mass_kg;
  current_.end_r_CT_H_m = t_end.r_CT_H;
  current_.end_v_CT_H_mps = t_end.v_CT_H;
  result_.phases.push_back(current_);
  for (PhaseRecord& p : result_.phases) p.nav.finish();
  result_.nav_at_s3.finish();
  result_.nav_at_contact.finish();
  result_.sim_time_s = t_end.time_s;
  result_.steps = t_end.tick;
  result_.propellant_kg = world_.propellant_used_kg();
}

void PhaseRecorder::finish(const World& world, const RunResult&) {
  close_flight();
  if (trajectory_every_ > 0) sample(world.truth());
}

void PhaseRecorder::close() {
  // The plan's named waypoints; the docking line's is the target port.
  for (const PlanPhase& p : s_.gnc.plan.phases) {
    if (p.waypoint.empty()) continue;
    result_.waypoints_H_m.emplace_back(p.waypoint,
                                       p.docking ? s_.world.ports.target_port_T_m : p.target_H_m);
  }
}

void PhaseRecorder::abandon(const RunResult&, const std::exception_ptr&) noexcept {
  try {
    close_flight();
  } catch (...) {
    // Out of memory: the result stays as it was.
  }
}

}  // namespace rvd

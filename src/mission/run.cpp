#include "mission/run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/error.h"
#include "common/interrupt.h"
#include "common/line_file.h"
#include "common/rotation.h"
#include "gnc/flight_software.h"
#include "link/status.h"
#include "mission/csv_writer.h"
#include "mission/gnc_endpoint.h"
#include "mission/run_folder.h"
#include "sim/world.h"

namespace rvd {
namespace {

// Attitude of the body relative to the Hill frame as a 3-2-1 rotation
// (roll, pitch, yaw) in degrees, for plots and logs.
Vec3 euler321_deg(const Quat& q_HB) {
  return euler321_from_dcm(q_HB.toRotationMatrix().transpose()) * kRadToDeg;
}

std::vector<std::string> envelope_violations(const PortRelative& c, const DockingEnvelope& e) {
  std::vector<std::string> v;
  auto check = [&](bool ok, const char* what) {
    if (!ok) v.emplace_back(what);
  };
  check(c.lateral_m <= e.max_lateral_misalignment_m, "lateral_misalignment");
  check(c.lateral_speed_mps <= e.max_lateral_speed_mps, "lateral_speed");
  check(c.closing_speed_mps >= e.min_closing_speed_mps, "closing_speed_low");
  check(c.closing_speed_mps <= e.max_closing_speed_mps, "closing_speed_high");
  check(c.angular_misalignment_deg <= e.max_angular_misalignment_deg, "angular_misalignment");
  check(c.angular_rate_deg_s <= e.max_angular_rate_deg_s, "angular_rate");
  return v;
}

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

// Tells the flight software when the run loop leaves on an exception, so
// that it stops too instead of waiting for a step that never comes.
class AbortOnUnwind {
 public:
  AbortOnUnwind(GncEndpoint& gnc, const World& world) : gnc_(gnc), world_(world) {}
  ~AbortOnUnwind() { fire(); }
  // Now, on an error path: the peer stops (and closes its logs) before the
  // summary is written.
  void fire() noexcept {
    if (armed_) gnc_.abort(world_.truth().tick);
    armed_ = false;
  }
  void disarm() { armed_ = false; }

 private:
  GncEndpoint& gnc_;
  const World& world_;
  bool armed_ = true;
};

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

namespace {

// How a run that did not complete ended, from the exception that ended it.
struct AbnormalEnd {
  enum class Kind { kInterrupted, kIo, kConfig, kOther };
  Kind kind = Kind::kOther;
  std::string end_reason;  // "interrupted", "io_error", "error"
  std::string message;     // the summary's "error"
  int signal = 0;
};

AbnormalEnd abnormal_end(const std::exception_ptr& error, double t_s) {
  AbnormalEnd a;
  try {
    std::rethrow_exception(error);
  } catch (const Interrupted& e) {
    char t[64];
    std::snprintf(t, sizeof t, "%.2f", t_s);
    a = {AbnormalEnd::Kind::kInterrupted, "interrupted",
         "interrupted by " + signal_name(e.signal()) + " at t = " + t + " s", e.signal()};
  } catch (const IoError& e) {
    a = {AbnormalEnd::Kind::kIo, "io_error", e.what(), 0};
  } catch (const ConfigError& e) {
    a = {AbnormalEnd::Kind::kConfig, "error", e.what(), 0};
  } catch (const std::exception& e) {
    a = {AbnormalEnd::Kind::kOther, "error", e.what(), 0};
  } catch (...) {
    a = {AbnormalEnd::Kind::kOther, "error", "unknown error", 0};
  }
  return a;
}

}  // namespace

void end_run_abnormally(const Scenario& s, const std::string& output_dir, RunResult result,
                        const std::exception_ptr& error) {
  const AbnormalEnd a = abnormal_end(error, result.sim_time_s);
  result.end_reason = a.end_reason;
  result.error = a.message;
  std::string not_written;
  if (!output_dir.empty()) {
    try {
      const std::filesystem::path dir(output_dir);
      std::filesystem::create_directories(dir);
      write_file_atomically(dir / "scenario.yaml", s.resolved_yaml + "\n");
      write_file_atomically(dir / "summary.json", summary_json(s, result));
    } catch (const std::exception& e) {
      // Where the disk is too full even for the summary, the message (one
      // line on stderr) says both.
      not_written = std::string("; no summary.json written: ") + e.what();
    }
  }
  if (a.kind == AbnormalEnd::Kind::kInterrupted) {
    throw Interrupted(a.signal, a.message + not_written);
  }
  if (not_written.empty()) std::rethrow_exception(error);
  switch (a.kind) {
    case AbnormalEnd::Kind::kIo:
      throw IoError(a.message + not_written);
    case AbnormalEnd::Kind::kConfig:
      throw ConfigError(a.message + not_written);
    default:
      throw RuntimeError(a.message + not_written);
  }
}

RunResult run_mission(const Scenario& s, const RunOptions& options) {
  // The folder is prepared before anything opens a file in it (the flight
  // software's log is opened by InProcessGnc's constructor).
  if (!options.output_dir.empty()) prepare_run_folder(options.output_dir);
  std::optional<InProcessGnc> gnc;
  try {
    gnc.emplace(s, options.output_dir);
  } catch (...) {
    end_run_abnormally(s, options.output_dir, RunResult{}, std::current_exception());
  }
  return run_mission(s, options, *gnc);
}

RunResult run_mission(const Scenario& s, const RunOptions& options, GncEndpoint& gnc) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Pipelined (docs/link.md): the frame of step k+1 goes out before the
  // answer of step k arrives, which the actuator delay allows, since step k
  // only uses the command of step k - delay. The world is built with one
  // step less of delay and the loop holds that step itself (`held` below),
  // so every model sees the same inputs in the same order as in lockstep:
  // the same bytes, with the link's round trip overlapped with the work.
  const bool pipelined =
      options.pipeline && gnc.can_pipeline() && s.world.actuator_delay_steps >= 1;
  WorldParams world_params = s.world;
  if (pipelined) --world_params.actuator_delay_steps;
  World world(world_params);
  AbortOnUnwind abort_on_unwind(gnc, world);
  RunResult result;

  const bool write = !options.output_dir.empty();
  CsvWriter truth_csv, sensors_csv;
  const bool log_sensors = s.world.sensors.enabled;
  // events.log: each event is written (one write(2)) as it happens, so the
  // file holds every event up to the moment a run stops, however it stops.
  LineFile events;
  const std::filesystem::path dir(options.output_dir);
  auto log_event = [&](double t, const std::string& text) {
    if (!write) return;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%12.2f ", t);
    events.append(buf);
    events.append(text);
    events.end_line();
    events.flush();
  };

  const double dt = s.world.step_s;
  const Ticks end_tick = static_cast<Ticks>(std::llround(s.run.duration_s / dt));
  const Ticks log_every = static_cast<Ticks>(std::llround(1.0 / (s.run.log_rate_hz * dt)));
  const MissionPlan& plan = s.gnc.plan;
  const std::vector<std::string> phase_names = plan.phase_names();
  auto phase_name = [&](Phase p) { return phase_names.at(static_cast<std::size_t>(p)); };
  // The hold before the docking line (the S3 hold of the thesis' plan).
  const Phase before_docking = plan.docking_phase() - 1;
  Phase phase = 0;
  PhaseRecord current;
  current.name = phase_name(phase);
  const Ticks trajectory_every =
      options.trajectory_period_s > 0.0
          ? std::max<Ticks>(1, static_cast<Ticks>(std::llround(options.trajectory_period_s / dt)))
          : 0;
  auto record_sample = [&](const TruthState& t) {
    result.trajectory.push_back({t.time_s, t.r_CT_H, t.v_CT_H, s.world.chaser.mass_kg - t.mass_kg});
  };
  double phase_start_mass = s.world.chaser.mass_kg;

  // The result at the end of the flight, however it ended: the phase in
  // progress closed at the last state, the statistics finished.
  bool flight_closed = false;
  auto close_flight = [&] {
    if (flight_closed) return;
    flight_closed = true;
    const TruthState& t_end = world.truth();
    current.end_s = t_end.time_s;
    current.propellant_kg = phase_start_mass - t_end.mass_kg;
    current.end_r_CT_H_m = t_end.r_CT_H;
    current.end_v_CT_H_mps = t_end.v_CT_H;
    result.phases.push_back(current);
    for (PhaseRecord& p : result.phases) p.nav.finish();
    result.nav_at_s3.finish();
    result.nav_at_contact.finish();
    result.sim_time_s = t_end.time_s;
    result.steps = t_end.tick;
    result.propellant_kg = world.propellant_used_kg();
  };

  try {
    if (write) {
      std::filesystem::create_directories(dir);
      std::string wheel_columns;
      for (int i = 0; i < world.wheel_count(); ++i) {
        wheel_columns += ",wheel" + std::to_string(i + 1) + "_h_Nms";
      }
      truth_csv.open(dir / "truth.csv",
                     "time_s," + xyz("r_CT_H", "m") + "," + xyz("v_CT_H", "mps") +
                         ",q_HB_w,q_HB_x,q_HB_y,q_HB_z,roll_deg,pitch_deg,yaw_deg," +
                         xyz("omega_BN_B", "rad_s") + "," + xyz("wheel_H_B", "Nms") +
                         wheel_columns + ",mass_kg,propellant_kg," + xyz("force_B", "N") +
                         ",valves_open," + xyz("disturbance_torque_B", "Nm") + ",sunlit," +
                         xyz("r_TN_N", "m") + "," + xyz("v_TN_N", "mps") + "," +
                         xyz("r_CN_N", "m") + "," + xyz("v_CN_N", "mps") +
                         ",target_roll_deg,target_pitch_deg,target_yaw_deg");
      if (log_sensors) {
        sensors_csv.open(
            dir / "sensors.csv",
            "time_s,gps_status,gps_counter," + xyz("gps_r_E", "m") + "," + xyz("gps_v_E", "mps") +
                ",gps_time_of_week_s,gps_week,imu_status,imu_counter," +
                xyz("imu_specific_force_B", "mps2") + "," + xyz("imu_omega_BN_B", "rad_s") +
                ",star_tracker_status,star_tracker_counter,st_q_NB_w,st_q_NB_x,st_q_NB_y,"
                "st_q_NB_z,radio_finder_status,radio_finder_counter,radio_finder_range_m,"
                "radio_finder_azimuth_rad,radio_finder_elevation_rad,lidar_status,lidar_counter,"
                "lidar_range_m,lidar_azimuth_rad,lidar_elevation_rad,camera_status,camera_counter,"
                "camera_range_m,camera_azimuth_rad,camera_elevation_rad,camera_roll_rad,"
                "camera_pitch_rad,camera_yaw_rad");
      }
      events.open(dir / "events.log");
    }
    log_event(0.0, std::string("start: phase ") + phase_name(phase));

    // The state before a step and what the actuators did over it; gnc.csv is
    // the flight software's (GncLog).
    auto log_row = [&](const TruthState& t, const ActuatorEffort& effort) {
      if (!write) return;
      const Vec3 euler = euler321_deg(t.q_HB);
      truth_csv.field(t.time_s).vec(t.r_CT_H).vec(t.v_CT_H);
      truth_csv.field(t.q_HB.w()).field(t.q_HB.x()).field(t.q_HB.y()).field(t.q_HB.z());
      truth_csv.vec(euler).vec(t.omega_BN_B).vec(world.wheels().momentum_B(t.wheel_momentum_Nms));
      for (int i = 0; i < world.wheel_count(); ++i) truth_csv.field(t.wheel_momentum_Nms[i]);
      truth_csv.field(t.mass_kg).field(s.world.chaser.mass_kg - t.mass_kg);
      truth_csv.vec(effort.rcs.force_B).field(effort.valves_open);
      truth_csv.vec(effort.disturbance_torque_B).field(t.sunlit ? 1.0 : 0.0);
      truth_csv.vec(t.rv_TN_N.head<3>()).vec(t.rv_TN_N.tail<3>());
      truth_csv.vec(t.rv_CN_N.head<3>()).vec(t.rv_CN_N.tail<3>());
      truth_csv.vec(euler321_deg(t.q_HT));
      truth_csv.end_row();
    };

    auto log_sensor_row = [&](const SensorFrame& f) {
      if (!write || !log_sensors) return;
      auto head = [&](SensorStatus st, std::uint32_t counter) {
        sensors_csv.field(static_cast<double>(static_cast<int>(st)))
            .field(static_cast<double>(counter));
      };
      sensors_csv.field(f.time_s);
      head(f.gps.status, f.gps.counter);
      sensors_csv.vec(f.gps.r_E_m).vec(f.gps.v_E_mps).field(f.gps.time_of_week_s).field(f.gps.week);
      head(f.imu.status, f.imu.counter);
      sensors_csv.vec(f.imu.specific_force_B_mps2).vec(f.imu.omega_BN_B_rad_s);
      head(f.star_tracker.status, f.star_tracker.counter);
      const Quat& q = f.star_tracker.q_NB;
      sensors_csv.field(q.w()).field(q.x()).field(q.y()).field(q.z());
      for (const RangeBearingMessage* m : {&f.radio_finder, &f.lidar}) {
        head(m->status, m->counter);
        sensors_csv.field(m->range_m).field(m->azimuth_rad).field(m->elevation_rad);
      }
      head(f.camera.status, f.camera.counter);
      sensors_csv.field(f.camera.range_m).field(f.camera.azimuth_rad).field(f.camera.elevation_rad);
      sensors_csv.field(f.camera.roll_rad).field(f.camera.pitch_rad).field(f.camera.yaw_rad);
      sensors_csv.end_row();
    };
    // Status changes of each sensor (acquisition, loss) go to events.log.
    std::array<SensorStatus, 6> last_status{};
    const char* sensor_names[6] = {"gps", "imu", "star_tracker", "radio_finder", "lidar", "camera"};
    auto sensor_events = [&](const SensorFrame& f) {
      const SensorStatus now[6] = {f.gps.status,          f.imu.status,   f.star_tracker.status,
                                   f.radio_finder.status, f.lidar.status, f.camera.status};
      for (int i = 0; i < 6; ++i) {
        if (now[i] != last_status[i]) {
          log_event(f.time_s, std::string("sensor ") + sensor_names[i] + ": " +
                                  to_string(last_status[i]) + " -> " + to_string(now[i]));
          last_status[i] = now[i];
        }
      }
    };

    result.end_reason = "timeout";
    result.waypoints_H_m.emplace_back("S0", s.world.r0_CT_H_m);
    // The end of the run after a step, if it ends there: sets the result and
    // returns the event text, logged after the step's other events.
    auto check_end = [&]() -> std::optional<std::string> {
      const PortRelative pr = world.port_relative();
      const double t_now = world.truth().time_s;
      if (pr.axial_m <= 0.0) {
        ContactReport& c = result.contact;
        c.happened = true;
        c.time_s = t_now;
        c.at = pr;
        c.violations = envelope_violations(pr, s.envelope);
        c.inside_envelope = c.violations.empty();
        result.docked = c.inside_envelope;
        result.end_reason = c.inside_envelope ? "contact" : "contact outside envelope";
        return std::string("contact: ") + (c.inside_envelope ? "inside" : "OUTSIDE") +
               " the envelope";
      }
      if (world.propellant_exhausted()) {
        result.end_reason = "propellant exhausted";
        return result.end_reason;
      }
      if (world.truth().r_CT_H.norm() > s.safety.max_range_m) {
        result.end_reason = "safety: range above safety.max_range_m";
        return result.end_reason;
      }
      if (pr.axial_m < s.safety.corridor_range_m) {
        const double allowed = s.safety.corridor_radius_m +
                               pr.axial_m * std::tan(s.safety.corridor_half_angle_deg * kDegToRad);
        if (pr.lateral_m > allowed) {
          result.end_reason = "safety: outside the approach corridor";
          return result.end_reason;
        }
      }
      return std::nullopt;
    };

    SensorFrame frame = world.sense();
    if (pipelined) gnc.request(frame);
    CommandFrame held{};  // pipelined: the last answer's command; first the delay line's fill
    for (Ticks k = 0; k < end_tick; ++k) {
      // A signal ends the run between two steps, where the state is whole.
      if (interrupt_requested()) {
        throw Interrupted(interrupt_signal(), "interrupted by " + signal_name(interrupt_signal()));
      }
      GncAnswer answer;
      if (pipelined) {
        world.actuate(held);
      } else {
        gnc.request(frame);
        answer = gnc.answer();
        world.actuate(answer.command);
      }
      // The state the step starts from, for the logs and the phase records,
      // which need the step's answer (pipelined, it arrives after the step).
      const TruthState truth_k = world.truth();
      const ActuatorEffort effort_k = world.effort();

      world.step();
      result.max_wheel_momentum_Nms = std::max(
          result.max_wheel_momentum_Nms, world.truth().wheel_momentum_Nms.cwiseAbs().maxCoeff());
      const std::optional<std::string> end = check_end();
      const bool more = !end && k + 1 < end_tick;
      SensorFrame next;
      if (more) next = world.sense();
      if (pipelined) {
        if (more) gnc.request(next);
        answer = gnc.answer();
        held = answer.command;
      }

      for (const GncEvent& e : answer.events) log_event(frame.time_s, "gnc: " + e.text);
      if (log_sensors) sensor_events(frame);

      const GncTelemetry& g = answer.telemetry;
      if (g.nav.valid) {
        // The estimate of this step against the truth it was made for.
        const NavError e = nav_error(g.nav, truth_k);
        current.nav.add(e.dr_H.norm(), e.dv_H.norm(), e.attitude_deg);
        if (g.phase != phase && phase == before_docking) {
          result.nav_at_s3.add(e.dr_H.norm(), e.dv_H.norm(), e.attitude_deg);
        }
        if (end && result.contact.happened) {
          result.nav_at_contact.add(e.dr_H.norm(), e.dv_H.norm(), e.attitude_deg);
          result.nav_position_error_at_contact_H_m = e.dr_H;
        }
      }
      if (g.phase != phase) {
        current.end_s = frame.time_s;
        current.propellant_kg = phase_start_mass - truth_k.mass_kg;
        current.end_r_CT_H_m = truth_k.r_CT_H;
        current.end_v_CT_H_mps = truth_k.v_CT_H;
        result.phases.push_back(current);
        phase = g.phase;
        // S1: where the first leg after an initial free drift began.
        if (phase == 1 && plan.phases[0].maneuver == Maneuver::kFreeDrift) {
          result.waypoints_H_m.emplace_back("S1", truth_k.r_CT_H);
        }
        current = PhaseRecord{};
        current.name = phase_name(phase);
        current.start_s = frame.time_s;
        phase_start_mass = truth_k.mass_kg;
      }
      if (k % log_every == 0) {
        log_row(truth_k, effort_k);
        log_sensor_row(frame);
      }
      if (trajectory_every > 0 && k % trajectory_every == 0) record_sample(truth_k);

      // Delta-V: propellant-equivalent (each thruster's |F_i| / m, what the
      // ideal plan of thesis §3.1.1 counts axis by axis) and net (|sum F| / m).
      const double m = truth_k.mass_kg;
      const double dv = effort_k.rcs.thrust_sum_N / m * dt;
      const double dv_net = effort_k.rcs.force_B.norm() / m * dt;
      current.delta_v_mps += dv;
      current.delta_v_net_mps += dv_net;
      result.delta_v_mps += dv;
      result.delta_v_net_mps += dv_net;

      if (end) {
        log_event(world.truth().time_s, *end);
        break;
      }
      frame = next;
    }
    close_flight();
    const TruthState& t_end = world.truth();
    if (write) log_row(t_end, world.effort());
    if (trajectory_every > 0) record_sample(t_end);
    log_event(t_end.time_s, "end: " + result.end_reason);
    gnc.finish(t_end.tick);
    abort_on_unwind.disarm();

    // The plan's named waypoints; the docking line's is the target port.
    for (const PlanPhase& p : plan.phases) {
      if (p.waypoint.empty()) continue;
      result.waypoints_H_m.emplace_back(p.waypoint,
                                        p.docking ? s.world.ports.target_port_T_m : p.target_H_m);
    }
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (write) {
      truth_csv.close();
      if (log_sensors) sensors_csv.close();
      events.close();
      // summary.json last: its presence says the run folder is complete.
      write_file_atomically(dir / "scenario.yaml", s.resolved_yaml + "\n");
      write_file_atomically(dir / "summary.json", summary_json(s, result));
    }
    return result;
  } catch (...) {
    const std::exception_ptr error = std::current_exception();
    // The flight software stops first (and closes its logs), then this
    // side's logs are closed on their last whole line.
    abort_on_unwind.fire();
    close_flight();
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    truth_csv.abandon();
    sensors_csv.abandon();
    if (write && events.is_open()) {
      try {
        const AbnormalEnd a = abnormal_end(error, result.sim_time_s);
        log_event(result.sim_time_s, "end: " + a.end_reason + " (" + a.message + ")");
      } catch (...) {
        // The disk may be full: the summary (or stderr) says why.
      }
    }
    events.abandon();
    end_run_abnormally(s, options.output_dir, std::move(result), error);
  }
}

std::string summary_json(const Scenario& s, const RunResult& r) {
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["seed"] = s.run.seed;
  j["docked"] = r.docked;
  j["end_reason"] = r.end_reason;
  // Only a run that did not complete has it (normal runs keep their bytes).
  if (!r.error.empty()) j["error"] = r.error;
  j["propellant_kg"] = r.propellant_kg;
  j["delta_v_mps"] = r.delta_v_mps;
  j["delta_v_net_mps"] = r.delta_v_net_mps;
  nlohmann::ordered_json c;
  c["happened"] = r.contact.happened;
  c["time_s"] = r.contact.time_s;
  c["closing_speed_mps"] = r.contact.at.closing_speed_mps;
  c["lateral_speed_mps"] = r.contact.at.lateral_speed_mps;
  c["lateral_misalignment_m"] = r.contact.at.lateral_m;
  c["angular_misalignment_deg"] = r.contact.at.angular_misalignment_deg;
  c["angular_rate_deg_s"] = r.contact.at.angular_rate_deg_s;
  c["inside_envelope"] = r.contact.inside_envelope;
  c["violations"] = r.contact.violations;
  j["contact"] = c;
  nlohmann::ordered_json env;
  env["max_lateral_misalignment_m"] = s.envelope.max_lateral_misalignment_m;
  env["max_lateral_speed_mps"] = s.envelope.max_lateral_speed_mps;
  env["min_closing_speed_mps"] = s.envelope.min_closing_speed_mps;
  env["max_closing_speed_mps"] = s.envelope.max_closing_speed_mps;
  env["max_angular_misalignment_deg"] = s.envelope.max_angular_misalignment_deg;
  env["max_angular_rate_deg_s"] = s.envelope.max_angular_rate_deg_s;
  j["envelope"] = env;
  auto nav_json = [](const NavErrorStats& n) {
    return nlohmann::ordered_json{{"samples", n.samples},
                                  {"position_rms_m", n.position_rms_m},
                                  {"position_max_m", n.position_max_m},
                                  {"velocity_rms_mps", n.velocity_rms_mps},
                                  {"velocity_max_mps", n.velocity_max_mps},
                                  {"attitude_rms_deg", n.attitude_rms_deg},
                                  {"attitude_max_deg", n.attitude_max_deg}};
  };
  nlohmann::ordered_json phases = nlohmann::ordered_json::array();
  for (const PhaseRecord& p : r.phases) {
    phases.push_back(
        {{"name", p.name},
         {"start_s", p.start_s},
         {"end_s", p.end_s},
         {"delta_v_mps", p.delta_v_mps},
         {"delta_v_net_mps", p.delta_v_net_mps},
         {"propellant_kg", p.propellant_kg},
         {"end_r_CT_H_m", {p.end_r_CT_H_m.x(), p.end_r_CT_H_m.y(), p.end_r_CT_H_m.z()}},
         {"end_v_CT_H_mps", {p.end_v_CT_H_mps.x(), p.end_v_CT_H_mps.y(), p.end_v_CT_H_mps.z()}},
         {"navigation_error", nav_json(p.nav)}});
  }
  j["phases"] = phases;
  nlohmann::ordered_json nav;
  nav["mode"] = s.gnc.navigation.mode == NavigationMode::kFilter ? "filter" : "ideal";
  nav["at_s3"] = nav_json(r.nav_at_s3);
  nav["at_contact"] = nav_json(r.nav_at_contact);
  const Vec3& e = r.nav_position_error_at_contact_H_m;
  nav["position_error_at_contact_H_m"] = {e.x(), e.y(), e.z()};
  j["navigation"] = nav;
  nlohmann::ordered_json wps;
  for (const auto& [name, r_H] : r.waypoints_H_m) wps[name] = {r_H.x(), r_H.y(), r_H.z()};
  j["waypoints_H_m"] = wps;
  j["max_wheel_momentum_Nms"] = r.max_wheel_momentum_Nms;
  j["steps"] = r.steps;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  return j.dump(2) + "\n";
}

}  // namespace rvd

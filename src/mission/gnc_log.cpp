#include "mission/gnc_log.h"

namespace rvd {

GncLog::GncLog(const std::filesystem::path& dir, double step_s, Ticks log_every)
    : step_s_(step_s), log_every_(log_every) {
  if (log_every_ < 1) throw RuntimeError("gnc log: log period must be at least one step");
  csv_.open(dir / "gnc.csv", "time_s,phase," + xyz("r_est_H", "m") + "," + xyz("v_est_H", "mps") +
                                 "," + xyz("accel_cmd_H", "mps2") + "," + xyz("force_cmd_B", "N") +
                                 "," + xyz("torque_cmd_B", "Nm") +
                                 ",mass_est_kg,s1_x_m,desaturating");
}

void GncLog::step(const SensorFrame& frame, const GncTelemetry& g) {
  if (csv_.is_open() && frame.tick % log_every_ == 0) row(frame.time_s, g);
}

void GncLog::finish(Ticks final_tick, const GncTelemetry& g) {
  if (!csv_.is_open()) return;
  // The simulator's time at the end is tick * step_s, computed the same way.
  row(static_cast<double>(final_tick) * step_s_, g);
  csv_.close();
}

void GncLog::row(double time_s, const GncTelemetry& g) {
  csv_.field(time_s).field(phase_name(g.phase)).vec(g.r_est_H).vec(g.v_est_H);
  csv_.vec(g.accel_cmd_H).vec(g.force_cmd_B).vec(g.torque_cmd_B).field(g.mass_est_kg);
  csv_.field(g.s1_x_m).field(g.desaturating ? 1.0 : 0.0);
  csv_.end_row();
}

}  // namespace rvd

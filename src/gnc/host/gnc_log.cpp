#include "gnc/host/gnc_log.h"

namespace rvd {

GncLog::GncLog(const std::filesystem::path& dir, double step_s, Ticks log_every, bool nav,
               std::vector<std::string> phase_names)
    : step_s_(step_s), log_every_(log_every), phase_names_(std::move(phase_names)) {
  if (log_every_ < 1) throw RuntimeError("gnc log: log period must be at least one step");
  csv_.open(dir / "gnc.csv", "time_s,phase," + xyz("r_est_H", "m") + "," + xyz("v_est_H", "mps") +
                                 "," + xyz("accel_cmd_H", "mps2") + "," + xyz("force_cmd_B", "N") +
                                 "," + xyz("torque_cmd_B", "Nm") +
                                 ",mass_est_kg,s1_x_m,desaturating");
  if (nav) {
    nav_csv_.open(dir / "nav.csv",
                  "time_s,valid,relative_source," + xyz("r_est_H", "m") + "," +
                      xyz("v_est_H", "mps") + "," + xyz("sigma_r_H", "m") + "," +
                      xyz("sigma_v_H", "mps") + ",q_HB_est_w,q_HB_est_x,q_HB_est_y,q_HB_est_z," +
                      xyz("sigma_attitude_B", "rad") + "," + xyz("gyro_bias_B", "rad_s") +
                      ",orbit_sigma_r_m,relative_nis,attitude_nis,orbit_nis,relative_updates,"
                      "attitude_updates,orbit_updates,outliers");
  }
}

void GncLog::step(const SensorFrame& frame, const GncTelemetry& g) {
  if (csv_.is_open() && frame.tick % log_every_ == 0) row(frame.time_s, g);
}

void GncLog::finish(Ticks final_tick, const GncTelemetry& g) {
  if (!csv_.is_open()) return;
  // The simulator's time at the end is tick * step_s, computed the same way.
  row(static_cast<double>(final_tick) * step_s_, g);
  csv_.close();
  if (nav_csv_.is_open()) nav_csv_.close();
}

void GncLog::abandon() noexcept {
  csv_.abandon();
  nav_csv_.abandon();
}

void GncLog::row(double time_s, const GncTelemetry& g) {
  csv_.field(time_s)
      .field(phase_names_.at(static_cast<std::size_t>(g.phase)))
      .vec(g.r_est_H)
      .vec(g.v_est_H);
  csv_.vec(g.accel_cmd_H).vec(g.force_cmd_B).vec(g.torque_cmd_B).field(g.mass_est_kg);
  csv_.field(g.s1_x_m).field(g.desaturating ? 1.0 : 0.0);
  csv_.end_row();
  if (!nav_csv_.is_open()) return;
  const NavSolution& n = g.nav;
  nav_csv_.field(time_s).field(n.valid ? 1.0 : 0.0).field(to_string(n.relative_source));
  nav_csv_.vec(n.x_CT_H.head<3>()).vec(n.x_CT_H.tail<3>());
  nav_csv_.vec(n.sigma_x_CT_H.head<3>()).vec(n.sigma_x_CT_H.tail<3>());
  nav_csv_.field(n.q_HB.w()).field(n.q_HB.x()).field(n.q_HB.y()).field(n.q_HB.z());
  nav_csv_.vec(n.attitude_sigma_rad).vec(n.gyro_bias_B_rad_s).field(n.orbit_position_sigma_m);
  nav_csv_.field(n.relative_nis).field(n.attitude_nis).field(n.orbit_nis);
  nav_csv_.field(static_cast<double>(n.relative_updates))
      .field(static_cast<double>(n.attitude_updates))
      .field(static_cast<double>(n.orbit_updates))
      .field(static_cast<double>(n.outliers));
  nav_csv_.end_row();
}

}  // namespace rvd

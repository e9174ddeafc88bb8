#include "mission/sensor_log.h"

#include <utility>

namespace rvd {

SensorLog::SensorLog(std::filesystem::path file, Ticks log_every)
    : file_(std::move(file)), log_every_(log_every) {}

void SensorLog::start(const World&) {
  csv_.open(file_,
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

void SensorLog::row(const SensorFrame& f) {
  auto head = [&](SensorStatus st, std::uint32_t counter) {
    csv_.field(static_cast<double>(static_cast<int>(st))).field(static_cast<double>(counter));
  };
  csv_.field(f.time_s);
  head(f.gps.status, f.gps.counter);
  csv_.vec(f.gps.r_E_m).vec(f.gps.v_E_mps).field(f.gps.time_of_week_s).field(f.gps.week);
  head(f.imu.status, f.imu.counter);
  csv_.vec(f.imu.specific_force_B_mps2).vec(f.imu.omega_BN_B_rad_s);
  head(f.star_tracker.status, f.star_tracker.counter);
  const Quat& q = f.star_tracker.q_NB;
  csv_.field(q.w()).field(q.x()).field(q.y()).field(q.z());
  for (const RangeBearingMessage* m : {&f.radio_finder, &f.lidar}) {
    head(m->status, m->counter);
    csv_.field(m->range_m).field(m->azimuth_rad).field(m->elevation_rad);
  }
  head(f.camera.status, f.camera.counter);
  csv_.field(f.camera.range_m).field(f.camera.azimuth_rad).field(f.camera.elevation_rad);
  csv_.field(f.camera.roll_rad).field(f.camera.pitch_rad).field(f.camera.yaw_rad);
  csv_.end_row();
}

}  // namespace rvd

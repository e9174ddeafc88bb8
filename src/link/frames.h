// The interface between the simulator and the flight software. The flight
// software sees the world only through SensorFrame and acts on it only
// through CommandFrame; nothing else crosses (docs/link.md describes how they
// travel over TCP). Plain value types, fixed sizes.
#pragma once

#include <array>
#include <cstdint>

#include "common/types.h"
#include "link/sensor_messages.h"
#include "link/sensor_status.h"

namespace rvd {

inline constexpr int kThrusterCount = 12;
// Room for up to this many reaction wheels in the link frames; the frames
// carry the actual count.
inline constexpr int kMaxWheels = 8;

// The thesis' "ideal case" navigation message: the relative state and the
// attitude exactly as they are, published by the simulator like a sensor.
struct IdealNavMessage {
  SensorStatus status = SensorStatus::kNop;
  std::uint32_t counter = 0;
  Vec3 r_CT_H = Vec3::Zero();      // chaser CoM relative to target CoM, Hill frame [m]
  Vec3 v_CT_H = Vec3::Zero();      // its rate of change seen in the Hill frame [m/s]
  Quat q_HB = Quat::Identity();    // chaser body -> Hill frame
  Vec3 omega_BN_B = Vec3::Zero();  // chaser inertial body rate, body frame [rad/s]
  double orbit_rate_rad_s = 0.0;   // target orbital rate w0 (Hill frame rate)
};

// Reaction-wheel telemetry: speed relative to the body and spin momentum of
// each wheel, in the wheel order of the configuration (entries past `count`
// are zero).
struct WheelTelemetry {
  std::uint8_t count = 0;
  std::array<double, kMaxWheels> speed_rad_s{};
  std::array<double, kMaxWheels> momentum_Nms{};
};

struct SensorFrame {
  Ticks tick = 0;
  double time_s = 0.0;
  IdealNavMessage ideal;
  WheelTelemetry wheels;
  GpsMessage gps;
  ImuMessage imu;
  StarTrackerMessage star_tracker;
  RangeBearingMessage radio_finder;
  RangeBearingMessage lidar;
  CameraMessage camera;
};

struct CommandFrame {
  Ticks tick = 0;
  std::uint8_t wheel_count = 0;                      // entries used in wheel_torque_Nm
  std::array<double, kMaxWheels> wheel_torque_Nm{};  // motor torque on each wheel, its axis
  std::array<bool, kThrusterCount> valve_open{};     // flow control valve commands
};

}  // namespace rvd

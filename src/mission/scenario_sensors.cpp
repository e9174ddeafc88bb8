// The scenario's sensors section: the suite, its switches and errors, and
// per-sensor overrides of the nominal parameters (docs/sensors.md,
// docs/scenario.md).
#include <cmath>
#include <string>

#include "common/rotation.h"
#include "mission/scenario_readers.h"

namespace rvd::scenario_io {
namespace {

// sensors.<name>: optional fault switches.
SensorFaults read_faults(const ConfigNode& sensors, const char* name, double step_s) {
  SensorFaults f;
  const auto node = sensors.optional_child(name);
  if (!node) return f;
  f.dropout = node->boolean("dropout", false);
  f.freeze = node->boolean("freeze", false);
  if (node->has("bias_step_from_s")) {
    f.bias_step_from_tick = static_cast<Ticks>(
        std::llround(node->number("bias_step_from_s", Range::non_negative()) / step_s));
  }
  return f;
}

// Optional overrides of one sensor's nominal parameters (docs/sensors.md):
// every key may be left out, and then keeps the nominal value.
void read_timing(const ConfigNode& n, double step_s, SensorTiming& t) {
  if (!n.has("rate_hz") && !n.has("delay_s") && !n.has("phase_s")) return;
  const double rate = n.number("rate_hz", 1.0 / t.period_s(), Range::positive());
  const double phase =
      n.number("phase_s", step_s * static_cast<double>(t.phase_ticks), Range::non_negative());
  const double delay =
      n.number("delay_s", step_s * static_cast<double>(t.delay_ticks), Range::non_negative());
  try {
    t = make_sensor_timing(step_s, rate, phase, delay);
  } catch (const std::exception& e) {
    n.fail_here(std::string("timing: ") + e.what());
  }
}

Quat read_mounting(const ConfigNode& n, const Quat& nominal) {
  if (!n.has("mounting_rotation_deg")) return nominal;
  return quat_from_rotation_vector(n.vec3("mounting_rotation_deg", Range::between(-360, 360)) *
                                   kDegToRad);
}

RangeBearingValues read_rbv(const ConfigNode& n, const std::string& key,
                            const RangeBearingValues& nominal) {
  const Vec3 v = n.vec3(key, Vec3(nominal.range_m, nominal.azimuth_rad, nominal.elevation_rad),
                        Range::non_negative());
  return RangeBearingValues{v[0], v[1], v[2]};
}

AttitudeAngles read_angles(const ConfigNode& n, const std::string& key,
                           const AttitudeAngles& nominal) {
  const Vec3 v = n.vec3(key, Vec3(nominal.roll_rad, nominal.pitch_rad, nominal.yaw_rad),
                        Range::non_negative());
  return AttitudeAngles{v[0], v[1], v[2]};
}

void read_triad(const ConfigNode& parent, const char* key, InertialTriadParams& t) {
  const auto n = parent.optional_child(key);
  if (!n) return;
  t.bias_sigma = n->number("bias_sigma", t.bias_sigma, Range::non_negative());
  t.scale_factor_sigma_ppm =
      n->number("scale_factor_sigma_ppm", t.scale_factor_sigma_ppm, Range::non_negative());
  t.axis_misalignment_sigma_rad = n->number("axis_misalignment_sigma_rad",
                                            t.axis_misalignment_sigma_rad, Range::non_negative());
  t.bias_instability_sigma =
      n->number("bias_instability_sigma", t.bias_instability_sigma, Range::non_negative());
  t.bias_instability_tau_s =
      n->number("bias_instability_tau_s", t.bias_instability_tau_s, Range::positive());
  t.random_walk = n->number("random_walk", t.random_walk, Range::non_negative());
  t.adc.full_scale = n->number("full_scale", t.adc.full_scale, Range::positive());
  t.adc.bits = static_cast<int>(n->integer("bits", t.adc.bits, 0, 53));
}

void read_range_bearing(const ConfigNode& n, double step_s, RangeBearingParams& p) {
  read_timing(n, step_s, p.timing);
  p.position_BG_m = n.vec3("position_BG_m", p.position_BG_m, Range::any());
  p.q_SB = read_mounting(n, p.q_SB);
  p.min_range_m = n.number("min_range_m", p.min_range_m, Range::non_negative());
  p.max_range_m = n.number("max_range_m", p.max_range_m, Range::positive());
  p.fov_half_angle_rad =
      n.number("fov_half_angle_deg", p.fov_half_angle_rad * kRadToDeg, Range::between(0, 180)) *
      kDegToRad;
  p.noise_sigma_at_min_range = read_rbv(n, "noise_sigma_at_min_range", p.noise_sigma_at_min_range);
  p.noise_sigma_at_max_range = read_rbv(n, "noise_sigma_at_max_range", p.noise_sigma_at_max_range);
  p.bias_sigma_at_min_range = read_rbv(n, "bias_sigma_at_min_range", p.bias_sigma_at_min_range);
  p.bias_sigma_at_max_range = read_rbv(n, "bias_sigma_at_max_range", p.bias_sigma_at_max_range);
}

void read_sensor_params(const ConfigNode& node, double step_s, SensorSuiteParams& p) {
  if (const auto n = node.optional_child("gps")) {
    read_timing(*n, step_s, p.gps.timing);
    p.gps.position_sigma_m =
        n->number("position_sigma_m", p.gps.position_sigma_m, Range::non_negative());
    p.gps.velocity_sigma_mps =
        n->number("velocity_sigma_mps", p.gps.velocity_sigma_mps, Range::non_negative());
    p.gps.time_sigma_s = n->number("time_sigma_s", p.gps.time_sigma_s, Range::non_negative());
    p.gps.position_bias_step_m =
        n->vec3("position_bias_step_m", p.gps.position_bias_step_m, Range::any());
  }
  if (const auto n = node.optional_child("imu")) {
    read_timing(*n, step_s, p.imu.timing);
    p.imu.position_BG_m = n->vec3("position_BG_m", p.imu.position_BG_m, Range::any());
    p.imu.box_misalignment_sigma_rad = n->number(
        "box_misalignment_sigma_rad", p.imu.box_misalignment_sigma_rad, Range::non_negative());
    read_triad(*n, "accel", p.imu.accel);  // m/s^2, m/s/sqrt(s)
    read_triad(*n, "gyro", p.imu.gyro);    // rad/s, rad/sqrt(s)
  }
  if (const auto n = node.optional_child("star_tracker")) {
    StarTrackerParams& st = p.star_tracker;
    read_timing(*n, step_s, st.timing);
    st.q_SB = read_mounting(*n, st.q_SB);
    st.mounting_error_sigma_rad =
        n->number("mounting_error_sigma_rad", st.mounting_error_sigma_rad, Range::non_negative());
    st.noise_sigma0_rad = n->vec3("noise_sigma0_rad", st.noise_sigma0_rad, Range::non_negative());
    st.noise_rate_gain_s =
        n->vec3("noise_rate_gain_s", st.noise_rate_gain_s, Range::non_negative());
    st.max_rate_rad_s = n->number("max_rate_rad_s", st.max_rate_rad_s, Range::positive());
  }
  if (const auto n = node.optional_child("radio_finder"))
    read_range_bearing(*n, step_s, p.radio_finder);
  if (const auto n = node.optional_child("lidar")) read_range_bearing(*n, step_s, p.lidar);
  if (const auto n = node.optional_child("camera")) {
    CameraParams& c = p.camera;
    read_timing(*n, step_s, c.timing);
    c.position_BG_m = n->vec3("position_BG_m", c.position_BG_m, Range::any());
    c.q_CB = read_mounting(*n, c.q_CB);
    c.min_range_m = n->number("min_range_m", c.min_range_m, Range::non_negative());
    c.max_position_range_m =
        n->number("max_position_range_m", c.max_position_range_m, Range::positive());
    c.max_attitude_range_m =
        n->number("max_attitude_range_m", c.max_attitude_range_m, Range::positive());
    c.fov_half_angle_rad =
        n->number("fov_half_angle_deg", c.fov_half_angle_rad * kRadToDeg, Range::between(0, 180)) *
        kDegToRad;
    c.position_noise_sigma_at_min_range =
        read_rbv(*n, "position_noise_sigma_at_min_range", c.position_noise_sigma_at_min_range);
    c.position_noise_sigma_at_max_range =
        read_rbv(*n, "position_noise_sigma_at_max_range", c.position_noise_sigma_at_max_range);
    c.attitude_noise_sigma_at_min_range =
        read_angles(*n, "attitude_noise_sigma_at_min_range", c.attitude_noise_sigma_at_min_range);
    c.attitude_noise_sigma_at_max_range =
        read_angles(*n, "attitude_noise_sigma_at_max_range", c.attitude_noise_sigma_at_max_range);
  }
}

}  // namespace

void read_sensors(const ConfigNode& node, double step_s, SensorSuiteParams& p) {
  const bool enabled = node.boolean("enabled");
  // errors: true gives the nominal suite of docs/sensors.md (noise, biases,
  // misalignments, quantisation, the thesis' delays); false the same sensors
  // error-free at the thesis' rates and without delay.
  const bool errors = node.boolean("errors");
  if (errors) {
    p = suggested_sensor_suite(step_s);
  } else {
    p = SensorSuiteParams{};
    for (SensorTiming* t : {&p.gps.timing, &p.imu.timing, &p.star_tracker.timing,
                            &p.radio_finder.timing, &p.lidar.timing, &p.camera.timing}) {
      const double rate_hz = 1.0 / (t->period_s());
      *t = make_sensor_timing(step_s, rate_hz, 0.0, 0.0);
    }
    const SensorSuiteParams geometry = suggested_sensor_suite(step_s);
    p.radio_finder.min_range_m = geometry.radio_finder.min_range_m;
    p.radio_finder.max_range_m = geometry.radio_finder.max_range_m;
    p.radio_finder.fov_half_angle_rad = geometry.radio_finder.fov_half_angle_rad;
    p.lidar.min_range_m = geometry.lidar.min_range_m;
    p.lidar.max_range_m = geometry.lidar.max_range_m;
    p.lidar.fov_half_angle_rad = geometry.lidar.fov_half_angle_rad;
  }
  p.enabled = enabled;
  read_sensor_params(node, step_s, p);
  // The models' own consistency checks (ranges, limits), reported as
  // configuration problems of the sensors section.
  try {
    validate(p);
  } catch (const RuntimeError& e) {
    node.fail_here(e.what());
  }
  p.gps_faults = read_faults(node, "gps", step_s);
  p.imu_faults = read_faults(node, "imu", step_s);
  p.star_tracker_faults = read_faults(node, "star_tracker", step_s);
  p.radio_finder_faults = read_faults(node, "radio_finder", step_s);
  p.lidar_faults = read_faults(node, "lidar", step_s);
  p.camera_faults = read_faults(node, "camera", step_s);
}

}  // namespace rvd::scenario_io

#include "mission/scenario.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <climits>
#include <cmath>
#include <cstdio>

#include "common/frames.h"
#include "common/rotation.h"
#include "common/time.h"

namespace rvd {
namespace {

// A rate must be a whole number of base steps.
double period_of_rate(const ConfigNode& node, const std::string& key, double step_s) {
  const double rate = node.number(key, Range::positive());
  const double steps = 1.0 / (rate * step_s);
  if (std::abs(steps - std::round(steps)) > 1e-9 || std::round(steps) < 1.0) {
    node.fail(key,
              "must divide the base step evenly (1 / (rate * sim.step_s) must be a whole number)");
  }
  return 1.0 / rate;
}

// "YYYY-MM-DDThh:mm:ss[.fff][Z]", UTC.
UtcDateTime parse_utc(const ConfigNode& node, const std::string& key) {
  const std::string text = node.text(key);
  UtcDateTime u;
  char tail[8] = {0};
  const int n = std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%lf%7s", &u.year, &u.month, &u.day,
                            &u.hour, &u.minute, &u.second, tail);
  const bool tail_ok = n == 6 || (n == 7 && std::string(tail) == "Z");
  if (!tail_ok || u.month < 1 || u.month > 12 || u.day < 1 || u.day > 31 || u.hour < 0 ||
      u.hour > 23 || u.minute < 0 || u.minute > 59 || u.second < 0.0 || u.second >= 61.0) {
    node.fail(key, "must be a UTC time like 2026-03-20T06:00:00Z (got '" + text + "')");
  }
  try {
    epoch_from_utc(u);
  } catch (const std::exception& e) {
    node.fail(key, std::string("is not a usable epoch: ") + e.what());
  }
  return u;
}

void read_aero(const ConfigNode& node, VehicleAero& aero) {
  aero.drag_coefficient = node.number("drag_coefficient", Range::non_negative());
  aero.area_m2 = node.number("drag_area_m2", Range::non_negative());
}

void read_srp(const ConfigNode& node, CannonballSrpParams& srp, const Vec3& com_BG) {
  srp.area_m2 = node.number("srp_area_m2", Range::non_negative());
  srp.reflectivity_cr = node.number("srp_reflectivity_cr", Range::between(0.0, 2.0));
  srp.centre_of_pressure_BG_m = node.vec3("srp_centre_of_pressure_BG_m", com_BG, Range::any());
}

void read_environment(const ConfigNode& e, EnvironmentParams& env) {
  env.gravity.j2_enabled = e.boolean("j2");
  env.drag = e.boolean("drag");
  const std::string atm = e.choice("atmosphere", {"us76", "thesis_polynomial"});
  env.atmosphere.model = atm == "us76" ? DensityModel::kUs76 : DensityModel::kThesisPolynomial;
  env.gravity_gradient = e.boolean("gravity_gradient");
  const std::string srp = e.choice("solar_pressure", {"physical", "thesis", "off"});
  env.solar_pressure = srp == "physical" ? SolarPressureModel::kPhysical
                       : srp == "thesis" ? SolarPressureModel::kThesis
                                         : SolarPressureModel::kOff;
  const std::string ecl = e.choice("eclipse", {"cylinder", "thesis", "none"});
  env.eclipse = ecl == "cylinder" ? EclipseModel::kCylinder
                : ecl == "thesis" ? EclipseModel::kThesisAngle
                                  : EclipseModel::kNone;
  if (const auto t = e.optional_child("thesis_solar")) {
    env.thesis_solar.pressure_N_m2 = t->number("pressure_N_m2", Range::positive());
    env.thesis_solar.area_m2 = t->number("area_m2", Range::positive());
  }
}

void read_run(const ConfigNode& sim, Scenario& s) {
  s.world.step_s = sim.number("step_s", Range{0.0, 1.0, true, false});
  s.run.duration_s = sim.number("duration_s", Range::positive());
  s.run.truth = sim.choice("truth", {"cw", "nonlinear"});
  s.world.truth = s.run.truth == "nonlinear" ? TruthModel::kNonlinear : TruthModel::kCw;
  s.world.epoch_utc = parse_utc(sim, "epoch_utc");
  s.world.actuator_delay_steps = static_cast<int>(sim.integer("actuator_delay_steps", 0, 0, 100));
  s.run.seed = static_cast<std::uint64_t>(sim.integer("seed", 0, INT64_MAX));
  s.world.seed = s.run.seed;
  s.run.log_rate_hz = 1.0 / period_of_rate(sim, "log_rate_hz", s.world.step_s);
}

void read_orbit(const ConfigNode& o, CircularOrbitParams& orbit) {
  orbit.radius_m = o.number("radius_m", Range::at_least(6.4e6));
  orbit.mu_m3_s2 = o.number("mu_m3_s2", Range::positive());
  orbit.inclination_rad = o.number("inclination_deg", Range::between(0.0, 180.0)) * kDegToRad;
  orbit.raan_rad = o.number("raan_deg", Range::between(-360.0, 360.0)) * kDegToRad;
  orbit.arg_latitude0_rad =
      o.number("arg_latitude_deg", 0.0, Range::between(-360.0, 360.0)) * kDegToRad;
}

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
    validate(p.gps);
    validate(p.imu);
    validate(p.star_tracker);
    validate(p.radio_finder, "radio_finder");
    validate(p.lidar, "lidar");
    validate(p.camera);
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

void check_inertia(const ConfigNode& node, const std::string& key, const Mat3& J) {
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-9 * J.cwiseAbs().maxCoeff()) {
    node.fail(key, "must be symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(J);
  const Vec3 p = eig.eigenvalues();
  if (p.minCoeff() <= 0.0) node.fail(key, "must be positive definite");
  if (p[0] + p[1] < p[2] * (1.0 - 1e-12))
    node.fail(key, "violates the triangle inequality of principal moments");
}

// What the flight software knows of a range/bearing sensor: its mounting
// and datasheet sigmas (noise and per-run bias combined), never the values
// drawn for a run.
RangeBearingSensorModel range_bearing_knowledge(
    const Vec3& position_BG, const Quat& q_SB, double min_range, double max_range,
    const RangeBearingValues& noise_min, const RangeBearingValues& noise_max,
    const RangeBearingValues& bias_min, const RangeBearingValues& bias_max, double delay_s) {
  // Floors keep the filter's innovation covariance positive with error-free
  // sensors (sensors.errors: false).
  const Vec3 floor(1e-3, 1e-6, 1e-6);
  auto total = [&](const RangeBearingValues& n, const RangeBearingValues& b) -> Vec3 {
    const Vec3 v(std::hypot(n.range_m, b.range_m), std::hypot(n.azimuth_rad, b.azimuth_rad),
                 std::hypot(n.elevation_rad, b.elevation_rad));
    return v.cwiseMax(floor);
  };
  RangeBearingSensorModel m;
  m.position_BG_m = position_BG;
  m.q_SB = q_SB;
  m.min_range_m = min_range;
  m.max_range_m = max_range;
  m.sigma_at_min_range = total(noise_min, bias_min);
  m.sigma_at_max_range = total(noise_max, bias_max);
  m.bias_sigma_at_min_range = Vec3(bias_min.range_m, bias_min.azimuth_rad, bias_min.elevation_rad);
  m.bias_sigma_at_max_range = Vec3(bias_max.range_m, bias_max.azimuth_rad, bias_max.elevation_rad);
  m.delay_s = delay_s;
  return m;
}

// gnc.navigation and the optional gnc.navigation_filter section: the
// filters' tunings (defaults in docs/navigation.md) and the sensor knowledge
// taken from the scenario's nominal sensor suite.
NavigationParams read_navigation(const ConfigNode& gnc, const Scenario& s, bool filter) {
  NavigationParams n;
  n.mode = filter ? NavigationMode::kFilter : NavigationMode::kIdeal;
  n.step_s = s.world.step_s;
  NavigationFilterParams& f = n.filter;
  const SensorSuiteParams& sensors = s.world.sensors;
  const bool nonlinear_world = s.world.truth == TruthModel::kNonlinear;
  const auto node = gnc.optional_child("navigation_filter");
  auto num = [&](const char* key, double fallback, Range r) {
    return node ? node->number(key, fallback, r) : fallback;
  };
  auto txt = [&](const char* key, const std::string& fallback) {
    return node ? node->text(key, fallback) : fallback;
  };
  // The relative prediction model and the orbit filter's J2 follow the world
  // the scenario flies in unless set.
  const std::string dyn = txt("relative_dynamics", nonlinear_world ? "nonlinear" : "cw");
  if (dyn != "cw" && dyn != "nonlinear") {
    node->fail("relative_dynamics", "must be one of: cw, nonlinear");
  }
  f.relative_dynamics = dyn == "cw" ? RelativeDynamics::kCw : RelativeDynamics::kNonlinear;
  const bool j2 =
      node ? node->boolean("orbit_j2", nonlinear_world && s.world.environment.gravity.j2_enabled)
           : (nonlinear_world && s.world.environment.gravity.j2_enabled);
  f.orbit.gravity.mu_m3_s2 = s.world.environment.gravity.mu_m3_s2;
  f.orbit.gravity.radius_m = s.world.environment.gravity.equatorial_radius_m;
  f.orbit.gravity.j2 = s.world.environment.gravity.j2;
  // The Earth's rotation axis at the epoch, from the Earth orientation model
  // the flight software also uses for GPS (ERFA).
  f.orbit.gravity.set_pole(earth_rotation_at(epoch_from_utc(s.world.epoch_utc)).pole_N());
  if (!j2) f.orbit.gravity.j2 = 0.0;
  const double gate = num("gate_probability", 0.9999, Range::between(0.0, 1.0));
  f.attitude.gate_probability = gate;
  f.orbit.gate_probability = gate;
  f.relative.gate_probability = gate;
  f.orbit.accel_noise_psd_m2_s3 =
      num("orbit_accel_psd_m2_s3", f.orbit.accel_noise_psd_m2_s3, Range::non_negative());
  f.relative.accel_noise_psd_m2_s3 = Vec3::Constant(
      num("relative_accel_psd_m2_s3", f.relative.accel_noise_psd_m2_s3.x(), Range::non_negative()));
  f.relative_psd_range_gain =
      num("relative_psd_range_gain", f.relative_psd_range_gain, Range::non_negative());
  f.thrust_error_fraction =
      num("thrust_error_fraction", f.thrust_error_fraction, Range::between(0.0, 1.0));
  f.thrust_error_correlation_s =
      num("thrust_error_correlation_s", f.thrust_error_correlation_s, Range::non_negative());
  f.initial_velocity_sigma_mps =
      num("initial_velocity_sigma_mps", f.initial_velocity_sigma_mps, Range::positive());
  f.handover_timeout_s = num("handover_timeout_s", f.handover_timeout_s, Range::positive());
  f.max_rejections_before_reset = static_cast<int>(
      node ? node->integer("max_rejections_before_reset", f.max_rejections_before_reset, 1, 1000000)
           : f.max_rejections_before_reset);

  // Gyro densities from the IMU's datasheet: ARW plus the quantisation
  // (LSB^2 / 12 per sample is a white density LSB^2 dt / 12), and the
  // Gauss-Markov bias instability seen as a random walk, sigma sqrt(2 / tau).
  const InertialTriadParams& gyro = sensors.imu.gyro;
  const double dt_imu = sensors.imu.timing.period_s();
  const double lsb = gyro.adc.bits > 0 ? adc_lsb(gyro.adc) : 0.0;
  const double arw = std::sqrt(gyro.random_walk * gyro.random_walk + lsb * lsb * dt_imu / 12.0);
  const double rrw =
      std::isfinite(gyro.bias_instability_tau_s)
          ? gyro.bias_instability_sigma * std::sqrt(2.0 / gyro.bias_instability_tau_s)
          : 0.0;
  f.attitude.gyro_arw_rad_sqrt_s =
      num("gyro_arw_rad_sqrt_s", std::max(arw, 1e-7), Range::positive());
  f.attitude.gyro_rrw_rad_s_sqrt_s =
      num("gyro_rrw_rad_s_sqrt_s", std::max(rrw, 1e-10), Range::positive());
  f.initial_bias_sigma_rad_s =
      std::max(std::hypot(gyro.bias_sigma, gyro.bias_instability_sigma), 1e-7);

  f.epoch = epoch_from_utc(s.world.epoch_utc);
  f.com_BG_m = s.gnc.vehicle.com_BG_m;
  f.thrust_N = s.gnc.vehicle.thrusters.thrust_N;
  f.thruster_direction_B = s.gnc.vehicle.thrusters.direction_B;
  f.gps.position_sigma_m = std::max(sensors.gps.position_sigma_m, 0.01);
  f.gps.velocity_sigma_mps = std::max(sensors.gps.velocity_sigma_mps, 1e-4);
  f.imu.delay_s = static_cast<double>(sensors.imu.timing.delay_ticks) * s.world.step_s;
  const StarTrackerParams& st = sensors.star_tracker;
  f.star_tracker.q_SB = st.q_SB;
  f.star_tracker.sigma0_S_rad = st.noise_sigma0_rad.cwiseMax(Vec3::Constant(1e-6));
  f.star_tracker.rate_gain_S_s = st.noise_rate_gain_s;
  f.star_tracker.mounting_sigma_rad = st.mounting_error_sigma_rad;
  f.star_tracker.delay_s = static_cast<double>(st.timing.delay_ticks) * s.world.step_s;
  for (auto [model, p] :
       {std::pair{&f.radio_finder, &sensors.radio_finder}, std::pair{&f.lidar, &sensors.lidar}}) {
    *model = range_bearing_knowledge(p->position_BG_m, p->q_SB, p->min_range_m, p->max_range_m,
                                     p->noise_sigma_at_min_range, p->noise_sigma_at_max_range,
                                     p->bias_sigma_at_min_range, p->bias_sigma_at_max_range,
                                     static_cast<double>(p->timing.delay_ticks) * s.world.step_s);
  }
  const CameraParams& cam = sensors.camera;
  f.camera = range_bearing_knowledge(
      cam.position_BG_m, cam.q_CB, cam.min_range_m, cam.max_position_range_m,
      cam.position_noise_sigma_at_min_range, cam.position_noise_sigma_at_max_range,
      cam.position_bias_sigma_at_min_range, cam.position_bias_sigma_at_max_range,
      static_cast<double>(cam.timing.delay_ticks) * s.world.step_s);
  f.camera_max_attitude_range_m = cam.max_attitude_range_m;
  if (filter && !sensors.enabled) {
    gnc.fail("navigation", "filter navigation needs the sensors (sensors.enabled: true)");
  }
  return n;
}

StraightLineParams read_approach(const ConfigNode& appr) {
  StraightLineParams a;
  a.cruise_speed_mps = appr.number("cruise_speed_mps", Range::positive());
  a.final_speed_mps = appr.number("final_speed_mps", Range::positive());
  a.slow_distance_m = appr.number("slow_distance_m", Range::non_negative());
  a.speed_gain_per_s = appr.number("speed_gain_per_s", Range::positive());
  a.lateral_natural_freq_rad_s = appr.number("lateral_natural_freq_rad_s", Range::positive());
  a.lateral_damping = appr.number("lateral_damping", Range::positive());
  a.cone_half_angle_deg =
      appr.number("cone_half_angle_deg", a.cone_half_angle_deg, Range{0.0, 90.0, false, true});
  a.cone_base_radius_m =
      appr.number("cone_base_radius_m", a.cone_base_radius_m, Range::non_negative());
  return a;
}

GuidanceLaw read_law(const ConfigNode& n, const std::string& key,
                     std::initializer_list<const char*> allowed) {
  const std::string law = n.choice(key, allowed);
  if (law == "continuous_lambert") return GuidanceLaw::kContinuousLambert;
  if (law == "modified_zemzev") return GuidanceLaw::kModifiedZemZev;
  if (law == "lqr") return GuidanceLaw::kLqr;
  if (law == "relative_lambert") return GuidanceLaw::kRelativeLambert;
  if (law == "straight_line") return GuidanceLaw::kStraightLine;
  if (law == "zemzev") return GuidanceLaw::kZemZev;
  if (law == "apn") return GuidanceLaw::kApn;
  if (law == "glideslope") return GuidanceLaw::kGlideslope;
  return GuidanceLaw::kNone;
}

// Tunings of the final-approach laws (docs/guidance.md, "Final-approach laws").
void read_approach_laws(const ConfigNode& laws, double guidance_period_s, double w,
                        PlanLawParams& l) {
  if (const auto z = laws.optional_child("zemzev")) {
    ZemZevApproachParams& p = l.zemzev_approach;
    p.min_t_go_s = z->number("min_t_go_s", p.min_t_go_s, Range::non_negative());
    p.hop_s = z->number("hop_s", p.hop_s, Range::at_least(guidance_period_s));
    if (p.hop_s <= p.min_t_go_s) z->fail("hop_s", "must be > min_t_go_s");
    // Beyond w t_go = 1.2757 rad a V-bar push moves the CW end point
    // backwards (d x(t) / d x'(0) = 4 sin(wt) / w - 3 t < 0): Eq. 2.5 then
    // corrects the wrong way. Keep the hops well inside a fifth of an orbit.
    if (w * p.hop_s > 1.2757) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%.0f", 1.2757 / w);
      z->fail("hop_s", std::string("must be below 1.2757 / w = ") + limit +
                           " s (beyond a fifth of an orbit the ZEM/ZEV runs away)");
    }
  }
  if (const auto a = laws.optional_child("apn")) {
    ApnApproachParams& p = l.apn;
    p.gain = a->number("gain", p.gain, Range::positive());
    p.min_t_go_s = a->number("min_t_go_s", p.min_t_go_s, Range::non_negative());
    p.target_accel_weight =
        a->number("target_accel_weight", p.target_accel_weight, Range::non_negative());
  }
  if (const auto g = laws.optional_child("glideslope")) {
    GlideslopeApproachParams& p = l.glideslope;
    p.initial_speed_mps = g->number("initial_speed_mps", p.initial_speed_mps, Range::positive());
    p.final_speed_mps = g->number("final_speed_mps", p.final_speed_mps, Range::positive());
    p.segments = static_cast<int>(g->integer("segments", p.segments, 1, 1000));
    p.min_t_go_s = g->number("min_t_go_s", p.min_t_go_s, Range::non_negative());
  }
}

void read_laws(const ConfigNode& plan, double guidance_period_s, double w, PlanLawParams& l) {
  l.lambert_segments = static_cast<int>(plan.integer("lambert_segments", 1, 1, 64));
  l.hold_horizon_s = plan.number("hold_horizon_s", Range::positive());
  l.relative_lambert.period_s = guidance_period_s;  // one impulse per guidance cycle
  const auto laws = plan.optional_child("laws");
  if (!laws) return;
  if (const auto z = laws->optional_child("modified_zemzev")) {
    l.zemzev.prediction_horizon_s = z->number("prediction_horizon_s", l.zemzev.prediction_horizon_s,
                                              Range::at_least(guidance_period_s));
  }
  if (const auto q = laws->optional_child("lqr")) {
    if (q->has("q_diag")) {
      const std::vector<double> v = q->numbers("q_diag", 6, Range::non_negative());
      for (int i = 0; i < 6; ++i) l.lqr.q_diag[i] = v[static_cast<std::size_t>(i)];
    }
    l.lqr.r_diag = q->vec3("r_diag", l.lqr.r_diag, Range::positive());
    l.lqr.feedforward = q->boolean("feedforward", l.lqr.feedforward);
  }
  if (const auto r = laws->optional_child("relative_lambert")) {
    l.relative_lambert.min_t_go_s =
        r->number("min_t_go_s", l.relative_lambert.min_t_go_s, Range::non_negative());
    l.relative_lambert.plan_accel_fraction =
        r->number("plan_accel_fraction", l.relative_lambert.plan_accel_fraction,
                  Range{0.0, 1.0, false, true});
    l.relative_lambert.correction_deadband_mps =
        r->number("correction_deadband_mps", l.relative_lambert.correction_deadband_mps,
                  Range::non_negative());
  }
  read_approach_laws(*laws, guidance_period_s, w, l);
}

// gnc.plan: the legs of the mission (thesis §3.1.1-3.1.2), each flattened
// into its maneuver phase and, if it has one, the hold at its end point.
MissionPlan read_plan(const ConfigNode& plan, double guidance_period_s, double w) {
  MissionPlan p;
  read_laws(plan, guidance_period_s, w, p.laws);
  const std::vector<ConfigNode> legs = plan.items("legs");
  if (legs.empty()) plan.fail("legs", "must list at least one leg");
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const ConfigNode& leg = legs[i];
    PlanPhase ph;
    ph.name = leg.text("name");
    ph.leg = static_cast<int>(i);
    ph.waypoint = leg.text("waypoint", "");
    const std::string m =
        leg.choice("maneuver", {"free_drift", "tangential_transfer", "radial_transfer", "hohmann",
                                "radial_boost", "fly_around", "cw_transfer", "straight_line"});
    if (m == "free_drift") {
      ph.maneuver = Maneuver::kFreeDrift;
      ph.min_duration_s = leg.number("min_duration_s", Range::non_negative());
    } else if (m == "straight_line") {
      ph.maneuver = Maneuver::kStraightLine;
      ph.docking = leg.boolean("docking");
      // The final-approach laws fly the docking leg only (they end in
      // contact, not on a point at rest).
      ph.law = ph.docking
                   ? read_law(leg, "guidance", {"straight_line", "zemzev", "apn", "glideslope"})
                   : read_law(leg, "guidance", {"straight_line"});
      if (!ph.docking) {
        ph.target_H_m = leg.vec3("to_H_m");
        ph.position_tol_m = leg.number("position_tol_m", Range::positive());
        ph.speed_tol_mps = leg.number("speed_tol_mps", Range::positive());
      } else if (i + 1 != legs.size()) {
        leg.fail("docking", "a docking line must be the last leg");
      }
      ph.approach = read_approach(leg.child("approach"));
    } else {
      ph.maneuver = m == "tangential_transfer" ? Maneuver::kTangentialTransfer
                    : m == "radial_transfer"   ? Maneuver::kRadialTransfer
                    : m == "hohmann"           ? Maneuver::kHohmann
                    : m == "radial_boost"      ? Maneuver::kRadialBoost
                    : m == "fly_around"        ? Maneuver::kFlyAround
                                               : Maneuver::kCwTransfer;
      ph.target_H_m = leg.vec3("to_H_m");
      ph.law = read_law(leg, "guidance",
                        {"continuous_lambert", "modified_zemzev", "lqr", "relative_lambert"});
      const bool impulsive =
          ph.maneuver == Maneuver::kHohmann || ph.maneuver == Maneuver::kRadialBoost;
      // The two-impulse legs of §3.1.1 take half an orbit (Eq. 3.6, 3.10).
      ph.duration_orbits = leg.number("duration_orbits", Range::positive());
      if (impulsive && ph.duration_orbits != 0.5) {
        leg.fail("duration_orbits", "must be 0.5 for a two-impulse leg (Eq. 3.6, 3.10)");
      }
      ph.coast_s = leg.number("coast_s", 0.0, Range::non_negative());
      ph.lambert_segments = static_cast<int>(leg.integer("lambert_segments", 0, 0, 64));
      if (ph.lambert_segments > 0 && ph.law != GuidanceLaw::kContinuousLambert) {
        leg.fail("lambert_segments", "applies to guidance: continuous_lambert only");
      }
      if (ph.law == GuidanceLaw::kRelativeLambert && !impulsive) {
        // In plane the CW two-point problem is singular at whole orbits: the
        // altitude cannot change (z(T) = z0 whatever the departure velocity).
        const double n = ph.duration_orbits;
        if (std::abs(n - std::round(n)) < 1e-6 && ph.maneuver == Maneuver::kTangentialTransfer) {
          leg.fail("guidance",
                   "relative_lambert cannot change the altitude in a whole number of orbits "
                   "(use maneuver: hohmann)");
        }
      }
    }
    ph.point_sensors = leg.boolean("point_sensors", false);
    if (ph.point_sensors && ph.docking) {
      leg.fail("point_sensors",
               "a docking line holds the Hill frame (or the target's axes from the camera)");
    }
    const std::string name = ph.name;
    const Vec3 end = ph.target_H_m;
    p.phases.push_back(ph);
    if (const auto hold = leg.optional_child("hold")) {
      if (ph.maneuver == Maneuver::kFreeDrift || ph.docking) {
        hold->fail_here("a free drift or a docking line has no hold");
      }
      PlanPhase h;
      h.name = hold->text("name");
      h.leg = static_cast<int>(i);
      h.maneuver = Maneuver::kHold;
      h.law = read_law(*hold, "guidance", {"continuous_lambert", "modified_zemzev", "lqr"});
      h.target_H_m = end;
      h.hold_min_s = hold->number("min_s", Range::non_negative());
      h.hold_max_s = hold->number("max_s", Range::positive());
      if (h.hold_max_s < h.hold_min_s) hold->fail("max_s", "must be >= min_s");
      h.position_tol_m = hold->number("position_tol_m", Range::positive());
      h.speed_tol_mps = hold->number("speed_tol_mps", Range::positive());
      h.point_sensors = ph.point_sensors;  // the hold keeps its leg's attitude reference
      p.phases.push_back(h);
    }
  }
  if (static_cast<int>(p.phases.size()) > kMaxPlanPhases) {
    plan.fail("legs", "make more than " + std::to_string(kMaxPlanPhases) + " phases");
  }
  for (std::size_t i = 0; i < p.phases.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (p.phases[i].name == p.phases[j].name) {
        plan.fail("legs", "use the phase name '" + p.phases[i].name + "' twice");
      }
    }
  }
  return p;
}

}  // namespace

Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides) {
  const ConfigDocument doc = ConfigDocument::load(file, overrides);
  const ConfigNode root = doc.root();
  Scenario s;
  s.name = file;
  read_run(root.child("sim"), s);
  read_orbit(root.child("orbit"), s.world.orbit);
  {
    const ConfigNode o = root.child("orbit");
    s.world.target_eccentricity = o.number("eccentricity", 0.0, Range::between(0.0, 0.1));
    s.world.target_arg_perigee_rad =
        o.number("arg_perigee_deg", 0.0, Range::between(-360.0, 360.0)) * kDegToRad;
    if (s.world.target_eccentricity != 0.0 && s.world.truth != TruthModel::kNonlinear) {
      o.fail("eccentricity", "needs sim.truth: nonlinear (the CW truth's target is circular)");
    }
  }
  const double w0 = s.world.orbit.rate_rad_s();

  WorldParams& w = s.world;
  read_environment(root.child("environment"), w.environment);
  // The target's orbit plane is laid on the equator of the pole that J2 and
  // the atmosphere use, so inclination and RAAN mean what they say.
  ChaserParams& c = w.chaser;
  const ConfigNode chaser = root.child("chaser");
  c.mass_kg = chaser.number("mass_kg", Range::positive());
  c.dry_mass_kg = chaser.number("dry_mass_kg", 0.0, Range::non_negative());
  if (c.dry_mass_kg >= c.mass_kg) {
    chaser.fail("dry_mass_kg", "must be below chaser.mass_kg: the tank would start empty");
  }
  c.inertia_B = chaser.mat3("inertia_kgm2");
  check_inertia(chaser, "inertia_kgm2", c.inertia_B);
  c.com_BG_m = chaser.vec3("com_BG_m");
  w.ports.chaser_port_BG_m = chaser.vec3("port_BG_m");
  read_aero(chaser, c.aero);
  read_srp(chaser, c.srp, c.com_BG_m);
  const ConfigNode initial = chaser.child("initial");
  w.r0_CT_H_m = initial.vec3("r_CT_H_m");
  w.v0_natural_drift = !initial.has("v_CT_H_mps");
  w.v0_CT_H_mps = initial.vec3("v_CT_H_mps", Vec3::Zero(), Range::any());
  w.v0_offset_CT_H_mps = initial.vec3("v_offset_CT_H_mps", Vec3::Zero(), Range::any());
  w.q0_HB = quat_from_rotation_vector(
      initial.vec3("attitude_error_deg", Range::between(-180, 180)) * kDegToRad);
  w.omega0_BH_B = initial.vec3("rate_error_deg_s", Range::between(-10, 10)) * kDegToRad;

  TargetParams& tp = w.target;
  const ConfigNode target = root.child("target");
  w.ports.target_port_T_m = target.vec3("port_T_m");
  tp.mass_kg = target.number("mass_kg", Range::positive());
  read_aero(target, tp.aero);
  read_srp(target, tp.srp, Vec3::Zero());
  const ConfigNode oscillation = target.child("attitude_oscillation");
  tp.attitude.amplitude_rad =
      oscillation.vec3("amplitude_deg", Range::between(0.0, 90.0)) * kDegToRad;
  tp.attitude.frequency_rad_s = oscillation.vec3("frequency_rad_s", Range::non_negative());
  tp.attitude.phase_rad = oscillation.vec3("phase_deg", Vec3::Zero(), Range::any()) * kDegToRad;

  const ConfigNode actuators = root.child("actuators");
  const ConfigNode rcs = actuators.child("rcs");
  const double thrust = rcs.number("thrust_N", Range::positive());
  const double isp = rcs.number("isp_s", Range::positive());
  c.thrusters = table_3_16_thrusters(thrust, isp);
  {
    const ConfigNode err = rcs.child("errors");
    ThrusterErrorSigmas& sg = c.thruster_errors.sigma;
    sg.magnitude_bias_N = err.number("magnitude_bias_sigma_N", Range::non_negative());
    sg.magnitude_random_N = err.number("magnitude_random_sigma_N", Range::non_negative());
    sg.misalignment_bias_rad =
        err.number("misalignment_bias_sigma_deg", Range::between(0.0, 10.0)) * kDegToRad;
    sg.misalignment_random_rad =
        err.number("misalignment_random_sigma_deg", Range::between(0.0, 10.0)) * kDegToRad;
    sg.position_bias_m = err.number("position_bias_sigma_m", 0.0, Range::between(0.0, 0.5));
  }
  const ConfigNode wheels = actuators.child("wheels");
  const double wheel_inertia = wheels.number("inertia_kgm2", Range::positive());
  const double wheel_torque = wheels.number("max_torque_Nm", Range::positive());
  const double wheel_speed = wheels.number("max_speed_rpm", Range::positive()) * 2.0 * kPi / 60.0;
  Eigen::Matrix3Xd axes = Eigen::Matrix3d::Identity();
  if (wheels.has("axes_B")) {
    const std::vector<ConfigNode> list = wheels.items("axes_B");
    if (list.size() < 3 || list.size() > static_cast<std::size_t>(kMaxWheels)) {
      wheels.fail("axes_B", "must list 3 to " + std::to_string(kMaxWheels) + " wheel axes");
    }
    axes.resize(3, static_cast<Eigen::Index>(list.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Vec3 a = list[i].as_vec3();
      if (a.norm() < 1e-9) list[i].fail_here("must not be a zero vector");
      axes.col(static_cast<Eigen::Index>(i)) = a.normalized();
    }
    // The wheels must span the three body axes.
    if (Eigen::JacobiSVD<Eigen::Matrix3Xd>(axes).singularValues().minCoeff() < 1e-3) {
      wheels.fail("axes_B", "do not span three dimensions");
    }
  }
  {
    WheelAxes z(3, axes.cols());
    for (Eigen::Index i = 0; i < axes.cols(); ++i) z.col(i) = axes.col(i);
    c.wheels = identical_wheels(z, wheel_inertia, wheel_torque, wheel_speed);
    const ConfigNode err = wheels.child("errors");
    c.wheel_errors.misalignment_rad =
        err.number("misalignment_sigma_deg", Range::between(0.0, 10.0)) * kDegToRad;
    c.wheel_errors.inertia_scale = err.number("inertia_scale_sigma", Range::between(0.0, 0.5));
    c.wheel_errors.torque_scale = err.number("torque_scale_sigma", Range::between(0.0, 0.5));
  }

  read_sensors(root.child("sensors"), w.step_s, w.sensors);

  const ConfigNode dock = root.child("docking");
  DockingEnvelope& e = s.envelope;
  e.max_lateral_misalignment_m = dock.number("max_lateral_misalignment_m", Range::positive());
  e.max_lateral_speed_mps = dock.number("max_lateral_speed_mps", Range::positive());
  e.min_closing_speed_mps = dock.number("min_closing_speed_mps", Range::non_negative());
  e.max_closing_speed_mps = dock.number("max_closing_speed_mps", Range::positive());
  if (e.max_closing_speed_mps <= e.min_closing_speed_mps) {
    dock.fail("max_closing_speed_mps", "must be > docking.min_closing_speed_mps");
  }
  e.max_angular_misalignment_deg = dock.number("max_angular_misalignment_deg", Range::positive());
  e.max_angular_rate_deg_s = dock.number("max_angular_rate_deg_s", Range::positive());

  const ConfigNode safety = root.child("safety");
  s.safety.max_range_m = safety.number("max_range_m", Range::positive());
  s.safety.corridor_range_m = safety.number("corridor_range_m", Range::non_negative());
  s.safety.corridor_half_angle_deg =
      safety.number("corridor_half_angle_deg", Range{0.0, 90.0, false, true});
  s.safety.corridor_radius_m = safety.number("corridor_radius_m", Range::non_negative());

  // Flight software: its knowledge of the vehicle is the as-designed values
  // above; later dispersions act on the truth only.
  const ConfigNode gnc = root.child("gnc");
  GncParams& g = s.gnc;
  const bool filter_navigation = gnc.choice("navigation", {"ideal", "filter"}) == "filter";
  g.guidance_frame = gnc.choice("guidance_frame", {"curvilinear", "rectilinear"}) == "curvilinear"
                         ? GuidanceFrame::kCurvilinear
                         : GuidanceFrame::kRectilinear;
  g.mu_m3_s2 = w.environment.gravity.mu_m3_s2;
  g.step_s = w.step_s;
  g.control_period_s = period_of_rate(gnc, "control_rate_hz", w.step_s);
  VehicleModel& v = g.vehicle;
  v.initial_mass_kg = c.mass_kg;
  v.isp_s = isp;
  v.inertia_B = c.inertia_B;
  v.com_BG_m = c.com_BG_m;
  for (int i = 0; i < kThrusterCount; ++i) {
    v.thrusters.position_BG_m[i] = c.thrusters[i].position_BG_m;
    v.thrusters.direction_B[i] = c.thrusters[i].direction_B;
  }
  v.wheel_axes_B = axes;
  v.thrusters.thrust_N = thrust;
  v.chaser_port_BG_m = w.ports.chaser_port_BG_m;
  v.target_port_H_m = w.ports.target_port_T_m;
  v.wheel_max_torque_Nm = wheel_torque;
  v.wheel_inertia_kgm2 = wheel_inertia;
  v.wheel_max_speed_rad_s = wheel_speed;

  const ConfigNode pwm = gnc.child("pwm");
  g.pwm.step_s = w.step_s;
  g.pwm.period_s = pwm.number("period_s", Range::positive());
  g.pwm.min_on_s = pwm.number("min_on_s", Range::non_negative());
  {
    const double steps = g.pwm.period_s / w.step_s;
    if (std::abs(steps - std::round(steps)) > 1e-9)
      pwm.fail("period_s", "must be a whole number of sim.step_s");
    if (g.pwm.min_on_s >= g.pwm.period_s) pwm.fail("min_on_s", "must be < gnc.pwm.period_s");
    const double ratio = g.pwm.period_s / g.control_period_s;
    if (std::abs(ratio - std::round(ratio)) > 1e-9)
      pwm.fail("period_s", "must be a whole number of control periods");
  }
  const ConfigNode att = gnc.child("attitude");
  g.attitude.law =
      att.choice("law", {"lqr", "pid"}) == "pid" ? AttitudeLaw::kPid : AttitudeLaw::kLqr;
  // PID tuning (thesis Eq. 2.64-2.65), all optional.
  g.attitude.pid_natural_freq_rad_s =
      att.number("pid_natural_freq_rad_s", g.attitude.pid_natural_freq_rad_s, Range::positive());
  g.attitude.pid_damping = att.number("pid_damping", g.attitude.pid_damping, Range::positive());
  g.attitude.pid_integral_time_s =
      att.number("pid_integral_time_s", g.attitude.pid_integral_time_s, Range::non_negative());
  g.attitude.J_B = c.inertia_B;
  g.attitude.orbit_rate_rad_s = w0;
  g.attitude.q_weight = att.number("q_weight", Range::positive());
  g.attitude.r_weight = att.number("r_weight", Range::positive());
  g.attitude.integral_weight = att.number("integral_weight", Range::non_negative());
  g.attitude.integral_max_torque_Nm = att.number("integral_max_torque_Nm", Range::positive());

  if (const auto ref = att.optional_child("reference")) {
    g.attitude_reference.camera_alignment = ref->boolean("camera_alignment", false);
    g.attitude_reference.time_constant_s =
        ref->number("time_constant_s", g.attitude_reference.time_constant_s, Range::positive());
    g.attitude_reference.max_range_m =
        ref->number("max_range_m", g.attitude_reference.max_range_m, Range::positive());
    g.attitude_reference.pointing_time_constant_s =
        ref->number("pointing_time_constant_s", g.attitude_reference.pointing_time_constant_s,
                    Range::positive());
    g.attitude_reference.pointing_max_rate_deg_s = ref->number(
        "pointing_max_rate_deg_s", g.attitude_reference.pointing_max_rate_deg_s, Range::positive());
  }

  const ConfigNode desat = gnc.child("desaturation");
  g.desaturation.start_fraction = desat.number("start_fraction", Range{0.0, 1.0, true, false});
  g.desaturation.stop_fraction = desat.number("stop_fraction", Range{0.0, 1.0, false, true});
  if (g.desaturation.stop_fraction >= g.desaturation.start_fraction) {
    desat.fail("stop_fraction", "must be < gnc.desaturation.start_fraction");
  }
  g.desaturation.duty = desat.number("duty", Range{0.0, 1.0, true, false});
  g.desaturation.translate_while_unloading = desat.boolean("translate_while_unloading");

  g.plan = read_plan(gnc.child("plan"), g.pwm.period_s, s.world.orbit.rate_rad_s());
  {
    // The transfers' coast model follows the world the scenario flies in
    // unless set (docs/gnc.md, "Coast prediction").
    const ConfigNode plan = gnc.child("plan");
    const bool nonlinear_world = s.world.truth == TruthModel::kNonlinear;
    const std::string coast = plan.text("coast_prediction", nonlinear_world ? "orbit" : "cw");
    if (coast != "cw" && coast != "orbit")
      plan.fail("coast_prediction", "must be one of: cw, orbit");
    g.plan.laws.coast_prediction = coast == "cw" ? CoastPrediction::kCw : CoastPrediction::kOrbit;
  }
  if (g.plan.docking_phase() < 0 && g.plan.phases.back().maneuver != Maneuver::kHold) {
    // Without a docking leg the plan must end on a hold, or the last leg's
    // guidance would have nothing to hand over to.
    gnc.child("plan").fail("legs", "must end with a docking straight line or a leg with a hold");
  }

  g.navigation = read_navigation(gnc, s, filter_navigation);
  // The filters propagate on the control ticks, where control and guidance
  // read the solution.
  g.navigation.propagation_period_s = g.control_period_s;

  doc.check_unused();
  s.resolved_yaml = doc.dump();
  return s;
}

}  // namespace rvd

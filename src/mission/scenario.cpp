#include "mission/scenario.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <climits>
#include <cmath>
#include <cstdio>

#include "common/frames.h"
#include "common/rotation.h"
#include "common/time.h"
#include "mission/scenario_limits.h"
#include "mission/scenario_readers.h"

namespace rvd {
namespace {

using scenario_io::read_navigation;
using scenario_io::read_plan;
using scenario_io::read_sensors;

// Shortest text of a number for a message.
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// A rate whose period is a whole number of base steps (at least one); the
// rate's range keeps the period within the longest run.
double period_of_rate(const ConfigNode& node, const std::string& key, double step_s) {
  const double rate = node.number(key, limits::rate_hz());
  const double steps = 1.0 / (rate * step_s);
  if (std::abs(steps - std::round(steps)) > 1e-9 || std::round(steps) < 1.0) {
    node.fail(key, "must make its period a whole number of sim.step_s (1 / (" + number_text(rate) +
                       " Hz x " + number_text(step_s) + " s) = " + number_text(steps) +
                       " steps): choose a rate that divides 1 / sim.step_s = " +
                       number_text(1.0 / step_s) + " Hz");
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
  aero.drag_coefficient = node.number("drag_coefficient", Range::between(0.0, 10.0));
  aero.area_m2 = node.number("drag_area_m2", limits::area_m2());
}

void read_srp(const ConfigNode& node, CannonballSrpParams& srp, const Vec3& com_BG) {
  srp.area_m2 = node.number("srp_area_m2", limits::area_m2());
  srp.reflectivity_cr = node.number("srp_reflectivity_cr", Range::between(0.0, 2.0));
  srp.centre_of_pressure_BG_m =
      node.vec3("srp_centre_of_pressure_BG_m", com_BG, limits::body_offset_m());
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
    env.thesis_solar.pressure_N_m2 = t->number("pressure_N_m2", Range::above(0.0, 1.0));
    env.thesis_solar.area_m2 = t->number("area_m2", Range::above(0.0, limits::kMaxArea_m2));
  }
}

void read_run(const ConfigNode& sim, Scenario& s) {
  s.world.step_s = sim.number("step_s", limits::step_s());
  s.run.duration_s = sim.number("duration_s", limits::duration_s());
  s.run.truth = sim.choice("truth", {"cw", "nonlinear"});
  s.world.truth = s.run.truth == "nonlinear" ? TruthModel::kNonlinear : TruthModel::kCw;
  s.world.epoch_utc = parse_utc(sim, "epoch_utc");
  s.world.actuator_delay_steps = static_cast<int>(sim.integer("actuator_delay_steps", 0, 0, 100));
  s.run.seed = sim.unsigned_integer("seed");  // 0 .. 2^64 - 1
  s.world.seed = s.run.seed;
  s.run.log_rate_hz = 1.0 / period_of_rate(sim, "log_rate_hz", s.world.step_s);
}

void read_orbit(const ConfigNode& o, CircularOrbitParams& orbit) {
  orbit.radius_m = o.number("radius_m", limits::orbit_radius_m());
  // The Earth's environment models (J2, US76, gravity gradient) fly around
  // the Earth: its GM within 1 %.
  orbit.mu_m3_s2 = o.number("mu_m3_s2", Range::between(3.946e14, 4.026e14));
  orbit.inclination_rad = o.number("inclination_deg", Range::between(0.0, 180.0)) * kDegToRad;
  orbit.raan_rad = o.number("raan_deg", Range::between(-360.0, 360.0)) * kDegToRad;
  orbit.arg_latitude0_rad =
      o.number("arg_latitude_deg", 0.0, Range::between(-360.0, 360.0)) * kDegToRad;
}

// The chaser's start must lie above the atmosphere's floor as well: its
// distance from the Earth's centre at t = 0, the target's start radius on
// its orbit plus the Hill-frame offset (z_H points to the Earth's centre).
void check_chaser_start(const ConfigNode& initial, const Scenario& s) {
  const double a = s.world.orbit.radius_m;
  const double e = s.world.target_eccentricity;
  const double nu = s.world.orbit.arg_latitude0_rad - s.world.target_arg_perigee_rad;
  const double r_T = a * (1.0 - e * e) / (1.0 + e * std::cos(nu));
  const Vec3& r = s.world.r0_CT_H_m;
  const double r_C = std::sqrt(r.x() * r.x() + r.y() * r.y() + (r_T - r.z()) * (r_T - r.z()));
  if (r_C < limits::kMinOrbitRadius_m) {
    initial.fail("r_CT_H_m", "puts the chaser " + number_text(r_C / 1e3) +
                                 " km from the Earth's centre at t = 0, below " +
                                 number_text(limits::kMinOrbitRadius_m / 1e3) +
                                 " km (100 km above the equator; the target starts at " +
                                 number_text(r_T / 1e3) + " km)");
  }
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

}  // namespace

Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides) {
  return read_scenario(ConfigDocument::load(file, overrides));
}

Scenario read_scenario(const ConfigDocument& doc) {
  const ConfigNode root = doc.root();
  Scenario s;
  s.name = doc.file();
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
    const double perigee = s.world.orbit.radius_m * (1.0 - s.world.target_eccentricity);
    if (perigee < limits::kMinOrbitRadius_m) {
      o.fail("eccentricity", "puts the perigee (orbit.radius_m x (1 - e) = " +
                                 number_text(perigee) + " m) below 100 km above the equator (" +
                                 number_text(limits::kMinOrbitRadius_m) + " m)");
    }
  }
  const double w0 = s.world.orbit.rate_rad_s();

  WorldParams& w = s.world;
  read_environment(root.child("environment"), w.environment);
  // The target's orbit plane is laid on the equator of the pole that J2 and
  // the atmosphere use, so inclination and RAAN mean what they say.
  ChaserParams& c = w.chaser;
  const ConfigNode chaser = root.child("chaser");
  c.mass_kg = chaser.number("mass_kg", limits::mass_kg());
  c.dry_mass_kg = chaser.number("dry_mass_kg", 0.0, Range::between(0.0, limits::kMaxMass_kg));
  if (c.dry_mass_kg >= c.mass_kg) {
    chaser.fail("dry_mass_kg", "must be below chaser.mass_kg: the tank would start empty");
  }
  c.inertia_B = chaser.mat3("inertia_kgm2", limits::inertia_kgm2());
  check_inertia(chaser, "inertia_kgm2", c.inertia_B);
  c.com_BG_m = chaser.vec3("com_BG_m", limits::body_offset_m());
  w.ports.chaser_port_BG_m = chaser.vec3("port_BG_m", limits::body_offset_m());
  read_aero(chaser, c.aero);
  read_srp(chaser, c.srp, c.com_BG_m);
  const ConfigNode initial = chaser.child("initial");
  w.r0_CT_H_m = initial.vec3("r_CT_H_m", limits::position_m());
  check_chaser_start(initial, s);
  w.v0_natural_drift = !initial.has("v_CT_H_mps");
  w.v0_CT_H_mps = initial.vec3("v_CT_H_mps", Vec3::Zero(), limits::velocity_mps());
  w.v0_offset_CT_H_mps = initial.vec3("v_offset_CT_H_mps", Vec3::Zero(), limits::velocity_mps());
  w.q0_HB = quat_from_rotation_vector(
      initial.vec3("attitude_error_deg", Range::between(-180, 180)) * kDegToRad);
  w.omega0_BH_B = initial.vec3("rate_error_deg_s", Range::between(-10, 10)) * kDegToRad;

  TargetParams& tp = w.target;
  const ConfigNode target = root.child("target");
  w.ports.target_port_T_m = target.vec3("port_T_m", limits::body_offset_m());
  tp.mass_kg = target.number("mass_kg", limits::mass_kg());
  read_aero(target, tp.aero);
  read_srp(target, tp.srp, Vec3::Zero());
  const ConfigNode oscillation = target.child("attitude_oscillation");
  tp.attitude.amplitude_rad =
      oscillation.vec3("amplitude_deg", Range::between(0.0, 90.0)) * kDegToRad;
  tp.attitude.frequency_rad_s = oscillation.vec3("frequency_rad_s", Range::between(0.0, 10.0));
  tp.attitude.phase_rad =
      oscillation.vec3("phase_deg", Vec3::Zero(), Range::between(-360.0, 360.0)) * kDegToRad;

  const ConfigNode actuators = root.child("actuators");
  const ConfigNode rcs = actuators.child("rcs");
  const double thrust = rcs.number("thrust_N", limits::positive_force_N());
  const double isp = rcs.number("isp_s", Range::between(1.0, 1e5));
  c.thrusters = table_3_16_thrusters(thrust, isp);
  {
    const ConfigNode err = rcs.child("errors");
    ThrusterErrorSigmas& sg = c.thruster_errors.sigma;
    sg.magnitude_bias_N = err.number("magnitude_bias_sigma_N", limits::force_N());
    sg.magnitude_random_N = err.number("magnitude_random_sigma_N", limits::force_N());
    sg.misalignment_bias_rad =
        err.number("misalignment_bias_sigma_deg", Range::between(0.0, 10.0)) * kDegToRad;
    sg.misalignment_random_rad =
        err.number("misalignment_random_sigma_deg", Range::between(0.0, 10.0)) * kDegToRad;
    sg.position_bias_m = err.number("position_bias_sigma_m", 0.0, Range::between(0.0, 0.5));
  }
  const ConfigNode wheels = actuators.child("wheels");
  const double wheel_inertia =
      wheels.number("inertia_kgm2", Range::between(1e-9, limits::kMaxInertia_kgm2));
  const double wheel_torque = wheels.number("max_torque_Nm", limits::positive_force_N());
  const double wheel_speed =
      wheels.number("max_speed_rpm", Range::between(1e-3, 1e6)) * 2.0 * kPi / 60.0;
  Eigen::Matrix3Xd axes = Eigen::Matrix3d::Identity();
  if (wheels.has("axes_B")) {
    const std::vector<ConfigNode> list = wheels.items("axes_B");
    if (list.size() < 3 || list.size() > static_cast<std::size_t>(kMaxWheels)) {
      wheels.fail("axes_B", "must list 3 to " + std::to_string(kMaxWheels) + " wheel axes");
    }
    axes.resize(3, static_cast<Eigen::Index>(list.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Vec3 a = list[i].as_vec3(Range::between(-1e6, 1e6));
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

  read_sensors(root.child("sensors"), root.child("sim"), w.step_s, w.sensors);

  const ConfigNode dock = root.child("docking");
  DockingEnvelope& e = s.envelope;
  e.max_lateral_misalignment_m =
      dock.number("max_lateral_misalignment_m", limits::positive_length_m());
  e.max_lateral_speed_mps = dock.number("max_lateral_speed_mps", limits::positive_speed_mps());
  e.min_closing_speed_mps = dock.number("min_closing_speed_mps", limits::speed_mps());
  e.max_closing_speed_mps = dock.number("max_closing_speed_mps", limits::positive_speed_mps());
  if (e.max_closing_speed_mps <= e.min_closing_speed_mps) {
    dock.fail("max_closing_speed_mps", "must be > docking.min_closing_speed_mps");
  }
  e.max_angular_misalignment_deg =
      dock.number("max_angular_misalignment_deg", Range::above(0.0, 180.0));
  e.max_angular_rate_deg_s = dock.number("max_angular_rate_deg_s", Range::above(0.0, 1e4));

  const ConfigNode safety = root.child("safety");
  s.safety.max_range_m = safety.number("max_range_m", limits::positive_length_m());
  s.safety.corridor_range_m = safety.number("corridor_range_m", limits::length_m());
  s.safety.corridor_half_angle_deg =
      safety.number("corridor_half_angle_deg", Range{0.0, 90.0, false, true});
  s.safety.corridor_radius_m = safety.number("corridor_radius_m", limits::length_m());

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
  g.pwm.period_s = pwm.number("period_s", Range::above(0.0, limits::kMaxDuration_s));
  g.pwm.min_on_s = pwm.number("min_on_s", limits::time_s());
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
      att.number("pid_natural_freq_rad_s", g.attitude.pid_natural_freq_rad_s,
                 limits::positive_angular_rate_rad_s());
  g.attitude.pid_damping =
      att.number("pid_damping", g.attitude.pid_damping, limits::positive_gain());
  g.attitude.pid_integral_time_s =
      att.number("pid_integral_time_s", g.attitude.pid_integral_time_s, limits::time_s());
  g.attitude.J_B = c.inertia_B;
  g.attitude.orbit_rate_rad_s = w0;
  g.attitude.q_weight = att.number("q_weight", limits::positive_weight());
  g.attitude.r_weight = att.number("r_weight", limits::positive_weight());
  g.attitude.integral_weight = att.number("integral_weight", limits::weight());
  g.attitude.integral_max_torque_Nm =
      att.number("integral_max_torque_Nm", limits::positive_force_N());

  if (const auto ref = att.optional_child("reference")) {
    g.attitude_reference.camera_alignment = ref->boolean("camera_alignment", false);
    g.attitude_reference.time_constant_s = ref->number(
        "time_constant_s", g.attitude_reference.time_constant_s, limits::positive_time_s());
    g.attitude_reference.max_range_m =
        ref->number("max_range_m", g.attitude_reference.max_range_m, limits::positive_length_m());
    g.attitude_reference.pointing_time_constant_s =
        ref->number("pointing_time_constant_s", g.attitude_reference.pointing_time_constant_s,
                    limits::positive_time_s());
    g.attitude_reference.pointing_max_rate_deg_s =
        ref->number("pointing_max_rate_deg_s", g.attitude_reference.pointing_max_rate_deg_s,
                    Range::above(0.0, 1e4));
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

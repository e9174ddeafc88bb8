// Validation that means finite and sane (docs/scenario.md, "Validation"):
// every numeric key of the shipped scenarios and campaign refuses
// infinities and numbers beyond its range at its own key and place, and
// the derived conditions (a step that does not divide a sensor or log
// period, an orbit or a start below the atmosphere's floor) are
// configuration errors that name the keys.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/error.h"
#include "mission/campaign.h"
#include "mission/scenario.h"

namespace rvd {
namespace {

namespace fs = std::filesystem;

const std::string kConfig = std::string(RVDSIM_SOURCE_DIR) + "/config";
const std::string kNominal = kConfig + "/nominal.yaml";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "no error";
}

std::string load_error(const std::vector<std::string>& overrides,
                       const std::string& file = kNominal) {
  return error_of([&] { load_scenario(file, overrides); });
}

bool is_number(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, v);
  return res.ec == std::errc() && res.ptr == end;
}

// Every numeric scalar of a YAML tree, as an override path ("a.b.2.c").
void numeric_leaves(const YAML::Node& node, const std::string& path,
                    std::vector<std::string>& out) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      numeric_leaves(it->second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      numeric_leaves(node[i], path + "." + std::to_string(i), out);
    }
  } else if (node.IsScalar() && is_number(node.Scalar())) {
    out.push_back(path);
  }
}

// "gnc.plan.legs.1.hold.min_s" -> "gnc.plan.legs[1].hold.min_s".
std::string key_path(const std::string& override_path) {
  std::string out;
  std::size_t i = 0;
  while (i < override_path.size()) {
    const std::size_t dot = override_path.find('.', i);
    const std::string step = override_path.substr(i, dot == std::string::npos ? dot : dot - i);
    const bool index = !step.empty() && step.find_first_not_of("0123456789") == std::string::npos;
    out += index ? "[" + step + "]" : (out.empty() ? "" : ".") + step;
    if (dot == std::string::npos) break;
    i = dot + 1;
  }
  return out;
}

class EveryNumericKey : public ::testing::TestWithParam<std::string> {};

// .inf, -.inf, 1e999 (beyond a double) and +-1e308 (beyond every range)
// through --set on each numeric key of the shipped scenarios: a
// configuration error located at the override and naming the key itself.
TEST_P(EveryNumericKey, RefusesInfinitiesAndHugeValuesAtItsOwnKey) {
  const std::string file = kConfig + "/" + GetParam();
  std::vector<std::string> leaves;
  numeric_leaves(YAML::LoadFile(file), "", leaves);
  ASSERT_GT(leaves.size(), 100u);
  for (const std::string& leaf : leaves) {
    for (const char* value : {".inf", "-.inf", "1e999", "1e308", "-1e308"}) {
      const std::string assignment = leaf + "=" + value;
      const std::string what = load_error({assignment}, file);
      EXPECT_EQ(what.rfind("--set " + assignment + ": " + key_path(leaf) + " must be ", 0), 0u)
          << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, EveryNumericKey,
                         ::testing::Values("nominal.yaml", "rbar_flyaround.yaml"));

// The optional keys the shipped scenarios leave out (docs/scenario.md):
// each refuses the same values at its own key. "[]" marks a list key (the
// value goes into its first item).
TEST(OptionalNumericKeys, RefuseInfinitiesAndHugeValuesAtTheirOwnKey) {
  std::vector<std::string> keys = {
      "environment.thesis_solar.pressure_N_m2",
      "environment.thesis_solar.area_m2",
      "chaser.initial.v_CT_H_mps[]",
      "chaser.initial.v_offset_CT_H_mps[]",
      "target.attitude_oscillation.phase_deg[]",
      "sensors.gps.position_sigma_m",
      "sensors.gps.velocity_sigma_mps",
      "sensors.gps.time_sigma_s",
      "sensors.gps.position_bias_step_m[]",
      "sensors.imu.box_misalignment_sigma_rad",
      "sensors.imu.position_BG_m[]",
      "sensors.star_tracker.mounting_error_sigma_rad",
      "sensors.star_tracker.noise_sigma0_rad[]",
      "sensors.star_tracker.noise_rate_gain_s[]",
      "sensors.star_tracker.mounting_rotation_deg[]",
      "sensors.camera.max_position_range_m",
      "sensors.camera.max_attitude_range_m",
      "sensors.camera.position_noise_sigma_at_min_range[]",
      "sensors.camera.position_noise_sigma_at_max_range[]",
      "sensors.camera.attitude_noise_sigma_at_min_range[]",
      "sensors.camera.attitude_noise_sigma_at_max_range[]",
      "gnc.navigation_filter.gate_probability",
      "gnc.navigation_filter.orbit_accel_psd_m2_s3",
      "gnc.navigation_filter.relative_accel_psd_m2_s3",
      "gnc.navigation_filter.relative_psd_range_gain",
      "gnc.navigation_filter.thrust_error_fraction",
      "gnc.navigation_filter.thrust_error_correlation_s",
      "gnc.navigation_filter.initial_velocity_sigma_mps",
      "gnc.navigation_filter.handover_timeout_s",
      "gnc.navigation_filter.max_rejections_before_reset",
      "gnc.navigation_filter.gyro_arw_rad_sqrt_s",
      "gnc.navigation_filter.gyro_rrw_rad_s_sqrt_s",
      "gnc.attitude.pid_natural_freq_rad_s",
      "gnc.attitude.pid_damping",
      "gnc.attitude.pid_integral_time_s",
      "gnc.attitude.reference.time_constant_s",
      "gnc.attitude.reference.max_range_m",
      "gnc.attitude.reference.pointing_time_constant_s",
      "gnc.attitude.reference.pointing_max_rate_deg_s",
      "gnc.plan.laws.modified_zemzev.prediction_horizon_s",
      "gnc.plan.laws.lqr.r_diag[]",
      "gnc.plan.laws.pd_tracking.natural_frequency_rad_s",
      "gnc.plan.laws.pd_tracking.damping_ratio",
      "gnc.plan.laws.relative_lambert.min_t_go_s",
      "gnc.plan.laws.relative_lambert.plan_accel_fraction",
      "gnc.plan.laws.relative_lambert.correction_deadband_mps",
      "gnc.plan.laws.zemzev.min_t_go_s",
      "gnc.plan.laws.zemzev.hop_s",
      "gnc.plan.laws.apn.gain",
      "gnc.plan.laws.apn.min_t_go_s",
      "gnc.plan.laws.apn.target_accel_weight",
      "gnc.plan.laws.glideslope.initial_speed_mps",
      "gnc.plan.laws.glideslope.final_speed_mps",
      "gnc.plan.laws.glideslope.segments",
      "gnc.plan.laws.glideslope.min_t_go_s",
  };
  for (const char* sensor : {"gps", "imu", "star_tracker", "radio_finder", "lidar", "camera"}) {
    for (const char* key : {"rate_hz", "phase_s", "delay_s", "bias_step_from_s"}) {
      keys.push_back(std::string("sensors.") + sensor + "." + key);
    }
  }
  for (const char* triad : {"accel", "gyro"}) {
    for (const char* key : {"bias_sigma", "scale_factor_sigma_ppm", "axis_misalignment_sigma_rad",
                            "bias_instability_sigma", "bias_instability_tau_s", "random_walk",
                            "full_scale", "bits"}) {
      keys.push_back(std::string("sensors.imu.") + triad + "." + key);
    }
  }
  for (const char* sensor : {"radio_finder", "lidar", "camera"}) {
    for (const char* key :
         {"min_range_m", "fov_half_angle_deg", "position_BG_m[]", "mounting_rotation_deg[]"}) {
      keys.push_back(std::string("sensors.") + sensor + "." + key);
    }
  }
  for (const char* sensor : {"radio_finder", "lidar"}) {
    for (const char* key :
         {"max_range_m", "noise_sigma_at_min_range[]", "noise_sigma_at_max_range[]",
          "bias_sigma_at_min_range[]", "bias_sigma_at_max_range[]"}) {
      keys.push_back(std::string("sensors.") + sensor + "." + key);
    }
  }
  // +inf has a meaning for these three (InfinityWhereTheModelGivesItAMeaning).
  const std::vector<std::string> infinity_ok = {
      "sensors.imu.accel.bias_instability_tau_s", "sensors.imu.gyro.bias_instability_tau_s",
      "sensors.imu.accel.full_scale", "sensors.imu.gyro.full_scale",
      "sensors.star_tracker.max_rate_rad_s"};
  keys.push_back("sensors.star_tracker.max_rate_rad_s");
  for (const std::string& k : keys) {
    const bool list = k.size() > 2 && k.compare(k.size() - 2, 2, "[]") == 0;
    const std::string path = list ? k.substr(0, k.size() - 2) : k;
    for (const std::string value : {".inf", "-.inf", "1e999", "1e308", "-1e308"}) {
      if (value == ".inf" &&
          std::find(infinity_ok.begin(), infinity_ok.end(), path) != infinity_ok.end()) {
        continue;
      }
      const std::string assignment = path + "=" + (list ? "[" + value + ", 0, 0]" : value);
      const std::string key = key_path(path) + (list ? "[0]" : "");
      std::vector<std::string> overrides;
      if (path.rfind("environment.thesis_solar.", 0) == 0) {
        overrides.push_back("environment.thesis_solar={pressure_N_m2: 1e-6, area_m2: 1}");
      }
      overrides.push_back(assignment);
      const std::string what = load_error(overrides);
      EXPECT_EQ(what.rfind("--set " + assignment + ": " + key + " must be ", 0), 0u) << what;
    }
  }
  for (const std::string value : {".inf", "-.inf", "1e999", "1e308", "-1e308"}) {
    const std::string axes =
        "actuators.wheels.axes_B=[[" + value + ", 0, 0], [0, 1, 0], [0, 0, 1]]";
    const std::string what = load_error({axes});
    EXPECT_EQ(what.rfind("--set " + axes + ": actuators.wheels.axes_B[0][0] must be ", 0), 0u)
        << what;
  }
}

TEST(CampaignNumbers, EveryNumericKeyOfTheShippedCampaignRefusesInfinity) {
  const fs::path dir = fs::temp_directory_path() / "rvd_validation_campaign";
  fs::create_directories(dir);
  YAML::Node base = YAML::LoadFile(kConfig + "/montecarlo.yaml");
  base["campaign"]["scenario"] = kNominal;  // the copy lives elsewhere
  std::vector<std::string> leaves;
  numeric_leaves(base, "", leaves);
  ASSERT_GT(leaves.size(), 20u);
  for (const std::string& leaf : leaves) {
    YAML::Node doc = YAML::Clone(base);
    // Walk to the leaf and replace it.
    YAML::Node cur = doc;
    std::vector<std::string> steps;
    for (std::size_t i = 0, dot; i <= leaf.size(); i = dot + 1) {
      dot = leaf.find('.', i);
      if (dot == std::string::npos) dot = leaf.size();
      steps.push_back(leaf.substr(i, dot - i));
    }
    for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
      YAML::Node next = cur.IsSequence() ? cur[std::stoul(steps[k])] : cur[steps[k]];
      cur.reset(next);
    }
    if (cur.IsSequence()) {
      cur[std::stoul(steps.back())] = ".inf";
    } else {
      cur[steps.back()] = ".inf";
    }
    const fs::path file = dir / "campaign.yaml";
    std::ofstream(file) << YAML::Dump(doc) << "\n";
    const std::string what = error_of([&] { load_campaign(file.string()); });
    EXPECT_NE(what.find(key_path(leaf) + " must be "), std::string::npos) << leaf << ": " << what;
    EXPECT_EQ(what.rfind(file.string() + ":", 0), 0u) << what;
  }
  fs::remove_all(dir);
}

// A run folder whose summary.json is not a run summary (edited, written by
// something else): the aggregate names the file and the remedy instead of
// a bare json exception.
TEST(CampaignAggregate, ASummaryOfTheWrongShapeNamesTheFileAndTheRemedy) {
  const fs::path dir = fs::temp_directory_path() / "rvd_validation_aggregate";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path campaign_file = dir / "campaign.yaml";
  std::ofstream(campaign_file) << "campaign:\n  scenario: " << kNominal
                               << "\n  seed: 1\n  runs: 3\ndispersions: {}\n";
  const Campaign c = load_campaign(campaign_file.string());
  const fs::path out = dir / "out";
  const fs::path run1 = out / "runs" / run_folder_name(1);
  fs::create_directories(run1);
  const fs::path file = run1 / "summary.json";
  const std::string remedy = "; delete the run folder " + run1.string() +
                             " (the same command then flies it again) or re-run it with --run 1";
  auto aggregate_error = [&](const std::string& text) {
    std::ofstream(file, std::ios::trunc) << text;
    try {
      write_campaign_aggregate(c, out.string());
    } catch (const RuntimeError& e) {
      return std::string(e.what());
    } catch (const std::exception& e) {
      return std::string("not a RuntimeError: ") + e.what();
    }
    return std::string("no error");
  };
  const std::string at = file.string() + ": not a run summary: ";
  EXPECT_EQ(aggregate_error("[]"), at + "a JSON object expected, got array" + remedy);
  EXPECT_EQ(aggregate_error("\"x\""), at + "a JSON object expected, got string" + remedy);
  EXPECT_EQ(aggregate_error("{\"docked\": \"yes\", \"end_reason\": \"contact\"}"),
            at + "\"docked\" must be true or false, got string" + remedy);
  EXPECT_EQ(aggregate_error("{}"), at + "\"docked\" is missing" + remedy);
  EXPECT_EQ(aggregate_error("{\"docked\": true, \"end_reason\": \"contact\", \"seed\": -3}"),
            at + "\"seed\" must be a non-negative integer, got number" + remedy);
  EXPECT_EQ(aggregate_error("{\"docked\": true, \"end_reason\": \"contact\", \"contact\": 1}"),
            at + "\"contact\" must be an object, got number" + remedy);
  EXPECT_EQ(aggregate_error("{\"docked\": true, \"end_reason\": \"contact\", \"contact\": "
                            "{\"happened\": true, \"closing_speed_mps\": \"fast\"}}"),
            at + "\"closing_speed_mps\" must be a number, got string" + remedy);
  EXPECT_EQ(aggregate_error("{\"docked\": true, \"end_reason\": \"contact\", "
                            "\"propellant_kg\": [1]}"),
            at + "\"propellant_kg\" must be a number or null, got array" + remedy);
  EXPECT_EQ(aggregate_error("{\"docked\": tr").rfind(file.string() + ": unreadable summary: ", 0),
            0u);
  // A well-formed one (as a failed run writes it) is aggregated.
  EXPECT_EQ(aggregate_error("{\"seed\": 5, \"docked\": false, \"end_reason\": \"error\", "
                            "\"propellant_kg\": null, \"contact\": {\"happened\": false}}"),
            "no error");
  fs::remove_all(dir);
}

// ------------------------------------------------------ the inputs

TEST(ScenarioNumbers, DurationsThatOverflowTheTickCountAreRefused) {
  EXPECT_EQ(load_error({"sim.duration_s=1e308"}),
            "--set sim.duration_s=1e308: sim.duration_s must be in (0, 10000000] (got 1e+308)");
  EXPECT_EQ(load_error({"sim.duration_s=.inf"}),
            "--set sim.duration_s=.inf: sim.duration_s must be in (0, 10000000] (got inf)");
  EXPECT_EQ(load_error({"sim.step_s=1e-300"}),
            "--set sim.step_s=1e-300: sim.step_s must be in [1e-06, 1] (got 1e-300)");
  EXPECT_EQ(load_error({"sim.duration_s=1e999"}),
            "--set sim.duration_s=1e999: sim.duration_s must be a finite number (got '1e999', "
            "beyond the largest double 1.8e308)");
  EXPECT_EQ(load_error({"sim.duration_s=.nan"}),
            "--set sim.duration_s=.nan: sim.duration_s must be a number (got '.nan')");
}

TEST(ScenarioNumbers, InfiniteMassesWeightsAndPositionsAreRefusedAtTheirKeys) {
  EXPECT_EQ(load_error({"chaser.mass_kg=.inf"}),
            "--set chaser.mass_kg=.inf: chaser.mass_kg must be in [1, 1000000] (got inf)");
  EXPECT_EQ(load_error({"gnc.attitude.q_weight=.inf"}),
            "--set gnc.attitude.q_weight=.inf: gnc.attitude.q_weight must be in [1e-12, "
            "1000000000000] (got inf)");
  EXPECT_EQ(load_error({"orbit.radius_m=1e308"}),
            "--set orbit.radius_m=1e308: orbit.radius_m must be in [6478137, 100000000] (got "
            "1e+308)");
  EXPECT_EQ(load_error({"chaser.initial.r_CT_H_m=[1e308,0,0]"}),
            "--set chaser.initial.r_CT_H_m=[1e308,0,0]: chaser.initial.r_CT_H_m[0] must be in "
            "[-100000000, 100000000] (got 1e+308)");
}

TEST(ScenarioNumbers, SeedsCoverTheUnsigned64BitRange) {
  EXPECT_EQ(load_scenario(kNominal, {"sim.seed=18446744073709551615", "sim.duration_s=1"}).run.seed,
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(load_scenario(kNominal, {"sim.seed=0", "sim.duration_s=1"}).run.seed, 0u);
  EXPECT_EQ(load_error({"sim.seed=1e20"}),
            "--set sim.seed=1e20: sim.seed must be in [0, 18446744073709551615] (got 1e+20)");
  EXPECT_EQ(load_error({"sim.seed=-1"}),
            "--set sim.seed=-1: sim.seed must be in [0, 18446744073709551615] (got -1)");
}

TEST(ScenarioNumbers, InfinityWhereTheModelGivesItAMeaning) {
  // A random-constant bias, a converter without saturation (no bits), a
  // star tracker never blinded: docs/sensors.md.
  const Scenario s =
      load_scenario(kNominal, {"sensors.imu.gyro.bias_instability_tau_s=.inf",
                               "sensors.imu.accel.full_scale=.inf", "sensors.imu.accel.bits=0",
                               "sensors.star_tracker.max_rate_rad_s=.inf"});
  EXPECT_EQ(s.world.sensors.imu.gyro.bias_instability_tau_s,
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.world.sensors.imu.accel.adc.full_scale, std::numeric_limits<double>::infinity());
  EXPECT_EQ(load_error({"sensors.imu.gyro.bias_instability_tau_s=-.inf"}),
            "--set sensors.imu.gyro.bias_instability_tau_s=-.inf: "
            "sensors.imu.gyro.bias_instability_tau_s must be in [1e-06, 1000000000] or .inf "
            "(got -inf)");
}

// ------------------------------------------------------ derived conditions

TEST(ScenarioDerived, AStepThatDoesNotDivideASensorPeriodNamesBothKeys) {
  EXPECT_EQ(load_error({"sim.step_s=0.02"}),
            "--set sim.step_s=0.02: sim.step_s does not divide the nominal update period of "
            "sensors.imu (0.01 s): set sensors.imu.rate_hz to a rate whose period is a whole "
            "number of steps, or choose a step that divides it");
  // The same with the error-free suite.
  EXPECT_EQ(
      load_error({"sim.step_s=0.02", "sensors.errors=false"})
          .rfind("--set sim.step_s=0.02: sim.step_s does not divide the nominal update period of "
                 "sensors.imu",
                 0),
      0u);
  // The IMU at 50 Hz: now its nominal 10 ms delay is the one to set.
  EXPECT_EQ(load_error({"sim.step_s=0.02", "sensors.imu.rate_hz=50"}),
            "--set sim.step_s=0.02: sim.step_s does not divide the nominal output delay of "
            "sensors.imu (0.01 s): set sensors.imu.delay_s to a whole number of steps, or choose "
            "a step that divides it");
  // Both set: the scenario flies at 20 ms.
  const Scenario s = load_scenario(
      kNominal, {"sim.step_s=0.02", "sensors.imu.rate_hz=50", "sensors.imu.delay_s=0.02"});
  EXPECT_EQ(s.world.sensors.imu.timing.period_ticks, 1);
  EXPECT_EQ(s.world.sensors.imu.timing.delay_ticks, 1);
  EXPECT_EQ(s.world.sensors.star_tracker.timing.period_ticks, 5);
  EXPECT_EQ(s.world.sensors.camera.timing.delay_ticks, 25);
}

TEST(ScenarioDerived, ASensorRateThatIsNotWholeStepsIsRefusedAtItsKey) {
  EXPECT_EQ(load_error({"sensors.imu.rate_hz=30"}),
            "--set sensors.imu.rate_hz=30: sensors.imu.rate_hz must make its update period "
            "(0.03333333333 s) a whole number of sim.step_s (0.01 s)");
  EXPECT_EQ(load_error({"sensors.gps.delay_s=0.005"}),
            "--set sensors.gps.delay_s=0.005: sensors.gps.delay_s must make its output delay "
            "(0.005 s) a whole number of sim.step_s (0.01 s)");
  EXPECT_EQ(load_error({"sensors.gps.phase_s=1"}),
            "--set sensors.gps.phase_s=1: sensors.gps.phase_s must be below the update period 1 "
            "/ rate_hz (1 s)");
}

TEST(ScenarioDerived, ALogRateMustMakeWholeStepsWithinTheLongestRun) {
  EXPECT_EQ(load_error({"sim.log_rate_hz=1e-300"}),
            "--set sim.log_rate_hz=1e-300: sim.log_rate_hz must be in [1e-07, 1000000] (got "
            "1e-300)");
  EXPECT_EQ(load_error({"sim.log_rate_hz=3"}),
            "--set sim.log_rate_hz=3: sim.log_rate_hz must make its period a whole number of "
            "sim.step_s (1 / (3 Hz x 0.01 s) = 33.33333333 steps): choose a rate that divides 1 "
            "/ sim.step_s = 100 Hz");
  EXPECT_EQ(
      load_error({"sim.log_rate_hz=1000"})
          .rfind("--set sim.log_rate_hz=1000: sim.log_rate_hz must make its period a whole number",
                 0),
      0u);
  EXPECT_EQ(load_error({"gnc.control_rate_hz=30"})
                .rfind("--set gnc.control_rate_hz=30: gnc.control_rate_hz must make its period", 0),
            0u);
}

TEST(ScenarioDerived, OrbitAndStartAboveTheAtmosphereFloor) {
  EXPECT_EQ(load_error({"orbit.eccentricity=0.1"}),
            "--set orbit.eccentricity=0.1: orbit.eccentricity puts the perigee (orbit.radius_m x "
            "(1 - e) = 6183900 m) below 100 km above the equator (6478137 m)");
  EXPECT_EQ(load_error({"chaser.initial.r_CT_H_m=[0, 0, 6000000]"}),
            "--set chaser.initial.r_CT_H_m=[0, 0, 6000000]: chaser.initial.r_CT_H_m puts the "
            "chaser 871 km from the Earth's centre at t = 0, below 6478.137 km (100 km above the "
            "equator; the target starts at 6871 km)");
  EXPECT_EQ(load_error({"orbit.radius_m=6400000"}),
            "--set orbit.radius_m=6400000: orbit.radius_m must be in [6478137, 100000000] (got "
            "6400000)");
}

TEST(ScenarioDerived, ATransferShorterThanAGuidancePeriod) {
  EXPECT_EQ(load_error({"gnc.plan.legs.1.duration_orbits=1e-6"}),
            "--set gnc.plan.legs.1.duration_orbits=1e-6: gnc.plan.legs[1].duration_orbits makes "
            "the leg shorter than one guidance period (gnc.pwm.period_s = 1 s)");
}

TEST(ScenarioDerived, PdTrackingGainsOutsideTheStableRange) {
  const std::string key = "gnc.plan.laws.pd_tracking.natural_frequency_rad_s";
  EXPECT_EQ(load_error({key + "=1e-3"}),
            "--set " + key + "=1e-3: " + key +
                " must be above sqrt(3) w = 0.00192 rad/s (below it the radial error diverges "
                "under the CW tidal term)");
  EXPECT_EQ(load_error({key + "=0.6"}),
            "--set " + key + "=0.6: " + key +
                " must be at most 0.5 / guidance period = 0.5 rad/s (the law is sampled once a "
                "period)");
  EXPECT_EQ(load_error({"gnc.plan.laws.pd_tracking.damping_ratio=0"}),
            "--set gnc.plan.laws.pd_tracking.damping_ratio=0: "
            "gnc.plan.laws.pd_tracking.damping_ratio must be in (0, 1000000] (got 0)");
}

}  // namespace
}  // namespace rvd

// Monte Carlo campaigns (docs/montecarlo.md): campaign files, the
// statistics of the draws, determinism, and the runner on tiny campaigns
// (200 s runs): a run re-run alone, resume, one thread against two.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/rotation.h"
#include "mission/campaign.h"

namespace rvd {
namespace {

namespace fs = std::filesystem;

const std::string kConfig = std::string(RVDSIM_SOURCE_DIR) + "/config";

// A campaign file in a fresh temporary folder, its scenario the shipped
// nominal one.
std::string write_campaign(const std::string& name, const std::string& dispersions,
                           const std::string& extra_head = "") {
  const fs::path dir = fs::temp_directory_path() / ("rvd_campaign_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "campaign.yaml";
  std::ofstream out(file);
  out << "campaign:\n  scenario: " << kConfig << "/nominal.yaml\n  seed: 7\n  runs: 10\n"
      << extra_head << "dispersions:\n"
      << dispersions;
  return file.string();
}

std::vector<double> values_of(const nlohmann::ordered_json& j) {
  if (j.is_number()) return {j.get<double>()};
  std::vector<double> v;
  for (const auto& x : j) {
    if (x.is_array()) {
      for (const auto& y : x) v.push_back(y.get<double>());
    } else {
      v.push_back(x.get<double>());
    }
  }
  return v;
}

// Draws of dispersion k over runs [0, n).
std::vector<std::vector<double>> draws(const Campaign& c, std::size_t k, int n, bool value) {
  std::vector<std::vector<double>> out;
  for (int i = 0; i < n; ++i) {
    const RunDraw d = draw_run(c, i);
    out.push_back(values_of(value ? d.values[k].value : d.values[k].offset));
  }
  return out;
}

struct Moments {
  double mean = 0.0, sigma = 0.0, min = INFINITY, max = -INFINITY;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) {
    m.mean += v;
    m.min = std::min(m.min, v);
    m.max = std::max(m.max, v);
  }
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.sigma += (v - m.mean) * (v - m.mean);
  m.sigma = std::sqrt(m.sigma / static_cast<double>(x.size() - 1));
  return m;
}

std::vector<double> column(const std::vector<std::vector<double>>& d, std::size_t i) {
  std::vector<double> c;
  for (const auto& r : d) c.push_back(r[i]);
  return c;
}

constexpr int kN = 4000;
// 4.5 standard errors: a false failure about once in 150 000 (the draws are
// deterministic anyway: a pass stays a pass).
constexpr double kZ = 4.5;

TEST(CampaignDraws, NormalHasItsMeanAndSigma) {
  const Campaign c = load_campaign(write_campaign("normal",
                                                  "  configuration:\n"
                                                  "    - path: chaser.mass_kg\n"
                                                  "      distribution: normal\n"
                                                  "      mean: 5.0\n"
                                                  "      sigma: 30.0\n"));
  const auto d = draws(c, 0, kN, false);
  const Moments m = moments(column(d, 0));
  EXPECT_NEAR(m.mean, 5.0, kZ * 30.0 / std::sqrt(kN));
  EXPECT_NEAR(m.sigma, 30.0, kZ * 30.0 / std::sqrt(2.0 * kN));
  // Applied as an offset to the scenario's 3000 kg.
  const auto v = draws(c, 0, 3, true);
  const auto o = draws(c, 0, 3, false);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(v[i][0], 3000.0 + o[i][0]);
}

TEST(CampaignDraws, TruncatedNormalStaysInsideItsBoundsWithTheTruncatedMoments) {
  const Campaign c = load_campaign(write_campaign("truncated",
                                                  "  orbital:\n"
                                                  "    - path: chaser.initial.r_CT_H_m\n"
                                                  "      distribution: truncated_normal\n"
                                                  "      sigma: [100.0, 50.0, 10.0]\n"
                                                  "      min: [-300.0, -50.0, 0.0]\n"
                                                  "      max: [300.0, 50.0, 30.0]\n"));
  const auto d = draws(c, 0, kN, false);
  const double sig[] = {100.0, 50.0, 10.0}, lo[] = {-300.0, -50.0, 0.0}, hi[] = {300.0, 50.0, 30.0};
  for (std::size_t a = 0; a < 3; ++a) {
    const Moments m = moments(column(d, a));
    EXPECT_GE(m.min, lo[a]);
    EXPECT_LE(m.max, hi[a]);
    // Moments of N(0, s) truncated to [lo, hi]: with alpha, beta the bounds
    // in sigmas and Z the kept mass,
    //   mean = s (phi(alpha) - phi(beta)) / Z,
    //   var  = s^2 (1 + (alpha phi(alpha) - beta phi(beta)) / Z - ((phi(a) - phi(b)) / Z)^2).
    auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); };
    auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    const double al = lo[a] / sig[a], be = hi[a] / sig[a];
    const double Z = Phi(be) - Phi(al);
    const double mean = sig[a] * (phi(al) - phi(be)) / Z;
    const double r = (phi(al) - phi(be)) / Z;
    const double sd = sig[a] * std::sqrt(1.0 + (al * phi(al) - be * phi(be)) / Z - r * r);
    EXPECT_NEAR(m.mean, mean, kZ * sd / std::sqrt(kN)) << "axis " << a;
    EXPECT_NEAR(m.sigma, sd, kZ * sd / std::sqrt(2.0 * kN)) << "axis " << a;
  }
}

TEST(CampaignDraws, UniformAndUniformIntegerCoverTheirRanges) {
  const Campaign c = load_campaign(write_campaign("uniform",
                                                  "  orbital:\n"
                                                  "    - path: orbit.arg_latitude_deg\n"
                                                  "      distribution: uniform\n"
                                                  "      min: -180.0\n"
                                                  "      max: 180.0\n"
                                                  "  buffers:\n"
                                                  "    - path: sim.actuator_delay_steps\n"
                                                  "      distribution: uniform_integer\n"
                                                  "      apply: set\n"
                                                  "      min: 1\n"
                                                  "      max: 3\n"));
  const auto u = column(draws(c, 0, kN, true), 0);
  const Moments m = moments(u);
  const double sd = 360.0 / std::sqrt(12.0);
  EXPECT_GE(m.min, -180.0);
  EXPECT_LT(m.max, 180.0);
  EXPECT_NEAR(m.mean, 0.0, kZ * sd / std::sqrt(kN));
  EXPECT_NEAR(m.sigma, sd, 0.02 * sd);
  int count[4] = {0, 0, 0, 0};
  for (const auto& v : draws(c, 1, kN, true)) {
    ASSERT_TRUE(v[0] == 1 || v[0] == 2 || v[0] == 3) << v[0];
    ++count[static_cast<int>(v[0])];
  }
  const double p = 1.0 / 3.0, se = std::sqrt(p * (1 - p) / kN);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(count[k] / double(kN), p, kZ * se) << k;
  // Integer keys get integer text.
  const std::string text = draw_run(c, 0).values[1].override_text;
  EXPECT_EQ(text.substr(text.find('=')).find('.'), std::string::npos) << text;
}

TEST(CampaignDraws, RandomDirectionIsIsotropicWithTheDrawnMagnitude) {
  const Campaign c = load_campaign(write_campaign("direction",
                                                  "  orbital:\n"
                                                  "    - path: chaser.initial.v_offset_CT_H_mps\n"
                                                  "      distribution: direction\n"
                                                  "      apply: set\n"
                                                  "      magnitude: {distribution: uniform, "
                                                  "min: 0.01, max: 0.02}\n"));
  const auto d = draws(c, 0, kN, false);
  std::vector<double> mag, ux, uy, uz;
  for (const auto& v : d) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    mag.push_back(n);
    ux.push_back(v[0] / n);
    uy.push_back(v[1] / n);
    uz.push_back(v[2] / n);
  }
  const Moments m = moments(mag);
  EXPECT_GE(m.min, 0.01);
  EXPECT_LE(m.max, 0.02);
  EXPECT_NEAR(m.mean, 0.015, kZ * (0.01 / std::sqrt(12.0)) / std::sqrt(kN));
  // A uniform direction: each component has mean 0 and variance 1/3.
  for (const auto* u : {&ux, &uy, &uz}) {
    const Moments mu = moments(*u);
    EXPECT_NEAR(mu.mean, 0.0, kZ * std::sqrt(1.0 / 3.0 / kN));
    EXPECT_NEAR(mu.sigma * mu.sigma, 1.0 / 3.0, kZ * std::sqrt(4.0 / 45.0 / kN));
  }
}

TEST(CampaignDraws, SmallRotationComposesWithTheNominalAttitude) {
  const Campaign c = load_campaign(write_campaign("rotation",
                                                  "  orbital:\n"
                                                  "    - path: chaser.initial.attitude_error_deg\n"
                                                  "      distribution: rotation\n"
                                                  "      angle_deg: {distribution: uniform, "
                                                  "min: 1.0, max: 5.0}\n"));
  const Vec3 nominal(2.0, -3.0, 5.0);  // config/nominal.yaml
  const Quat q0 = quat_from_rotation_vector(nominal * kDegToRad);
  std::vector<double> angles;
  for (int i = 0; i < 1000; ++i) {
    const RunDraw r = draw_run(c, i);
    const auto v = values_of(r.values[0].value);
    const auto o = values_of(r.values[0].offset);
    const Quat q = quat_from_rotation_vector(Vec3(v[0], v[1], v[2]) * kDegToRad);
    // q = q0 * dq with dq the drawn rotation vector: the angle between the
    // nominal and the dispersed attitude is the drawn angle.
    const double angle = rotation_angle(q0.conjugate() * q) * kRadToDeg;
    const double drawn = Vec3(o[0], o[1], o[2]).norm();
    EXPECT_NEAR(angle, drawn, 1e-9);
    const Quat dq = quat_from_rotation_vector(Vec3(o[0], o[1], o[2]) * kDegToRad);
    EXPECT_LT(rotation_angle((q0 * dq).conjugate() * q), 1e-12);
    angles.push_back(drawn);
  }
  const Moments m = moments(angles);
  EXPECT_GE(m.min, 1.0);
  EXPECT_LE(m.max, 5.0);
}

TEST(CampaignDraws, MatrixScaleAndRoundTo) {
  const Campaign c = load_campaign(write_campaign("matrix",
                                                  "  configuration:\n"
                                                  "    - path: chaser.inertia_kgm2\n"
                                                  "      distribution: uniform\n"
                                                  "      apply: scale\n"
                                                  "      min: -0.05\n"
                                                  "      max: 0.05\n"
                                                  "  buffers:\n"
                                                  "    - path: sensors.camera.delay_s\n"
                                                  "      distribution: uniform\n"
                                                  "      apply: set\n"
                                                  "      min: 0.3\n"
                                                  "      max: 0.8\n"
                                                  "      round_to: 0.01\n"));
  for (int i = 0; i < 50; ++i) {
    const RunDraw r = draw_run(c, i);
    const auto j = values_of(r.values[0].value);
    const double f = values_of(r.values[0].offset)[0];
    ASSERT_EQ(j.size(), 9u);
    EXPECT_DOUBLE_EQ(j[0], 2000.0 * (1 + f));
    EXPECT_DOUBLE_EQ(j[4], 4500.0 * (1 + f));
    EXPECT_EQ(j[1], 0.0);
    const double delay = values_of(r.values[1].value)[0];
    EXPECT_NEAR(delay * 100.0, std::round(delay * 100.0), 1e-9);
    EXPECT_GE(delay, 0.3);
    EXPECT_LE(delay, 0.8);
  }
  // The dispersed scenario reads: truth inertia scaled, flight software not.
  const RunDraw r = draw_run(c, 3);
  const Scenario s = dispersed_scenario(c, r);
  const double f = values_of(r.values[0].offset)[0];
  EXPECT_DOUBLE_EQ(s.world.chaser.inertia_B(0, 0), 2000.0 * (1 + f));
  EXPECT_DOUBLE_EQ(s.gnc.vehicle.inertia_B(0, 0), 2000.0);
  EXPECT_DOUBLE_EQ(s.gnc.attitude.J_B(0, 0), 2000.0);
  EXPECT_EQ(s.run.seed, r.sim_seed);
}

TEST(CampaignDraws, RunsDependOnSeedAndIndexOnly) {
  const std::string one =
      "  configuration:\n"
      "    - path: chaser.mass_kg\n"
      "      distribution: normal\n"
      "      sigma: 30.0\n";
  const std::string two = one +
                          "    - path: chaser.drag_coefficient\n"
                          "      distribution: uniform\n"
                          "      min: -0.1\n"
                          "      max: 0.1\n";
  const Campaign a = load_campaign(write_campaign("det_a", one));
  const Campaign b = load_campaign(write_campaign("det_b", two));
  // Any order, any number of times: the same draw.
  const RunDraw a7 = draw_run(a, 7);
  (void)draw_run(a, 3);
  EXPECT_EQ(draw_run(a, 7).overrides(), a7.overrides());
  EXPECT_NE(draw_run(a, 8).overrides(), a7.overrides());
  // Another dispersion added: the mass draws and the run seeds are unchanged.
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(draw_run(a, i).values[0].override_text, draw_run(b, i).values[0].override_text);
    EXPECT_EQ(draw_run(a, i).sim_seed, draw_run(b, i).sim_seed);
  }
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 1000; ++i) seeds.insert(run_sim_seed(7, i));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_NE(run_sim_seed(7, 0), run_sim_seed(8, 0));
}

TEST(CampaignFile, ProblemsAreReportedWithTheirPlace) {
  auto message = [](const std::string& file) {
    try {
      load_campaign(file);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(write_campaign("e1",
                                   "  configuration:\n"
                                   "    - path: chaser.mass_kg\n"
                                   "      distribution: normal\n"
                                   "      sigmaa: 3\n"))
                .find("campaign.yaml:7:7: dispersions.configuration[0].sigma is required"),
            std::string::npos);
  EXPECT_NE(message(write_campaign("e2",
                                   "  configuration:\n"
                                   "    - path: chaser.mass_kg\n"
                                   "      distribution: gaussian\n"))
                .find("campaign.yaml:8:21: dispersions.configuration[0].distribution must be one "
                      "of"),
            std::string::npos);
  EXPECT_NE(message(write_campaign("e3",
                                   "  configurations:\n"
                                   "    - path: chaser.mass_kg\n"))
                .find("campaign.yaml:6:3: dispersions.configurations is not a known key"),
            std::string::npos);
  EXPECT_NE(message(write_campaign("e4",
                                   "  sensors:\n"
                                   "    - path: sensors.lidar.position_BG_m\n"
                                   "      distribution: normal\n"
                                   "      sigma: 0.01\n"))
                .find("has no numeric value there to add to"),
            std::string::npos);
  EXPECT_NE(message(write_campaign("e5",
                                   "  configuration:\n"
                                   "    - path: chaser.mass_kg\n"
                                   "      distribution: uniform\n"
                                   "      min: -4000\n"
                                   "      max: -3500\n"))
                .find("run 0's dispersed scenario is invalid: --set chaser.mass_kg="),
            std::string::npos);
  EXPECT_NE(message(write_campaign("e6",
                                   "  configuration:\n"
                                   "    - path: chaser.mass_kg\n"
                                   "      distribution: truncated_normal\n"
                                   "      sigma: 1\n"
                                   "      min: 5\n"
                                   "      max: 6\n"))
                .find("keeps less than 1 %"),
            std::string::npos);
}

TEST(CampaignFile, TheShippedCampaignLoadsAndCoversTheFiveClasses) {
  const Campaign c = load_campaign(kConfig + "/montecarlo.yaml");
  std::set<std::string> classes;
  for (const auto& d : c.dispersions) classes.insert(d.klass);
  EXPECT_EQ(classes,
            (std::set<std::string>{"orbital", "configuration", "actuators", "sensors", "buffers"}));
  // A few runs' scenarios are all valid.
  for (int i = 0; i < 20; ++i) EXPECT_NO_THROW(dispersed_scenario(c, draw_run(c, i))) << i;
}

// ------------------------------------------------------------------ runner

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// summary.json without its wall-clock line.
std::string without_wall_time(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("\"wall_time_s\"") == std::string::npos) out += line + "\n";
  }
  return out;
}

class TinyCampaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    campaign_ = new Campaign(
        load_campaign(kConfig + "/montecarlo.yaml", {"sim.duration_s=200", "sim.log_rate_hz=1"}));
    campaign_->runs = 4;
  }
  static void TearDownTestSuite() { delete campaign_; }
  static fs::path fresh(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("rvd_mc_" + name);
    fs::remove_all(d);
    return d;
  }
  static CampaignOutcome run(const fs::path& dir, int jobs, std::int64_t first = 0,
                             std::int64_t last = 4, bool force = false) {
    CampaignOptions o;
    o.output_dir = dir.string();
    o.jobs = jobs;
    o.first = first;
    o.last = last;
    o.force = force;
    o.progress = false;
    return run_campaign(*campaign_, o);
  }
  static Campaign* campaign_;
};
Campaign* TinyCampaign::campaign_ = nullptr;

TEST_F(TinyCampaign, OneThreadAndTwoGiveTheSameFilesAndARunAloneReproducesItsFolder) {
  const fs::path one = fresh("jobs1"), two = fresh("jobs2"), alone = fresh("alone");
  const CampaignOutcome a = run(one, 1);
  const CampaignOutcome b = run(two, 2);
  EXPECT_EQ(a.ran, 4);
  EXPECT_EQ(b.ran, 4);
  EXPECT_EQ(read(one / "campaign.json"), read(two / "campaign.json"));
  EXPECT_EQ(read(one / "report.md"), read(two / "report.md"));
  EXPECT_EQ(fs::exists(one / "campaign.h5"), fs::exists(two / "campaign.h5"));
  if (fs::exists(one / "campaign.h5")) {  // built with libhdf5
    EXPECT_EQ(read(one / "campaign.h5"), read(two / "campaign.h5"));
  }
  for (int i = 0; i < 4; ++i) {
    const fs::path r1 = one / "runs" / run_folder_name(i), r2 = two / "runs" / run_folder_name(i);
    EXPECT_EQ(without_wall_time(read(r1 / "summary.json")),
              without_wall_time(read(r2 / "summary.json")));
    EXPECT_EQ(read(r1 / "dispersions.json"), read(r2 / "dispersions.json"));
    EXPECT_EQ(read(r1 / "scenario.yaml"), read(r2 / "scenario.yaml"));
    EXPECT_EQ(read(r1 / "trajectory.csv"), read(r2 / "trajectory.csv"));
  }
  // Run 2 alone, as `rvdsim mc --run 2` does.
  const CampaignOutcome c = run(alone, 1, 2, 3, true);
  EXPECT_EQ(c.ran, 1);
  const fs::path r1 = one / "runs" / run_folder_name(2), r3 = alone / "runs" / run_folder_name(2);
  EXPECT_EQ(without_wall_time(read(r1 / "summary.json")),
            without_wall_time(read(r3 / "summary.json")));
  EXPECT_EQ(read(r1 / "dispersions.json"), read(r3 / "dispersions.json"));
  EXPECT_EQ(read(r1 / "scenario.yaml"), read(r3 / "scenario.yaml"));
  EXPECT_EQ(read(r1 / "trajectory.csv"), read(r3 / "trajectory.csv"));
  // 0 to 190 s every 10 s, and the end at 200 s: a header and 21 rows.
  const std::string t = read(r1 / "trajectory.csv");
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 22);
  // The runs differ from each other.
  EXPECT_NE(read(one / "runs" / run_folder_name(0) / "dispersions.json"),
            read(one / "runs" / run_folder_name(1) / "dispersions.json"));
  const auto agg = nlohmann::json::parse(read(one / "campaign.json"));
  EXPECT_EQ(agg["runs_finished"], 4);
  EXPECT_EQ(agg["runs"].size(), 4u);
  // 200 s runs end on the time-out: four failures of one cause.
  EXPECT_EQ(agg["failures_by_cause"]["timeout"]["count"], 4);
}

TEST_F(TinyCampaign, ResumeRunsOnlyWhatIsMissing) {
  const fs::path dir = fresh("resume");
  EXPECT_EQ(run(dir, 2).ran, 4);
  const std::string aggregate = read(dir / "campaign.json");
  const std::string kept = read(dir / "runs" / run_folder_name(0) / "summary.json");
  fs::remove_all(dir / "runs" / run_folder_name(1));
  // A half-written folder of an interrupted run is not a finished run.
  fs::create_directories(dir / "runs" / ".000001.tmp.1" / "summary.json");
  const CampaignOutcome again = run(dir, 2);
  EXPECT_EQ(again.ran, 1);
  EXPECT_EQ(again.skipped, 3);
  EXPECT_EQ(read(dir / "campaign.json"), aggregate);
  EXPECT_EQ(read(dir / "runs" / run_folder_name(0) / "summary.json"), kept);  // untouched
  EXPECT_FALSE(fs::exists(dir / "runs" / ".000001.tmp.1"));  // cleaned when run 1 was flown
  EXPECT_EQ(run(dir, 2).ran, 0);
  // The folder belongs to this campaign: other options are refused.
  Campaign other = *campaign_;
  other.overrides.push_back("sim.duration_s=300");
  CampaignOptions o;
  o.output_dir = dir.string();
  o.first = 0;
  o.last = 4;
  o.progress = false;
  EXPECT_THROW(run_campaign(other, o), ConfigError);
  // A range for a batch scheduler, then the rest.
  const fs::path split = fresh("split");
  EXPECT_EQ(run(split, 1, 0, 2).ran, 2);
  EXPECT_EQ(run(split, 1, 2, 4).ran, 2);
  EXPECT_EQ(read(split / "campaign.json"), aggregate);
}

TEST(CampaignAggregate, WilsonIntervalAndPercentiles) {
  // Known values: 95 of 100 -> [0.8883, 0.9785]; 0 of 10 -> [0, 0.2775].
  auto [lo, hi] = wilson_interval(95, 100);
  EXPECT_NEAR(lo, 0.88829, 1e-4);
  EXPECT_NEAR(hi, 0.97847, 1e-4);
  std::tie(lo, hi) = wilson_interval(0, 10);
  EXPECT_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.27753, 1e-4);
  const std::vector<double> v = {1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 50), 3.0);
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 95), 4.8);  // numpy.percentile
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 100), 5.0);
}

}  // namespace
}  // namespace rvd

namespace rvd {
namespace {

// chaser.initial.v_offset_CT_H_mps adds to the initial relative velocity in
// both truths, natural drift or not.
TEST(InitialVelocityOffset, AddsToTheHillVelocityInBothTruths) {
  const std::string nominal = kConfig + "/nominal.yaml";
  for (const char* truth : {"sim.truth=cw", "sim.truth=nonlinear"}) {
    const Scenario base = load_scenario(nominal, {truth});
    const Scenario off =
        load_scenario(nominal, {truth, "chaser.initial.v_offset_CT_H_mps=[0.01, -0.02, 0.005]"});
    const World a(base.world), b(off.world);
    const Vec3 dv = b.truth().v_CT_H - a.truth().v_CT_H;
    EXPECT_NEAR((dv - Vec3(0.01, -0.02, 0.005)).norm(), 0.0, 1e-9) << truth;
    EXPECT_NEAR((b.truth().r_CT_H - a.truth().r_CT_H).norm(), 0.0, 1e-6) << truth;
  }
}

}  // namespace
}  // namespace rvd

// The navigation filters inside the flight software, fed by the simulator's
// sensor models: consistency over seeded runs (NEES, NIS), the validation of
// the messages (stale counters, outliers) and the hand-over between relative
// sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/rotation.h"
#include "gnc/flight_software.h"
#include "gnc/nav/kalman.h"
#include "mission/scenario.h"
#include "sim/world.h"

namespace rvd {
namespace {

const std::string kNominal = std::string(RVDSIM_SOURCE_DIR) + "/config/nominal.yaml";

// Free drift 3 km behind the target on its orbit, both relative sensors in
// range, no manoeuvre (the raise never starts).
std::vector<std::string> free_drift_at_s2(std::vector<std::string> more = {}) {
  std::vector<std::string> all = {
      "chaser.initial.r_CT_H_m=[-3000, 0, 0]",
      "chaser.initial.attitude_error_deg=[0.2, -0.3, 0.5]",
      "chaser.initial.rate_error_deg_s=[0, 0, 0]",
      "gnc.plan.legs.0.min_duration_s=1e9",
      "gnc.navigation=filter",
  };
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

// The same with the errors a filter cannot see removed: per-run sensor
// biases and mountings (constants the filters do not estimate), and the
// process noise of the orbit and relative filters matched to the simulated
// world of this test (no thrust; J2 and the exact relative motion are
// modelled, drag and solar pressure are ~5e-8 m/s^2 absolute and ~1e-7 m/s^2
// differential, nearly constant over the 600 s).
std::vector<std::string> white_errors_only(std::uint64_t seed) {
  return free_drift_at_s2({
      "sim.seed=" + std::to_string(seed),
      "sensors.radio_finder.bias_sigma_at_min_range=[0, 0, 0]",
      "sensors.radio_finder.bias_sigma_at_max_range=[0, 0, 0]",
      "sensors.lidar.bias_sigma_at_min_range=[0, 0, 0]",
      "sensors.lidar.bias_sigma_at_max_range=[0, 0, 0]",
      "sensors.star_tracker.mounting_error_sigma_rad=0",
      "gnc.navigation_filter.orbit_accel_psd_m2_s3=1e-12",
      "gnc.navigation_filter.relative_accel_psd_m2_s3=1e-12",
  });
}

// Runs the world and the flight software in lockstep, calling `at` before
// every step with the frame's tick.
template <class Callback>
void fly(const Scenario& s, double duration_s, Callback at) {
  World world(s.world);
  FlightSoftware fsw(s.gnc);
  const Ticks end = static_cast<Ticks>(std::llround(duration_s / s.world.step_s));
  for (Ticks k = 0; k < end; ++k) {
    const SensorFrame frame = world.sense();
    world.actuate(fsw.step(frame));
    at(k, world, fsw);
    world.step();
  }
}

double nees(const Eigen::VectorXd& e, const Eigen::MatrixXd& P) {
  return e.dot(P.ldlt().solve(e));
}

TEST(NavigationInTheLoop, FiltersAreConsistentOverSeededRuns) {
  // 20 runs of 600 s. NEES at 6 epochs per filter, averaged over the runs:
  // chi-square with dof x runs degrees of freedom, two-sided 95 % with a
  // Bonferroni split over the epochs. NIS: the time average of each
  // filter's update NIS over all runs, chi-square with dof x count.
  constexpr int kRuns = 20;
  const std::vector<double> epochs = {100, 200, 300, 400, 500, 600};
  const double per_epoch = 0.05 / static_cast<double>(epochs.size());
  struct Sums {
    std::vector<double> relative, orbit, attitude;
  } sums{std::vector<double>(epochs.size()), std::vector<double>(epochs.size()),
         std::vector<double>(epochs.size())};
  double relative_nis = 0.0, orbit_nis = 0.0, attitude_nis = 0.0;
  long relative_n = 0, orbit_n = 0, attitude_n = 0;
  for (int run = 0; run < kRuns; ++run) {
    const Scenario s = load_scenario(kNominal, white_errors_only(100 + run));
    Quat q_NB_previous = Quat::Identity();
    fly(s, epochs.back() + 0.5, [&](Ticks k, const World& w, const FlightSoftware& f) {
      const Navigation& nav = f.navigation();
      const NavStepReport& rep = nav.last_report();
      if (rep.relative.applied()) relative_nis += rep.relative.nis, ++relative_n;
      if (rep.orbit.applied()) orbit_nis += rep.orbit.nis, ++orbit_n;
      if (rep.attitude.applied()) attitude_nis += rep.attitude.nis, ++attitude_n;
      const TruthState& t = w.truth();
      for (std::size_t e = 0; e < epochs.size(); ++e) {
        if (k != static_cast<Ticks>(std::llround(epochs[e] / s.world.step_s))) continue;
        // The filters were propagated to this tick (a propagation tick).
        const RelativeEkf& rel = nav.relative_filter();
        ASSERT_NEAR(rel.time_s(), t.time_s, 1e-9);
        Vec6 x_true;
        x_true << t.r_CT_H, t.v_CT_H;
        sums.relative[e] += nees(rel.state() - x_true, rel.covariance());
        const OrbitEkf& orb = nav.orbit_filter();
        ASSERT_NEAR(orb.time_s(), t.time_s, 1e-9);
        sums.orbit[e] += nees(orb.state() - t.rv_CN_N, orb.covariance());
        // The attitude filter runs at the gyro's time of validity, one base
        // step back: compare with the truth of the previous step.
        const AttitudeEkf& att = nav.attitude_filter();
        ASSERT_NEAR(att.time_s(), t.time_s - s.world.step_s, 1e-9);
        const Vec3 dtheta = rotation_vector(att.q_NB().conjugate() * q_NB_previous);
        sums.attitude[e] += nees(dtheta, att.covariance().topLeftCorner<3, 3>());
      }
      q_NB_previous = t.q_NB;
    });
  }
  auto check_nees = [&](const std::vector<double>& sum, int dof, const char* name) {
    const double lo = chi_square_quantile(per_epoch / 2.0, dof * kRuns) / kRuns;
    const double hi = chi_square_quantile(1.0 - per_epoch / 2.0, dof * kRuns) / kRuns;
    std::printf("%s [%.3f, %.3f]:", name, lo, hi);
    for (double v : sum) std::printf(" %.3f", v / kRuns);
    std::printf("\n");
    for (std::size_t e = 0; e < epochs.size(); ++e) {
      const double anees = sum[e] / kRuns;
      EXPECT_GT(anees, lo) << name << " at t = " << epochs[e];
      EXPECT_LT(anees, hi) << name << " at t = " << epochs[e];
    }
  };
  check_nees(sums.relative, 6, "relative NEES");
  check_nees(sums.orbit, 6, "orbit NEES");
  check_nees(sums.attitude, 3, "attitude NEES");
  auto check_nis = [&](double sum, long n, int dof, const char* name) {
    ASSERT_GT(n, 1000) << name;
    const double lo = chi_square_quantile(0.025, static_cast<int>(dof * n)) / n;
    const double hi = chi_square_quantile(0.975, static_cast<int>(dof * n)) / n;
    std::printf("%s over %ld updates: %.4f [%.4f, %.4f]\n", name, n, sum / n, lo, hi);
    EXPECT_GT(sum / n, lo) << name;
    EXPECT_LT(sum / n, hi) << name;
  };
  check_nis(relative_nis, relative_n, 3, "relative NIS");
  check_nis(orbit_nis, orbit_n, 6, "orbit NIS");
  check_nis(attitude_nis, attitude_n, 3, "attitude NIS");
}

TEST(NavigationInTheLoop, LidarTakesOverFromTheRadioFinder) {
  const Scenario s = load_scenario(kNominal, free_drift_at_s2());
  RelativeSource source = RelativeSource::kNone;
  fly(s, 20.0, [&](Ticks, const World&, const FlightSoftware& f) {
    source = f.navigation().solution().relative_source;
  });
  EXPECT_EQ(source, RelativeSource::kLidar);
}

TEST(NavigationInTheLoop, FrozenSensorIsStaleAndTheNextOneTakesOver) {
  // A frozen lidar repeats its counter: after its first message nothing it
  // sends is fused, and the radio finder takes over once the hand-over
  // time-out has passed.
  const Scenario s = load_scenario(kNominal, free_drift_at_s2({"sensors.lidar.freeze=true"}));
  RelativeSource source = RelativeSource::kNone;
  std::uint64_t updates_at_10s = 0, updates_at_60s = 0;
  fly(s, 60.0, [&](Ticks k, const World&, const FlightSoftware& f) {
    const NavSolution& n = f.navigation().solution();
    source = n.relative_source;
    if (k == 1000) updates_at_10s = n.relative_updates;
    if (k == 5999) updates_at_60s = n.relative_updates;
  });
  EXPECT_EQ(source, RelativeSource::kRadioFinder);
  // One radio-finder update per second from the hand-over on (the lidar's
  // frozen messages add none).
  EXPECT_NEAR(static_cast<double>(updates_at_60s - updates_at_10s), 50.0, 1.0);
}

TEST(NavigationInTheLoop, GpsBiasStepIsGatedAndTheOrbitEstimateHolds) {
  // A 300 m jump of every GPS fix from t = 120 s: the orbit filter's
  // innovation gate refuses them, the estimate coasts on its dynamics.
  const Scenario s =
      load_scenario(kNominal, free_drift_at_s2({"sensors.gps.position_bias_step_m=[300, 0, 0]",
                                                "sensors.gps.bias_step_from_s=120"}));
  std::uint64_t outliers_before = 0, outliers_after = 0;
  double worst_error_m = 0.0;
  fly(s, 240.0, [&](Ticks k, const World& w, const FlightSoftware& f) {
    const Navigation& nav = f.navigation();
    if (k == 11900) outliers_before = nav.orbit_filter().outliers_rejected();
    outliers_after = nav.orbit_filter().outliers_rejected();
    if (k > 11900 && k % 10 == 0) {
      const double e = (nav.orbit_filter().r_N() - w.truth().rv_CN_N.head<3>()).norm();
      worst_error_m = std::max(worst_error_m, e);
    }
  });
  EXPECT_EQ(outliers_before, 0u);
  EXPECT_GE(outliers_after, 115u);  // one per fix from 121 s (delivered 1 s late)
  EXPECT_LT(worst_error_m, 10.0);
}

}  // namespace
}  // namespace rvd

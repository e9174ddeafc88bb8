// Campaign throughput: runs per hour of the shipped Monte Carlo campaign
// (config/montecarlo.yaml: the nominal mission with every dispersion, the
// nonlinear truth, all sensor errors and filter navigation) on this machine,
// with one and two worker threads. Each iteration flies four fresh runs into
// a temporary folder (nothing is skipped), so the figure includes writing the
// run folders and the aggregate.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "mission/campaign.h"

namespace {

const std::string kCampaign = std::string(RVDSIM_SOURCE_DIR) + "/config/montecarlo.yaml";
constexpr int kRunsPerIteration = 4;

void BM_CampaignThroughput(benchmark::State& state) {
  const rvd::Campaign campaign = rvd::load_campaign(kCampaign);
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "rvdsim_bench_campaign";
  rvd::CampaignOptions options;
  options.output_dir = folder.string();
  options.jobs = static_cast<int>(state.range(0));
  options.first = 0;
  options.last = kRunsPerIteration;
  options.force = true;
  options.progress = false;
  std::int64_t runs = 0;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const rvd::CampaignOutcome outcome = rvd::run_campaign(campaign, options);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    runs += outcome.ran;
    benchmark::DoNotOptimize(outcome.failed);
  }
  std::filesystem::remove_all(folder);
  // A plain number (not a rate, which the library would print per second).
  state.counters["runs_per_hour"] = static_cast<double>(runs) * 3600.0 / wall_s;
}
BENCHMARK(BM_CampaignThroughput)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

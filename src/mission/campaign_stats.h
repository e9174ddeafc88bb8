// Statistics of a campaign's metrics: the success rate's confidence
// interval, percentiles, and the summary of one metric over the runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

namespace rvd {

// Wilson score interval of k successes in n trials at the normal quantile z.
std::pair<double, double> wilson_interval(std::int64_t k, std::int64_t n, double z = 1.959963985);

// Linear-interpolated percentile (numpy's default) of sorted values, p in [0, 100].
double percentile_sorted(const std::vector<double>& sorted, double p);

// One run's value of a metric.
struct RunSample {
  std::int64_t run;
  std::uint64_t seed;
  double value;
};

// samples, mean, sigma, min, percentiles (5, 50, 95, 99), max and the
// `worst` runs (largest values, the lower run first among equals).
nlohmann::ordered_json stats_of(std::vector<RunSample> s, std::size_t worst = 5);

}  // namespace rvd

#include "mission/campaign_stats.h"

#include <algorithm>
#include <cmath>

namespace rvd {

std::pair<double, double> wilson_interval(std::int64_t k, std::int64_t n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double percentile_sorted(const std::vector<double>& v, double p) {
  if (v.empty()) return NAN;
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// mean, sigma, percentiles and the worst runs (largest values) of a metric.
nlohmann::ordered_json stats_of(std::vector<RunSample> s, std::size_t worst) {
  nlohmann::ordered_json j;
  j["samples"] = s.size();
  if (s.empty()) return j;
  std::vector<double> v;
  double sum = 0.0;
  for (const auto& x : s) {
    v.push_back(x.value);
    sum += x.value;
  }
  std::sort(v.begin(), v.end());
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  j["mean"] = mean;
  j["sigma"] = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  j["min"] = v.front();
  j["p5"] = percentile_sorted(v, 5);
  j["p50"] = percentile_sorted(v, 50);
  j["p95"] = percentile_sorted(v, 95);
  j["p99"] = percentile_sorted(v, 99);
  j["max"] = v.back();
  std::stable_sort(s.begin(), s.end(), [](const RunSample& a, const RunSample& b) {
    return a.value != b.value ? a.value > b.value : a.run < b.run;
  });
  nlohmann::ordered_json w = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < std::min(worst, s.size()); ++i) {
    w.push_back({{"run", s[i].run}, {"seed", s[i].seed}, {"value", s[i].value}});
  }
  j["worst"] = w;
  return j;
}

}  // namespace rvd

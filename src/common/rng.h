// Random streams. One seed per run; each model draws from its own stream,
// derived from (seed, stream name), so adding a model never changes another
// model's numbers. Generator: xoshiro256++ seeded through splitmix64; the
// normal deviate is our own Box-Muller so results do not depend on the
// standard library's distribution implementations.
#pragma once

#include <cstdint>
#include <string_view>

namespace rvd {

class Rng {
 public:
  Rng(std::uint64_t seed, std::string_view stream_name);
  explicit Rng(std::uint64_t seed);

  std::uint64_t next_u64();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  double normal();                       // N(0, 1)
  double normal(double mean, double sigma);

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// FNV-1a hash of a stream name, used to derive stream seeds.
std::uint64_t stream_hash(std::string_view name);

}  // namespace rvd

// Thruster pulse-width modulation (thesis Eq. 2.76-2.78, with two fixes: the
// the corrected period factor (docs/thesis-corrections.md) in Eq. 2.76, and a strict "<" in
// Eq. 2.78).
#include "gnc/control/pwm.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rvd {
namespace {

void check_timing(const PwmParams& p, const char* who) {
  if (!std::isfinite(p.period_s) || !(p.period_s > 0.0))
    throw RuntimeError(std::string(who) + ": period_s must be finite and > 0");
  if (!std::isfinite(p.min_on_s) || p.min_on_s < 0.0)
    throw RuntimeError(std::string(who) + ": min_on_s must be finite and >= 0");
}

// Eq. 2.77: saturate at the period, drop pulses shorter than the minimum
// on-time (the valve cannot open and close that fast).
double clip_on_time(double t_on, const PwmParams& p) {
  if (t_on >= p.period_s) return p.period_s;
  if (t_on < p.min_on_s) return 0.0;
  return t_on;
}

}  // namespace

double pwm_on_time(double requested, double maximum, const PwmParams& params) {
  check_timing(params, "pwm_on_time");
  if (!std::isfinite(maximum) || !(maximum > 0.0))
    throw RuntimeError("pwm_on_time: maximum must be finite and > 0");
  if (!std::isfinite(requested)) throw RuntimeError("pwm_on_time: request must be finite");
  // Eq. 2.76 with the correction (docs/thesis-corrections.md): the duty |F_req| / F_max is a
  // fraction of the modulation period, so the on-time is that fraction times the period.
  return clip_on_time(params.period_s * std::abs(requested) / maximum, params);
}

PwmModulator::PwmModulator(const PwmParams& params) : params_(params), period_ticks_(0) {
  check_timing(params, "PwmModulator");
  if (!std::isfinite(params.step_s) || !(params.step_s > 0.0))
    throw RuntimeError("PwmModulator: step_s must be finite and > 0");
  // Cycles start on ticks, so the period must be a whole number of steps.
  const double n = params.period_s / params.step_s;
  const double n_round = std::round(n);
  if (n_round < 1.0 || std::abs(n - n_round) > 1e-9 * n_round)
    throw RuntimeError("PwmModulator: period_s (" + std::to_string(params.period_s) +
                       ") must be a positive whole number of step_s (" +
                       std::to_string(params.step_s) + ")");
  period_ticks_ = static_cast<Ticks>(n_round);
}

void PwmModulator::start_cycle(Ticks cycle_start,
                               const std::array<double, kThrusterCount>& on_time_s) {
  std::array<Ticks, kThrusterCount> steps{};
  for (int i = 0; i < kThrusterCount; ++i) {
    const double t = on_time_s[i];
    if (!std::isfinite(t) || t < 0.0)
      throw RuntimeError("PwmModulator: on-time of thruster " + std::to_string(i) +
                         " must be finite and >= 0, got " + std::to_string(t));
    // Eq. 2.77 again (the allocator hands over unclipped times), then round to
    // the nearest base step: the valve can only change state on a tick. The
    // rounding error is at most half a step per cycle, and an on-time that
    // rounds to zero steps never opens the valve.
    const Ticks n = std::llround(clip_on_time(t, params_) / params_.step_s);
    steps[i] = std::clamp<Ticks>(n, 0, period_ticks_);
  }
  // Commit only once every entry is valid, so a throw leaves the old cycle.
  on_steps_ = steps;
  cycle_start_ = cycle_start;
}

void PwmModulator::start_allocated_cycle(Ticks cycle_start,
                                         std::array<double, kThrusterCount> on_time_s) {
  for (double& t_on : on_time_s) t_on = pwm_on_time(t_on, params_.period_s, params_);
  start_cycle(cycle_start, on_time_s);
}

std::array<bool, kThrusterCount> PwmModulator::valves(Ticks tick) const {
  // Eq. 2.78 with a strict bound: open for exactly n steps, ticks
  // cycle_start .. cycle_start + n - 1. The printed "<=" would open every
  // valve for one step even with t_on = 0.
  const Ticks k = tick - cycle_start_;
  std::array<bool, kThrusterCount> open{};
  for (int i = 0; i < kThrusterCount; ++i) open[i] = k >= 0 && k < on_steps_[i];
  return open;
}

}  // namespace rvd

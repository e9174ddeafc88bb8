// Pulse-width modulation of the on/off thrusters (thesis Eq. 2.76-2.78, with
// the correction t_on = Dt_mod |F_req| / F_max). Each modulation cycle of
// length period_s starts at a multiple of the period; the on-time of each
// thruster is clipped to [min_on_s, period_s] (below min_on_s: off), then
// quantised to whole base steps, and the valve is open for the first n steps
// of the cycle.
#pragma once

#include <array>

#include "link/frames.h"

namespace rvd {

struct PwmParams {
  double period_s = 1.0;
  double min_on_s = 0.02;
  double step_s = 0.01;  // base step of the flight software clock
};

// Eq. 2.76-2.77: on-time for a duty request |F_req| / F_max.
double pwm_on_time(double requested, double maximum, const PwmParams& params);

class PwmModulator {
 public:
  explicit PwmModulator(const PwmParams& params);

  // Start a cycle at tick `cycle_start` with the given on-times [s].
  void start_cycle(Ticks cycle_start, const std::array<double, kThrusterCount>& on_time_s);
  // Start a cycle from the allocator's on-times (gnc/control/allocation.h):
  // each is taken as the duty |F_req| / F_max of its thrusters times the
  // period, and Eq. 2.76-2.77 (pwm_on_time) applied to it here, the one
  // place of the on-time rule, before start_cycle.
  void start_allocated_cycle(Ticks cycle_start, std::array<double, kThrusterCount> on_time_s);
  // Eq. 2.78 valve states for the given tick.
  std::array<bool, kThrusterCount> valves(Ticks tick) const;
  // Ticks per cycle.
  Ticks period_ticks() const { return period_ticks_; }
  // The on-steps actually commanded in the current cycle, per thruster.
  const std::array<Ticks, kThrusterCount>& on_steps() const { return on_steps_; }

 private:
  PwmParams params_;
  Ticks period_ticks_;
  Ticks cycle_start_ = 0;
  std::array<Ticks, kThrusterCount> on_steps_{};
};

}  // namespace rvd

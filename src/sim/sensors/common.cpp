#include "sim/sensors/common.h"

#include <algorithm>
#include <string>

namespace rvd {
namespace {

// x / step as a whole number of steps, or RuntimeError naming `what`.
Ticks whole_steps(double x, double step, const char* what) {
  const double n = x / step;
  const double r = std::round(n);
  if (!std::isfinite(n) || std::abs(n - r) > 1e-9 * std::max(1.0, std::abs(n))) {
    throw RuntimeError(std::string("sensor timing: ") + what + " (" + std::to_string(x) +
                       " s) is not a whole number of base steps (" + std::to_string(step) + " s)");
  }
  return static_cast<Ticks>(r);
}

}  // namespace

SensorTiming make_sensor_timing(double base_step_s, double rate_hz, double phase_s,
                                double delay_s) {
  if (!(base_step_s > 0.0) || !std::isfinite(base_step_s)) {
    throw RuntimeError("sensor timing: base step must be > 0");
  }
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw RuntimeError("sensor timing: rate must be > 0");
  }
  SensorTiming t;
  t.base_step_s = base_step_s;
  t.period_ticks = whole_steps(1.0 / rate_hz, base_step_s, "update period");
  t.phase_ticks = whole_steps(phase_s, base_step_s, "phase");
  t.delay_ticks = whole_steps(delay_s, base_step_s, "delay");
  validate_sensor_timing(t);
  return t;
}

void validate_sensor_timing(const SensorTiming& t) {
  if (!(t.base_step_s > 0.0) || !std::isfinite(t.base_step_s)) {
    throw RuntimeError("sensor timing: base_step_s must be > 0");
  }
  if (t.period_ticks < 1) throw RuntimeError("sensor timing: period_ticks must be >= 1");
  if (t.phase_ticks < 0 || t.phase_ticks >= t.period_ticks) {
    throw RuntimeError("sensor timing: phase_ticks must be in [0, period_ticks)");
  }
  if (t.delay_ticks < 0) throw RuntimeError("sensor timing: delay_ticks must be >= 0");
}

GaussMarkovStep gauss_markov_step(double sigma, double tau_s, double dt_s) {
  if (!(sigma >= 0.0) || !std::isfinite(sigma)) {
    throw RuntimeError("Gauss-Markov: sigma must be >= 0");
  }
  if (!(tau_s > 0.0)) throw RuntimeError("Gauss-Markov: correlation time must be > 0");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw RuntimeError("Gauss-Markov: dt must be > 0");
  GaussMarkovStep s;
  if (std::isinf(tau_s)) return s;  // random constant
  s.phi = std::exp(-dt_s / tau_s);
  // 1 - phi^2 through expm1 keeps its precision when dt << tau.
  s.noise = sigma * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s));
  return s;
}

void validate_adc(const AdcParams& adc, const char* what) {
  const std::string name(what);
  if (!(adc.full_scale > 0.0)) throw RuntimeError(name + ": full scale must be > 0");
  if (adc.bits != 0 && (adc.bits < 2 || adc.bits > 53)) {
    throw RuntimeError(name + ": word length must be 0 (off) or 2..53 bits");
  }
  if (adc.bits != 0 && !std::isfinite(adc.full_scale)) {
    throw RuntimeError(name + ": a quantised output needs a finite full scale");
  }
}

double adc_lsb(const AdcParams& adc) {
  return std::ldexp(adc.full_scale, 1 - adc.bits);
}

AdcConverter make_adc_converter(const AdcParams& adc) {
  AdcConverter c;
  c.full_scale = adc.full_scale;
  c.bits = adc.bits;
  if (adc.bits != 0) {
    c.lsb = adc_lsb(adc);
    c.top = std::ldexp(1.0, adc.bits - 1);
  }
  return c;
}

double adc_convert(const AdcParams& adc, double x) {
  return adc_convert(make_adc_converter(adc), x);
}

double linear_in_range(double range_m, double min_range_m, double max_range_m, double at_min,
                       double at_max) {
  if (!(max_range_m > min_range_m)) return at_min;
  const double f = std::clamp((range_m - min_range_m) / (max_range_m - min_range_m), 0.0, 1.0);
  return at_min + f * (at_max - at_min);
}

Quat rotation_quat(const Vec3& theta) {
  const double angle = theta.norm();
  if (angle < 1e-300) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, theta / angle));
}

}  // namespace rvd

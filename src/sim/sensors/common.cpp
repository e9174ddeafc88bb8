#include "sim/sensors/common.h"

#include <algorithm>
#include <string>

namespace rvd {
namespace {}  // namespace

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

}  // namespace rvd

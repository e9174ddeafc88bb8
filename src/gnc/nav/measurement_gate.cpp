#include "gnc/nav/measurement_gate.h"

#include <cmath>

#include "common/error.h"

namespace rvd {

const char* to_string(GateVerdict v) {
  switch (v) {
    case GateVerdict::kAccepted:
      return "accepted";
    case GateVerdict::kBadStatus:
      return "bad_status";
    case GateVerdict::kStale:
      return "stale";
    case GateVerdict::kNotNewer:
      return "not_newer";
    case GateVerdict::kTooOld:
      return "too_old";
    case GateVerdict::kFromFuture:
      return "from_future";
    case GateVerdict::kNotFinite:
      return "not_finite";
    case GateVerdict::kCount:
      break;
  }
  return "?";
}

MeasurementGate::MeasurementGate(const MeasurementGateParams& params) : params_(params) {
  if (!(params.max_age_s >= 0.0) || !(params.max_lead_s >= 0.0))
    throw RuntimeError("MeasurementGate: max_age_s and max_lead_s must be >= 0");
}

GateVerdict MeasurementGate::record(GateVerdict v) {
  ++counts_[static_cast<std::size_t>(v)];
  return v;
}

GateVerdict MeasurementGate::check_counter(std::uint8_t status, std::uint32_t counter) {
  if ((status_bit(status) & params_.accepted_status_mask) == 0)
    return record(GateVerdict::kBadStatus);
  if (has_last_ && counter == last_counter_) return record(GateVerdict::kStale);
  has_last_ = true;
  last_counter_ = counter;
  return record(GateVerdict::kAccepted);
}

GateVerdict MeasurementGate::check_time(std::uint8_t status, double t_meas_s, double t_now_s) {
  if ((status_bit(status) & params_.accepted_status_mask) == 0)
    return record(GateVerdict::kBadStatus);
  if (!std::isfinite(t_meas_s) || !std::isfinite(t_now_s)) return record(GateVerdict::kNotFinite);
  if (has_last_ && !(t_meas_s > last_time_s_)) return record(GateVerdict::kNotNewer);
  if (t_meas_s < t_now_s - params_.max_age_s) return record(GateVerdict::kTooOld);
  if (t_meas_s > t_now_s + params_.max_lead_s) return record(GateVerdict::kFromFuture);
  has_last_ = true;
  last_time_s_ = t_meas_s;
  return record(GateVerdict::kAccepted);
}

void MeasurementGate::reset() {
  has_last_ = false;
  last_counter_ = 0;
  last_time_s_ = 0.0;
}

}  // namespace rvd

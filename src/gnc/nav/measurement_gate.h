// Validation of sensor messages before they reach a navigation filter
// (thesis §3.3.5): the status says whether the sensor claims a valid
// measure (NOP 0, NACQ 1, ACQ 2, CAMACQ 3); the counter, which a healthy
// sensor increments with every new output, says whether the measure is new.
// A repeated counter means nothing new arrived (or the sensor is stuck): the
// message is stale and must not be fused twice. The GPS carries no counter;
// its time of validity plays the same role, and is also checked for age.
//
// Plain integers and doubles so that it does not depend on the message
// structs. One gate per sensor: it remembers the last accepted counter/time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace rvd {

enum class GateVerdict : std::uint8_t {
  kAccepted = 0,
  kBadStatus,   // status not in the accepted set
  kStale,       // counter equal to the last accepted one
  kNotNewer,    // time of validity not after the last accepted one
  kTooOld,      // older than max_age_s at the time of the check
  kFromFuture,  // later than max_lead_s ahead of the check time
  kNotFinite,   // time is NaN or infinite
  kCount
};
const char* to_string(GateVerdict v);

// Bit of a status value in an accepted-status mask.
constexpr std::uint32_t status_bit(std::uint8_t status) {
  return status < 32 ? (std::uint32_t{1} << status) : 0u;
}

struct MeasurementGateParams {
  // Bit s set: status s is accepted. Default ACQ only; a camera used for its
  // position also in CAMACQ is status_bit(2) | status_bit(3).
  std::uint32_t accepted_status_mask = status_bit(2);
  // Time gate (check_time only): accept when
  //   t_last < t_meas  and  t_now - max_age_s <= t_meas <= t_now + max_lead_s.
  // max_age_s bounds the delay the filter has to bridge (the simulated GPS
  // delivers its fixes 1.0 s late; the orbit filter accepts up to 1.5 s by
  // default); max_lead_s tolerates a measurement time-tagged slightly ahead
  // of the on-board clock (GPS time error).
  double max_age_s = 1.5;
  double max_lead_s = 0.05;
};

class MeasurementGate {
 public:
  explicit MeasurementGate(const MeasurementGateParams& params = {});

  // Counter-validated sensors: accepted when the status is in the set and
  // the counter differs from the last accepted one (the first message with a
  // good status is always accepted). Accepting records the counter.
  GateVerdict check_counter(std::uint8_t status, std::uint32_t counter);

  // Time-validated sensors (GPS): accepted when the status is in the set,
  // the time of validity is after the last accepted one and inside the age
  // window around t_now_s. Accepting records the time.
  GateVerdict check_time(std::uint8_t status, double t_meas_s, double t_now_s);

  // Forget the last accepted counter/time (counts are kept).
  void reset();

  bool has_accepted() const { return has_last_; }
  std::uint32_t last_counter() const { return last_counter_; }
  double last_time_s() const { return last_time_s_; }
  // How many checks ended with verdict v since construction.
  std::uint64_t count(GateVerdict v) const { return counts_[static_cast<std::size_t>(v)]; }

 private:
  GateVerdict record(GateVerdict v);

  MeasurementGateParams params_;
  bool has_last_ = false;
  std::uint32_t last_counter_ = 0;
  double last_time_s_ = 0.0;
  std::array<std::uint64_t, static_cast<std::size_t>(GateVerdict::kCount)> counts_{};
};

}  // namespace rvd

// Sensor message validation (thesis §3.3.5): status, counter, GPS time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gnc/nav/measurement_gate.h"

namespace rvd {
namespace {

constexpr std::uint8_t kNop = 0, kNacq = 1, kAcq = 2, kCamAcq = 3;

TEST(MeasurementGate, CounterMustChangeAndStatusMustBeAcq) {
  MeasurementGate gate;
  EXPECT_FALSE(gate.has_accepted());
  EXPECT_EQ(gate.check_counter(kNop, 1), GateVerdict::kBadStatus);
  EXPECT_EQ(gate.check_counter(kNacq, 1), GateVerdict::kBadStatus);
  EXPECT_FALSE(gate.has_accepted());  // a bad status records nothing
  EXPECT_EQ(gate.check_counter(kAcq, 7), GateVerdict::kAccepted);
  EXPECT_EQ(gate.last_counter(), 7u);
  EXPECT_EQ(gate.check_counter(kAcq, 7), GateVerdict::kStale);  // nothing new arrived
  EXPECT_EQ(gate.check_counter(kAcq, 7), GateVerdict::kStale);
  EXPECT_EQ(gate.check_counter(kAcq, 8), GateVerdict::kAccepted);
  // A good counter with a bad status is refused and not recorded: the same
  // counter with ACQ afterwards is still new.
  EXPECT_EQ(gate.check_counter(kNacq, 9), GateVerdict::kBadStatus);
  EXPECT_EQ(gate.check_counter(kAcq, 9), GateVerdict::kAccepted);
  // Counters only have to change: a wrap-around or a restart is accepted.
  EXPECT_EQ(gate.check_counter(kAcq, 0), GateVerdict::kAccepted);
  EXPECT_EQ(gate.check_counter(kCamAcq, 1), GateVerdict::kBadStatus);  // not in the default set
  EXPECT_EQ(gate.count(GateVerdict::kAccepted), 4u);
  EXPECT_EQ(gate.count(GateVerdict::kStale), 2u);
  EXPECT_EQ(gate.count(GateVerdict::kBadStatus), 4u);
  gate.reset();
  EXPECT_FALSE(gate.has_accepted());
  EXPECT_EQ(gate.check_counter(kAcq, 0), GateVerdict::kAccepted);  // first again after reset
}

TEST(MeasurementGate, StatusSetIsConfigurable) {
  MeasurementGateParams p;
  p.accepted_status_mask = status_bit(kAcq) | status_bit(kCamAcq);  // camera position
  MeasurementGate gate(p);
  EXPECT_EQ(gate.check_counter(kCamAcq, 1), GateVerdict::kAccepted);
  EXPECT_EQ(gate.check_counter(kAcq, 2), GateVerdict::kAccepted);
  EXPECT_EQ(gate.check_counter(kNacq, 3), GateVerdict::kBadStatus);
  EXPECT_EQ(gate.check_counter(200, 4), GateVerdict::kBadStatus);  // out-of-range status
  EXPECT_EQ(status_bit(40), 0u);
}

TEST(MeasurementGate, GpsTimeMustBeNewerAndRecent) {
  MeasurementGateParams p;
  p.max_age_s = 1.0;
  p.max_lead_s = 0.05;
  MeasurementGate gate(p);
  EXPECT_EQ(gate.check_time(kAcq, 99.5, 100.0), GateVerdict::kAccepted);  // 0.5 s delay
  EXPECT_EQ(gate.last_time_s(), 99.5);
  EXPECT_EQ(gate.check_time(kAcq, 99.5, 100.1), GateVerdict::kNotNewer);   // repeated time = stale
  EXPECT_EQ(gate.check_time(kAcq, 99.2, 100.1), GateVerdict::kNotNewer);   // older than accepted
  EXPECT_EQ(gate.check_time(kAcq, 100.5, 101.6), GateVerdict::kTooOld);    // 1.1 s old
  EXPECT_EQ(gate.check_time(kAcq, 100.6, 101.6), GateVerdict::kAccepted);  // exactly 1 s: inside
  EXPECT_EQ(gate.check_time(kAcq, 101.7, 101.6), GateVerdict::kFromFuture);
  EXPECT_EQ(gate.check_time(kAcq, 101.64, 101.6), GateVerdict::kAccepted);  // within the lead
  EXPECT_EQ(gate.check_time(kNacq, 102.0, 102.0), GateVerdict::kBadStatus);
  EXPECT_EQ(gate.check_time(kAcq, std::numeric_limits<double>::quiet_NaN(), 102.0),
            GateVerdict::kNotFinite);
  EXPECT_EQ(gate.last_time_s(), 101.64);  // rejections recorded nothing
  EXPECT_EQ(gate.count(GateVerdict::kAccepted), 3u);
  EXPECT_EQ(gate.count(GateVerdict::kNotNewer), 2u);
}

TEST(MeasurementGate, RejectsNegativeWindows) {
  MeasurementGateParams p;
  p.max_age_s = -1.0;
  EXPECT_ANY_THROW(MeasurementGate{p});
}

}  // namespace
}  // namespace rvd

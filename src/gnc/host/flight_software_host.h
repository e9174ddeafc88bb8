// The flight software and its own log (gnc.csv, nav.csv: GncLog): what runs
// on the flight-software side of any link to the simulator, the same code in
// the simulator's process (InProcessGnc) and in rvdgnc, so the log has the
// same bytes in every mode.
#pragma once

#include <string>
#include <vector>

#include "gnc/flight_software.h"
#include "gnc/host/gnc_log.h"
#include "link/messages.h"

namespace rvd {

// What the flight software answers for one sensor frame.
struct GncAnswer {
  CommandFrame command;
  GncTelemetry telemetry;        // after the step
  std::vector<GncEvent> events;  // raised in the step
};

// output_dir empty: no log. log_period_ticks: steps between log rows.
class FlightSoftwareHost {
 public:
  FlightSoftwareHost(const GncParams& gnc, Ticks log_period_ticks, const std::string& output_dir);

  GncAnswer step(const SensorFrame& frame);
  void finish(Ticks final_tick);  // the last gnc.csv row; closes the log
  void abandon() noexcept;        // the run stopped: the log's rows so far, closed

 private:
  FlightSoftware fsw_;
  GncLog log_;
};

}  // namespace rvd

// gnc.csv, the flight software's own log: one row per log period with the
// GncTelemetry after the step, and a last row when the run ends; with filter
// navigation also nav.csv, the navigation solution and its diagnostics. Written on
// the flight-software side by the one class below, whether the flight
// software runs in the simulator's process or in rvdgnc, so the file has
// the same bytes in both modes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/csv_writer.h"
#include "gnc/flight_software.h"

namespace rvd {

class GncLog {
 public:
  GncLog() = default;  // writes nothing
  // step_s: the base step; log_every: steps between rows (>= 1); nav: also
  // write nav.csv; phase_names: the plan's phases, by number.
  GncLog(const std::filesystem::path& dir, double step_s, Ticks log_every, bool nav,
         std::vector<std::string> phase_names);

  // After the flight software's step on this frame: a row when the tick is
  // on the log period.
  void step(const SensorFrame& frame, const GncTelemetry& g);
  // The run ended at final_tick (the state after the last step): the last
  // row, then the files are closed (checked: IoError).
  void finish(Ticks final_tick, const GncTelemetry& g);
  // The run stopped on an error or a signal: the rows so far, no last row,
  // files closed; never throws.
  void abandon() noexcept;

 private:
  void row(double time_s, const GncTelemetry& g);

  CsvWriter csv_;
  CsvWriter nav_csv_;
  double step_s_ = 0.0;
  Ticks log_every_ = 1;
  std::vector<std::string> phase_names_;
};

}  // namespace rvd

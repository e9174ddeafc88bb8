// sensors.csv: the sensor frame the flight software was given, every
// run.log_rate_hz, when the sensors are on (docs/outputs.md).
#pragma once

#include <filesystem>

#include "mission/csv_writer.h"
#include "mission/run_observer.h"

namespace rvd {

class SensorLog final : public MissionObserver {
 public:
  SensorLog(std::filesystem::path file, Ticks log_every);

  void start(const World& world) override;
  void step(const StepRecord& step) override {
    if (step.k % log_every_ == 0) row(step.frame);
  }
  void finish(const World&, const RunResult&) override {}
  void close() override { csv_.close(); }
  void abandon(const RunResult&, const std::exception_ptr&) noexcept override { csv_.abandon(); }

 private:
  void row(const SensorFrame& f);

  std::filesystem::path file_;
  Ticks log_every_;
  CsvWriter csv_;
};

}  // namespace rvd

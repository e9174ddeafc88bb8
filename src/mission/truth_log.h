// truth.csv: the true state before a step and what the actuators did over
// it, every run.log_rate_hz, and the last state at the end (docs/outputs.md).
#pragma once

#include <filesystem>

#include "mission/csv_writer.h"
#include "mission/run_observer.h"

namespace rvd {

class TruthLog final : public MissionObserver {
 public:
  TruthLog(const Scenario& s, std::filesystem::path file, Ticks log_every);

  void start(const World& world) override;
  void step(const StepRecord& step) override {
    if (step.k % log_every_ == 0) row(step.world, step.truth, step.effort);
  }
  void finish(const World& world, const RunResult& result) override;
  void close() override { csv_.close(); }
  void abandon(const RunResult&, const std::exception_ptr&) noexcept override { csv_.abandon(); }

 private:
  void row(const World& world, const TruthState& t, const ActuatorEffort& effort);

  const Scenario& s_;
  std::filesystem::path file_;
  Ticks log_every_;
  CsvWriter csv_;
};

}  // namespace rvd

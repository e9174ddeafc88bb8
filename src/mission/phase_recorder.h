// The result of a run as it flies (RunResult, written to summary.json by
// summary_json): the phases of the plan with their delta-V, propellant and
// navigation error, the navigation error at the end of the hold before the
// docking line and at contact, the largest wheel momentum, the waypoints as
// flown and, when asked for, the trajectory.
#pragma once

#include <string>
#include <vector>

#include "mission/run_observer.h"

namespace rvd {

class PhaseRecorder final : public MissionObserver {
 public:
  // Records into `result`, which the run loop owns; `world` is the run's.
  PhaseRecorder(const Scenario& s, const RunOptions& options, const World& world,
                RunResult& result);

  void start(const World& world) override;
  void step(const StepRecord& step) override;
  // Closes the flight: the phase in progress ends at the last state, the
  // statistics are finished.
  void finish(const World& world, const RunResult& result) override;
  // The plan's named waypoints (after the flight software finished).
  void close() override;
  // Closes the flight where it stopped.
  void abandon(const RunResult& result, const std::exception_ptr& error) noexcept override;

 private:
  void close_flight();
  void sample(const TruthState& t);

  const Scenario& s_;
  const World& world_;
  RunResult& result_;
  double dt_;
  Ticks trajectory_every_;  // 0: no trajectory
  std::vector<std::string> phase_names_;
  Phase before_docking_;  // the hold before the docking line (the S3 hold of the thesis' plan)
  Phase phase_ = 0;
  PhaseRecord current_;
  double phase_start_mass_;
  bool flight_closed_ = false;
};

}  // namespace rvd

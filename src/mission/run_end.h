// How a run ends. A run that completes ends on the first of the checks made
// after every step (check_run_end: contact, inside the docking envelope or
// not; propellant exhausted; the safety limits: range and approach corridor)
// or at the end of run.duration_s ("timeout"). A run that does not complete
// ends "interrupted", "io_error" or "error" (abnormal_end), and
// end_run_abnormally (mission/run.h) writes its summary.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "mission/run.h"
#include "sim/world.h"

namespace rvd {

// The end of a run after a step.
struct RunEnd {
  std::string reason;     // summary.json's end_reason
  std::string event;      // the events.log text
  ContactReport contact;  // when it ended on contact (contact.happened)
};

// The envelope limits exceeded at contact (none: inside the envelope).
std::vector<std::string> envelope_violations(const PortRelative& at,
                                             const DockingEnvelope& envelope);

// Whether the run ends after the step that led to world's state.
std::optional<RunEnd> check_run_end(const World& world, const Scenario& s);

// The end in the result: end_reason, and contact and docked for a contact.
void record_end(RunResult& result, const RunEnd& end);

// How a run that did not complete ended, from the exception that ended it.
struct AbnormalEnd {
  enum class Kind { kInterrupted, kIo, kConfig, kOther };
  Kind kind = Kind::kOther;
  std::string end_reason;  // "interrupted", "io_error", "error"
  std::string message;     // the summary's "error"
  int signal = 0;
};
AbnormalEnd abnormal_end(const std::exception_ptr& error, double t_s);

}  // namespace rvd

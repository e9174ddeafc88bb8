// SIGINT, SIGTERM and SIGHUP as a request to stop: the programs install the
// handlers once (install_interrupt_handlers), the handler only records the
// signal, and the long loops look at the record where they can stop cleanly
// (the run loop once per step, the link's blocking waits when the signal
// wakes them, the campaign between runs). What then stops throws
// Interrupted; the programs exit with 128 + the signal's number.
//
// The record is the one process-wide state of rvdsim: a signal has no other
// place to go.
#pragma once

#include <atomic>
#include <string>

#include "common/error.h"

namespace rvd {

namespace detail {
// 0: no request; otherwise the number of the first signal received.
extern std::atomic<int> interrupt_signal;
}  // namespace detail

// SIGINT, SIGTERM, SIGHUP record the request (without SA_RESTART, so that a
// blocking wait returns EINTR and can look; SIGHUP only when it was not
// ignored at the start, as under nohup); SIGPIPE and SIGXFSZ are ignored,
// so that a closed socket and a file-size limit are errors of the write
// that met them (EPIPE, EFBIG) instead of killing the process.
void install_interrupt_handlers();

// Cheap enough for every step: one relaxed atomic load.
inline bool interrupt_requested() noexcept {
  return detail::interrupt_signal.load(std::memory_order_relaxed) != 0;
}
// The signal of the request, 0 if none.
inline int interrupt_signal() noexcept {
  return detail::interrupt_signal.load(std::memory_order_relaxed);
}
// Records a request as the handler does (tests; a program stopping itself).
void request_interrupt(int signal) noexcept;
// Forgets the request (tests).
void clear_interrupt() noexcept;

// "SIGINT", "SIGTERM", "SIGHUP", else "signal N".
std::string signal_name(int signal);

// A run or a wait stopped on a signal. what(): "interrupted by SIGINT ...".
class Interrupted : public RuntimeError {
 public:
  Interrupted(int signal, const std::string& message) : RuntimeError(message), signal_(signal) {}
  int signal() const { return signal_; }
  int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};

// Throws Interrupted("interrupted by SIGx while <doing>") if a request is
// recorded.
void throw_if_interrupted(const std::string& doing);

}  // namespace rvd

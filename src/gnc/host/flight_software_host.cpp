#include "gnc/host/flight_software_host.h"

#include <filesystem>

namespace rvd {

FlightSoftwareHost::FlightSoftwareHost(const GncParams& gnc, Ticks log_period_ticks,
                                       const std::string& output_dir)
    : fsw_(gnc) {
  if (!output_dir.empty()) {
    std::filesystem::create_directories(output_dir);
    log_ = GncLog(output_dir, gnc.step_s, log_period_ticks,
                  gnc.navigation.mode == NavigationMode::kFilter, gnc.plan.phase_names());
  }
}

GncAnswer FlightSoftwareHost::step(const SensorFrame& frame) {
  GncAnswer a;
  a.command = fsw_.step(frame);
  a.telemetry = fsw_.telemetry();
  a.events = fsw_.take_events();
  log_.step(frame, a.telemetry);
  return a;
}

void FlightSoftwareHost::finish(Ticks final_tick) {
  log_.finish(final_tick, fsw_.telemetry());
}

void FlightSoftwareHost::abandon() noexcept {
  log_.abandon();
}

}  // namespace rvd

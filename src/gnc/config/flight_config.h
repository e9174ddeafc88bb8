// What the flight software needs to fly a scenario, whichever process it
// runs in: its parameters, the period of its log and the identity it states
// in the link's handshake (docs/link.md).
#pragma once

#include <string>

#include "common/types.h"
#include "common/vehicle_design.h"
#include "gnc/flight_software.h"
#include "link/messages.h"

namespace rvd {

struct FlightConfig {
  GncParams gnc;
  Ticks log_period_ticks = 1;  // steps between gnc.csv rows
  link::Handshake identity;
  std::string flight_part;  // the text the identity hashes (flight_part_text)
};

// What the flight software believes of the vehicle: its design.
VehicleModel vehicle_model(const VehicleDesign& d);

}  // namespace rvd

// The flight software's configuration reader (rvdgnc): its part of the
// scenario file, the one source of truth for both programs, read with the
// same functions as the simulator's scenario reader uses for the flight
// software it runs in process (gnc_readers.h, vehicle_design_reader.h,
// common/sensor_params_reader.h). It reads only what the flight software
// uses (the list in flight_part_text) and never builds the simulator's
// parameters.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config.h"
#include "gnc/config/flight_config.h"
#include "link/messages.h"

namespace rvd {

// Reads and validates the flight software's part; every problem is a
// ConfigError. Keys of the simulator's part are neither read nor checked
// (the simulator checks the whole file).
FlightConfig read_flight_config(const ConfigDocument& doc);
FlightConfig load_flight_config(const std::string& file, const std::vector<std::string>& overrides);

// The flight software's part of the resolved scenario (overrides applied) in
// one canonical text: one line "path: value" per key or section it reads,
// in a fixed order, each value in YAML flow style as resolved. Both sides of
// the link hash it for the handshake (docs/link.md, "Scenario identity").
std::string flight_part_text(const ConfigDocument& doc);

// The identity both sides state in the handshake: the scenario file's stem
// as the name, the 64-bit FNV-1a hash of flight_part_text, the base step
// and the seed.
link::Handshake flight_identity(const std::string& scenario_file, const std::string& flight_part,
                                double step_s, std::uint64_t seed);

}  // namespace rvd

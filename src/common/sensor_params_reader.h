// Reads the scenario's sensors section (docs/sensors.md, docs/scenario.md):
// the suite's switches and errors and the per-sensor overrides of the
// nominal parameters, every problem a ConfigError at its key. The world's
// sensors and the flight software's sensor knowledge both come from it.
#pragma once

#include "common/config.h"
#include "common/sensor_params.h"

namespace rvd {

// sensors: the suite's switches, errors and per-sensor overrides on top of
// the nominal parameters. `sim` locates sim.step_s when a nominal sensor
// timing is not a whole number of steps.
void read_sensors(const ConfigNode& node, const ConfigNode& sim, double step_s,
                  SensorSuiteParams& p);

}  // namespace rvd

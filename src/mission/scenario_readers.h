// Readers of the scenario file's sections, shared by scenario.cpp (the run,
// the world, the vehicles), scenario_sensors.cpp (the sensor suite) and
// scenario_gnc.cpp (navigation filters and the mission plan). Internal to
// rvd_mission: load_scenario (mission/scenario.h) is the interface.
#pragma once

#include "common/config.h"
#include "gnc/flight_software.h"
#include "gnc/nav/navigation.h"
#include "mission/scenario.h"
#include "sim/sensors/suite.h"

namespace rvd::scenario_io {

// sensors: the suite's switches, errors and per-sensor overrides
// (docs/sensors.md) on top of the nominal parameters in p. `sim` locates
// sim.step_s when a nominal sensor timing is not a whole number of steps.
void read_sensors(const ConfigNode& node, const ConfigNode& sim, double step_s,
                  SensorSuiteParams& p);

// gnc.navigation and the optional gnc.navigation_filter section: the
// filters' tunings (defaults in docs/navigation.md) and the sensor knowledge
// taken from the scenario's nominal sensor suite.
NavigationParams read_navigation(const ConfigNode& gnc, const Scenario& s, bool filter);

// gnc.plan: the legs, their laws and tunings (docs/guidance.md).
MissionPlan read_plan(const ConfigNode& plan, double guidance_period_s, double w);

}  // namespace rvd::scenario_io

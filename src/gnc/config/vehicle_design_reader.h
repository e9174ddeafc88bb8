// Reads the vehicle design (common/vehicle_design.h) from its keys in the
// scenario (docs/scenario.md): the chaser's mass, inertia, centre of mass
// and port, the target's port, the thrusters' thrust and Isp and the
// wheels' geometry and limits. The flight software's reader and the
// simulator's scenario reader both take the design from here, so both sides
// start from the same values; every problem is a ConfigError at its key.
// In three parts, called in the order of the scenario's sections.
#pragma once

#include "common/config.h"
#include "common/vehicle_design.h"

namespace rvd {

// chaser: mass_kg, inertia_kgm2, com_BG_m, port_BG_m.
void read_chaser_design(const ConfigNode& chaser, VehicleDesign& d);
// target: port_T_m.
void read_target_design(const ConfigNode& target, VehicleDesign& d);
// actuators.rcs: thrust_N, isp_s.
void read_rcs_design(const ConfigNode& rcs, VehicleDesign& d);
// actuators.wheels: inertia_kgm2, max_torque_Nm, max_speed_rpm, axes_B.
void read_wheel_design(const ConfigNode& wheels, VehicleDesign& d);

// All of the above from the scenario's root.
VehicleDesign read_vehicle_design(const ConfigNode& root);

}  // namespace rvd

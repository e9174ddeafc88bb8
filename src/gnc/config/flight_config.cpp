#include "gnc/config/flight_config.h"

namespace rvd {

static_assert(kRcsThrusters == kThrusterCount, "one valve command per designed thruster");

VehicleModel vehicle_model(const VehicleDesign& d) {
  VehicleModel v;
  v.initial_mass_kg = d.mass_kg;
  v.isp_s = d.isp_s;
  v.inertia_B = d.inertia_B;
  v.com_BG_m = d.com_BG_m;
  v.thrusters.position_BG_m = d.thrusters.position_BG_m;
  v.thrusters.direction_B = d.thrusters.direction_B;
  v.thrusters.thrust_N = d.thrust_N;
  v.wheel_axes_B = d.wheel_axes_B;
  v.chaser_port_BG_m = d.chaser_port_BG_m;
  v.target_port_H_m = d.target_port_T_m;
  v.wheel_max_torque_Nm = d.wheel_max_torque_Nm;
  v.wheel_inertia_kgm2 = d.wheel_inertia_kgm2;
  v.wheel_max_speed_rad_s = d.wheel_max_speed_rad_s;
  return v;
}

}  // namespace rvd

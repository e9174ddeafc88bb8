// Aerodynamic drag on one vehicle from its own inertial state (the correction of
// thesis Eq. 3.42 and §3.2.1, where drag acts on the chaser only, along LVLH
// x, with the orbital speed):
//
//   v_rel = v - omega_E x r                 velocity relative to the air,
//                                           which co-rotates with the Earth
//   a     = -1/2 rho(h) (Cd A / m) |v_rel| v_rel
//
// with rho at the vehicle's geodetic altitude h (WGS84, common/frames.h) from
// the selected atmosphere (sim/environment/atmosphere.h). Each vehicle has its own
// ballistic coefficient; the relative effect is the difference of the two
// accelerations. Inputs and outputs in ECI (N), SI units.
//
// Assumptions: attitude-independent reference area (a cannonball model; the
// thesis' S), no winds beyond co-rotation, no lift.
#pragma once

#include "common/frames.h"
#include "common/types.h"
#include "sim/environment/atmosphere.h"

namespace rvd {

struct VehicleAero {
  double drag_coefficient = 2.2;  // thesis §3.3.3 ("commonly set in 2.2")
  double area_m2 = 0.0;           // reference (frontal) area
  double mass_kg = 1.0;
  double cd_area_per_mass_m2_kg() const { return drag_coefficient * area_m2 / mass_kg; }
};

// RuntimeError naming the bad field (Cd, area >= 0, mass > 0).
void validate(const VehicleAero& a);

// v - omega_EN_N x r.
Vec3 velocity_relative_to_atmosphere(const Vec3& r_N, const Vec3& v_N, const Vec3& omega_EN_N);

// -1/2 rho B |v_rel| v_rel with B = Cd A / m.
Vec3 drag_acceleration(const Vec3& v_rel_N, double density_kg_m3, double cd_area_per_mass_m2_kg);

// The whole model: altitude about earth.pole_N(), density, co-rotation at
// earth.omega_EN_N() (set earth.rate_rad_s = 0 for a still atmosphere).
// The atmosphere's RuntimeError propagates below its range (US76: 0 km).
Vec3 drag_acceleration(const Vec3& r_N, const Vec3& v_N, const Atmosphere& atmosphere,
                       const EarthRotation& earth, const VehicleAero& aero);

}  // namespace rvd

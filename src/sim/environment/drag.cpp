#include "sim/environment/drag.h"

#include "common/error.h"

namespace rvd {

void validate(const VehicleAero& a) {
  if (!(a.drag_coefficient >= 0.0)) throw RuntimeError("aero: drag_coefficient must be >= 0");
  if (!(a.area_m2 >= 0.0)) throw RuntimeError("aero: area_m2 must be >= 0");
  if (!(a.mass_kg > 0.0)) throw RuntimeError("aero: mass_kg must be > 0");
}

Vec3 velocity_relative_to_atmosphere(const Vec3& r_N, const Vec3& v_N, const Vec3& omega_EN_N) {
  return v_N - omega_EN_N.cross(r_N);
}

Vec3 drag_acceleration(const Vec3& v_rel_N, double density_kg_m3, double cd_area_per_mass_m2_kg) {
  return (-0.5 * density_kg_m3 * cd_area_per_mass_m2_kg * v_rel_N.norm()) * v_rel_N;
}

Vec3 drag_acceleration(const Vec3& r_N, const Vec3& v_N, const Atmosphere& atmosphere,
                       const EarthRotation& earth, const VehicleAero& aero) {
  const Vec3 pole = earth.pole_N();
  // The altitude depends only on the position's axial and equatorial parts,
  // so no Earth rotation angle is needed here.
  const double h = geodetic_altitude_m(r_N, pole);
  const Vec3 v_rel = velocity_relative_to_atmosphere(r_N, v_N, earth.rate_rad_s * pole);
  return drag_acceleration(v_rel, atmosphere.density_kg_m3(h), aero.cd_area_per_mass_m2_kg());
}

}  // namespace rvd

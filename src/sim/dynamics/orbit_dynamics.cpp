#include "sim/dynamics/orbit_dynamics.h"

namespace rvd {

OrbitEnvironment make_orbit_environment(const Epoch& epoch, const GravityParams& gravity,
                                        const AtmosphereParams& atmosphere, bool drag_enabled) {
  OrbitEnvironment env{gravity, earth_rotation_at(epoch), Atmosphere(atmosphere), drag_enabled};
  env.gravity.pole_N = env.earth.pole_N();
  validate(env.gravity);
  return env;
}

OrbitAccelerations orbit_accelerations(const Vec6& rv_N, double /*t_s*/,
                                       const OrbitEnvironment& env, const VehicleAero& aero,
                                       const Vec3& extra_accel_N) {
  const Vec3 r = rv_N.head<3>();
  OrbitAccelerations a;
  a.gravity_N = gravity_acceleration(r, env.gravity);
  if (env.drag_enabled)
    a.drag_N = drag_acceleration(r, rv_N.tail<3>(), env.atmosphere, env.earth, aero);
  a.extra_N = extra_accel_N;
  return a;
}

Vec6 orbit_derivative(const Vec6& rv_N, double t_s, const OrbitEnvironment& env,
                      const VehicleAero& aero, const Vec3& extra_accel_N) {
  Vec6 d;
  d.head<3>() = rv_N.tail<3>();
  d.tail<3>() = orbit_accelerations(rv_N, t_s, env, aero, extra_accel_N).total_N();
  return d;
}

Vec6 orbit_derivative_given_drag(const Vec6& rv_N, const OrbitEnvironment& env, const Vec3& drag_N,
                                 const Vec3& extra_accel_N) {
  OrbitAccelerations a;
  a.gravity_N = gravity_acceleration(rv_N.head<3>(), env.gravity);
  a.drag_N = drag_N;
  a.extra_N = extra_accel_N;
  Vec6 d;
  d.head<3>() = rv_N.tail<3>();
  d.tail<3>() = a.total_N();
  return d;
}

}  // namespace rvd

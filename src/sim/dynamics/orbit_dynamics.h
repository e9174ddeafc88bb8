// Translational dynamics of one vehicle in ECI for the nonlinear truth
// (both vehicles integrated inertially and mapped to the target's Hill
// frame with common/frames.h, thesis Eq. 3.35-3.39):
//
//   d/dt [r; v] = [v; a_grav(r) + a_drag(r, v) + a_extra]
//
// a_grav: two-body + J2 (sim/environment/gravity.h); a_drag: co-rotating atmosphere
// (sim/environment/drag.h); a_extra: anything the caller adds (thrust F_N / m, ...).
// The Earth's rotation is EarthRotation's constant-rate spin about the pole
// of the epoch; drag needs only its pole and rate (the atmospheres here are
// axisymmetric and static), so the derivative does not call ERFA.
#pragma once

#include "common/frames.h"
#include "common/time.h"
#include "common/types.h"
#include "sim/environment/atmosphere.h"
#include "sim/environment/drag.h"
#include "sim/environment/gravity.h"

namespace rvd {

struct OrbitEnvironment {
  GravityParams gravity;
  EarthRotation earth;
  Atmosphere atmosphere{AtmosphereParams{DensityModel::kConstant, 0.0}};
  bool drag_enabled = false;
};

// Environment at an epoch: the Earth rotation from ERFA at the epoch, the
// J2 axis set to its pole, the atmosphere built from `atmosphere`.
OrbitEnvironment make_orbit_environment(const Epoch& epoch, const GravityParams& gravity,
                                        const AtmosphereParams& atmosphere, bool drag_enabled);

// The accelerations one by one (the IMU wants the non-gravitational part).
struct OrbitAccelerations {
  Vec3 gravity_N = Vec3::Zero();
  Vec3 drag_N = Vec3::Zero();
  Vec3 extra_N = Vec3::Zero();
  Vec3 total_N() const { return gravity_N + drag_N + extra_N; }
  Vec3 non_gravitational_N() const { return drag_N + extra_N; }
};

// t_s (seconds since the epoch) is not used by the present models (static,
// axisymmetric atmosphere; J2 about the epoch's pole); it is in the
// signature for time-dependent ones.
OrbitAccelerations orbit_accelerations(const Vec6& rv_N, double t_s, const OrbitEnvironment& env,
                                       const VehicleAero& aero, const Vec3& extra_accel_N);

Vec6 orbit_derivative(const Vec6& rv_N, double t_s, const OrbitEnvironment& env,
                      const VehicleAero& aero, const Vec3& extra_accel_N);

// The same with the drag acceleration at rv_N given (drag_acceleration of the
// vehicle at that state, or zero with drag off): the same sum, bit for bit.
Vec6 orbit_derivative_given_drag(const Vec6& rv_N, const OrbitEnvironment& env, const Vec3& drag_N,
                                 const Vec3& extra_accel_N);

}  // namespace rvd

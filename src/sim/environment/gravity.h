// Earth gravity on one vehicle in ECI: two-body plus the J2 zonal term.
//
//   a = -mu r / r^3
//       - (3/2) J2 mu Re^2 / r^5 [ (1 - 5 z^2/r^2) r + 2 z k ]
//
// with z = r . k and k the Earth's rotation axis (unit, ECI). With k = N's z
// axis this is the corrected component form (docs/thesis-corrections.md)
//   -(3/2) J2 mu Re^2 / r^5 [x(1 - 5z^2/r^2), y(1 - 5z^2/r^2), z(3 - 5z^2/r^2)],
// the gradient of U = -(mu/r)(J2/2)(Re/r)^2 (3 sin^2(lat) - 1) (a = +grad U;
// Vallado, Fundamentals of Astrodynamics, 4th ed., §8.6.1). It replaces the
// thesis' Eq. 3.45 (a force with sin(i^2), one value for both vehicles, in
// body axes): each vehicle gets its own J2 acceleration from its own position.
//
// J2 = 1.08262668e-3 is the EGM96 value (J2 = -sqrt(5) C20 with the
// normalised C20 = -4.84165371736e-4); the thesis prints 0.0010827, 6.8e-5
// higher. Re is the WGS84 equatorial radius, the reference radius of that
// coefficient (the thesis says "mean radius": 6371 km would lower the J2
// acceleration by 0.22 %). mu is the EGM96/WGS84 3.986004418e14 m^3/s^2.
#pragma once

#include "common/earth.h"
#include "common/types.h"

namespace rvd {

struct GravityParams {
  double mu_m3_s2 = kEarthMu_m3_s2;
  double j2 = kEarthJ2;
  double equatorial_radius_m = kEarthGravityRadius_m;
  bool j2_enabled = true;
  // Rotation axis in ECI (unit). Use EarthRotation::pole_N() so that J2 and
  // the atmosphere share the pole; N's z axis differs from it by 0.14 deg in
  // 2025 (precession since J2000).
  Vec3 pole_N = Vec3::UnitZ();
};

// RuntimeError naming the bad field (mu, radius > 0, J2 >= 0, pole unit).
void validate(const GravityParams& p);

// -mu r / r^3.
Vec3 two_body_acceleration(const Vec3& r_N, double mu_m3_s2);

// The J2 term alone (whatever p.j2_enabled says).
Vec3 j2_acceleration(const Vec3& r_N, const GravityParams& p);

// Two-body plus J2 if enabled.
Vec3 gravity_acceleration(const Vec3& r_N, const GravityParams& p);

// Jacobian d a_i / d r_j of the two-body field (the gravity-gradient matrix
// of thesis Eq. 3.29-3.31 as corrected in docs/thesis-corrections.md):
//   -mu / r^3 (I - 3 r r^T / r^2).
// Symmetric and traceless (the field is a gradient and satisfies Laplace).
Mat3 two_body_gravity_jacobian(const Vec3& r_N, double mu_m3_s2);

}  // namespace rvd

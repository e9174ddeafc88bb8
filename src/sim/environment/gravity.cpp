#include "sim/environment/gravity.h"

#include <cmath>

#include "common/error.h"

namespace rvd {

void validate(const GravityParams& p) {
  if (!(p.mu_m3_s2 > 0.0)) throw RuntimeError("gravity: mu_m3_s2 must be > 0");
  if (!(p.equatorial_radius_m > 0.0))
    throw RuntimeError("gravity: equatorial_radius_m must be > 0");
  if (!(p.j2 >= 0.0)) throw RuntimeError("gravity: j2 must be >= 0");
  if (!(std::abs(p.pole_N.norm() - 1.0) < 1e-12))
    throw RuntimeError("gravity: pole_N must be a unit vector");
}

Vec3 two_body_acceleration(const Vec3& r_N, double mu_m3_s2) {
  const double r2 = r_N.squaredNorm();
  return (-mu_m3_s2 / (r2 * std::sqrt(r2))) * r_N;
}

Vec3 j2_acceleration(const Vec3& r_N, const GravityParams& p) {
  const double r2 = r_N.squaredNorm();
  const double r = std::sqrt(r2);
  const double z = r_N.dot(p.pole_N);
  const double k =
      -1.5 * p.j2 * p.mu_m3_s2 * p.equatorial_radius_m * p.equatorial_radius_m / (r2 * r2 * r);
  // Vector form of the component formula: along k it gives z (3 - 5 z^2/r^2).
  return k * ((1.0 - 5.0 * z * z / r2) * r_N + (2.0 * z) * p.pole_N);
}

Vec3 gravity_acceleration(const Vec3& r_N, const GravityParams& p) {
  Vec3 a = two_body_acceleration(r_N, p.mu_m3_s2);
  if (p.j2_enabled) a += j2_acceleration(r_N, p);
  return a;
}

Mat3 two_body_gravity_jacobian(const Vec3& r_N, double mu_m3_s2) {
  const double r2 = r_N.squaredNorm();
  const double r3 = r2 * std::sqrt(r2);
  return (-mu_m3_s2 / r3) * (Mat3::Identity() - (3.0 / r2) * (r_N * r_N.transpose()));
}

}  // namespace rvd

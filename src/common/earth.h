// The Earth's gravity constants (docs/environment.md): the world's gravity
// model and the flight software's orbit filter start from the same values.
#pragma once

namespace rvd {

inline constexpr double kEarthMu_m3_s2 = 3.986004418e14;
inline constexpr double kEarthJ2 = 1.08262668e-3;
inline constexpr double kEarthGravityRadius_m = 6378137.0;  // equatorial radius of the J2 model

}  // namespace rvd

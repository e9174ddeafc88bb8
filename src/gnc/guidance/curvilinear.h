// Curvilinear (cylindrical/spherical) relative coordinates for guidance.
//
// The CW equations are the linearisation of the relative motion about a
// circular orbit; written in the rectilinear Hill frame their error grows
// with the square of the separation (a chaser on the target's own orbit
// 17 km behind sits 21 m "below" the V-bar tangent, and CW sees it falling).
// Written in curvilinear coordinates -- arc length along the target orbit,
// radial distance below it, arc across it -- the same equations stay
// accurate over tens of kilometres (Fehse, ch. 3; the usual choice of
// relative guidance). The flight software converts its rectilinear estimate
// to these coordinates for the transfers and holds, and converts the
// commanded acceleration back to the Hill axes.
//
// With the target at the origin of the Hill frame H and the Earth's centre
// at [0, 0, R] (z points to the Earth), the chaser's position from the
// Earth's centre is rho = [x, y, z - R], r = |rho|, and
//   theta = atan2(x, R - z)    along-track angle (ahead > 0)
//   phi   = asin(y / r)        cross-track angle
//   x_c = R theta,  y_c = R phi,  z_c = R - r   (below the target's orbit > 0)
#pragma once

#include "common/types.h"

namespace rvd {

// [x_c, y_c, z_c, x_c', y_c', z_c'] from the rectilinear Hill state [r; v].
Vec6 curvilinear_from_rectilinear(const Vec6& state_H, double orbit_radius_m);

// The inverse map.
Vec6 rectilinear_from_curvilinear(const Vec6& state_c, double orbit_radius_m);

// An acceleration given along the curvilinear axes at the chaser (along
// track, cross track, down) expressed in the Hill axes.
Vec3 hill_accel_from_curvilinear(const Vec3& accel_c, const Vec6& state_H, double orbit_radius_m);

}  // namespace rvd

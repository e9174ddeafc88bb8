// Radio finder and lidar (thesis §3.3.5 "Radio Finder" and "LIDAR",
// Eq. 3.88-3.96, Table 3.14): one model, two parameter sets. The sensor
// measures range, azimuth and elevation of a tracked point (the target's
// centre of mass, or a reflector on it) in its own frame S, boresight +x.
//
// Geometry. With r_PC_B the tracked point relative to the chaser's centre
// of mass (chaser body axes), c the centre of mass and s the sensor in the
// body-geometric frame (body axes, origin at the docking port):
//   r_S = dcm_SB (r_PC_B - (s - c))                       (Eq. 3.90, 3.95 fixed)
// The thesis prints r_rel - r_CoG + r_RF, the offsets with the wrong sign:
// the point is seen from the sensor, which sits at s - c from the centre of
// mass (the lever arm of Eq. 3.73).
//   range     R  = |r_S|                                  (Eq. 3.91)
//   azimuth   az = atan2(y_S, x_S)                        (Eq. 3.92)
//   elevation el = atan2(-z_S, sqrt(x_S^2 + y_S^2))        (Eq. 3.93, sign changed)
// so that the line of sight is R [cos el cos az, cos el sin az, -sin el]:
// azimuth is a rotation about +z_S and elevation about +y_S (yaw then pitch
// of the line of sight). With the sensor on the body axes, z_S is towards
// the Earth in the LVLH hold and positive elevation is up.
//
// Errors (Eq. 3.94, 3.96): measured = true + bias + noise per channel. Both
// sigmas vary linearly with the true range between their values at
// min_range and at max_range. The bias is a per-run standard normal draw
// times its range-dependent sigma.
//
// Acquisition: ACQ when min_range <= R <= max_range and the angle between
// the line of sight and the boresight is at most fov_half_angle (a cone; the
// thesis' limits on azimuth and elevation separately are a pyramid); NACQ
// otherwise, with zero fields.
#pragma once

#include "common/rng.h"
#include "common/sensor_params.h"
#include "common/types.h"
#include "link/sensor_messages.h"
#include "sim/sensors/common.h"

namespace rvd {

struct RangeBearingState {
  Vec3 bias_unit = Vec3::Zero();  // standard normal draws for the range, azimuth, elevation biases
};

struct RangeBearingTruth {
  Vec3 r_PC_B_m = Vec3::Zero();    // tracked point relative to the chaser CoM, chaser body axes
  Vec3 r_com_BG_m = Vec3::Zero();  // chaser centre of mass, body-geometric frame
};

// The tracked point in the sensor frame (Eq. 3.90 with the sign fixed).
Vec3 point_in_sensor_frame(const Vec3& r_PC_B_m, const Vec3& r_com_BG_m, const Vec3& sensor_BG_m,
                           const Quat& q_SB);
// Range, azimuth, elevation of a sensor-frame vector (Eq. 3.91-3.93, el sign as above).
RangeBearingValues line_of_sight(const Vec3& r_S);
// Angle between r_S and the boresight +x, in [0, pi].
double off_boresight_angle(const Vec3& r_S);

RangeBearingValues range_bearing_bias_sigma(const RangeBearingParams& p, double range_m);
RangeBearingValues range_bearing_noise_sigma(const RangeBearingParams& p, double range_m);

// Draws the bias directions (3 normals).
RangeBearingState range_bearing_init(const RangeBearingParams& p, Rng& rng);

// One measurement, ACQ or NACQ. Draws exactly 3 normals.
RangeBearingMessage range_bearing_measure(const RangeBearingParams& p, const RangeBearingState& s,
                                          const RangeBearingTruth& truth, bool bias_step_active,
                                          Rng& rng);

// Wraps an angle into (-pi, pi].
double wrap_pi(double a);

}  // namespace rvd

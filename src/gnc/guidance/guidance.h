// Translational guidance laws of the first cut (thesis §2.2.2, §3.1.1).
// All work in the Hill frame of the target with the CW model, on the flight
// software's estimated relative state; they return an acceleration demand.
#pragma once

#include "common/types.h"

namespace rvd {

// Continuous Lambert-type guidance (thesis Eq. 2.41-2.57): the constant
// acceleration u, held from now to the leg's end time t_f, that takes the
// current state to the target state at t_f, in the weighted least-squares
// sense: minimise |W (x_f - Phi(t_go) x - Gamma(t_go) u)|. Position rows have
// weight 1, velocity rows weight t_go (a velocity error left at t_f grows
// into that much position error over a comparable time), so the units agree.
// With an exactly reachable target (the thesis' transfers) the residual is
// zero and u is the closed-form constant thrust of Eq. 3.8 / 3.14.
// segments = 2 splits the remaining time in two constant-acceleration halves
// and solves the four in-plane conditions exactly, returning the first half's
// acceleration; H-bar is then held by the least-squares law over a rolling
// horizon of out_of_plane_horizon_s (see docs/gnc.md).
// segments = N > 2 splits it in N equal pieces and, of the profiles that meet
// the four in-plane conditions, takes the one closest to the constant
// design_accel (least sum of |u_k - design|^2; design 0: least energy), and
// returns its first piece; H-bar as above (docs/gnc.md).
Vec3 continuous_lambert_accel(const Vec6& state, const Vec6& target, double w, double t_go,
                              int segments = 1, double out_of_plane_horizon_s = 400.0,
                              const Vec3& design_accel = Vec3::Zero());

// The same law with the coast supplied: coast_end is where the state would
// be at t_go without thrust (the CW law uses Phi(t_go) x; the transfer
// guidance passes the coast on the estimated orbits, gnc/guidance/coast_prediction.h,
// in the same coordinates as state and target). The thrust's effect stays the
// CW response: the plan is re-solved every cycle, so its O(e) error shrinks
// with the remaining thrust. H-bar keeps the rolling-horizon CW law.
Vec3 continuous_lambert_accel_from_coast(const Vec6& state, const Vec6& coast_end,
                                         const Vec6& target, double w, double t_go,
                                         int segments = 1, double out_of_plane_horizon_s = 400.0,
                                         const Vec3& design_accel = Vec3::Zero());

// Forced straight-line motion along the V-bar towards a docking point
// (thesis §3.1.2, phase S3-S4). The CW coupling terms are cancelled (exact
// feedback linearisation of the CW model) and the lateral offset from the
// approach axis is driven to zero by a PD law, while the V-bar speed tracks a
// profile: `cruise_speed` until `slow_distance` from the docking point, then
// `final_speed`. The approach is flown inside a cone about the V-bar with its
// apex at the docking point: while the lateral offset is outside it, the
// V-bar advance is stopped (desired speed 0) until the lateral loop has
// brought the chaser back in.
struct StraightLineParams {
  double cruise_speed_mps = 0.1;
  double final_speed_mps = 0.03;
  double slow_distance_m = 50.0;
  double speed_gain_per_s = 0.05;  // V-bar speed loop
  double lateral_natural_freq_rad_s = 0.02;
  double lateral_damping = 1.0;
  double cone_half_angle_deg = 10.0;
  double cone_base_radius_m = 0.2;  // allowed lateral offset at the apex
};

// Whether a lateral offset at distance-to-go d is inside the approach cone.
bool inside_approach_cone(double distance_to_go_m, double lateral_offset_m,
                          const StraightLineParams& params);

Vec3 straight_line_accel(const Vec6& state, const Vec3& docking_point_H, double w,
                         const StraightLineParams& params);

// Forced straight-line motion from `start` to a stop at `end` along the line
// between them (V-bar, R-bar or any axis; thesis §3.1.1, Eq. 3.15-3.17): the
// CW terms are cancelled as above, the offset from the line is driven to zero
// by the lateral PD law, and the speed along the line follows the profile of
// `params` (cruise, then final speed inside slow_distance_m) capped by a
// position loop, v <= (speed_gain / 4) d, so that the chaser stops on `end`
// (the factor 4 keeps the cascade of the position and speed loops critically
// damped). No cone: the chaser stops on a point, it does not dock.
Vec3 straight_line_to_point_accel(const Vec6& state, const Vec3& start_H, const Vec3& end_H,
                                  double w, const StraightLineParams& params);

// Speed the profile asks for at distance-to-go d (positive ahead).
double straight_line_speed(double distance_to_go_m, const StraightLineParams& params);

}  // namespace rvd

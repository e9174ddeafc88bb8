// The classical laws of the thesis' review (§2.2.1) as final-approach laws:
// from the last hold point on V-bar to contact with the target's port, in the
// Hill frame, on the rectilinear estimate. Each needs something the bare law
// does not have to dock: a terminal velocity (contact at the docking speed,
// not at rest and not at the intercept speed), a time-to-go short enough for
// the law to be valid, and a path that stays inside the approach corridor.
// See docs/guidance.md ("Final-approach laws").
#pragma once

#include "common/types.h"
#include "gnc/guidance/classical.h"
#include "gnc/guidance/guidance.h"

namespace rvd {

// Classical ZEM/ZEV (Eq. 2.5-2.9) flown as a chain of short fixed-time arcs
// ("hops"). Over one long arc the law is unusable here: beyond w t_go =
// 1.2757 rad (0.2 orbit) the CW V-bar response to a V-bar push changes sign
// and the law runs away, and a 500 m approach short enough to stay below
// that needs more deceleration than a thruster pair gives and swings tens of
// metres off V-bar, out of the corridor. Each hop instead aims at the point
// the approach speed profile reaches hop_s later, with the profile's speed
// along V-bar as the final velocity (Eq. 2.6-2.7 with v_f != 0).
struct ZemZevApproachParams {
  double hop_s = 200.0;      // t_go at the start of each hop; w hop_s << 1.2757 rad
  double min_t_go_s = 10.0;  // the law coasts below this (ZemZevParams::min_t_go_s)
};

// Final state aimed at by a hop started in `state`: on the V-bar line of the
// docking point, at the V-bar distance the profile of `profile` (cruise speed,
// then final speed inside slow_distance_m) covers in hop_s from the chaser's
// V-bar position, moving along +x at the profile's speed there. Past the
// docking point the profile goes on at the final speed, so the last hop aims
// ahead of the port and contact comes while t_go > 0, at the final speed and
// with the law still steering (no 1/t_go^2 end).
Vec6 zem_zev_hop_target(const Vec6& state, const Vec3& docking_point_H, double hop_s,
                        const StraightLineParams& profile);

// APN for docking (Eq. 2.1-2.4): across the line of sight to the docking
// point, true PN (N Vc lambda') plus `target_accel_weight` times the
// "target acceleration" a_T = -g_CW across the LOS; along the LOS, the CW
// term is cancelled and the closing speed follows the approach profile
// (speed loop with profile.speed_gain_per_s). Two known issues of the
// intercept law are handled so: (i) PN controls nothing along the LOS (it
// does not start from rest and does not brake: it hits at the closing
// speed), hence the speed loop; (ii) with Eq. 2.4's weight N/2 = 1.5 the
// compensation over-corrects the Coriolis term, which depends on the chaser's
// own velocity rather than being a constant target acceleration, and with
// t_go = range / Vc near an orbit PN's 1/t_go feedback is too weak to stop the
// drift (measured in the CW loop: 75 m off V-bar). Weight 1 cancels
// the CW terms across the LOS: the LOS then stays put and the chaser flies the
// straight line it started on into the port.
struct ApnApproachParams {
  double gain = 3.0;                 // N
  double min_t_go_s = 5.0;           // PN off below this range / Vc
  double target_accel_weight = 1.0;  // 1: cancel the CW terms; 0.5 N: Eq. 2.4
};

Vec3 apn_approach_accel(const Vec6& state, const Vec3& docking_point_H, double w,
                        const ApnApproachParams& params, const StraightLineParams& profile);

// Glideslope (Eq. 2.10-2.11) from the chaser's position at the start of the
// approach to the docking point, closing at initial_speed_mps first and at
// final_speed_mps when it arrives. Hablani's burns are impulses; one thruster
// pair (6.7e-4 m/s^2 on 3000 kg) needs tens of seconds for each, so the law
// re-solves, every guidance period, the relative Lambert arc from the current
// state to the next burn point at its planned time, and asks for that
// impulse over one period (saturated by the allocation): a burn the thrusters
// cannot give at once is finished on the following periods, and between
// burns, on the arc, the demand is nil. Burn points closer than min_t_go_s
// in time are skipped (the Lambert impulse grows as 1/t_go). At the end point
// the last burn sets the final velocity along the line.
struct GlideslopeApproachParams {
  double initial_speed_mps = 0.1;  // |rho'_0|
  double final_speed_mps = 0.03;   // |rho'_T|, the docking speed
  int segments = 50;               // arcs between burn points
  double min_t_go_s = 10.0;
};

// t: time since the plan was made (the start of the approach).
Vec3 glideslope_approach_accel(const GlideslopePlan& plan, const Vec6& state, double w, double t,
                               double period_s, double min_t_go_s);

}  // namespace rvd

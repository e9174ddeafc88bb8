// Relative Lambert guidance: the CW two-point boundary-value problem (thesis
// §2.2.2, Eq. 2.32-2.40), solved by inverting the CW transition blocks rather
// than with the printed closed forms (docs/thesis-corrections.md, Eq. 2.32-2.34). See
// docs/guidance.md.
#pragma once

#include <limits>

#include "common/types.h"

namespace rvd {

// Velocity wanted at the final point once the arrival impulse is given.
enum class LambertArrival {
  kRest,       // x' = y' = z' = 0
  kFreeDrift,  // Eq. 2.38-2.40: x' = 1.5 w z_f, y' = 0, z' = 0 (drift at the final altitude)
};

struct RelativeLambertParams {
  LambertArrival arrival = LambertArrival::kRest;
  // A block of w Phi_rv (in plane: 2x2, out of plane: scalar) is singular when
  // its reciprocal condition number (smallest over largest singular value;
  // out of plane |sin wt| / min(wt, 1)) is below this.
  double singular_rcond = 1e-9;
  // At a singular time the transfer exists only if the final position is
  // reachable whatever the departure velocity along the singular direction;
  // this is the accepted miss [m].
  double consistency_tol_m = 1e-6;
};

struct RelativeLambertSolution {
  Vec3 departure_velocity = Vec3::Zero();  // v0 of Eq. 2.32-2.34
  Vec3 departure_dv = Vec3::Zero();        // Eq. 2.35-2.37
  Vec3 arrival_velocity = Vec3::Zero();    // velocity at the final point before the impulse
  Vec3 arrival_dv = Vec3::Zero();          // Eq. 2.38-2.40 (or to rest)
};

// Two impulses that take `state` to `target_position` in `transfer_time_s` of
// free CW motion: v0 = Phi_rv^-1 (r_f - Phi_rr r0). At a singular transfer
// time (e.g. t = k T/2 out of plane, t = k T in plane) a consistent boundary
// is solved with the smallest departure impulse (no impulse along the
// direction that does not move the final position); an inconsistent one
// throws RuntimeError naming the block, the time and the miss. Also throws for
// transfer_time_s <= 0.
RelativeLambertSolution relative_lambert(const Vec6& state, const Vec3& target_position, double w,
                                         double transfer_time_s,
                                         const RelativeLambertParams& params = {});

// Finite-burn relative Lambert: each impulse of the two-impulse transfer is
// flown as a constant-acceleration arc centred on its impulse time, and the
// two arcs' accelerations are re-solved from the closed-form CW response of a
// constant-thrust arc (cw_pulse_response, the corrected Eq. 2.49-2.51) so
// that the transfer ends exactly on the target state. With a thruster pair of
// 6.7e-4 m/s^2 and impulses of 0.7-0.8 m/s an arc lasts 1000-1600 s, a third
// to a half of the half-orbit transfer: an impulse spread over that long no
// longer lands where the impulsive solution says.
struct BurnArc {
  double start_s = 0.0;  // from the start of the transfer
  double end_s = 0.0;
  Vec3 accel = Vec3::Zero();  // constant, Hill frame [m/s^2]
};

struct FiniteBurnTransfer {
  RelativeLambertSolution impulsive;  // the two impulses the arcs replace
  double impulse_separation_s = 0.0;  // time between the impulses (the impulsive transfer time)
  double duration_s = 0.0;            // first arc's start to second arc's end
  BurnArc departure;                  // [0, tau_1]
  BurnArc arrival;                    // [duration - tau_2, duration]
};

// The accelerations of two constant-thrust arcs [a.start, a.end] and
// [b.start, b.end] (seconds from now, b.end = t_f) that take `state` to
// `target` (position and velocity) at t_f: the six conditions
//   target - Phi(t_f) state = G_a a + G_b b,
//   G_i = Gamma(t_f - start_i) - Gamma(t_f - end_i),
// solved in the least-squares, smallest-norm sense (out of plane the
// response can be singular, e.g. arcs T/2 apart; in plane, for arcs that do
// not overlap, it is regular). Writes a.accel and b.accel.
void solve_two_arcs(const Vec6& state, const Vec6& target, double w, BurnArc& a, BurnArc& b);

// Finite-burn transfer from `state` to target_position (velocity of
// params.arrival) whose impulses are transfer_time_s apart: arc lengths
// tau_i are iterated until the largest Hill component of each arc's
// acceleration is plan_accel_mps2 (an arc's delta-V may differ from its
// impulse, so tau_i = |dV_i| / a is the first guess only), with
// tau_i >= min_burn_s. The transfer lasts transfer_time_s + (tau_1 + tau_2)/2.
// Throws RuntimeError if the arcs would overlap (not enough thrust for this
// transfer time) or the iteration does not settle.
FiniteBurnTransfer finite_burn_lambert(const Vec6& state, const Vec3& target_position, double w,
                                       double transfer_time_s, double plan_accel_mps2,
                                       const RelativeLambertParams& params = {},
                                       double min_burn_s = 10.0);

struct RelativeLambertGuidanceParams {
  RelativeLambertParams lambert;
  // Finite burns: the arcs are planned at this fraction of the thrust
  // available (one pair per axis); the rest is the closed loop's margin for
  // thrust and navigation errors and for the nonlinear truth.
  double plan_accel_fraction = 0.8;
  // Coast corrections (one guidance period long) smaller than this are not
  // flown: a navigation error of a few mm/s would otherwise fire every period.
  double correction_deadband_mps = 0.002;
  // Guidance period [s]: an impulse is flown as dV / period held for one
  // period, and re-solved from the new state at the next period.
  double period_s = 1.0;
  // No departure corrections when t_go is at or below this (they grow as
  // 1/t_go); the arrival impulse is flown once t_go <= 0.
  double min_t_go_s = 10.0;
  double max_accel_mps2 = std::numeric_limits<double>::infinity();
};

// Closed-loop use: with t_go > min_t_go_s, the departure impulse of the
// transfer from the current state to target_position in t_go, spread over
// one period; with 0 < t_go <= min_t_go_s nothing; with t_go <= 0 the arrival
// impulse (to rest or to the drift of the current altitude), spread over one
// period. Saturated per axis.
Vec3 relative_lambert_accel(const Vec6& state, const Vec3& target_position, double w, double t_go,
                            const RelativeLambertGuidanceParams& params = {});

// Closed-loop finite-burn law, t_leg seconds after the start of `plan`; the
// command is saturated per Hill axis at max_accel_mps2 (the thrust there is).
// Re-solved every period from the current state with the time left:
//  - departure arc (and the coast after it): the departure arc's remainder,
//    at least one period long (in the coast: a correction, flown only above
//    correction_deadband_mps), and the planned arrival arc;
//  - arrival arc: its remainder split into two constant halves, solved
//    exactly (four in-plane conditions, four unknowns), the first flown;
//  - t_go <= min_t_go_s: the arrival velocity (rest or drift) over a period.
Vec3 finite_burn_lambert_accel(const Vec6& state, const Vec3& target_position, double w,
                               const FiniteBurnTransfer& plan, double t_leg, double max_accel_mps2,
                               const RelativeLambertGuidanceParams& params = {});

}  // namespace rvd

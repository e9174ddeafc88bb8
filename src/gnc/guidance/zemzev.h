// Zero-effort-miss / zero-effort-velocity guidance in the Hill frame
// (thesis §2.2.1 Eq. 2.5-2.9 and the thesis' modified law, §2.2.2 Eq. 2.15-2.25).
// Both laws return an acceleration demand in the Hill frame; the flight
// software multiplies it by its mass estimate. See docs/guidance.md.
#pragma once

#include <limits>

#include "common/types.h"

namespace rvd {

// A leg of the thesis' plan flown with a constant acceleration from the state
// of the waypoint it starts from: gamma is held over [0, duration_s], the CW
// motion is free after that (for the thesis' legs the end state is a waypoint
// at rest, so the reference then stays there). This is the reference profile
// of Eq. 2.15-2.20, shared by the modified ZEM/ZEV and the LQR guidance.
struct ReferenceLeg {
  Vec6 start = Vec6::Zero();  // waypoint state at the start of the leg
  Vec3 gamma = Vec3::Zero();  // constant acceleration [m/s^2] (Eq. 3.8 / 3.14)
  double duration_s = 0.0;    // thrust time; one orbit for the thesis' transfers
};

// Reference state at time t since the start of the leg.
Vec6 reference_state(const ReferenceLeg& leg, double w, double t);

// Reference acceleration at time t: gamma on [0, duration_s), zero elsewhere.
Vec3 reference_accel(const ReferenceLeg& leg, double t);

// Eq. 3.8: constant V-bar acceleration that changes the altitude by
// dz = z_final - z_0 in exactly one orbit, from and to drift orbits.
double orbit_raising_gamma_x(double w, double dz);

// Eq. 3.14: constant R-bar acceleration that moves the chaser by
// dx = x_final - x_0 along V-bar in exactly one orbit, from rest to rest.
double radial_transfer_gamma_z(double w, double dx);

// ZEM and ZEV of Eq. 2.6-2.7: desired minus predicted final position and
// velocity, the prediction being the CW free motion over t_go from the current
// state, Phi(t_go) x (the CW form of Eq. 2.8-2.9: the "gravity" integrals are
// the Coriolis and tidal terms of the CW equations, solved in closed form).
struct ZemZev {
  Vec3 zem = Vec3::Zero();
  Vec3 zev = Vec3::Zero();
};
ZemZev zem_zev_errors(const Vec6& state, const Vec6& target, double w, double t_go);

// Eq. 2.5: a = 6 ZEM / t_go^2 - 2 ZEV / t_go.
Vec3 zem_zev_command(const ZemZev& e, double t_go);

struct ZemZevParams {
  // Below this time-to-go the law commands nothing: the command grows as
  // 1/t_go^2 and the last seconds would only saturate the thrusters.
  double min_t_go_s = 10.0;
  // Per-axis limit on |a| [m/s^2]; suggested: pair thrust / mass estimate.
  double max_accel_mps2 = std::numeric_limits<double>::infinity();
};

// Classical ZEM/ZEV to the final target state (waypoint position and
// velocity) at time-to-go t_go.
Vec3 zem_zev_accel(const Vec6& state, const Vec6& target, double w, double t_go,
                   const ZemZevParams& params = {});

struct ModifiedZemZevParams {
  // T_pred of Eq. 2.21-2.25 [s]. The law is in effect a PD law about the
  // reference with k_p = 6 / T_pred^2, k_d = 4 / T_pred; it must stay well
  // above the guidance period to be stable when sampled. Short horizons end
  // closer to the waypoint on a nominal leg but pay more for any correction
  // and, saturated, lose large offsets; 100 s is the compromise measured in
  // docs/guidance.md (the thesis says "a few tens of seconds").
  double prediction_horizon_s = 100.0;
  double max_accel_mps2 = std::numeric_limits<double>::infinity();
};

// Modified ZEM/ZEV: the target is the reference state T_pred ahead of the
// current leg time t_leg (Eq. 2.21-2.23), the prediction the free motion over
// T_pred from the current state (Eq. 2.24-2.25), t_go = T_pred.
// Throws RuntimeError if prediction_horizon_s <= 0.
Vec3 modified_zem_zev_accel(const Vec6& state, const ReferenceLeg& leg, double w, double t_leg,
                            const ModifiedZemZevParams& params = {});

}  // namespace rvd

// Where a coast takes the chaser relative to the target when both fly on
// their actual orbits: the free-motion part of the transfer guidance
// (docs/gnc.md, "Coast prediction").
//
// The CW model predicts the relative motion about a circular orbit of rate
// w. On an eccentric target orbit the Hill frame's rate and the radial
// gravity gradient swing at the orbital frequency (by 2e and 3e of their
// mean), which at 30 km is a periodic relative acceleration of ~5e-5 m/s^2
// for e = 3e-4: a CW-planned constant thrust re-solved every second keeps
// chasing it (measured on the nominal mission with e = 3e-4: 2.4 m/s flown
// in the orbit raising for 1.9 m/s of net delta-V). Here instead both
// vehicles are propagated on two-body + J2 gravity (the flight software's
// own model, gnc/nav/orbit.h) from the estimated inertial state of the
// target and the estimated relative state, and the relative state is read
// in the target's Hill frame at the end (thesis Eq. 3.35-3.39, with the
// frame's roll from the target's out-of-plane acceleration):
//   r_C(t0) = r_T + dcm_NH r_CT_H,  v_C(t0) = v_T + dcm_NH (v_CT_H + omega x r_CT_H),
//   x_CT_H(t0 + dt) = relative_state_hill(rv_T(t0 + dt), rv_C(t0 + dt), a_T).
// Not modelled: drag and solar pressure (the guidance's re-planning absorbs
// their slow differential part).
#pragma once

#include "common/types.h"
#include "gnc/nav/orbit.h"

namespace rvd {

// One vehicle's inertial state rv = [r_N; v_N] after dt of coasting, RK4 in
// equal steps of at most max_step_s (the target's estimate brought to the
// current time; both vehicles of the prediction below).
Vec6 coast_inertial(const Vec6& rv_N, double dt_s, const EarthGravity& gravity, double max_step_s);

// The relative state x_CT_H = [r_CT_H; v_CT_H] (Hill frame of the target,
// the velocity as seen in that rotating frame) after dt of coasting, from the
// target's inertial state rv_TN_N and the relative state at the same time.
Vec6 predict_coast_relative(const Vec6& rv_TN_N, const Vec6& x_CT_H, double dt_s,
                            const EarthGravity& gravity, double max_step_s = 30.0);

}  // namespace rvd

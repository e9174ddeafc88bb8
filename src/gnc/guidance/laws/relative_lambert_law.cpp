#include "gnc/guidance/laws/relative_lambert_law.h"

#include <cstdio>

namespace rvd {

void RelativeLambertLaw::enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) {
  const PlanPhase& ph = setup_.phase;
  target_ << ph.target_H_m, Vec3::Zero();
  accel_.setZero();
  if (ph.maneuver == Maneuver::kHold) return;
  // The two impulses of Eq. 2.32-2.40 need 1000-1600 s each with one
  // thruster pair (0.7-0.8 m/s at 6.7e-4 m/s^2), a third to a half of the
  // half-orbit transfer: flown as stretched impulses the transfer misses by
  // kilometres. They are planned instead as two constant-thrust arcs centred
  // on the impulse times, at a fraction of the pair's thrust
  // (finite_burn_lambert); the leg lasts the impulse separation plus half of
  // each arc. In plane only: H-bar is held apart (accel).
  const RelativeLambertGuidanceParams& p = setup_.laws.relative_lambert;
  Vec6 in_plane = c.x;
  in_plane[1] = 0.0;
  in_plane[4] = 0.0;
  Vec3 r_f = ph.target_H_m;
  r_f.y() = 0.0;
  const double separation = ph.duration_orbits * 2.0 * kPi / c.w;
  plan_ = finite_burn_lambert(in_plane, r_f, c.w, separation, p.plan_accel_fraction * c.pair_accel,
                              p.lambert);
  stage_ = 0;
  *leg_end_s = c.t + plan_.duration_s;
  const double tau2 = plan_.arrival.end_s - plan_.arrival.start_s;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "relative Lambert: finite burns of %.0f s and %.0f s, transfer %.0f s",
                plan_.departure.end_s, tau2, plan_.duration_s);
  events.add(buf);
}

void RelativeLambertLaw::update(const GuidanceContext& c, GncEventLog& events) {
  // Re-solved every period from the current estimate (in plane) with the
  // time left (finite_burn_lambert_accel); the flight manager ends the leg
  // once the arrival velocity is reached after the transfer time.
  const RelativeLambertGuidanceParams& p = setup_.laws.relative_lambert;
  const double t_leg = c.t - c.phase_start_s;
  const int stage = t_leg < plan_.departure.end_s ? 0 : t_leg < plan_.arrival.start_s ? 1 : 2;
  if (stage != stage_) {
    events.add(stage == 1 ? "relative Lambert: departure burn ended, coasting"
                          : "relative Lambert: arrival burn started");
    stage_ = stage;
  }
  Vec6 in_plane = c.x;
  in_plane[1] = 0.0;  // H-bar: see accel
  in_plane[4] = 0.0;
  Vec3 r_f = setup_.phase.target_H_m;
  r_f.y() = 0.0;
  accel_ = finite_burn_lambert_accel(in_plane, r_f, c.w, plan_, t_leg, c.pair_accel, p);
}

Vec3 RelativeLambertLaw::accel(const GuidanceContext& c) const {
  // In plane: the two-impulse CW transfer re-solved every period
  // (Eq. 2.32-2.40). H-bar is held by the Lambert-type law over the hold
  // horizon instead: at half an orbit the out-of-plane block is singular
  // (y(T/2) = -y0 whatever y'0), so a navigation error in y could not be
  // corrected by the departure impulse.
  // This cycle's impulse (update), flown over one period.
  Vec3 a = accel_;
  a.y() = continuous_lambert_accel(c.x, target_, c.w, setup_.laws.hold_horizon_s).y();
  return a;
}

}  // namespace rvd

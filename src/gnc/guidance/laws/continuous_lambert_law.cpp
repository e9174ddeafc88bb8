#include "gnc/guidance/laws/continuous_lambert_law.h"

#include <cmath>

#include "gnc/guidance/coast_prediction.h"
#include "gnc/guidance/curvilinear.h"

namespace rvd {

void ContinuousLambertLaw::enter(const GuidanceContext& c, double*, GncEventLog&) {
  target_ << setup_.phase.target_H_m, Vec3::Zero();
  // The Lambert-type law in pieces keeps its design thrust (Eq. 3.8 / 3.14)
  // from the reference the tracking laws would fly (Eq. 2.15-2.20).
  reference_ = reference_for(setup_.phase, c.x, c.w);
}

Vec6 ContinuousLambertLaw::orbit_coast_end(const GuidanceContext& c, double t_go) const {
  const NavSolution& nav = *c.nav;
  // The target's estimate is that of the last frame rebuild (at most one
  // filter period old): brought to now, then both coast to the leg's end.
  const Vec6 rv_T =
      coast_inertial(nav.rv_TN_N, c.t - nav.target_time_s, setup_.gravity, kCoastStepS);
  const Vec6 end_H = predict_coast_relative(rv_T, c.x_hill, t_go, setup_.gravity, kCoastStepS);
  if (setup_.frame != GuidanceFrame::kCurvilinear) return end_H;
  // The same radius as the state's own conversion: target, state and coast
  // in one set of coordinates.
  return curvilinear_from_rectilinear(end_H, std::cbrt(setup_.mu_m3_s2 / (c.w * c.w)));
}

Vec3 ContinuousLambertLaw::accel(const GuidanceContext& c) const {
  const PlanPhase& ph = setup_.phase;
  const PlanLawParams& laws = setup_.laws;
  if (ph.maneuver == Maneuver::kHold) {
    return continuous_lambert_accel(c.x, target_, c.w, laws.hold_horizon_s);
  }
  const double t_go = c.leg_end_s - c.t;
  if (t_go <= ph.coast_s) return Vec3::Zero();
  const int segments = ph.lambert_segments > 0 ? ph.lambert_segments : laws.lambert_segments;
  if (laws.coast_prediction == CoastPrediction::kOrbit && c.nav->target_inertial_valid) {
    return continuous_lambert_accel_from_coast(c.x, orbit_coast_end(c, t_go), target_, c.w, t_go,
                                               segments, laws.hold_horizon_s, reference_.gamma);
  }
  return continuous_lambert_accel(c.x, target_, c.w, t_go, segments, laws.hold_horizon_s,
                                  reference_.gamma);
}

}  // namespace rvd

#include "gnc/manager/mission_plan.h"

#include "common/cw.h"
#include "common/types.h"

namespace rvd {
namespace {

Vec6 stack(const Vec3& r, const Vec3& v) {
  Vec6 x;
  x << r, v;
  return x;
}

}  // namespace

const char* maneuver_name(Maneuver m) {
  switch (m) {
    case Maneuver::kFreeDrift:
      return "free_drift";
    case Maneuver::kTangentialTransfer:
      return "tangential_transfer";
    case Maneuver::kRadialTransfer:
      return "radial_transfer";
    case Maneuver::kHohmann:
      return "hohmann";
    case Maneuver::kRadialBoost:
      return "radial_boost";
    case Maneuver::kFlyAround:
      return "fly_around";
    case Maneuver::kCwTransfer:
      return "cw_transfer";
    case Maneuver::kStraightLine:
      return "straight_line";
    case Maneuver::kHold:
      return "hold";
  }
  return "unknown";
}

int MissionPlan::docking_phase() const {
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].maneuver == Maneuver::kStraightLine && phases[i].docking) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::vector<std::string> MissionPlan::phase_names() const {
  std::vector<std::string> names;
  for (const PlanPhase& p : phases) names.push_back(p.name);
  return names;
}

bool vbar_travel(const PlanPhase& next, double dz, double* travel_m) {
  switch (next.maneuver) {
    case Maneuver::kTangentialTransfer:
      // Constant V-bar thrust over N orbits from a drift orbit to rest
      // (Eq. 3.8): 3 pi / 2 N dz along V-bar (Eq. 3.9 with the drift).
      *travel_m = 1.5 * kPi * next.duration_orbits * dz;
      return true;
    case Maneuver::kHohmann:
      // Half an orbit on the transfer ellipse (Eq. 3.6-3.7): 3 pi / 4 dz.
      *travel_m = 0.75 * kPi * dz;
      return true;
    default:
      return false;
  }
}

ReferenceLeg reference_for(const PlanPhase& ph, const Vec6& x, double w) {
  ReferenceLeg leg;
  const Vec6 target = stack(ph.target_H_m, Vec3::Zero());
  if (ph.maneuver == Maneuver::kHold) {
    leg.start = target;  // the hold point at rest, no thrust
    return leg;
  }
  const Vec3& r_f = ph.target_H_m;
  switch (ph.maneuver) {
    case Maneuver::kTangentialTransfer: {
      // From the drift orbit at the altitude reached, 3 pi / 2 N dz behind
      // the end point (the waypoint S1 of the thesis' plan).
      const double z0 = x[2];
      leg.start << r_f.x() - 1.5 * kPi * ph.duration_orbits * (z0 - r_f.z()), r_f.y(), z0,
          1.5 * w * z0, 0.0, 0.0;
      break;
    }
    case Maneuver::kRadialTransfer:
      // From rest on the end point's V-bar line, where the chaser is.
      leg.start << x[0], r_f.y(), r_f.z(), 0.0, 0.0, 0.0;
      break;
    default:
      leg.start = x;
      break;
  }
  // Out of plane the reference keeps the chaser's own motion: a constant
  // H-bar thrust over whole orbits moves nothing (the block is singular), so
  // an H-bar offset at the start of a transfer is left to the hold after it.
  leg.start[1] = x[1];
  leg.start[4] = x[4];
  leg.duration_s = ph.duration_orbits * 2.0 * kPi / w;
  // The constant acceleration that takes the start to the end point at rest:
  // exact for the thesis' legs (it is Eq. 3.8 / 3.14 there, see the tests),
  // least squares otherwise (Eq. 2.54).
  leg.gamma = continuous_lambert_accel(leg.start, target, w, leg.duration_s, 1);
  return leg;
}

}  // namespace rvd

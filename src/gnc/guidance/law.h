// The guidance law of a phase as a stage of the flight software: one object
// per phase, built by the registry (gnc/guidance/law_registry.h) when the
// flight manager enters the phase, owning whatever the law keeps between
// cycles (its reference leg, gain, finite-burn plan, hop, glideslope plan).
// The flight manager calls enter() once and update() every guidance cycle
// (before its own end-of-phase rules); the flight software then asks accel().
#pragma once

#include "common/types.h"
#include "gnc/events.h"
#include "gnc/manager/mission_plan.h"
#include "gnc/nav/navigation.h"
#include "gnc/nav/orbit.h"

namespace rvd {

// What a law is built with, once per phase.
struct LawSetup {
  PlanPhase phase;
  PlanLawParams laws;
  Vec3 docking_point_H = Vec3::Zero();  // chaser centre of mass at contact, body on Hill
  double pwm_period_s = 1.0;            // the guidance period
  // The coast on the estimated orbits (CoastPrediction::kOrbit).
  EarthGravity gravity;
  GuidanceFrame frame = GuidanceFrame::kCurvilinear;
  double mu_m3_s2 = 3.986004418e14;
};

// What a law sees in one guidance cycle.
struct GuidanceContext {
  double t = 0.0;
  Vec6 x = Vec6::Zero();       // estimated state, guidance coordinates
  Vec6 x_hill = Vec6::Zero();  // the same, rectilinear Hill frame
  double w = 0.0;              // estimated orbital rate
  double pair_accel = 0.0;     // one thruster pair at the estimated mass
  double phase_start_s = 0.0;
  double leg_end_s = 0.0;  // end of the transfer time (a phase's duration)
  // Docking line: inside the approach cone now, and in the previous cycle.
  bool inside_cone = true;
  bool was_inside_cone = true;
  const NavSolution* nav = nullptr;
};

class GuidanceLaw {
 public:
  virtual ~GuidanceLaw() = default;
  // On entering the phase; a law that plans its own duration moves the end
  // of the leg (*leg_end_s).
  virtual void enter(const GuidanceContext& /*c*/, double* /*leg_end_s*/, GncEventLog& /*events*/) {
  }
  // Every guidance cycle of a transfer or of the docking line, before the
  // flight manager's end-of-phase rules.
  virtual void update(const GuidanceContext& /*c*/, GncEventLog& /*events*/) {}
  // The acceleration demand, in the guidance coordinates (the Hill frame on
  // straight lines).
  virtual Vec3 accel(const GuidanceContext& c) const = 0;
};

// Free drift (and any phase without a law that applies to it): no thrust.
class NoThrustLaw final : public GuidanceLaw {
 public:
  Vec3 accel(const GuidanceContext&) const override { return Vec3::Zero(); }
};

}  // namespace rvd

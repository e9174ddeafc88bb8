// The one table of the guidance laws: name, id, the legs each may fly, and
// how to build it for a phase. The flight manager builds the law of every
// phase from it; the scenario reader takes its lists of valid names (and so
// its error messages) from it, and `rvdsim compare` its lists of laws to
// compare. Adding a law: a GuidanceLawId, its class under
// gnc/guidance/laws/, and a row here (docs/guidance.md).
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "gnc/guidance/law.h"

namespace rvd {

// The legs of the plan a law may fly (bits).
enum LawLegs : unsigned {
  kTransferLegs = 1u << 0,  // the timed transfers of §3.1.1
  kHoldLegs = 1u << 1,      // station keeping after a leg
  kLineLegs = 1u << 2,      // a straight line to a point (not docking)
  kDockingLegs = 1u << 3,   // the final approach: the docking line
};

struct GuidanceLawEntry {
  GuidanceLawId id;
  const char* name;  // as in the scenario (gnc.plan.legs.N.guidance) and the reports
  unsigned legs;     // LawLegs
  std::unique_ptr<GuidanceLaw> (*make)(const LawSetup& setup);
};

// Every law, in the order the scenario reader and `rvdsim compare` list them.
std::span<const GuidanceLawEntry> guidance_laws();
// The entry of a name or an id; nullptr if there is none (kNone).
const GuidanceLawEntry* find_guidance_law(std::string_view name);
const GuidanceLawEntry* find_guidance_law(GuidanceLawId id);
// Names of the laws that may fly any of `legs`, in table order.
std::vector<const char*> guidance_law_names(unsigned legs);
// "none" for kNone.
const char* guidance_law_name(GuidanceLawId id);

// The legs a phase is: a straight line (to a point, or docking), a hold, or
// a transfer (a free drift counts as one: it flies its law, kNone).
unsigned legs_of(const PlanPhase& phase);

// The law that flies a phase: a straight line to a point is always flown by
// the straight-line law; a law that does not apply to the phase's legs (the
// scenario reader refuses those), and kNone, by no thrust.
std::unique_ptr<GuidanceLaw> make_guidance_law(const LawSetup& setup);

}  // namespace rvd

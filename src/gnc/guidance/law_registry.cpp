#include "gnc/guidance/law_registry.h"

#include <array>

#include "gnc/guidance/laws/apn_law.h"
#include "gnc/guidance/laws/continuous_lambert_law.h"
#include "gnc/guidance/laws/glideslope_law.h"
#include "gnc/guidance/laws/lqr_law.h"
#include "gnc/guidance/laws/modified_zemzev_law.h"
#include "gnc/guidance/laws/pd_tracking_law.h"
#include "gnc/guidance/laws/relative_lambert_law.h"
#include "gnc/guidance/laws/straight_line_law.h"
#include "gnc/guidance/laws/zemzev_hop_law.h"

namespace rvd {
namespace {

template <class Law>
std::unique_ptr<GuidanceLaw> make(const LawSetup& setup) {
  return std::make_unique<Law>(setup);
}

// The order is that of the valid-name lists in the scenario reader's error
// messages (tested): transfers and holds first, then the final approach.
const std::array<GuidanceLawEntry, 9> kLaws = {{
    {GuidanceLawId::kContinuousLambert, "continuous_lambert", kTransferLegs | kHoldLegs,
     make<ContinuousLambertLaw>},  // Eq. 2.41-2.57
    {GuidanceLawId::kModifiedZemZev, "modified_zemzev", kTransferLegs | kHoldLegs,
     make<ModifiedZemZevLaw>},                                              // Eq. 2.15-2.25
    {GuidanceLawId::kLqr, "lqr", kTransferLegs | kHoldLegs, make<LqrLaw>},  // Eq. 2.26-2.31
    {GuidanceLawId::kRelativeLambert, "relative_lambert", kTransferLegs,
     make<RelativeLambertLaw>},  // Eq. 2.32-2.40
    {GuidanceLawId::kPdTracking, "pd_tracking", kTransferLegs | kHoldLegs,
     make<PdTrackingLaw>},  // gnc/guidance/pd_tracking.h
    {GuidanceLawId::kStraightLine, "straight_line", kLineLegs | kDockingLegs,
     make<StraightLineLaw>},                                                        // §3.1.2
    {GuidanceLawId::kZemZev, "zemzev", kDockingLegs, make<ZemZevHopLaw>},           // Eq. 2.5-2.9
    {GuidanceLawId::kApn, "apn", kDockingLegs, make<ApnLaw>},                       // Eq. 2.1-2.4
    {GuidanceLawId::kGlideslope, "glideslope", kDockingLegs, make<GlideslopeLaw>},  // Eq. 2.10-2.11
}};

}  // namespace

std::span<const GuidanceLawEntry> guidance_laws() {
  return kLaws;
}

const GuidanceLawEntry* find_guidance_law(std::string_view name) {
  for (const GuidanceLawEntry& e : kLaws) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

const GuidanceLawEntry* find_guidance_law(GuidanceLawId id) {
  for (const GuidanceLawEntry& e : kLaws) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

std::vector<const char*> guidance_law_names(unsigned legs) {
  std::vector<const char*> names;
  for (const GuidanceLawEntry& e : kLaws) {
    if (e.legs & legs) names.push_back(e.name);
  }
  return names;
}

const char* guidance_law_name(GuidanceLawId id) {
  if (id == GuidanceLawId::kNone) return "none";
  const GuidanceLawEntry* e = find_guidance_law(id);
  return e ? e->name : "unknown";
}

unsigned legs_of(const PlanPhase& phase) {
  if (phase.maneuver == Maneuver::kStraightLine) return phase.docking ? kDockingLegs : kLineLegs;
  if (phase.maneuver == Maneuver::kHold) return kHoldLegs;
  return kTransferLegs;
}

std::unique_ptr<GuidanceLaw> make_guidance_law(const LawSetup& setup) {
  const PlanPhase& ph = setup.phase;
  if (ph.maneuver == Maneuver::kStraightLine && !ph.docking) {
    return std::make_unique<StraightLineLaw>(setup);
  }
  const GuidanceLawEntry* e = find_guidance_law(ph.law);
  if (e == nullptr || !(e->legs & legs_of(ph))) return std::make_unique<NoThrustLaw>();
  return e->make(setup);
}

}  // namespace rvd

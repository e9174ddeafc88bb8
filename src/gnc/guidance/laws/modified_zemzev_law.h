// Modified ZEM/ZEV guidance about the leg's constant-thrust reference
// (thesis Eq. 2.15-2.25, gnc/guidance/zemzev.h).
#pragma once

#include "gnc/guidance/law.h"

namespace rvd {

class ModifiedZemZevLaw final : public GuidanceLaw {
 public:
  explicit ModifiedZemZevLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) override;
  Vec3 accel(const GuidanceContext& c) const override;

 private:
  LawSetup setup_;
  ReferenceLeg reference_;  // built at the start of the leg (reference_for)
};

}  // namespace rvd

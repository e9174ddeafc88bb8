// LQR guidance about the leg's constant-thrust reference (thesis
// Eq. 2.26-2.31, gnc/guidance/lqr.h).
#pragma once

#include <optional>

#include "gnc/guidance/law.h"

namespace rvd {

class LqrLaw final : public GuidanceLaw {
 public:
  explicit LqrLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) override;
  Vec3 accel(const GuidanceContext& c) const override;

 private:
  LawSetup setup_;
  ReferenceLeg reference_;          // built at the start of the leg (reference_for)
  std::optional<LqrGuidance> lqr_;  // gain for the orbital rate at the start of the leg
};

}  // namespace rvd

// Continuous Lambert-type guidance of a transfer or a hold (thesis
// Eq. 2.41-2.57, gnc/guidance/guidance.h), re-solved every cycle.
#pragma once

#include "gnc/guidance/law.h"

namespace rvd {

class ContinuousLambertLaw final : public GuidanceLaw {
 public:
  explicit ContinuousLambertLaw(const LawSetup& setup) : setup_(setup) {}
  void enter(const GuidanceContext& c, double* leg_end_s, GncEventLog& events) override;
  Vec3 accel(const GuidanceContext& c) const override;

 private:
  // Where the estimated state coasts to in t_go on the estimated orbits, in
  // the guidance coordinates (CoastPrediction::kOrbit).
  Vec6 orbit_coast_end(const GuidanceContext& c, double t_go) const;
  // RK4 step of that coast: the relative end state is within 4 mm of a 1 s
  // step over one orbit at 30 km (test_coast_prediction.cpp).
  static constexpr double kCoastStepS = 30.0;

  LawSetup setup_;
  Vec6 target_ = Vec6::Zero();  // the end point at rest
  ReferenceLeg reference_;      // its design thrust (Eq. 3.8 / 3.14)
};

}  // namespace rvd

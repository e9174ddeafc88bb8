// Reaction control system with the error model of thesis §3.3.4, beside the
// nominal rcs_output() of sim/actuators/rcs.h (which stays the error-free reference).
//
// Per thruster i (Table 3.16 layout or any ThrusterSet):
//   magnitude   F_i = F_nom + dF_bias_i + dF_rand_i              (Eq. 3.51)
//   direction   d_i = R_rand_i R_bias_i e_i                       (Eq. 3.52)
//   force       sum F_i d_i                                       (Eq. 3.53)
//   torque      sum (r_i - c) x F_i d_i, c the CURRENT centre of
//               mass passed by the caller                         (Eq. 3.54-3.55)
//   mass flow   sum F_i / (Isp_i g0), from the actual magnitude   (Eq. 3.56-3.57)
// dF_bias and R_bias are constant (manufacturing and mounting); dF_rand and
// R_rand are drawn again at every valve opening (closed -> open) and held
// for the whole firing, whatever its length (thesis text below Eq. 3.51).
//
// Small rotations are given as rotation vectors (axis * angle, body axes,
// rad) and applied as exact rotations, R = exp([v]x). A random rotation
// vector has three independent N(0, sigma) components: the distribution is
// isotropic (its axis is uniform on the sphere) with angle sigma * chi_3.
// For a direction e this tilts e by two independent N(0, sigma) components
// perpendicular to it (the component of v along e does nothing), i.e. a
// Rayleigh(sigma) pointing error.
#pragma once

#include <array>

#include "common/rng.h"
#include "common/types.h"
#include "link/frames.h"
#include "sim/actuators/rcs.h"

namespace rvd {

using ValveArray = std::array<bool, kThrusterCount>;

// 1-sigma values of the four error sources (0: source absent).
struct ThrusterErrorSigmas {
  double magnitude_bias_N = 0.0;         // dF_bias, one value per thruster for the run
  double magnitude_random_N = 0.0;       // dF_rand, one value per firing
  double misalignment_bias_rad = 0.0;    // R_bias, per component of its rotation vector
  double misalignment_random_rad = 0.0;  // R_rand, per component of its rotation vector
  // Mounting position error, one offset per thruster for the run, per axis.
  // Drawn from a stream of its own (draw_thruster_position_errors), so that
  // switching it on leaves the other errors' draws unchanged.
  double position_bias_m = 0.0;
};

// Switches per source. A switched-off source is not applied, but its random
// numbers are still drawn, so that switching one source off never changes
// the values the other sources receive from the same stream.
struct ThrusterErrorSwitches {
  bool magnitude_bias = true;
  bool magnitude_random = true;
  bool misalignment_bias = true;
  bool misalignment_random = true;
};

struct ThrusterErrorConfig {
  ThrusterErrorSigmas sigma;
  ThrusterErrorSwitches enabled;
};

// Constant errors of one thruster.
struct ThrusterBias {
  double magnitude_N = 0.0;                 // dF_bias
  Vec3 misalignment_B_rad = Vec3::Zero();   // rotation vector of R_bias
  Vec3 position_offset_B_m = Vec3::Zero();  // mounting position error (body-geometric axes)
};
using ThrusterBiasSet = std::array<ThrusterBias, kThrusterCount>;

// Errors of the current firing of one thruster, as applied (zero when the
// source is switched off).
struct ThrusterFiring {
  double magnitude_error_N = 0.0;          // dF_rand
  Vec3 misalignment_B_rad = Vec3::Zero();  // rotation vector of R_rand
};

// Draws the constant errors: thruster by thruster in index order, four
// normals each (magnitude, then the x, y, z rotation-vector components).
// Throws RuntimeError for a negative or non-finite sigma.
ThrusterBiasSet draw_thruster_biases(const ThrusterErrorSigmas& sigma, Rng& rng);

// Adds the mounting position errors to `bias`: thruster by thruster in index
// order, three normals each (x, y, z) of sigma.position_bias_m. Draws nothing
// when that sigma is 0. The position error moves the line of action of the
// thrust, so it changes the torque about the centre of mass (Eq. 3.54-3.55)
// and nothing else.
void draw_thruster_position_errors(const ThrusterErrorSigmas& sigma, Rng& rng,
                                   ThrusterBiasSet& bias);

// The 12-thruster set with errors. Stateful only in what a real valve set
// remembers: which valves were open at the last command, and the errors of
// the firings in progress.
class ThrusterArray {
 public:
  // Constant errors given explicitly (e.g. from a datasheet or a test).
  // Throws RuntimeError for a non-positive thrust or Isp, a non-unit nominal
  // direction, or a negative or non-finite sigma.
  ThrusterArray(const ThrusterSet& nominal, const ThrusterBiasSet& bias,
                const ThrusterErrorConfig& config);
  // Constant errors drawn once from config.sigma (draw_thruster_biases).
  ThrusterArray(const ThrusterSet& nominal, const ThrusterErrorConfig& config, Rng& rng);

  // Latches the valve commands for the coming step. Each valve that opens
  // (closed at the previous command, open now) draws its per-firing errors:
  // thrusters in index order, four normals each (magnitude, then x, y, z of
  // the rotation vector). All valves start closed.
  void command(const ValveArray& open, Rng& rng);

  // Force and torque about com_BG_m (body-geometric frame, the current centre
  // of mass: it moves as propellant is used), mass flow and thrust sum of the
  // latched valves. Pure: may be called at every integrator stage.
  RcsOutput output(const Vec3& com_BG_m) const;

  // command() then output(): one call per step when the centre of mass is
  // held over the step.
  RcsOutput fire(const ValveArray& open, const Vec3& com_BG_m, Rng& rng);

  // Inspection (logs and tests). Index 0..kThrusterCount-1.
  const ThrusterSet& nominal() const { return nominal_; }
  const ThrusterBiasSet& bias() const { return bias_; }
  const ValveArray& valves() const { return open_; }
  const ThrusterFiring& firing(int i) const { return firing_[i]; }
  // Magnitude [N] and unit direction (body) of thruster i for its current or
  // last firing, errors included.
  double magnitude_N(int i) const { return magnitude_N_[i]; }
  const Vec3& direction_B(int i) const { return direction_B_[i]; }
  // Direction with the mounting error only, R_bias e_i.
  const Vec3& mounted_direction_B(int i) const { return mounted_B_[i]; }

 private:
  ThrusterSet nominal_;
  ThrusterBiasSet bias_;
  ThrusterErrorConfig config_;
  std::array<double, kThrusterCount> base_magnitude_N_{};  // F_nom + dF_bias
  std::array<Vec3, kThrusterCount> mounted_B_;
  ValveArray open_{};
  std::array<ThrusterFiring, kThrusterCount> firing_{};
  std::array<double, kThrusterCount> magnitude_N_{};
  std::array<Vec3, kThrusterCount> direction_B_;
  std::array<Vec3, kThrusterCount> position_BG_m_;  // nominal position + mounting error
};

}  // namespace rvd

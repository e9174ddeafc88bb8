// Reaction-wheel assembly of N >= 3 wheels with errors (thesis §3.3.4,
// Eq. 3.59-3.66); without errors it is the ideal wheel set of Eq. 3.40.
//
// Geometry: the nominal spin axes are the unit columns of Z (3 x N, body
// axes, Eq. 3.65-3.66). Each wheel's true axis is its nominal axis turned by
// a small mounting rotation (rotation vector, exact rotation); the true
// columns form Z_true, which is what the body feels.
//
// State per wheel: h_i, the rotor's absolute angular momentum about its axis
// [N m s] (the same state as the world's three wheels). The motor torque
// tau_i acts between rotor and body, so it changes exactly this momentum:
//   dh_i/dt = tau_i,   body torque -Z_true tau,   H_rw = Z_true h   (Eq. 3.40)
// whatever the rotor's inertia. The inertia scale factor K_i (true / nominal
// inertia) therefore changes only the speed that goes with a momentum:
//   I_i = K_i I_nom_i,   Omega_i = h_i / I_i - a_i . omega_BN_B
// (Omega_i: speed relative to the body, what a tachometer measures and what
// the bearings limit), so the same torque spins the wheel up at 1/K_i the
// nominal rate and the momentum capacity is K_i I_nom_i Omega_max.
// A separate torque scale factor k_tau_i (true motor torque / commanded,
// a torque-constant error) scales the applied torque.
//
// Departure from the thesis: Eq. 3.59-3.62 put K both in the inertia
// (I_true = I_nom / K) and in the torque (dh_in = K M_cmd), so the wheel's
// momentum changes at K M_cmd. That is this model with k_tau = K and
// inertia_scale = 1 / K; the two effects are kept separate here because
// they are separate physical errors (rotor manufacture vs motor constant).
//
// The chaser inertia used with H_rw = Z h must exclude the rotors'
// spin-axis inertia (J_body = J_total - sum I_i a_i a_i^T); at I_i ~ 0.2 kg m^2
// against ~3000 kg m^2 the difference is below the knowledge of J.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/rng.h"
#include "common/types.h"

namespace rvd {

// Upper bound on the wheel count, so that per-wheel vectors live on the stack
// (no allocation per step); the count itself is a runtime value >= 3.
inline constexpr int kMaxWheelAssemblyCount = 8;

using WheelValues =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxWheelAssemblyCount, 1>;
using WheelAxes =
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxWheelAssemblyCount>;

struct WheelAssemblyParams {
  WheelAxes axes_nominal_B;          // Z: unit spin axes as columns, body axes
  WheelValues inertia_nominal_kgm2;  // spin-axis inertia per wheel
  WheelValues max_torque_Nm;         // motor torque limit per wheel (on the command)
  WheelValues max_speed_rad_s;       // speed limit per wheel, relative to the body
};

// Identical wheels on the axes Z.
WheelAssemblyParams identical_wheels(const WheelAxes& axes_nominal_B, double inertia_kgm2,
                                     double max_torque_Nm, double max_speed_rad_s);

// Four wheels in a pyramid about body +z: axis i at azimuth 45 + 90 i deg,
// cant angle beta from +z. At beta = acos(1 / sqrt(3)) = 54.7356 deg the
// axes are [+-1, +-1, 1] / sqrt(3) and Z Z^T = 4/3 I (isotropic).
WheelAxes pyramid_wheel_axes(double cant_angle_rad);

struct WheelError {
  Vec3 misalignment_B_rad = Vec3::Zero();  // rotation vector: nominal axis -> true axis
  double inertia_scale = 1.0;              // K_i = I_true / I_nom, > 0
  double torque_scale = 1.0;               // k_tau_i = applied / commanded torque, >= 0
};
using WheelErrors = std::vector<WheelError>;

struct WheelErrorSigmas {
  double misalignment_rad = 0.0;  // per component of the rotation vector
  double inertia_scale = 0.0;     // K_i = 1 + sigma n
  double torque_scale = 0.0;      // k_tau_i = 1 + sigma n
};

// Draws the errors of `count` wheels, wheel by wheel: five normals each
// (rotation vector x, y, z, then inertia scale, then torque scale).
WheelErrors draw_wheel_errors(int count, const WheelErrorSigmas& sigma, Rng& rng);

class WheelAssembly {
 public:
  // errors: one per wheel, or empty for none. Throws RuntimeError if the
  // count is outside 3..kMaxWheelAssemblyCount, a vector has the wrong size,
  // an axis is not unit, the axes do not span 3-D, or a value is out of range.
  explicit WheelAssembly(const WheelAssemblyParams& params, const WheelErrors& errors = {});

  int count() const { return static_cast<int>(axes_B_.cols()); }
  const WheelAxes& axes_B() const { return axes_B_; }  // Z_true (misaligned)
  const WheelAxes& axes_nominal_B() const { return params_.axes_nominal_B; }
  const WheelValues& inertia_kgm2() const { return inertia_kgm2_; }  // true inertia K_i I_nom_i
  const WheelErrors& errors() const { return errors_; }

  // Motor torques acting on the rotors [N m] for the commanded ones, given the
  // momenta h at the start of the step and the body rate: the command is
  // clipped to +-max_torque, scaled by k_tau, and cut to zero if it would
  // drive a wheel already at or beyond its speed limit further (braking is
  // always allowed). The limit is checked once per step, so a wheel may pass
  // it by one step of torque.
  WheelValues applied_torque(const WheelValues& commanded_Nm, const WheelValues& momentum_Nms,
                             const Vec3& omega_BN_B) const;

  // Reaction of the applied motor torques on the body, -Z_true tau [N m].
  Vec3 body_torque_B(const WheelValues& applied_Nm) const;
  // dH_rw/dt of Eq. 3.40, Z_true tau (Eq. 3.65 with the thesis' output sign
  // folded in: -body_torque_B).
  Vec3 momentum_rate_B(const WheelValues& applied_Nm) const;
  // H_rw = Z_true h [N m s] (Eq. 3.66).
  Vec3 momentum_B(const WheelValues& momentum_Nms) const;
  // State derivative dh/dt for the integrator: the applied torques.
  WheelValues momentum_rate(const WheelValues& applied_Nm) const;

  // True wheel speeds relative to the body [rad/s] (telemetry before any
  // sensor model), Omega_i = h_i / I_i - a_i . omega_BN_B.
  WheelValues speed_rad_s(const WheelValues& momentum_Nms, const Vec3& omega_BN_B) const;
  // Inverse: momenta of wheels spinning at `speed` relative to the body.
  WheelValues momentum_Nms(const WheelValues& speed_rad_s, const Vec3& omega_BN_B) const;

 private:
  void check_size(const WheelValues& v, const char* what) const;

  WheelAssemblyParams params_;
  WheelErrors errors_;
  WheelAxes axes_B_;
  WheelValues inertia_kgm2_;
  WheelValues torque_scale_;
};

}  // namespace rvd

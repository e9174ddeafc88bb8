#include "sim/actuators/thruster_errors.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rvd {
namespace {

// exp([v]x): exact rotation by |v| about v / |v|; the identity (bit for bit)
// for v = 0, so a switched-off or zero misalignment leaves directions as given.
Mat3 rotation_from_vector(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw RuntimeError("thruster errors: " + what);
}

void check_sigmas(const ThrusterErrorSigmas& s) {
  for (double v : {s.magnitude_bias_N, s.magnitude_random_N, s.misalignment_bias_rad,
                   s.misalignment_random_rad, s.position_bias_m}) {
    require(std::isfinite(v) && v >= 0.0, "sigmas must be finite and >= 0");
  }
}

Vec3 normal_vector(double sigma, Rng& rng) {
  const double x = rng.normal();
  const double y = rng.normal();
  const double z = rng.normal();
  return sigma * Vec3(x, y, z);
}

}  // namespace

ThrusterBiasSet draw_thruster_biases(const ThrusterErrorSigmas& sigma, Rng& rng) {
  check_sigmas(sigma);
  ThrusterBiasSet bias;
  for (ThrusterBias& b : bias) {
    b.magnitude_N = sigma.magnitude_bias_N * rng.normal();
    b.misalignment_B_rad = normal_vector(sigma.misalignment_bias_rad, rng);
  }
  return bias;
}

void draw_thruster_position_errors(const ThrusterErrorSigmas& sigma, Rng& rng,
                                   ThrusterBiasSet& bias) {
  check_sigmas(sigma);
  if (sigma.position_bias_m == 0.0) return;
  for (ThrusterBias& b : bias) b.position_offset_B_m = normal_vector(sigma.position_bias_m, rng);
}

ThrusterArray::ThrusterArray(const ThrusterSet& nominal, const ThrusterBiasSet& bias,
                             const ThrusterErrorConfig& config)
    : nominal_(nominal), bias_(bias), config_(config) {
  check_sigmas(config.sigma);
  for (int i = 0; i < kThrusterCount; ++i) {
    const ThrusterParams& t = nominal[i];
    const std::string id = "thruster " + std::to_string(i) + ": ";
    require(std::isfinite(t.thrust_N) && t.thrust_N > 0.0, id + "thrust must be > 0");
    require(std::isfinite(t.isp_s) && t.isp_s > 0.0, id + "Isp must be > 0");
    require(std::abs(t.direction_B.norm() - 1.0) < 1e-9, id + "direction must be a unit vector");
    require(std::isfinite(bias[i].magnitude_N) && bias[i].misalignment_B_rad.allFinite() &&
                bias[i].position_offset_B_m.allFinite(),
            id + "bias must be finite");
    // Left untouched without an offset, so that the error-free model stays
    // bit-identical to rcs_output().
    position_BG_m_[i] = bias[i].position_offset_B_m.isZero()
                            ? t.position_BG_m
                            : Vec3(t.position_BG_m + bias[i].position_offset_B_m);
    // Eq. 3.51 without the per-firing term, Eq. 3.52 without R_rand.
    base_magnitude_N_[i] = t.thrust_N + (config.enabled.magnitude_bias ? bias[i].magnitude_N : 0.0);
    mounted_B_[i] = config.enabled.misalignment_bias
                        ? Vec3(rotation_from_vector(bias[i].misalignment_B_rad) * t.direction_B)
                        : t.direction_B;
    magnitude_N_[i] = std::max(0.0, base_magnitude_N_[i]);
    direction_B_[i] = mounted_B_[i];
  }
}

ThrusterArray::ThrusterArray(const ThrusterSet& nominal, const ThrusterErrorConfig& config,
                             Rng& rng)
    : ThrusterArray(nominal, draw_thruster_biases(config.sigma, rng), config) {}

void ThrusterArray::command(const ValveArray& open, Rng& rng) {
  const ThrusterErrorSwitches& on = config_.enabled;
  for (int i = 0; i < kThrusterCount; ++i) {
    if (!open[i] || open_[i]) continue;  // only a closed -> open transition starts a firing
    // Always draw all four numbers (see ThrusterErrorSwitches).
    const double dF = config_.sigma.magnitude_random_N * rng.normal();
    const Vec3 v = normal_vector(config_.sigma.misalignment_random_rad, rng);
    ThrusterFiring& f = firing_[i];
    f.magnitude_error_N = on.magnitude_random ? dF : 0.0;
    f.misalignment_B_rad = on.misalignment_random ? v : Vec3::Zero();
    // Eq. 3.51. A magnitude cannot be negative: an error draw below -F_nom
    // (beyond 20 sigma at the thesis' 5 %) gives no thrust rather than suction.
    magnitude_N_[i] = std::max(0.0, base_magnitude_N_[i] + f.magnitude_error_N);
    // Eq. 3.52: R_rand applied after the mounting rotation, both in body axes.
    direction_B_[i] = on.misalignment_random
                          ? Vec3(rotation_from_vector(f.misalignment_B_rad) * mounted_B_[i])
                          : mounted_B_[i];
  }
  open_ = open;
}

RcsOutput ThrusterArray::output(const Vec3& com_BG_m) const {
  // Same operations in the same order as rcs_output(), so that with every
  // error off the result is bit-identical to the nominal model.
  RcsOutput out;
  for (int i = 0; i < kThrusterCount; ++i) {
    if (!open_[i]) continue;
    const ThrusterParams& t = nominal_[i];
    const Vec3 f = direction_B_[i] * magnitude_N_[i];                      // Eq. 3.52
    out.force_B += f;                                                      // Eq. 3.53
    out.torque_B += (position_BG_m_[i] - com_BG_m).cross(f);               // Eq. 3.54-3.55
    out.mass_flow_kg_s += magnitude_N_[i] / (t.isp_s * kStandardGravity);  // Eq. 3.56-3.57
    out.thrust_sum_N += magnitude_N_[i];
  }
  return out;
}

RcsOutput ThrusterArray::fire(const ValveArray& open, const Vec3& com_BG_m, Rng& rng) {
  command(open, rng);
  return output(com_BG_m);
}

}  // namespace rvd

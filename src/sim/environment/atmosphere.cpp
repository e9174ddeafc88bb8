#include "sim/environment/atmosphere.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace rvd {
namespace {

// ------------------------------------------------ US76 constants (Table 2-8)
constexpr double kG0 = 9.80665;      // m/s^2
constexpr double kR0 = 6356766.0;    // m, effective Earth radius of the standard
constexpr double kRgas = 8314.32;    // J / (kmol K), R*
constexpr double kNa = 6.022169e26;  // 1/kmol
constexpr double kM0 = 28.9644;      // kg/kmol, sea-level mean molecular weight

enum Gas { kN2 = 0, kO, kO2, kAr, kHe, kH, kGasCount };
constexpr std::array<double, kGasCount> kMolWeight{28.0134, 15.9994, 31.9988,
                                                   39.948,  4.0026,  1.00797};
// Thermal-diffusion factors alpha_i (only He and H are non-zero).
constexpr std::array<double, kGasCount> kAlpha{0.0, 0.0, 0.0, 0.0, -0.40, -0.25};
// Molecular diffusion D_i = a_i / n (T / 273.15)^b_i, a_i in 1/(m s).
constexpr std::array<double, kGasCount> kDiffA{0.0,      6.986e20, 4.863e20,
                                               4.487e20, 1.700e21, 3.305e21};
constexpr std::array<double, kGasCount> kDiffB{0.0, 0.750, 0.750, 0.870, 0.691, 0.500};
// Number densities at 86 km [1/m^3] (N2 .. He).
constexpr std::array<double, 5> kN86{1.129794e20, 8.6e16, 3.030898e19, 1.3514e18, 7.58173e14};
// Vertical-flux terms nu_i / (D_i + K) = Q (Z - U)^2 exp(-W (Z - U)^3)
// [+ q (u - Z)^2 exp(-w (u - Z)^3) for O below 97 km], Z in km, result 1/km.
constexpr std::array<double, kGasCount> kFluxQ{0.0,         -5.809644e-4, 1.366212e-4,
                                               9.434079e-5, -2.457369e-4, 0.0};
constexpr std::array<double, kGasCount> kFluxU{0.0, 56.90311, 86.0, 86.0, 86.0, 0.0};
constexpr std::array<double, kGasCount> kFluxW{0.0,         2.706240e-5, 8.333333e-5,
                                               8.333333e-5, 6.666667e-4, 0.0};
constexpr double kFluxQO = -3.416248e-3, kFluxUO = 97.0, kFluxWO = 5.008765e-4;

// Layer boundaries of the upper model [m].
constexpr double kZ7 = 86.0e3, kZ8 = 91.0e3, kZeddy = 95.0e3, kZm = 100.0e3, kZ9 = 110.0e3;
constexpr double kZk = 115.0e3, kZ10 = 120.0e3, kZh = 150.0e3, kZ11 = 500.0e3, kZ12 = 1000.0e3;
constexpr double kT7 = 186.8673, kT9 = 240.0, kT10 = 360.0, kTinf = 1000.0;
constexpr double kTc = 263.1905, kEllA = -76.3232, kEllAz = 19.9429e3;  // elliptical segment
constexpr double kLk9 = 0.012;                                          // K/m, 110-120 km
constexpr double kLambda = kLk9 / (kTinf - kT10);                       // 1/m
constexpr double kK7 = 120.0;                                           // m^2/s, eddy diffusion
constexpr double kNh500 = 8.0e10;                                       // 1/m^3, H at 500 km
constexpr double kPhiH = 7.2e11;                                        // 1/(m^2 s), H flux

double gravity(double z) {
  const double s = kR0 / (kR0 + z);
  return kG0 * s * s;
}

// Kinetic temperature and its gradient; `layer` picks the formula (the
// altitude of a step's midpoint, so that a step never mixes two layers).
void temperature(double z, double layer, double& t, double& dt_dz) {
  if (layer < kZ8) {
    t = kT7;
    dt_dz = 0.0;
  } else if (layer < kZ9) {
    const double b = (z - kZ8) / kEllAz;
    const double s = std::sqrt(1.0 - b * b);
    t = kTc + kEllA * s;
    dt_dz = -kEllA * b / (kEllAz * s);
  } else if (layer < kZ10) {
    t = kT9 + kLk9 * (z - kZ9);
    dt_dz = kLk9;
  } else {
    const double ratio = (kR0 + kZ10) / (kR0 + z);
    const double e = (kTinf - kT10) * std::exp(-kLambda * (z - kZ10) * ratio);
    t = kTinf - e;
    dt_dz = kLambda * ratio * ratio * e;
  }
}

double eddy_diffusion(double z, double layer) {
  if (layer < kZeddy) return kK7;
  if (layer < kZk) {
    const double x = (z - kZeddy) / 1000.0;  // km
    return kK7 * std::exp(1.0 - 400.0 / (400.0 - x * x));
  }
  return 0.0;
}

double flux_term(int gas, double z) {  // 1/m
  const double zk = z / 1000.0;
  const double x = zk - kFluxU[gas];
  double f = kFluxQ[gas] * x * x * std::exp(-kFluxW[gas] * x * x * x);
  if (gas == kO && zk < kFluxUO) {
    const double y = kFluxUO - zk;
    f += kFluxQO * y * y * std::exp(-kFluxWO * y * y * y);
  }
  return f / 1000.0;
}

// State of the upper-model ODE in altitude: ln n of N2 .. He, then, from
// 150 km, tau(Z) = int_150^Z M_H g / (R* T) and
// J(Z) = int_150^Z (T / T11)^(1 + alpha_H) exp(tau) / D_H (the H integrals,
// referred to 150 km; shifted to the standard's 500 km reference at the end).
using UpperState = Eigen::Matrix<double, 7, 1>;

UpperState upper_derivative(double z, double layer, const UpperState& y, double t11) {
  double t = 0.0, dt_dz = 0.0;
  temperature(z, layer, t, dt_dz);
  const double g = gravity(z);
  const double k_eddy = eddy_diffusion(z, layer);
  std::array<double, 5> n{};
  for (int i = 0; i < 5; ++i) n[i] = std::exp(y[i]);

  UpperState d = UpperState::Zero();
  const double common = -dt_dz / t;  // the (1/T) dT/dZ term of every species
  const double gr = g / (kRgas * t);
  // N2 is mixed with the M0 scale below 100 km and diffusive above.
  d[kN2] = common - (layer < kZm ? kM0 : kMolWeight[kN2]) * gr;
  for (int i = kO; i <= kHe; ++i) {
    double f = 0.0;
    const double thermal = kAlpha[i] * kRgas * dt_dz / g;
    if (layer < kZk) {
      // Molecular diffusion through the gases below it in the standard's
      // order (O, O2 through N2; Ar, He through N2 + O + O2), mixed by K.
      const int last = (i == kO || i == kO2) ? kN2 : kO2;
      double sum_n = 0.0, sum_nm = 0.0;
      for (int j = kN2; j <= last; ++j) {
        sum_n += n[j];
        sum_nm += n[j] * kMolWeight[j];
      }
      const double m_mean = layer < kZm ? kM0 : sum_nm / sum_n;
      const double diff = kDiffA[i] * std::pow(t / 273.15, kDiffB[i]) / sum_n;
      f = gr * diff * (kMolWeight[i] + m_mean * k_eddy / diff + thermal) / (diff + k_eddy);
    } else {
      f = gr * (kMolWeight[i] + thermal);
    }
    d[i] = common - f - flux_term(i, z);
  }
  if (layer >= kZh) {
    double sum_n = 0.0;
    for (int j = kN2; j <= kHe; ++j) sum_n += n[j];
    const double diff_h = kDiffA[kH] * std::pow(t / 273.15, kDiffB[kH]) / sum_n;
    d[5] = kMolWeight[kH] * gr;
    d[6] = std::pow(t / t11, 1.0 + kAlpha[kH]) * std::exp(y[5]) / diff_h;
  }
  return d;
}

// Lower atmosphere, 0-86 km: layers in geopotential height (m') with linear
// molecular-scale temperature; rho = P M0 / (R* T_M).
double lower_density(double z) {
  constexpr std::array<double, 8> hb{0.0,     11000.0, 20000.0, 32000.0,
                                     47000.0, 51000.0, 71000.0, 84852.0};
  constexpr std::array<double, 7> lapse{-0.0065, 0.0, 0.0010, 0.0028, 0.0, -0.0028, -0.0020};
  const double h = kR0 * z / (kR0 + z);
  double tb = 288.15, pb = 101325.0;
  const double gmr = kG0 * kM0 / kRgas;
  for (int b = 0; b < 7; ++b) {
    const bool last = (b == 6) || h < hb[b + 1];
    const double top = last ? h : hb[b + 1];
    const double dh = top - hb[b];
    const double t = tb + lapse[b] * dh;
    const double p =
        lapse[b] == 0.0 ? pb * std::exp(-gmr * dh / tb) : pb * std::pow(tb / t, gmr / lapse[b]);
    if (last) return p * kM0 / (kRgas * t);
    tb = t;
    pb = p;
  }
  return 0.0;  // not reached
}

double total_density(const std::array<double, 6>& n) {
  double s = 0.0;
  for (int i = 0; i < kGasCount; ++i) s += n[i] * kMolWeight[i];
  return s / kNa;
}

// Thesis Eq. 3.44 coefficients, h in metres.
constexpr std::array<double, 6> kPoly{-3.817e-28, 1.187e-21, -1.403e-15,
                                      7.929e-10,  -2.301e-4, 1.844};

double poly_exponent(double h) {
  double f = 0.0;
  for (double c : kPoly) f = f * h + c;
  return f;
}

double poly_exponent_slope(double h) {
  double f = 0.0;
  for (int i = 0; i < 5; ++i) f = f * h + (5 - i) * kPoly[i];
  return f;
}

}  // namespace

double us76_temperature_K(double z_m) {
  if (!(z_m >= kZ7 && z_m <= kZ12)) {
    throw RuntimeError("atmosphere: US76 upper temperature is defined for 86-1000 km (got " +
                       std::to_string(z_m) + " m)");
  }
  double t = 0.0, dt_dz = 0.0;
  temperature(z_m, z_m, t, dt_dz);
  return t;
}

Us76Profile us76_profile(double step_m) {
  const double per_km = 1000.0 / step_m;
  if (!(step_m > 0.0) || std::abs(per_km - std::round(per_km)) > 1e-9) {
    throw RuntimeError("atmosphere: us76_step_m must be > 0 and divide 1000 m (got " +
                       std::to_string(step_m) + ")");
  }
  const int per = static_cast<int>(std::round(per_km));
  const int n_nodes = 1000 * per + 1;
  const int i86 = 86 * per, i150 = 150 * per, i500 = 500 * per;

  Us76Profile prof;
  prof.step_m = step_m;
  prof.altitude_m.resize(n_nodes);
  prof.density_kg_m3.resize(n_nodes);
  prof.number_density_m3.assign(n_nodes, std::array<double, 6>{});
  for (int i = 0; i < n_nodes; ++i) prof.altitude_m[i] = i * (1000.0 / per);  // exact on km nodes
  for (int i = 0; i < i86; ++i) prof.density_kg_m3[i] = lower_density(prof.altitude_m[i]);

  double t11 = 0.0, dummy = 0.0;
  temperature(kZ11, kZ11, t11, dummy);

  std::vector<UpperState> ys(n_nodes);
  UpperState y = UpperState::Zero();
  for (int i = 0; i < 5; ++i) y[i] = std::log(kN86[i]);
  ys[i86] = y;
  for (int i = i86; i < n_nodes - 1; ++i) {
    const double z0 = prof.altitude_m[i], z1 = prof.altitude_m[i + 1];
    const double h = z1 - z0, zm = 0.5 * (z0 + z1);
    // Classical RK4; every stage uses the formulas of this step's layer.
    const UpperState k1 = upper_derivative(z0, zm, y, t11);
    const UpperState k2 = upper_derivative(zm, zm, UpperState(y + 0.5 * h * k1), t11);
    const UpperState k3 = upper_derivative(zm, zm, UpperState(y + 0.5 * h * k2), t11);
    const UpperState k4 = upper_derivative(z1, zm, UpperState(y + h * k3), t11);
    y += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    ys[i + 1] = y;
  }

  // H (US76 Eq. for n(H), 150-1000 km):
  // n_H(Z) = [n_H(500) + phi int_Z^500 (T/T11)^(1+a) e^tau' / D_H dz]
  //          (T11/T)^(1+a) e^-tau'(Z), with tau' referred to 500 km.
  const double tau500 = ys[i500][5];
  const double j500 = ys[i500][6];
  for (int i = i86; i < n_nodes; ++i) {
    auto& n = prof.number_density_m3[i];
    for (int s = 0; s < 5; ++s) n[s] = std::exp(ys[i][s]);
    if (i >= i150) {
      double t = 0.0, dt_dz = 0.0;
      temperature(prof.altitude_m[i], prof.altitude_m[i], t, dt_dz);
      const double bracket = kNh500 + kPhiH * std::exp(-tau500) * (j500 - ys[i][6]);
      n[kH] = bracket * std::pow(t11 / t, 1.0 + kAlpha[kH]) * std::exp(tau500 - ys[i][5]);
    }
    prof.density_kg_m3[i] = total_density(n);
  }
  return prof;
}

double us76_lower_density_kg_m3(double z_m) {
  if (!(z_m >= 0.0 && z_m <= kZ7)) {
    throw RuntimeError("atmosphere: US76 lower layers are defined for 0-86 km (got " +
                       std::to_string(z_m) + " m)");
  }
  return lower_density(z_m);
}

double thesis_polynomial_density_kg_m3(double altitude_m) {
  return std::exp(poly_exponent(altitude_m));
}

void validate(const AtmosphereParams& p) {
  if (p.model == DensityModel::kConstant && !(p.constant_density_kg_m3 >= 0.0)) {
    throw RuntimeError("atmosphere: constant_density_kg_m3 must be >= 0");
  }
  if (p.model == DensityModel::kUs76) {
    const double per_km = 1000.0 / p.us76_step_m;
    if (!(p.us76_step_m > 0.0) || std::abs(per_km - std::round(per_km)) > 1e-9) {
      throw RuntimeError("atmosphere: us76_step_m must be > 0 and divide 1000 m");
    }
  }
}

Atmosphere::Atmosphere(const AtmosphereParams& p) : params_(p) {
  validate(p);
  if (p.model == DensityModel::kUs76) {
    const Us76Profile prof = us76_profile(p.us76_step_m);
    // Tabulate from 86 km only: below, the closed form is used directly (its
    // layer kinks do not fall on table nodes).
    const std::size_t first = static_cast<std::size_t>(std::lround(kZ7 / p.us76_step_m));
    log_density_.resize(prof.density_kg_m3.size() - first);
    for (std::size_t i = 0; i < log_density_.size(); ++i)
      log_density_[i] = std::log(prof.density_kg_m3[first + i]);
    inv_step_ = 1.0 / p.us76_step_m;
    const std::size_t n = log_density_.size();
    top_log_slope_ = (log_density_[n - 1] - log_density_[n - 2]) * inv_step_;
  } else if (p.model == DensityModel::kThesisPolynomial) {
    top_log_slope_ = poly_exponent_slope(kUs76TopAltitude_m);
  }
}

double Atmosphere::density_kg_m3(double h) const {
  switch (params_.model) {
    case DensityModel::kConstant:
      return params_.constant_density_kg_m3;
    case DensityModel::kThesisPolynomial:
      if (!(h >= kThesisPolynomialMinAltitude_m)) {
        throw RuntimeError("atmosphere: thesis polynomial is valid from 100 km (altitude " +
                           std::to_string(h) + " m)");
      }
      if (h > kUs76TopAltitude_m) {
        return std::exp(poly_exponent(kUs76TopAltitude_m) +
                        top_log_slope_ * (h - kUs76TopAltitude_m));
      }
      return std::exp(poly_exponent(h));
    case DensityModel::kUs76:
      break;
  }
  if (!(h >= kZ7)) {
    if (h >= 0.0) return us76_lower_density_kg_m3(h);
    throw RuntimeError("atmosphere: US76 is defined from 0 km (altitude " + std::to_string(h) +
                       " m)");
  }
  const std::size_t last = log_density_.size() - 1;
  const double x = (h - kZ7) * inv_step_;
  if (x >= static_cast<double>(last)) {
    return std::exp(log_density_[last] + top_log_slope_ * (h - kUs76TopAltitude_m));
  }
  const std::size_t i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  return std::exp(log_density_[i] + f * (log_density_[i + 1] - log_density_[i]));
}

}  // namespace rvd

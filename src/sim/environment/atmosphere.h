// Atmospheric density for the drag model, one of three named options:
//
// kUs76 (default): the U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562,
//   NASA-TM-X-74335), 0 to 1000 km geometric altitude.
//   - 0 to 86 km: the standard's seven lower layers, closed form in
//     geopotential height (hydrostatic, constant molecular weight).
//   - 86 to 1000 km: the standard's upper model. Kinetic temperature
//     isothermal 86-91 km, elliptical 91-110, linear (12 K/km) 110-120,
//     exponential towards T_inf = 1000 K above 120 km; number densities of
//     N2, O, O2, Ar, He from the diffusion equation with eddy mixing below
//     115 km, thermal diffusion and the O/O2/Ar/He flux terms; H from 150 km
//     with its fixed upward flux (7.2e11 m^-2 s^-1) and 8.0e10 m^-3 at 500 km.
//     The ODEs in ln n_i are integrated once, at construction, with RK4 on
//     the table step (default 250 m) with the standard's breakpoints (86, 91,
//     95, 97, 100, 110, 115, 120, 150, 500 km) on nodes, each step using the
//     formulas of the layer it lies in.
//   Each call from 86 km up interpolates ln(rho) linearly in the table (a few
//   ns); below 86 km the closed form is evaluated (its layer boundaries are
//   not on table nodes). Above 1000 km ln(rho) continues with the slope of
//   the last table interval (exponential with the last scale height, 237 km);
//   below 0 km it throws.
// kThesisPolynomial: thesis Eq. 3.43-3.44, rho = exp(p1 h^5 + ... + p6), h in
//   metres, for 100-1000 km (it errs by -29 % to +50 % against US76; see
//   docs/environment.md). Above 1000 km it continues exponentially with the
//   polynomial's own log-slope at 1000 km; below 100 km it throws.
// kConstant: constant_density_kg_m3 at every altitude (analysis and tests).
#pragma once

#include <array>
#include <vector>

#include "common/types.h"

namespace rvd {

enum class DensityModel { kUs76, kThesisPolynomial, kConstant };

struct AtmosphereParams {
  DensityModel model = DensityModel::kUs76;
  double constant_density_kg_m3 = 0.0;  // kConstant only
  double us76_step_m = 250.0;           // table and integration step; must divide 1000 m
};

// RuntimeError naming the bad field.
void validate(const AtmosphereParams& p);

// The US76 profile on a regular grid 0, step, ..., 1000 km.
struct Us76Profile {
  double step_m = 0.0;
  std::vector<double> altitude_m;
  std::vector<double> density_kg_m3;
  // N2, O, O2, Ar, He, H [1/m^3] from 86 km (zero below; H zero below 150 km).
  std::vector<std::array<double, 6>> number_density_m3;
};

// Integrates the standard's upper-atmosphere equations (see above).
// RuntimeError unless step_m > 0 divides 1000 m.
Us76Profile us76_profile(double step_m);

// US76 lower layers, closed form, 0-86 km (RuntimeError outside).
double us76_lower_density_kg_m3(double z_m);

// US76 kinetic temperature [K] at geometric altitude z_m, 86-1000 km
// (RuntimeError outside).
double us76_temperature_K(double z_m);

// Thesis Eq. 3.43-3.44, h in metres, no range check.
double thesis_polynomial_density_kg_m3(double altitude_m);

inline constexpr double kUs76TopAltitude_m = 1000.0e3;
inline constexpr double kThesisPolynomialMinAltitude_m = 100.0e3;

class Atmosphere {
 public:
  // Builds the US76 table when the model needs it (about 5 ms).
  explicit Atmosphere(const AtmosphereParams& p = {});

  // Density at geometric (geodetic) altitude [kg/m^3]. RuntimeError below the
  // model's range or for a NaN altitude.
  double density_kg_m3(double altitude_m) const;

  const AtmosphereParams& params() const { return params_; }

 private:
  AtmosphereParams params_;
  std::vector<double> log_density_;  // US76 table, ln(kg/m^3) at 86 km + k * step
  double inv_step_ = 0.0;
  double top_log_slope_ = 0.0;  // d ln(rho) / dh above the table [1/m]
};

}  // namespace rvd

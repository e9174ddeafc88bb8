// The ranges of the scenario's numbers (docs/scenario.md, "Validation").
//
// Every number is finite (ConfigNode refuses infinities and NaN); these
// bounds go further and keep every key inside what a rendezvous in Earth
// orbit can mean, wide enough for any real mission and narrow enough that
// the run's arithmetic stays finite: tick counts fit in 64 bits, products
// of masses, lengths and speeds stay far from the largest double, and a
// weight or a time constant that is divided by is never so small that its
// inverse overflows. Keys with their own tighter checks keep them.
#pragma once

#include "common/config.h"

namespace rvd::limits {

// sim.duration_s: 116 days, 1e9 steps of the nominal 10 ms (the nominal
// mission is 3e4 s).
inline constexpr double kMaxDuration_s = 1e7;
// sim.step_s: a microsecond to a second; with kMaxDuration_s at most 1e13
// ticks (int64 holds 9.2e18).
inline constexpr double kMinStep_s = 1e-6;
inline constexpr double kMaxStep_s = 1.0;
// Any other time (holds, horizons, time constants, sensor delays): up to
// 1e9 s, longer than any run ("forever" in a plan, as in the tests' 1e9 s
// free drift), never below a microsecond when it must be > 0.
inline constexpr double kMaxTime_s = 1e9;
inline constexpr double kMinPositiveTime_s = 1e-6;
// Rates in Hz: a period of at most kMaxDuration_s (and, separately, a whole
// number of base steps, so never above 1 / sim.step_s).
inline constexpr double kMinRate_Hz = 1.0 / kMaxDuration_s;
inline constexpr double kMaxRate_Hz = 1.0 / kMinStep_s;
// Lengths and positions in metres: 1e8 m, a quarter of the way to the
// Moon; the orbit radius lies between 100 km above the equator and that.
inline constexpr double kMaxLength_m = 1e8;
inline constexpr double kMinPositiveLength_m = 1e-6;
inline constexpr double kEarthEquatorialRadius_m = 6378137.0;  // WGS-84
inline constexpr double kMinOrbitRadius_m = kEarthEquatorialRadius_m + 100e3;
inline constexpr double kMaxOrbitRadius_m = kMaxLength_m;
// Positions in a vehicle's own body frame (centre of mass, ports, sensor
// mountings, centre of pressure): a vehicle at most 1 km across.
inline constexpr double kMaxBodyOffset_m = 1e3;
// Speeds in m/s: orbital speed at 100 km is 7.8 km/s.
inline constexpr double kMaxSpeed_mps = 1e4;
inline constexpr double kMinPositiveSpeed_mps = 1e-6;
// Masses in kg: 1 kg (a CubeSat) to 1e6 kg (twice the ISS).
inline constexpr double kMinMass_kg = 1.0;
inline constexpr double kMaxMass_kg = 1e6;
// Inertia entries in kg m^2 (the ISS: about 1e8).
inline constexpr double kMaxInertia_kgm2 = 1e9;
// Areas in m^2 (the ISS's solar arrays: 2500 m^2).
inline constexpr double kMaxArea_m2 = 1e6;
// Forces, torques and their error sigmas (N, N m).
inline constexpr double kMaxForce_N = 1e6;
inline constexpr double kMinPositiveForce_N = 1e-9;
// Weights of the LQR laws (Q, R) and other tuning weights: twelve decades
// either side of 1; a positive weight below 1e-12 is inverted in a Riccati
// equation.
inline constexpr double kMaxWeight = 1e12;
inline constexpr double kMinPositiveWeight = 1e-12;
// Dimensionless gains and factors (APN gain, damping ratios, Cd, PSD range
// gain).
inline constexpr double kMaxGain = 1e6;
// Angular frequencies and angular rates in rad/s (the wheels' 6000 rpm is
// 628 rad/s).
inline constexpr double kMaxAngularRate_rad_s = 1e4;
inline constexpr double kMinPositiveAngularRate_rad_s = 1e-12;
// Angular sigmas and misalignments in radians: at most pi.
inline constexpr double kMaxAngle_rad = 3.141592653589793;
// Sensor noise and bias values in the sensors' own units (m/s^2, rad/s,
// ppm, ...), and acceleration PSDs in m^2/s^3.
inline constexpr double kMaxSensorError = 1e6;

// Ranges by quantity. `time_s()` and friends include 0; `positive_*()`
// exclude it and have the minimum above.
inline Range duration_s() {
  return Range::above(0.0, kMaxDuration_s);
}
inline Range step_s() {
  return Range::between(kMinStep_s, kMaxStep_s);
}
inline Range time_s() {
  return Range::between(0.0, kMaxTime_s);
}
inline Range positive_time_s() {
  return Range::between(kMinPositiveTime_s, kMaxTime_s);
}
inline Range rate_hz() {
  return Range::between(kMinRate_Hz, kMaxRate_Hz);
}
inline Range length_m() {
  return Range::between(0.0, kMaxLength_m);
}
inline Range positive_length_m() {
  return Range::between(kMinPositiveLength_m, kMaxLength_m);
}
inline Range position_m() {
  return Range::between(-kMaxLength_m, kMaxLength_m);
}
inline Range body_offset_m() {
  return Range::between(-kMaxBodyOffset_m, kMaxBodyOffset_m);
}
inline Range orbit_radius_m() {
  return Range::between(kMinOrbitRadius_m, kMaxOrbitRadius_m);
}
inline Range speed_mps() {
  return Range::between(0.0, kMaxSpeed_mps);
}
inline Range positive_speed_mps() {
  return Range::between(kMinPositiveSpeed_mps, kMaxSpeed_mps);
}
inline Range velocity_mps() {
  return Range::between(-kMaxSpeed_mps, kMaxSpeed_mps);
}
inline Range mass_kg() {
  return Range::between(kMinMass_kg, kMaxMass_kg);
}
inline Range inertia_kgm2() {
  return Range::between(-kMaxInertia_kgm2, kMaxInertia_kgm2);
}
inline Range area_m2() {
  return Range::between(0.0, kMaxArea_m2);
}
inline Range force_N() {
  return Range::between(0.0, kMaxForce_N);
}
inline Range positive_force_N() {
  return Range::between(kMinPositiveForce_N, kMaxForce_N);
}
inline Range weight() {
  return Range::between(0.0, kMaxWeight);
}
inline Range positive_weight() {
  return Range::between(kMinPositiveWeight, kMaxWeight);
}
inline Range gain() {
  return Range::between(0.0, kMaxGain);
}
inline Range positive_gain() {
  return Range::above(0.0, kMaxGain);
}
inline Range angular_rate_rad_s() {
  return Range::between(0.0, kMaxAngularRate_rad_s);
}
inline Range positive_angular_rate_rad_s() {
  return Range::between(kMinPositiveAngularRate_rad_s, kMaxAngularRate_rad_s);
}
inline Range angle_rad() {
  return Range::between(0.0, kMaxAngle_rad);
}
inline Range sensor_error() {
  return Range::between(0.0, kMaxSensorError);
}

}  // namespace rvd::limits

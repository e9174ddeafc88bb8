// Helpers shared by every test executable (tests/CMakeLists.txt links them
// all to rvd_test_support): the expected-error check, the orbit constants of
// the nominal mission, state builders, number formatting for reports, and a
// closed-loop flyer on the CW plant for the guidance tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/cw.h"
#include "common/error.h"
#include "common/types.h"

namespace rvd::test {

// `f()` must throw a RuntimeError whose message is exactly `message`.
template <class F>
void expect_error(F&& f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no error, expected: " << message;
  } catch (const RuntimeError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

// --- Orbit constants of the nominal mission (500 km circular) ------------------

inline constexpr double kMu = 3.986004418e14;  // Earth's gravitational parameter [m^3/s^2]
inline constexpr double kRadius_m = 6871.0e3;  // target orbit radius (500 km altitude)
// Orbit rate of the target, rounded to 8 digits [rad/s].
inline constexpr double kW = 1.1085083e-3;
// The same rate computed from kMu and kRadius_m (differs from kW past the 8th digit).
inline const double kW_exact = std::sqrt(kMu / std::pow(kRadius_m, 3));

// --- State builders ------------------------------------------------------------

// Position and velocity stacked.
inline Vec6 state(const Vec3& r, const Vec3& v) {
  Vec6 x;
  x << r, v;
  return x;
}

inline Vec6 state(double x, double y, double z, double vx, double vy, double vz) {
  Vec6 s;
  s << x, y, z, vx, vy, vz;
  return s;
}

// --- Reports ---------------------------------------------------------------------

// Four significant digits in scientific notation, for RecordProperty and messages.
inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

// --- Closed loop on the CW plant -------------------------------------------------

struct CwFlight {
  Vec6 end;
  double dv = 0.0;         // sum over axes of |a| dt
  double max_accel = 0.0;  // largest |a| on any axis
  Vec3 last_command = Vec3::Zero();
  double last_command_t_go = 0.0;  // duration - t when last_command was issued
};

// The law `law(x, t)` is evaluated every `period` seconds and its command held
// until the next evaluation (the flight software's cycle); the last step is
// shortened so the flight ends exactly at `duration`. The plant is cw_propagate
// at orbit rate `w`.
template <class Law>
CwFlight fly_cw(const Vec6& start, double duration, Law law, double w = kW, double period = 1.0) {
  CwFlight f;
  Vec6 x = start;
  double t = 0.0;
  while (t < duration) {
    const double h = std::min(period, duration - t);
    const Vec3 a = law(x, t);
    if (a != Vec3::Zero()) {
      f.last_command = a;
      f.last_command_t_go = duration - t;
    }
    f.dv += a.cwiseAbs().sum() * h;
    f.max_accel = std::max(f.max_accel, a.cwiseAbs().maxCoeff());
    x = cw_propagate(x, w, h, a);
    t += h;
  }
  f.end = x;
  return f;
}

// A whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A CSV on disk is complete: it ends with a newline and every row has the
// header's number of fields.
inline void expect_complete_csv(const std::filesystem::path& p) {
  SCOPED_TRACE(p.string());
  const std::string text = slurp(p);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream in(text);
  std::string header, line;
  std::getline(in, header);
  const auto fields = std::count(header.begin(), header.end(), ',');
  while (std::getline(in, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << line;
  }
}

}  // namespace rvd::test

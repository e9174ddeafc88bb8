// GNC housekeeping (APID 0x212): GncTelemetry over the link, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "gnc/housekeeping.h"
#include "link/messages.h"

namespace rvd {
namespace {

GncTelemetry sample() {
  GncTelemetry t;
  t.tick = 123456789;
  t.phase = Phase{5};
  t.r_est_H = Vec3(-500.25, 0.125, -0.0);
  t.v_est_H = Vec3(0.1, -2e-3, 1e-300);
  // The flight software's own telemetry travels as it is, NaN included.
  t.accel_cmd_H = Vec3(1e-5, std::numeric_limits<double>::quiet_NaN(), 3e-5);
  t.force_cmd_B = Vec3(0.5, -0.25, 0.125);
  t.torque_cmd_B = Vec3(-0.01, 0.02, -0.03);
  t.mass_est_kg = 2987.654321;
  t.s1_x_m = -17137.166941;
  t.desaturating = true;
  t.nav_valid = true;
  t.inside_cone = false;
  t.aligned_on_target = true;
  t.nav.q_HB = Quat(0.999, 0.01, -0.02, 0.03);
  t.q_HR = Quat(0.9999, -0.001, 0.002, -0.003);
  return t;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

TEST(Housekeeping, LayoutAndRoundTripToTheBit) {
  const GncTelemetry t = sample();
  link::ByteWriter w(kGncHousekeepingBytes, "GNC housekeeping");
  encode(w, t);
  const std::vector<std::uint8_t>& b = w.bytes();
  ASSERT_EQ(b.size(), kGncHousekeepingBytes);
  EXPECT_EQ(b[7], 123456789 & 0xff);            // tick, u64 at 0
  EXPECT_EQ(b[8], static_cast<int>(Phase{5}));  // phase, u8 at 8
  EXPECT_EQ(b[9], 0b1011);                      // nav_valid | desaturating | aligned_on_target
  // r_est_H at 10, v_est_H at 34, ..., mass at 130, s1 at 138.
  link::ByteReader at10(std::span<const std::uint8_t>(b).subspan(10, 8), "r");
  EXPECT_EQ(at10.get_f64(), -500.25);
  link::ByteReader at130(std::span<const std::uint8_t>(b).subspan(130, 16), "m");
  EXPECT_EQ(at130.get_f64(), 2987.654321);
  EXPECT_EQ(at130.get_f64(), -17137.166941);

  link::ByteReader r(b, "GNC housekeeping");
  GncTelemetry back;
  decode(r, back);
  r.expect_end();
  EXPECT_EQ(back.tick, t.tick);
  EXPECT_EQ(back.phase, t.phase);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(bits(back.r_est_H[i]), bits(t.r_est_H[i]));
    EXPECT_EQ(bits(back.v_est_H[i]), bits(t.v_est_H[i]));
    EXPECT_EQ(bits(back.accel_cmd_H[i]), bits(t.accel_cmd_H[i]));
    EXPECT_EQ(bits(back.force_cmd_B[i]), bits(t.force_cmd_B[i]));
    EXPECT_EQ(bits(back.torque_cmd_B[i]), bits(t.torque_cmd_B[i]));
  }
  EXPECT_EQ(bits(back.mass_est_kg), bits(t.mass_est_kg));
  EXPECT_EQ(bits(back.s1_x_m), bits(t.s1_x_m));
  EXPECT_EQ(back.desaturating, true);
  EXPECT_EQ(back.nav_valid, true);
  EXPECT_EQ(back.inside_cone, false);
  EXPECT_EQ(back.aligned_on_target, true);
  EXPECT_EQ(bits(back.nav.q_HB.w()), bits(t.nav.q_HB.w()));
  EXPECT_EQ(bits(back.nav.q_HB.z()), bits(t.nav.q_HB.z()));
  EXPECT_EQ(bits(back.q_HR.x()), bits(t.q_HR.x()));
  EXPECT_EQ(bits(back.q_HR.z()), bits(t.q_HR.z()));
  // The simulator's view of the navigation solution: valid, and the
  // relative state as r_est_H, v_est_H.
  EXPECT_TRUE(back.nav.valid);
  EXPECT_EQ(bits(back.nav.x_CT_H[0]), bits(t.r_est_H[0]));
  EXPECT_EQ(bits(back.nav.x_CT_H[4]), bits(t.v_est_H[1]));
  // q_HB_est at 146, q_HR at 178.
  link::ByteReader at146(std::span<const std::uint8_t>(b).subspan(146, 64), "q");
  EXPECT_EQ(at146.get_f64(), 0.999);
  for (int i = 0; i < 3; ++i) at146.get_f64();
  EXPECT_EQ(at146.get_f64(), 0.9999);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const RuntimeError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Housekeeping, ErrorsNameTheField) {
  link::PacketStreamWriter tx(link::PacketType::kTelecommand);
  write_gnc_housekeeping(tx, sample(), 0.01);
  std::vector<std::uint8_t> bytes = tx.take();
  link::PacketStreamReader rx(link::simulator_reader_config());
  rx.feed(bytes);
  link::Packet p = *rx.next();
  EXPECT_EQ(read_gnc_housekeeping(p, 123456789, 0.01).phase, Phase{5});
  EXPECT_EQ(error_of([&] { read_gnc_housekeeping(p, 5, 0.01); }),
            "GNC housekeeping (APID 0x212, count 0) is for tick 123456789, expected tick 5");
  link::Packet bad = p;
  bad.user_data[8] = kMaxPlanPhases;
  EXPECT_EQ(error_of([&] { read_gnc_housekeeping(bad, 123456789, 0.01); }),
            "GNC housekeeping (APID 0x212, count 0) payload: phase 32 at byte offset 8 is not a "
            "phase (0-31)");
  bad = p;
  bad.user_data[9] = 0x10;
  EXPECT_EQ(error_of([&] { read_gnc_housekeeping(bad, 123456789, 0.01); }),
            "GNC housekeeping (APID 0x212, count 0) payload: flags 16 at byte offset 9 set a bit "
            "above bit 3");
  bad = p;
  bad.user_data.pop_back();
  EXPECT_NE(error_of([&] { read_gnc_housekeeping(bad, 123456789, 0.01); }).find("needs 8 bytes"),
            std::string::npos);
}

// The simulator makes its navigation statistics (summary.json) from the
// estimate of a step flagged nav_valid: one that is not finite is refused
// by field, byte offset and tick, at both ends.
TEST(Housekeeping, ValidEstimateMustBeFinite) {
  link::PacketStreamWriter tx(link::PacketType::kTelecommand);
  write_gnc_housekeeping(tx, sample(), 0.01);
  link::PacketStreamReader rx(link::simulator_reader_config());
  rx.feed(tx.take());
  const link::Packet p = *rx.next();
  auto with_f64 = [&](std::size_t offset, double v) {
    link::Packet b = p;
    const auto raw = std::bit_cast<std::uint64_t>(v);
    for (std::size_t k = 0; k < 8; ++k)
      b.user_data[offset + k] = static_cast<std::uint8_t>(raw >> (56 - 8 * k));
    return b;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { read_gnc_housekeeping(with_f64(18, nan), 123456789, 0.01); }),
            "GNC housekeeping (APID 0x212, count 0) payload for tick 123456789: r_est_H[1] nan at "
            "byte offset 18 is not finite (the estimate is flagged valid)");
  EXPECT_EQ(
      error_of([&] {
        read_gnc_housekeeping(with_f64(50, std::numeric_limits<double>::infinity()), 123456789,
                              0.01);
      }),
      "GNC housekeeping (APID 0x212, count 0) payload for tick 123456789: v_est_H[2] inf at byte "
      "offset 50 is not finite (the estimate is flagged valid)");
  EXPECT_EQ(error_of([&] { read_gnc_housekeeping(with_f64(146, nan), 123456789, 0.01); }),
            "GNC housekeeping (APID 0x212, count 0) payload for tick 123456789: q_HB_est[0] nan at "
            "byte offset 146 is not finite (the estimate is flagged valid)");
  // Not flagged valid: the simulator does not use it, so it passes as it is.
  link::Packet invalid = with_f64(18, nan);
  invalid.user_data[9] &= static_cast<std::uint8_t>(~1u);
  EXPECT_TRUE(std::isnan(read_gnc_housekeeping(invalid, 123456789, 0.01).r_est_H[1]));

  GncTelemetry t = sample();
  t.r_est_H[2] = -nan;
  link::ByteWriter w(kGncHousekeepingBytes, "GNC housekeeping");
  EXPECT_EQ(error_of([&] { encode(w, t); }),
            "GNC housekeeping for tick 123456789: r_est_H[2] -nan at byte offset 26 is not finite "
            "(the estimate is flagged valid)");
}

}  // namespace
}  // namespace rvd

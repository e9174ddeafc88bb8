#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "common/error.h"
#include "link/ccsds.h"
#include "support/test_support.h"

namespace rvd::link {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Runs f, expecting a RuntimeError with exactly this message.
using ::rvd::test::expect_error;

Packet sample_packet() {
  Packet p;
  p.type = PacketType::kTelemetry;
  p.apid = 0x101;
  p.sequence_count = 0x1234;
  p.time = SimTime{0x01020304, 0x80000000};
  p.user_data = {0xAA, 0xBB, 0xCC};
  return p;
}

// The bytes below are assembled by hand from CCSDS 133.0-B; the CRC is
// Python's binascii.crc_hqx(bytes, 0xFFFF) over the first 17 bytes.
TEST(Ccsds, TelemetryPacketBitLayout) {
  const Bytes expected = {
      0x09, 0x01,              // version 000, type 0, secondary header 1, APID 001 0000 0001
      0xD2, 0x34,              // sequence flags 11, count 01 0010 0011 0100
      0x00, 0x0C,              // data field 8 + 3 + 2 = 13 octets, minus one
      0x01, 0x02, 0x03, 0x04,  // seconds
      0x80, 0x00, 0x00, 0x00,  // fraction: half a second
      0xAA, 0xBB, 0xCC,        // user data
      0x1A, 0xEA};             // CRC-16/CCITT-FALSE, big-endian
  EXPECT_EQ(encode_packet(sample_packet()), expected);
}

TEST(Ccsds, TelecommandBitAndFieldLimits) {
  Packet p;
  p.type = PacketType::kTelecommand;
  p.apid = 0x7FF;
  p.sequence_count = 0x3FFF;
  const Bytes expected = {0x1F, 0xFF, 0xFF, 0xFF, 0x00, 0x09, 0, 0, 0, 0, 0, 0, 0, 0, 0xA7, 0x2B};
  EXPECT_EQ(encode_packet(p), expected);
}

TEST(Ccsds, ParsePrimaryHeaderFields) {
  const Bytes b = encode_packet(sample_packet());
  const PrimaryHeader h = parse_primary_header(b);
  EXPECT_EQ(h.version, 0);
  EXPECT_EQ(h.type, PacketType::kTelemetry);
  EXPECT_TRUE(h.has_secondary_header);
  EXPECT_EQ(h.apid, 0x101);
  EXPECT_EQ(h.sequence_flags, 0b11);
  EXPECT_EQ(h.sequence_count, 0x1234);
  EXPECT_EQ(h.data_length, 12);
  EXPECT_EQ(h.packet_bytes(), 19u);
  // Every bit of the version field is seen.
  const Bytes v7 = {0xE9, 0x01, 0xD2, 0x34, 0x00, 0x0C};
  EXPECT_EQ(parse_primary_header(v7).version, 7);
  expect_error(
      [] {
        parse_primary_header(Bytes{1, 2, 3});
      },
      "ccsds: primary header needs 6 bytes, got 3");
}

TEST(Ccsds, RoundTrip) {
  const Packet p = sample_packet();
  EXPECT_EQ(decode_packet(encode_packet(p)), p);
  Packet empty;
  empty.type = PacketType::kTelecommand;
  EXPECT_EQ(decode_packet(encode_packet(empty)), empty);
  EXPECT_EQ(encode_packet(empty).size(), kMinPacketBytes);
}

TEST(Ccsds, EncodeRejectsFieldsThatDoNotFit) {
  Packet p;
  p.apid = 0x800;
  expect_error([&] { encode_packet(p); }, "ccsds: APID 2048 does not fit in 11 bits");
  p.apid = 0x20;
  p.sequence_count = 0x4000;
  expect_error([&] { encode_packet(p); },
               "ccsds: APID 0x020: sequence count 16384 does not fit in 14 bits");
  p.sequence_count = 0;
  p.user_data.resize(kMaxUserDataBytes + 1);
  expect_error([&] { encode_packet(p); },
               "ccsds: APID 0x020: 65527 bytes of user data exceed the 65526-byte maximum");
  p.user_data.resize(kMaxUserDataBytes);  // the largest packet still encodes
  EXPECT_EQ(encode_packet(p).size(), kMaxCcsdsPacketBytes);
}

TEST(Ccsds, DecodeErrors) {
  const Bytes good = encode_packet(sample_packet());
  expect_error([&] { decode_packet(std::span(good).first(15)); },
               "packet: 15 bytes, shorter than the 16-byte minimum packet");
  Bytes b = good;
  b[0] |= 0x20;  // version 1
  expect_error([&] { decode_packet(b, "here"); }, "here: version 1, expected 0");
  b = good;
  b[0] &= static_cast<std::uint8_t>(~0x08);
  expect_error([&] { decode_packet(b); },
               "packet: secondary header flag 0, expected 1 (time header)");
  b = good;
  b[2] &= 0x7F;  // sequence flags 01: first segment
  expect_error([&] { decode_packet(b); }, "packet: sequence flags 1, expected 3 (unsegmented)");
  b = good;
  b.push_back(0);
  expect_error([&] { decode_packet(b); },
               "packet: data length field 12 announces 19 bytes, got 20");
  b = good;
  b[15] ^= 0x01;  // one user-data bit
  expect_error([&] { decode_packet(b); },
               "packet: CRC 0x1aea in the trailer, computed 0x29db");  // 0x29db: crc_hqx of the
                                                                       // altered bytes
}

TEST(Ccsds, EveryFlippedBitIsCaught) {
  const Bytes good = encode_packet(sample_packet());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = good;
      b[i] ^= static_cast<std::uint8_t>(1u << bit);
      bool threw = false;
      try {
        // APID, count, time and user-data bits pass every header check; the
        // CRC catches them.
        decode_packet(b);
      } catch (const RuntimeError&) {
        threw = true;
      }
      EXPECT_TRUE(threw) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(Ccsds, SimTimeConversion) {
  EXPECT_EQ(sim_time_from_seconds(0.0), (SimTime{0, 0}));
  EXPECT_EQ(sim_time_from_seconds(0.5), (SimTime{0, 0x80000000u}));
  EXPECT_EQ(sim_time_from_seconds(1.25), (SimTime{1, 0x40000000u}));
  // 0.01 s is 42949672.96 units: rounds to nearest.
  EXPECT_EQ(sim_time_from_seconds(0.01), (SimTime{0, 42949673u}));
  // Just below a whole second rounds up into it.
  EXPECT_EQ(sim_time_from_seconds(std::nextafter(7.0, 0.0)), (SimTime{7, 0}));
  EXPECT_EQ(sim_time_from_seconds(4294967295.5), (SimTime{0xFFFFFFFFu, 0x80000000u}));
  EXPECT_DOUBLE_EQ(to_seconds(SimTime{3, 0xC0000000u}), 3.75);
  EXPECT_EQ(to_fraction_count(SimTime{1, 2}), (1ull << 32) + 2);
  expect_error([] { sim_time_from_seconds(-1.0); },
               "link time: -1.000000 s is outside the secondary header range [0, 2^32) s");
  expect_error([] { sim_time_from_seconds(4294967296.0); },
               "link time: 4294967296.000000 s is outside the secondary header range [0, 2^32) s");
  EXPECT_THROW(sim_time_from_seconds(std::numeric_limits<double>::quiet_NaN()), RuntimeError);
}

TEST(ByteWriter, BigEndianLayout) {
  ByteWriter w(64, "test");
  w.put_u8(0x01);
  w.put_u16(0x0203);
  w.put_u32(0x04050607);
  w.put_u64(0x08090A0B0C0D0E0Full);
  w.put_i32(-2);
  w.put_f64(1.0);
  const Bytes bytes = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09,
                       0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F, 0xFF, 0xFF, 0xFF,
                       0xFE, 0x3F, 0xF0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(w.bytes(), bytes);

  ByteReader r(bytes, "test");
  EXPECT_EQ(r.get_u8(), 0x01);
  EXPECT_EQ(r.get_u16(), 0x0203);
  EXPECT_EQ(r.get_u32(), 0x04050607u);
  EXPECT_EQ(r.get_u64(), 0x08090A0B0C0D0E0Full);
  EXPECT_EQ(r.get_i32(), -2);
  EXPECT_EQ(r.get_f64(), 1.0);
  EXPECT_EQ(r.remaining(), 0u);
  r.expect_end();
}

TEST(ByteWriter, DoublesSurviveToTheBit) {
  const double values[] = {0.0,
                           -0.0,
                           1.0 / 3.0,
                           -6.02214076e23,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::bit_cast<double>(0x7FF8DEADBEEF0001ull)};  // NaN with payload
  for (const double v : values) {
    ByteWriter w(8, "test");
    w.put_f64(v);
    ByteReader r(w.bytes(), "test");
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.get_f64()), std::bit_cast<std::uint64_t>(v));
  }
  const std::int32_t ints[] = {0, 1, -1, std::numeric_limits<std::int32_t>::min(),
                               std::numeric_limits<std::int32_t>::max()};
  for (const std::int32_t v : ints) {
    ByteWriter w(4, "test");
    w.put_i32(v);
    ByteReader r(w.bytes(), "test");
    EXPECT_EQ(r.get_i32(), v);
  }
}

TEST(ByteWriter, OverrunThrows) {
  ByteWriter w(5, "wheel telemetry");
  w.put_u32(1);
  expect_error([&] { w.put_u16(2); },
               "wheel telemetry: u16 at byte offset 4 needs 2 bytes, capacity is 5");
  w.put_u8(3);
  EXPECT_EQ(w.size(), 5u);
  expect_error([&] { w.put_f64(1.0); },
               "wheel telemetry: f64 at byte offset 5 needs 8 bytes, capacity is 5");
}

TEST(ByteReader, OverrunAndTrailingBytesThrow) {
  const Bytes b = {1, 2, 3, 4, 5, 6};
  ByteReader r(b, "bye payload");
  EXPECT_EQ(r.get_u32(), 0x01020304u);
  expect_error([&] { r.get_u64(); },
               "bye payload: u64 at byte offset 4 needs 8 bytes, only 2 remain");
  expect_error([&] { r.expect_end(); }, "bye payload: 2 unexpected bytes after byte offset 4");
  expect_error([&] { r.get_bytes(3); },
               "bye payload: byte string at byte offset 4 needs 3 bytes, only 2 remain");
  EXPECT_EQ(r.get_u16(), 0x0506);
  expect_error([&] { r.get_u8(); },
               "bye payload: u8 at byte offset 6 needs 1 bytes, only 0 remain");
}

}  // namespace
}  // namespace rvd::link

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "link/crc16.h"
#include "link/packet_stream.h"
#include "support/test_support.h"

namespace rvd::link {
namespace {

using Bytes = std::vector<std::uint8_t>;

using ::rvd::test::expect_error;

PacketStreamConfig config() {
  PacketStreamConfig c;
  c.type = PacketType::kTelemetry;
  c.known_apids = {0x011, 0x100, 0x101};
  c.max_packet_bytes = 1024;
  return c;
}

Bytes payload(std::size_t n, std::uint8_t seed) {
  Bytes b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return b;
}

// Five packets of three APIDs and four sizes (0, 1, 117, 48 bytes of user
// data) and the stream the writer makes of them.
struct Sample {
  std::vector<Packet> packets;
  Bytes stream;
};

Sample sample() {
  PacketStreamWriter w(PacketType::kTelemetry);
  const struct {
    std::uint16_t apid;
    std::size_t size;
  } spec[] = {{0x100, 117}, {0x101, 48}, {0x011, 0}, {0x100, 1}, {0x011, 8}};
  Sample s;
  std::uint16_t counts[0x800] = {};
  for (std::size_t i = 0; i < std::size(spec); ++i) {
    const SimTime t{static_cast<std::uint32_t>(i), 0x12345678};
    const Bytes data = payload(spec[i].size, static_cast<std::uint8_t>(i));
    w.append(spec[i].apid, t, data);
    s.packets.push_back(
        Packet{PacketType::kTelemetry, spec[i].apid, counts[spec[i].apid]++, t, data});
  }
  s.stream = w.take();
  return s;
}

std::vector<Packet> drain(PacketStreamReader& r) {
  std::vector<Packet> out;
  while (auto p = r.next()) out.push_back(std::move(*p));
  return out;
}

TEST(PacketStream, WholeStreamInOneChunk) {
  const Sample s = sample();
  PacketStreamReader r(config());
  r.feed(s.stream);
  EXPECT_EQ(drain(r), s.packets);
  EXPECT_EQ(r.buffered_bytes(), 0u);
  EXPECT_EQ(r.stream_offset(), s.stream.size());
  r.finish();
}

TEST(PacketStream, SplitAtEveryByteBoundary) {
  const Sample s = sample();
  for (std::size_t cut = 0; cut <= s.stream.size(); ++cut) {
    PacketStreamReader r(config());
    r.feed(std::span(s.stream).first(cut));
    std::vector<Packet> got = drain(r);
    r.feed(std::span(s.stream).subspan(cut));
    for (Packet& p : drain(r)) got.push_back(std::move(p));
    ASSERT_EQ(got, s.packets) << "cut at byte " << cut;
  }
}

TEST(PacketStream, OneByteAtATime) {
  const Sample s = sample();
  PacketStreamReader r(config());
  std::vector<Packet> got;
  for (const std::uint8_t b : s.stream) {
    r.feed(std::span(&b, 1));
    EXPECT_LE(r.buffered_bytes(), 117u + kMinPacketBytes);
    for (Packet& p : drain(r)) got.push_back(std::move(p));
  }
  EXPECT_EQ(got, s.packets);
}

TEST(PacketStream, RandomChunksAndEmptyChunks) {
  const Sample s = sample();
  Rng rng(3, "chunks");
  for (int trial = 0; trial < 200; ++trial) {
    PacketStreamReader r(config());
    std::size_t pos = 0;
    while (pos < s.stream.size()) {
      const std::size_t n = std::min<std::size_t>(rng.next_u64() % 40, s.stream.size() - pos);
      r.feed(std::span(s.stream).subspan(pos, n));  // n may be 0
      pos += n;
    }
    ASSERT_EQ(drain(r), s.packets) << "trial " << trial;
  }
}

TEST(PacketStream, SequenceCountWrapsAt14Bits) {
  PacketStreamWriter w(PacketType::kTelemetry);
  PacketStreamReader r(config());
  for (int i = 0; i < 0x4000 + 2; ++i) {
    w.append(0x100, SimTime{}, {});
    r.feed(w.take());
    const auto p = r.next();
    ASSERT_TRUE(p.has_value());
    ASSERT_EQ(p->sequence_count, i % 0x4000);
  }
}

std::string hex16(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(v));
  return buf;
}

TEST(PacketStream, BadCrc) {
  Sample s = sample();
  // Packet 1 (APID 0x101) starts after packet 0's 16 + 117 bytes.
  const std::size_t start = 133, size = 16 + 48;
  s.stream[start + 20] ^= 0x40;
  const std::uint16_t stored =
      static_cast<std::uint16_t>(s.stream[start + size - 2] << 8 | s.stream[start + size - 1]);
  const std::uint16_t computed = crc16(std::span(s.stream).subspan(start, size - 2));
  ASSERT_EQ(hex16(stored), "0xf6fa");
  ASSERT_EQ(hex16(computed), "0x6448");
  PacketStreamReader r(config());
  expect_error([&] { r.feed(s.stream); },
               "packet stream: packet at byte 133 (APID 0x101, count 0): CRC 0xf6fa in the "
               "trailer, computed 0x6448");
  // The packet before the bad one was complete and valid: it is delivered.
  ASSERT_EQ(drain(r), std::vector<Packet>{s.packets[0]});
  EXPECT_TRUE(r.failed());
}

TEST(PacketStream, LengthAboveTheMaximum) {
  PacketStreamWriter w(PacketType::kTelemetry);
  w.append(0x100, SimTime{}, payload(1100, 1));
  PacketStreamReader r(config());
  // Detected from the header alone: the reader never buffers the body.
  expect_error([&] { r.feed(std::span(w.pending()).first(6)); },
               "packet stream: packet at byte 0 (APID 0x100, count 0): length 1116 bytes (data "
               "length field 1109) exceeds the 1024-byte maximum");
}

TEST(PacketStream, LengthBelowTheMinimum) {
  const Bytes b = {0x09, 0x00, 0xC0, 0x00, 0x00, 0x08};  // 15 bytes announced
  PacketStreamReader r(config());
  expect_error([&] { r.feed(b); },
               "packet stream: packet at byte 0 (APID 0x100, count 0): length 15 bytes (data "
               "length field 8) is below the 16-byte minimum");
}

TEST(PacketStream, UnknownApid) {
  const Sample s = sample();
  PacketStreamWriter w(PacketType::kTelemetry);
  w.append(0x1FF, SimTime{}, {});
  Bytes stream = s.stream;
  const Bytes bad = w.take();
  stream.insert(stream.end(), bad.begin(), bad.end());
  PacketStreamReader r(config());
  expect_error([&] { r.feed(stream); }, "packet stream: packet at byte " +
                                            std::to_string(s.stream.size()) +
                                            " (APID 0x1ff, count 0): unknown APID");
  EXPECT_EQ(drain(r), s.packets);
}

TEST(PacketStream, SequenceGap) {
  PacketStreamWriter w(PacketType::kTelemetry);
  w.append(0x100, SimTime{}, {});
  const Bytes first = w.take();
  w.append(0x100, SimTime{}, {});
  w.take();  // lost
  w.append(0x100, SimTime{}, {});
  const Bytes third = w.take();
  PacketStreamReader r(config());
  r.feed(first);
  expect_error(
      [&] { r.feed(third); },
      "packet stream: packet at byte 16 (APID 0x100, count 2): sequence count 2, expected 1");
}

TEST(PacketStream, FirstPacketOfAnApidMustCountFromZero) {
  Packet p;
  p.apid = 0x101;
  p.sequence_count = 5;
  PacketStreamReader r(config());
  expect_error(
      [&] { r.feed(encode_packet(p)); },
      "packet stream: packet at byte 0 (APID 0x101, count 5): sequence count 5, expected 0");
}

TEST(PacketStream, CountsAreKeptPerApid) {
  // 0x100 twice, then 0x101 from zero: no gap.
  PacketStreamWriter w(PacketType::kTelemetry);
  w.append(0x100, SimTime{}, {});
  w.append(0x100, SimTime{}, {});
  w.append(0x101, SimTime{}, {});
  PacketStreamReader r(config());
  r.feed(w.take());
  EXPECT_EQ(r.queued_packets(), 3u);
}

TEST(PacketStream, WrongVersion) {
  Bytes b = encode_packet(Packet{PacketType::kTelemetry, 0x100, 0, {}, {}});
  b[0] |= 0x40;  // version 2
  PacketStreamReader r(config());
  expect_error([&] { r.feed(std::span(b).first(6)); },
               "packet stream: packet at byte 0 (APID 0x100, count 0): version 2, expected 0");
}

TEST(PacketStream, WrongTypeAndHeaderFlags) {
  {
    PacketStreamReader r(config());
    expect_error(
        [&] {
          r.feed(encode_packet(Packet{PacketType::kTelecommand, 0x100, 0, {}, {}}));
        },
        "packet stream: packet at byte 0 (APID 0x100, count 0): telecommand packet, "
        "expected telemetry");
  }
  {
    Bytes b = encode_packet(Packet{PacketType::kTelemetry, 0x100, 0, {}, {}});
    b[0] &= static_cast<std::uint8_t>(~0x08);
    PacketStreamReader r(config());
    expect_error([&] { r.feed(b); },
                 "packet stream: packet at byte 0 (APID 0x100, count 0): secondary header flag 0, "
                 "expected 1 (time header)");
  }
  {
    Bytes b = encode_packet(Packet{PacketType::kTelemetry, 0x100, 0, {}, {}});
    b[2] &= 0x3F;
    PacketStreamReader r(config());
    expect_error([&] { r.feed(b); },
                 "packet stream: packet at byte 0 (APID 0x100, count 0): sequence flags 0, "
                 "expected 3 (unsegmented)");
  }
}

TEST(PacketStream, RefusesInputAfterAnError) {
  PacketStreamReader r(config());
  const Bytes bad = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_THROW(r.feed(bad), RuntimeError);
  const Sample s = sample();
  expect_error([&] { r.feed(s.stream); },
               "packet stream: input refused after an earlier error: packet stream: packet at "
               "byte 0 (APID 0x7ff, count 16383): version 7, expected 0");
  EXPECT_THROW(r.finish(), RuntimeError);
}

TEST(PacketStream, QueueIsBounded) {
  PacketStreamConfig c = config();
  c.max_queued_packets = 3;
  PacketStreamWriter w(PacketType::kTelemetry);
  for (int i = 0; i < 4; ++i) w.append(0x100, SimTime{}, {});
  PacketStreamReader r(c);
  expect_error([&] { r.feed(w.pending()); },
               "packet stream: packet at byte 48 (APID 0x100, count 3): 3 decoded packets are "
               "waiting (limit 3); pull them with next() between feeds");
  // Pulling between feeds keeps the same stream within the bound.
  PacketStreamReader ok(c);
  for (std::size_t i = 0; i < w.pending().size(); i += 16) {
    ok.feed(std::span(w.pending()).subspan(i, 16));
    ASSERT_TRUE(ok.next().has_value());
  }
}

TEST(PacketStream, BufferNeverExceedsOnePacket) {
  // A valid header announcing the largest allowed packet, then a long run
  // of bytes: the reader holds at most one packet before judging it.
  PacketStreamWriter w(PacketType::kTelemetry);
  w.append(0x100, SimTime{}, payload(1024 - 16, 9));
  Bytes stream = w.take();
  stream[100] ^= 1;  // CRC will fail
  stream.resize(stream.size() + 100000, 0xAB);
  PacketStreamReader r(config());
  bool threw = false;
  for (std::size_t i = 0; i < stream.size() && !threw; i += 100) {
    try {
      r.feed(std::span(stream).subspan(i, 100));
    } catch (const RuntimeError&) {
      threw = true;
    }
    EXPECT_LE(r.buffered_bytes(), 1024u);
  }
  EXPECT_TRUE(threw);
  EXPECT_EQ(r.stream_offset(), 1024u);  // nothing read past the bad packet
}

TEST(PacketStream, FinishInsideAPacket) {
  const Sample s = sample();
  {
    PacketStreamReader r(config());
    r.feed(std::span(s.stream).first(133 + 3));
    expect_error([&] { r.finish(); },
                 "packet stream: stream ended inside the packet at byte 133 (3 of its 6 primary "
                 "header bytes received)");
  }
  {
    PacketStreamReader r(config());
    r.feed(std::span(s.stream).first(133 + 10));
    expect_error([&] { r.finish(); },
                 "packet stream: packet at byte 133 (APID 0x101, count 0): stream ended after 10 "
                 "of 64 bytes");
  }
}

TEST(PacketStream, ConfigIsValidated) {
  PacketStreamConfig c = config();
  c.max_packet_bytes = 15;
  expect_error([&] { PacketStreamReader r(c); },
               "packet stream: max_packet_bytes 15 is outside [16, 65542]");
  c = config();
  c.known_apids.push_back(0x800);
  expect_error([&] { PacketStreamReader r(c); },
               "packet stream: known APID 2048 does not fit in 11 bits");
  c = config();
  c.max_queued_packets = 0;
  expect_error([&] { PacketStreamReader r(c); },
               "packet stream: max_queued_packets must be at least 1");
}

TEST(PacketStreamWriter, NumbersPerApidAndTakes) {
  PacketStreamWriter w(PacketType::kTelecommand);
  w.append(0x210, SimTime{}, {});
  w.append(0x211, SimTime{}, {});
  w.append(0x211, SimTime{}, {});
  const Bytes b = w.take();
  EXPECT_TRUE(w.pending().empty());
  ASSERT_EQ(b.size(), 48u);
  EXPECT_EQ(parse_primary_header(std::span(b).subspan(0)).sequence_count, 0);
  EXPECT_EQ(parse_primary_header(std::span(b).subspan(16)).sequence_count, 0);
  EXPECT_EQ(parse_primary_header(std::span(b).subspan(32)).sequence_count, 1);
  EXPECT_EQ(parse_primary_header(b).type, PacketType::kTelecommand);
  expect_error([&] { w.append(0x800, SimTime{}, {}); },
               "packet stream writer: APID 2048 does not fit in 11 bits");
}

}  // namespace
}  // namespace rvd::link

// libFuzzer target: the link's packet stream reader and the message decoders
// behind it, on arbitrary bytes cut into arbitrary chunks.
//
// Input layout (so the fuzzer also explores how the stream is cut):
//   byte 0       bit 0: 0 = flight-software side (reads telemetry),
//                       1 = simulator side (reads telecommands)
//                bits 1-4: k, the number of chunk descriptors that follow
//   bytes 1..k   chunk descriptors, used in turn: bits 0-6 + 1 = chunk size,
//                bit 7 set = do not pull packets after this chunk (lets
//                the queue fill up to its limit)
//   the rest     the byte stream; with k = 0 it is fed as one chunk
//
// Properties checked: no crash or undefined behaviour (the sanitizers), no
// exception other than rvd::RuntimeError, the reader's buffer and queue
// within their configured bounds after every chunk, and every accepted
// packet re-encodes to itself.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <span>

#include "common/error.h"
#include "gnc/housekeeping.h"
#include "link/messages.h"
#include "link/packet_stream.h"

namespace {

using namespace rvd::link;

[[noreturn]] void die(const char* what) {
  std::fprintf(stderr, "packet_stream_fuzzer: %s\n", what);
  std::abort();
}

struct Side {
  bool simulator = false;
  std::optional<SensorFrameAssembler> assembler;
  double step_s = 0.01;
};

// What each end does with a packet; payload errors are expected and
// counted as handled, as long as they are RuntimeErrors.
void handle(Side& side, const Packet& p) {
  bool same = false;
  try {
    same = decode_packet(encode_packet(p)) == p;
  } catch (...) {
  }
  if (!same) die("an accepted packet does not survive re-encoding");
  try {
    if (side.simulator) {
      if (p.apid == apid::kHandshakeAnswer) {
        side.step_s = read_handshake(p).step_s;
      } else if (p.apid == apid::kGncEvent) {
        read_gnc_event(p, decode_gnc_event(p.user_data).tick, side.step_s);
      } else if (p.apid == apid::kGncHousekeeping) {
        rvd::link::ByteReader r(p.user_data, "housekeeping");
        rvd::GncTelemetry t;
        rvd::decode(r, t);
        rvd::read_gnc_housekeeping(p, t.tick, side.step_s);
      } else {
        const rvd::CommandFrame c = decode_command_answer(p.user_data);
        read_command_answer(p, c.tick, side.step_s);
      }
      return;
    }
    if (p.apid == apid::kHandshake) {
      side.step_s = read_handshake(p).step_s;
      side.assembler.emplace(side.step_s);
    } else if (p.apid == apid::kBye) {
      read_bye(p);
    } else {
      if (!side.assembler) side.assembler.emplace(side.step_s);
      side.assembler->add(p);
    }
  } catch (const rvd::RuntimeError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> input(data, size);
  Side side;
  side.simulator = (input[0] & 1u) != 0;
  const std::size_t k = (input[0] >> 1) & 0x0Fu;
  if (size < 1 + k) return 0;
  const auto descriptors = input.subspan(1, k);
  const auto stream = input.subspan(1 + k);

  PacketStreamConfig config =
      side.simulator ? simulator_reader_config() : flight_software_reader_config();
  config.max_queued_packets = 8;  // small, so inputs can reach it
  try {
    PacketStreamReader reader(config);
    std::size_t pos = 0;
    std::size_t turn = 0;
    while (pos < stream.size()) {
      std::size_t n = stream.size() - pos;
      bool pull = true;
      if (k > 0) {
        const std::uint8_t d = descriptors[turn++ % k];
        n = std::min<std::size_t>(n, (d & 0x7Fu) + 1u);
        pull = (d & 0x80u) == 0;
      }
      reader.feed(stream.subspan(pos, n));
      pos += n;
      if (reader.buffered_bytes() > config.max_packet_bytes) die("buffer beyond one packet");
      if (reader.queued_packets() > config.max_queued_packets) die("queue beyond its limit");
      if (pull) {
        while (std::optional<Packet> p = reader.next()) handle(side, *p);
      }
    }
    while (std::optional<Packet> p = reader.next()) handle(side, *p);
    reader.finish();
  } catch (const rvd::RuntimeError&) {
    // The expected outcome for most inputs.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "packet_stream_fuzzer: exception other than RuntimeError: %s\n", e.what());
    std::abort();
  } catch (...) {
    die("exception that is not a std::exception");
  }
  return 0;
}

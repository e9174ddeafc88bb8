// Packets over a byte stream (TCP). The reader accepts the stream in chunks
// of any size, however they cut the packets, validates every packet as soon
// as its bytes are in and hands out decoded packets in order. The writer
// numbers packets per APID and concatenates them.
//
// Every problem is a RuntimeError naming the packet's byte offset in the
// stream, its APID and sequence count. A byte stream has no resynchronisation
// point, so after the first error the reader refuses further input; packets
// validated before the bad one can still be taken with next().
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "link/ccsds.h"

namespace rvd::link {

struct PacketStreamConfig {
  PacketType type = PacketType::kTelemetry;  // every packet must have this type
  std::vector<std::uint16_t> known_apids;    // anything else is an error
  std::size_t max_packet_bytes = 1024;       // whole packet, in [16, 65542]
  // Decoded packets waiting for next(); one more throws. Together with
  // max_packet_bytes this bounds the memory the reader holds.
  std::size_t max_queued_packets = 1024;
};

class PacketStreamReader {
 public:
  explicit PacketStreamReader(PacketStreamConfig config);

  // Consumes every byte of the chunk. Complete packets are validated and
  // queued for next(); a partial packet stays buffered for the next chunk.
  void feed(std::span<const std::uint8_t> chunk);

  // The oldest validated packet, or nothing when none is complete yet.
  std::optional<Packet> next();

  // Throws when the stream ends inside a packet (call when the peer closed).
  void finish() const;

  std::size_t buffered_bytes() const { return partial_.size(); }  // of the packet in progress
  std::size_t queued_packets() const { return ready_.size(); }
  std::uint64_t stream_offset() const { return consumed_; }  // bytes fed so far
  bool failed() const { return !error_.empty(); }

 private:
  void on_header();
  void on_packet();
  [[noreturn]] void fail(const std::string& message);
  std::string where() const;

  PacketStreamConfig config_;
  std::bitset<kMaxApid + 1> known_;
  std::array<std::uint16_t, kMaxApid + 1> expected_count_{};  // next count per APID
  std::vector<std::uint8_t> partial_;                         // bytes of the packet in progress
  std::size_t need_ = kPrimaryHeaderBytes;  // bytes partial_ must reach for the next step
  PrimaryHeader header_;                    // valid once partial_ holds the header
  std::uint64_t packet_start_ = 0;          // stream offset of the packet in progress
  std::uint64_t consumed_ = 0;
  std::deque<Packet> ready_;
  std::string error_;
};

// Numbers packets per APID (from 0, modulo 2^14) and appends their bytes to
// an output buffer the caller sends and takes.
class PacketStreamWriter {
 public:
  explicit PacketStreamWriter(PacketType type);

  void append(std::uint16_t apid, SimTime time, std::span<const std::uint8_t> user_data);

  const std::vector<std::uint8_t>& pending() const { return out_; }
  // Returns the bytes appended since the last take and clears the buffer.
  std::vector<std::uint8_t> take();
  // Empties the buffer after its bytes were sent from pending(); unlike
  // take() it keeps the buffer's memory for the next step.
  void clear() { out_.clear(); }

  PacketType type() const { return type_; }

 private:
  PacketType type_;
  std::array<std::uint16_t, kMaxApid + 1> next_count_{};
  std::vector<std::uint8_t> out_;
};

}  // namespace rvd::link

// GNC housekeeping: the flight software's GncTelemetry on the link (APID
// 0x212, docs/link.md). The flight software sends it with every command
// answer; the simulator keeps the phase records of summary.json from it, so
// a remote flight software gives the same summary as the in-process one.
//
// The codec lives here, next to GncTelemetry, because the link library knows
// no gnc types. Extending GncTelemetry: add the field to encode() and
// decode() below (same order), raise kGncHousekeepingBytes and
// link::kProtocolVersion, and add its row to the table in docs/link.md. The
// static_assert in housekeeping.cpp fails the build as a reminder when the
// struct changes size.
#pragma once

#include <cstddef>

#include "gnc/flight_software.h"
#include "link/ccsds.h"
#include "link/packet_stream.h"

namespace rvd {

inline constexpr std::size_t kGncHousekeepingBytes = 210;

// Every field as it is (bit for bit); the decoder refuses a phase outside
// the Phase enum, set spare flag bits, a negative tick and, in a step
// flagged nav_valid, an estimate (r_est_H, v_est_H, q_HB_est) that is not
// finite; the encoder refuses the same.
void encode(link::ByteWriter& w, const GncTelemetry& t);
void decode(link::ByteReader& r, GncTelemetry& t);

void write_gnc_housekeeping(link::PacketStreamWriter& out, const GncTelemetry& t, double step_s);
// A housekeeping packet of the step expected_tick, with the matching header time.
GncTelemetry read_gnc_housekeeping(const link::Packet& p, Ticks expected_tick, double step_s);

}  // namespace rvd

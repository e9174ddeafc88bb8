#!/usr/bin/python3
"""A flight-software client for `rvdsim serve` that sends one bad command.

Built on the link code of examples/station_keeping_client.py (written from
docs/link.md, standard library only). It echoes the handshake, answers every
step with an idle command (3 wheels, zero torque, valves closed) and, at
tick --at, sends the command given by --torque SLOT=VALUE (VALUE as Python's
float() reads it: nan, inf, -inf, 1e300) and --wheel-count N, then answers
idly again until the simulator ends the run (a bye or the end of the
connection). Exit 0 when the simulator stopped at the bad command, 1 when it
flew on with it, 2 on a link error before the bad command.

    hostile_client.py --connect 127.0.0.1:PORT --at 50 --torque 0=nan
"""

import argparse
import os
import socket
import struct
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "examples"))
import station_keeping_client as sk  # noqa: E402


def run(host, port, at_tick, slot, value, wheel_count, timeout_s):
    sock = socket.create_connection((host, port), timeout=timeout_s)
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    link = sk.Link(sock, timeout_s)
    apid, payload = link.recv_packet()
    if apid != sk.APID_HANDSHAKE:
        raise sk.LinkError("expected the handshake, got APID 0x%03x" % apid)
    step_s = struct.unpack(">d", payload[10:18])[0]
    sock.sendall(link.packet(sk.APID_HANDSHAKE_ANSWER, 0.0, payload))
    sent_bad = False
    last_tick = None
    while True:
        try:
            apid, payload = link.recv_packet()
        except (sk.LinkError, OSError) as e:
            if not sent_bad:
                raise
            print("hostile_client: the simulator closed the link after tick %d (%s)"
                  % (last_tick, e))
            return verdict(at_tick, last_tick)
        if apid == sk.APID_REQUEST:
            tick = struct.unpack(">Q", payload)[0]
            last_tick = tick
            torques, count = [0.0] * 8, 3
            if tick == at_tick:
                torques[slot], count, sent_bad = value, wheel_count, True
            answer = struct.pack(">QB8dH", tick, count, *torques, 0)
            sock.sendall(link.packet(sk.APID_COMMAND_ANSWER, tick * step_s, answer))
        elif apid == sk.APID_BYE:
            final_tick, reason = struct.unpack(">QB", payload)
            sock.close()
            if not sent_bad:
                raise sk.LinkError("the run ended at tick %d before tick %d" % (final_tick, at_tick))
            print("hostile_client: %s bye at tick %d" % ("aborted" if reason else "completed",
                                                         final_tick))
            return verdict(at_tick, final_tick) if reason else 1


def verdict(at_tick, last_tick):
    """0 when the simulator stopped at the bad command (pipelining lets it
    ask for one step more), 1 when it flew on with it."""
    return 0 if last_tick is not None and last_tick <= at_tick + 1 else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--connect", required=True, help="HOST:PORT of rvdsim serve")
    parser.add_argument("--at", type=int, default=50, help="tick of the bad command")
    parser.add_argument("--torque", default="0=nan", metavar="SLOT=VALUE")
    parser.add_argument("--wheel-count", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds")
    args = parser.parse_args()
    host, _, port = args.connect.rpartition(":")
    slot, _, value = args.torque.partition("=")
    try:
        return run(host, int(port), args.at, int(slot), float(value), args.wheel_count,
                   args.timeout)
    except (sk.LinkError, OSError) as e:
        print("hostile_client: error: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

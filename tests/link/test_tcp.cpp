#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <future>
#include <thread>

#include "common/error.h"
#include "link/messages.h"
#include "link/tcp.h"
#include "link_test_util.h"
#include "support/test_support.h"

namespace rvd::link {
namespace {

using Bytes = std::vector<std::uint8_t>;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Generous bounds for the happy paths; the short ones are the timeouts under test.
constexpr Millis kLong{5000};
constexpr Millis kShort{200};

using ::rvd::test::expect_error;

// A port nobody listens on (right after this returns; good enough on loopback).
std::uint16_t free_port() {
  TcpServer s(0);
  return s.port();
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TEST(Tcp, PortZeroReportsTheActualPort) {
  TcpServer s(0);
  EXPECT_NE(s.port(), 0);
  EXPECT_EQ(s.address(), "127.0.0.1:" + std::to_string(s.port()));
  TcpServer other(0);
  EXPECT_NE(other.port(), s.port());
  expect_error([&] { TcpServer again(s.port()); },
               "link tcp: cannot listen on 127.0.0.1:" + std::to_string(s.port()) +
                   " (Address already in use)");
}

TEST(Tcp, BadHost) {
  expect_error([] { TcpServer s(0, "localhost"); },
               "link tcp: 'localhost' is not a numeric IPv4 address");
  expect_error([] { tcp_connect("127.0.0.300", 1, kShort); },
               "link tcp: '127.0.0.300' is not a numeric IPv4 address");
}

// The whole protocol, simulator and flight software in two threads.
TEST(Tcp, LoopbackStepExchange) {
  const double step_s = 0.01;
  const int steps = 50;
  Handshake hs;
  hs.scenario_hash = 99;
  hs.scenario_name = "loopback";
  hs.step_s = step_s;
  hs.seed = 5;
  TcpServer server(0);

  auto simulator = std::async(std::launch::async, [&] {
    TcpConnection c = server.accept(kLong);
    PacketStreamWriter tx(PacketType::kTelemetry);
    PacketStreamReader rx(simulator_reader_config());
    StepWriter step_writer(step_s);
    write_handshake(tx, hs);
    c.send_all(tx.take(), kLong, "handshake");
    check_handshake_match(hs, read_handshake(receive_packet(c, rx, kLong, "handshake answer")));
    std::vector<CommandFrame> answers;
    for (Ticks k = 0; k < steps; ++k) {
      SensorFrame f;
      f.tick = k;
      f.time_s = static_cast<double>(k) * step_s;
      f.ideal.counter = static_cast<std::uint32_t>(k);
      f.ideal.r_CT_H = Vec3(-30000.0 + double(k), 0.0, 3000.0);
      step_writer.write(tx, f);
      c.send_all(tx.take(), kLong, "sensor messages");
      answers.push_back(read_command_answer(
          receive_packet(c, rx, kLong, "command answer for tick " + std::to_string(k)), k, step_s));
    }
    write_bye(tx, Bye{steps, ByeReason::kCompleted}, step_s);
    c.send_all(tx.take(), kLong, "bye");
    c.close_gracefully(kLong);
    return answers;
  });

  auto flight_software = std::async(std::launch::async, [&] {
    TcpConnection c = tcp_connect("127.0.0.1", server.port(), kLong);
    PacketStreamWriter tx(PacketType::kTelecommand);
    PacketStreamReader rx(flight_software_reader_config());
    const Handshake got = read_handshake(receive_packet(c, rx, kLong, "handshake"));
    write_handshake(tx, got);
    c.send_all(tx.take(), kLong, "handshake answer");
    SensorFrameAssembler assembler(got.step_s);
    int frames = 0;
    for (;;) {
      const Packet p = receive_packet(c, rx, kLong, "sensor messages");
      if (p.apid == apid::kBye) {
        EXPECT_EQ(read_bye(p).final_tick, steps);
        break;
      }
      if (auto f = assembler.add(p)) {
        ++frames;
        CommandFrame cmd;
        cmd.tick = f->tick;
        cmd.wheel_count = 3;
        cmd.wheel_torque_Nm = {f->ideal.r_CT_H.x(), 0.0, 0.0};  // echo: proves the data crossed
        cmd.valve_open[static_cast<std::size_t>(f->tick % kThrusterCount)] = true;
        write_command_answer(tx, cmd, got.step_s);
        c.send_all(tx.take(), kLong, "command answer");
      }
    }
    rx.finish();  // nothing left half-read after bye
    c.close_gracefully(kLong);
    return frames;
  });

  ASSERT_EQ(flight_software.wait_for(20s), std::future_status::ready);
  ASSERT_EQ(simulator.wait_for(20s), std::future_status::ready);
  EXPECT_EQ(flight_software.get(), steps);
  const std::vector<CommandFrame> answers = simulator.get();
  ASSERT_EQ(answers.size(), std::size_t{steps});
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(answers[k].wheel_count, 3);
    EXPECT_EQ(answers[k].wheel_torque_Nm[0], -30000.0 + k);
    EXPECT_TRUE(answers[k].valve_open[static_cast<std::size_t>(k % kThrusterCount)]);
  }
}

// The lockstep exchange at the traffic of a run (every kind at its rate,
// test::SensorSuite): each frame the flight software assembles is the
// simulator's to the bit. Prints the time and the bytes per step.
// RVDSIM_LINK_SOAK_STEPS sets the number of steps (default 20000; the
// nominal mission is 2.1 million).
TEST(Tcp, LockstepAtMissionTraffic) {
  Ticks steps = 20000;
  if (const char* env = std::getenv("RVDSIM_LINK_SOAK_STEPS")) steps = std::atoll(env);
  ASSERT_GT(steps, 0);
  const double step_s = test::SensorSuite::kStep_s;
  constexpr std::uint64_t kSeed = 41;
  Handshake hs;
  hs.scenario_name = "soak";
  hs.step_s = step_s;
  TcpServer server(0);

  struct Traffic {
    std::uint64_t bytes = 0;
    Ticks mismatches = 0;
  };
  const auto t0 = Clock::now();
  auto simulator = std::async(std::launch::async, [&] {
    TcpConnection c = server.accept(kLong);
    PacketStreamWriter tx(PacketType::kTelemetry);
    PacketStreamReader rx(simulator_reader_config());
    StepWriter step_writer(step_s);
    test::SensorSuite suite(kSeed);
    write_handshake(tx, hs);
    c.send_all(tx.take(), kLong, "handshake");
    check_handshake_match(hs, read_handshake(receive_packet(c, rx, kLong, "handshake answer")));
    Traffic t;
    for (Ticks k = 0; k < steps; ++k) {
      step_writer.write(tx, suite.frame(k));
      const std::vector<std::uint8_t> bytes = tx.take();
      t.bytes += bytes.size();
      c.send_all(bytes, kLong, "sensor messages");
      const CommandFrame cmd =
          read_command_answer(receive_packet(c, rx, kLong, "command answer"), k, step_s);
      if (cmd.wheel_count != 3 ||
          cmd.valve_open[static_cast<std::size_t>(k % kThrusterCount)] != true) {
        ++t.mismatches;
      }
    }
    write_bye(tx, Bye{steps, ByeReason::kCompleted}, step_s);
    c.send_all(tx.take(), kLong, "bye");
    c.close_gracefully(kLong);
    return t;
  });

  auto flight_software = std::async(std::launch::async, [&] {
    TcpConnection c = tcp_connect("127.0.0.1", server.port(), kLong);
    PacketStreamWriter tx(PacketType::kTelecommand);
    PacketStreamReader rx(flight_software_reader_config());
    const Handshake got = read_handshake(receive_packet(c, rx, kLong, "handshake"));
    write_handshake(tx, got);
    c.send_all(tx.take(), kLong, "handshake answer");
    SensorFrameAssembler assembler(got.step_s);
    test::SensorSuite expected(kSeed);  // the simulator's frames, made again here
    Traffic t;
    Ticks k = 0;
    for (;;) {
      const Packet p = receive_packet(c, rx, kLong, "sensor messages");
      if (p.apid == apid::kBye) break;
      if (auto f = assembler.add(p)) {
        if (!test::same_bits(*f, expected.frame(k))) ++t.mismatches;
        ++k;
        CommandFrame cmd;
        cmd.tick = f->tick;
        cmd.wheel_count = f->wheels.count;
        cmd.wheel_torque_Nm = {0.001, -0.002, 0.003};
        cmd.valve_open[static_cast<std::size_t>(f->tick % kThrusterCount)] = true;
        write_command_answer(tx, cmd, got.step_s);
        const std::vector<std::uint8_t> bytes = tx.take();
        t.bytes += bytes.size();
        c.send_all(bytes, kLong, "command answer");
      }
    }
    EXPECT_EQ(k, steps);
    c.close_gracefully(kLong);
    return t;
  });

  const auto bound = 30s + std::chrono::microseconds(100) * steps;
  ASSERT_EQ(flight_software.wait_for(bound), std::future_status::ready);
  ASSERT_EQ(simulator.wait_for(10s), std::future_status::ready);
  const double wall_s = seconds_since(t0);
  const Traffic fsw = flight_software.get();
  const Traffic sim = simulator.get();
  EXPECT_EQ(fsw.mismatches, 0);
  EXPECT_EQ(sim.mismatches, 0);
  const double n = static_cast<double>(steps);
  std::printf(
      "link lockstep: %lld steps in %.2f s (%.2f us per step); %.1f bytes per step "
      "simulator -> flight software, %.1f back\n",
      static_cast<long long>(steps), wall_s, wall_s / n * 1e6, static_cast<double>(sim.bytes) / n,
      static_cast<double>(fsw.bytes) / n);
}

// More than the socket buffers hold: send_all must loop over partial sends.
TEST(Tcp, LargeTransfer) {
  TcpServer server(0);
  Bytes data(4 << 20);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 131 + 7);
  auto sender = std::async(std::launch::async, [&] {
    TcpConnection c = server.accept(kLong);
    c.send_all(data, kLong, "bulk data");
    c.close_gracefully(kLong);
  });
  TcpConnection c = tcp_connect("127.0.0.1", server.port(), kLong);
  Bytes got;
  std::array<std::uint8_t, 65536> buf;
  while (got.size() < data.size()) {
    const std::size_t n = c.receive_some(buf, kLong, "bulk data");
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
  EXPECT_EQ(got, data);
  c.close();
  ASSERT_EQ(sender.wait_for(10s), std::future_status::ready);
  sender.get();
}

TEST(Tcp, TimeoutWhenThePeerStopsAnswering) {
  TcpServer server(0);
  std::promise<void> done;
  auto silent = std::async(std::launch::async, [&] {
    TcpConnection c = server.accept(kLong);
    done.get_future().wait_for(kLong);  // holds the connection open, says nothing
  });
  TcpConnection c = tcp_connect("127.0.0.1", server.port(), kLong);
  PacketStreamWriter tx(PacketType::kTelemetry);
  tx.append(apid::kCommandRequest, SimTime{}, encode_command_request(CommandRequest{0}));
  c.send_all(tx.take(), kLong, "command request");
  PacketStreamReader rx(simulator_reader_config());
  const auto t0 = Clock::now();
  expect_error([&] { receive_packet(c, rx, kShort, "command answer for tick 0"); },
               "link tcp: timed out after 200 ms waiting for command answer for tick 0 from "
               "127.0.0.1:" +
                   std::to_string(server.port()));
  const double waited = seconds_since(t0);
  EXPECT_GE(waited, 0.19);
  EXPECT_LT(waited, 2.0);
  done.set_value();
  ASSERT_EQ(silent.wait_for(10s), std::future_status::ready);
}

// Half a packet, then silence: the timeout covers the whole packet, not
// each receive.
TEST(Tcp, TimeoutInsideAPacket) {
  TcpServer server(0);
  std::promise<void> done;
  auto partial = std::async(std::launch::async, [&] {
    TcpConnection c = server.accept(kLong);
    PacketStreamWriter tx(PacketType::kTelecommand);
    write_command_answer(tx, CommandFrame{}, 0.01);
    const Bytes b = tx.take();
    c.send_all(std::span(b).first(20), kLong, "half an answer");
    done.get_future().wait_for(kLong);
  });
  TcpConnection c = tcp_connect("127.0.0.1", server.port(), kLong);
  PacketStreamReader rx(simulator_reader_config());
  const auto t0 = Clock::now();
  EXPECT_THROW(receive_packet(c, rx, kShort, "command answer"), RuntimeError);
  EXPECT_LT(seconds_since(t0), 2.0);
  EXPECT_EQ(rx.buffered_bytes(), 20u);
  done.set_value();
  ASSERT_EQ(partial.wait_for(10s), std::future_status::ready);
}

TEST(Tcp, PeerClosesEarly) {
  TcpServer server(0);
  auto closer = std::async(std::launch::async, [&] {
    TcpConnection c = server.accept(kLong);
    c.close();
  });
  TcpConnection c = tcp_connect("127.0.0.1", server.port(), kLong);
  ASSERT_EQ(closer.wait_for(10s), std::future_status::ready);
  closer.get();
  const std::string peer = "127.0.0.1:" + std::to_string(server.port());
  EXPECT_EQ(c.peer(), peer);
  std::array<std::uint8_t, 16> buf;
  expect_error([&] { c.receive_some(buf, kLong, "handshake"); },
               "link tcp: " + peer + " closed the connection while we waited for handshake");
  // Sending to a closed peer fails too (the first send may still be
  // accepted by the kernel; the reset it provokes fails a later one).
  const Bytes data(1000, 0x55);
  std::string message;
  for (int i = 0; i < 100 && message.empty(); ++i) {
    try {
      c.send_all(data, kShort, "command answer");
      std::this_thread::sleep_for(5ms);
    } catch (const RuntimeError& e) {
      message = e.what();
    }
  }
  EXPECT_EQ(
      message.rfind("link tcp: connection to " + peer + " lost while sending command answer (", 0),
      0u)
      << message;
}

TEST(Tcp, AcceptTimesOut) {
  TcpServer server(0);
  const auto t0 = Clock::now();
  expect_error([&] { server.accept(kShort); },
               "link tcp: no client connected to " + server.address() + " within 200 ms");
  EXPECT_GE(seconds_since(t0), 0.19);
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(Tcp, ConnectGivesUpAtTheDeadline) {
  const std::uint16_t port = free_port();
  const auto t0 = Clock::now();
  expect_error([&] { tcp_connect("127.0.0.1", port, kShort); },
               "link tcp: could not connect to 127.0.0.1:" + std::to_string(port) +
                   " within 200 ms (last error: Connection refused)");
  EXPECT_GE(seconds_since(t0), 0.19);
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(Tcp, ConnectRetriesUntilTheServerListens) {
  const std::uint16_t port = free_port();
  auto client = std::async(std::launch::async, [&] {
    TcpConnection c = tcp_connect("127.0.0.1", port, kLong);
    Bytes hello = {1, 2, 3};
    c.send_all(hello, kLong, "hello");
    c.close_gracefully(kLong);
  });
  std::this_thread::sleep_for(150ms);  // the client is refused a few times meanwhile
  TcpServer server(port);
  TcpConnection c = server.accept(kLong);
  std::array<std::uint8_t, 8> buf;
  std::size_t got = 0;
  while (got < 3) got += c.receive_some(std::span(buf).subspan(got), kLong, "hello");
  EXPECT_EQ(buf[0], 1);
  EXPECT_EQ(buf[2], 3);
  expect_error([&] { c.receive_some(buf, kLong, "more"); },
               "link tcp: " + c.peer() + " closed the connection while we waited for more");
  c.close();  // ends the client's graceful close at once
  ASSERT_EQ(client.wait_for(10s), std::future_status::ready);
  client.get();
}

TEST(Tcp, ClosedAndMovedConnections) {
  TcpConnection none;
  EXPECT_FALSE(none.is_open());
  std::array<std::uint8_t, 4> buf;
  expect_error([&] { none.receive_some(buf, kShort, "bye"); },
               "link tcp: cannot wait for bye: not connected");
  expect_error([&] { none.send_all(buf, kShort, "bye"); },
               "link tcp: cannot send bye: not connected");
  none.close_gracefully(kShort);  // harmless

  TcpServer server(0);
  auto peer = std::async(std::launch::async, [&] { return server.accept(kLong); });
  TcpConnection a = tcp_connect("127.0.0.1", server.port(), kLong);
  TcpConnection b = std::move(a);
  EXPECT_FALSE(a.is_open());
  EXPECT_TRUE(b.is_open());
  ASSERT_EQ(peer.wait_for(10s), std::future_status::ready);
  TcpConnection other = peer.get();
  const Bytes x = {42};
  b.send_all(x, kLong, "x");
  EXPECT_EQ(other.receive_some(buf, kLong, "x"), 1u);
  EXPECT_EQ(buf[0], 42);
  TcpServer moved = std::move(server);
  expect_error([&] { server.accept(kShort); }, "link tcp: accept on a closed server");
}

}  // namespace
}  // namespace rvd::link

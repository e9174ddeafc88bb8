// Speed of the simulator / flight-software link over loopback TCP: the
// lockstep exchange alone (exchanges per second, with the traffic of a
// nominal step), and the whole nominal mission with the flight software in
// a second thread over a real socket (rvdsim run --link tcp).
#include <benchmark/benchmark.h>

#include <future>
#include <string>

#include "gnc/housekeeping.h"
#include "link/messages.h"
#include "link/tcp.h"
#include "mission/link_run.h"
#include "mission/run.h"
#include "mission/scenario.h"

namespace {

using rvd::link::Millis;
const std::string kNominal = std::string(RVDSIM_SOURCE_DIR) + "/config/nominal.yaml";
constexpr Millis kWait{10000};

// A typical step: ideal navigation, 3 wheels and the IMU change, the rest
// does not (docs/link.md, traffic).
rvd::SensorFrame step_frame(rvd::Ticks k, double step_s) {
  rvd::SensorFrame f;
  f.tick = k;
  f.time_s = static_cast<double>(k) * step_s;
  f.ideal.status = rvd::SensorStatus::kAcq;
  f.ideal.counter = static_cast<std::uint32_t>(k + 1);
  f.ideal.r_CT_H = rvd::Vec3(-30000.0 + 0.01 * static_cast<double>(k), 0.0, 3000.0);
  f.wheels.count = 3;
  f.wheels.speed_rad_s[0] = 1e-3 * static_cast<double>(k);
  f.imu.status = rvd::SensorStatus::kAcq;
  f.imu.counter = static_cast<std::uint32_t>(k + 1);
  return f;
}

// Exchanges per second: the simulator sends a step and takes the answer
// (housekeeping + command answer, as rvdgnc sends them); with range(0) = 1
// it sends step k+1 before taking the answer of step k, as the pipelined
// run loop does.
void BM_LoopbackExchange(benchmark::State& state) {
  const bool pipelined = state.range(0) != 0;
  const double step_s = 0.01;
  rvd::link::TcpServer server(0);
  auto flight_software = std::async(std::launch::async, [&] {
    rvd::link::TcpConnection c = rvd::link::tcp_connect("127.0.0.1", server.port(), kWait);
    rvd::link::PacketStreamWriter tx(rvd::link::PacketType::kTelecommand);
    rvd::link::PacketStreamReader rx(rvd::link::flight_software_reader_config());
    rvd::link::SensorFrameAssembler assembler(step_s);
    for (;;) {
      const rvd::link::Packet p = rvd::link::receive_packet(c, rx, kWait, "step");
      if (p.apid == rvd::link::apid::kBye) break;
      if (auto f = assembler.add(p)) {
        rvd::GncTelemetry g;
        g.tick = f->tick;
        g.r_est_H = f->ideal.r_CT_H;
        rvd::write_gnc_housekeeping(tx, g, step_s);
        rvd::CommandFrame cmd;
        cmd.tick = f->tick;
        cmd.wheel_count = 3;
        rvd::link::write_command_answer(tx, cmd, step_s);
        c.send_all(tx.pending(), kWait, "answer");
        tx.clear();
      }
    }
    c.close_gracefully(kWait);
  });
  rvd::link::TcpConnection c = server.accept(kWait);
  rvd::link::PacketStreamWriter tx(rvd::link::PacketType::kTelemetry);
  rvd::link::PacketStreamReader rx(rvd::link::simulator_reader_config());
  rvd::link::StepWriter writer(step_s);
  rvd::Ticks k = 0;
  auto send_step = [&](rvd::Ticks tick) {
    writer.write(tx, step_frame(tick, step_s));
    c.send_all(tx.pending(), kWait, "step");
    tx.clear();
  };
  auto take_answer = [&](rvd::Ticks tick) {
    rvd::read_gnc_housekeeping(rvd::link::receive_packet(c, rx, kWait, "housekeeping"), tick,
                               step_s);
    return rvd::link::read_command_answer(rvd::link::receive_packet(c, rx, kWait, "answer"), tick,
                                          step_s);
  };
  if (pipelined) send_step(k);
  for (auto _ : state) {
    if (pipelined) {
      send_step(k + 1);
    } else {
      send_step(k);
    }
    benchmark::DoNotOptimize(take_answer(k));
    ++k;
  }
  if (pipelined) take_answer(k);
  rvd::link::write_bye(tx, rvd::link::Bye{k, rvd::link::ByeReason::kCompleted}, step_s);
  c.send_all(tx.take(), kWait, "bye");
  c.close_gracefully(kWait);
  flight_software.get();
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(pipelined ? "one step ahead" : "lockstep");
}
BENCHMARK(BM_LoopbackExchange)->Arg(0)->Arg(1)->UseRealTime();

// The whole nominal mission (2.12 million steps) with the flight software
// over loopback TCP in a second thread; range(0) = 1 pipelined, 0 lockstep
// (only the pipelined one is registered: tools/time_tcp_mission.sh times
// both, and the two processes).
void BM_NominalMissionTcp(benchmark::State& state) {
  const rvd::Scenario s = rvd::load_scenario(kNominal, {});
  rvd::RunOptions options;
  options.pipeline = state.range(0) != 0;
  double steps = 0.0;
  for (auto _ : state) {
    const rvd::RunResult r = rvd::run_mission_loopback(s, options, rvd::LinkOptions{});
    steps = static_cast<double>(r.steps);
    benchmark::DoNotOptimize(r.propellant_kg);
  }
  state.counters["steps_per_s"] = benchmark::Counter(
      steps * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(options.pipeline ? "pipelined" : "lockstep");
}
BENCHMARK(BM_NominalMissionTcp)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

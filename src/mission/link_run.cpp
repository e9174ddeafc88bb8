#include "mission/link_run.h"

#include <exception>
#include <string>
#include <thread>

#include "common/error.h"

namespace rvd {

RunResult serve_mission(const Scenario& s, const RunOptions& options, link::TcpServer& server,
                        const LinkOptions& link) {
  link::TcpConnection connection = server.accept(link.connect_timeout);
  // One client per run: a second one is refused at once instead of waiting
  // in the listen queue until its own timeout.
  server.close();
  RemoteGnc gnc(std::move(connection), link_identity(s), link, command_limits(s));
  return run_mission(s, options, gnc);
}

RunResult run_mission_loopback(const Scenario& s, const RunOptions& options,
                               const LinkOptions& link) {
  std::exception_ptr sim_error, fsw_error;
  RunResult result;
  {
    link::TcpServer server(0);
    GncClientOptions client;
    client.host = "127.0.0.1";
    client.port = server.port();
    client.output_dir = options.output_dir;
    client.link = link;
    std::thread flight_software([&] {
      try {
        run_flight_software_client(s, client);
      } catch (...) {
        fsw_error = std::current_exception();
      }
    });
    try {
      result = serve_mission(s, options, server, link);
    } catch (...) {
      sim_error = std::current_exception();
    }
    // The connection is closed by now. If the simulator failed before it
    // accepted, closing the server resets a client still waiting in the
    // listen queue, so the join below never waits for a client's timeout.
    server.close();
    flight_software.join();
  }
  auto message = [](const std::exception_ptr& e) -> std::string {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      return x.what();
    } catch (...) {
      return "unknown error";
    }
  };
  if (sim_error && fsw_error) {
    bool fsw_caused_it = false;
    try {
      std::rethrow_exception(fsw_error);
    } catch (const SimulatorAborted&) {
      // The simulator failed first and told the flight software.
    } catch (...) {
      // The simulator only saw the link end: the flight software's error says why.
      fsw_caused_it = message(sim_error).rfind("link tcp:", 0) == 0;
    }
    if (fsw_caused_it) throw RuntimeError("flight software: " + message(fsw_error));
    std::rethrow_exception(sim_error);
  }
  if (sim_error) std::rethrow_exception(sim_error);
  if (fsw_error) throw RuntimeError("flight software: " + message(fsw_error));
  return result;
}

}  // namespace rvd

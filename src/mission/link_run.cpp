#include "mission/link_run.h"

#include <exception>
#include <string>
#include <thread>

#include "common/error.h"

namespace rvd {

RunResult serve_mission(const Scenario& s, const RunOptions& options, link::TcpServer& server,
                        const LinkOptions& link) {
  RemoteGnc gnc(server.accept(link.connect_timeout), link_identity(s), link);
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
    // The server is still open here; a client that never got through would
    // be reset when it closes, but serve_mission has accepted and closed the
    // connection by now (or failed to accept, when the client failed first).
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

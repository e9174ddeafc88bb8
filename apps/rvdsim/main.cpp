// rvdsim: command-line front end. `rvdsim run SCENARIO` runs one mission in
// one process and writes the run folder.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common/error.h"
#include "mission/run.h"
#include "mission/scenario.h"

namespace {

void print_summary(const rvd::RunResult& r, const std::string& dir) {
  std::printf("rvdsim run: %s\n", r.docked ? "DOCKED" : "NOT DOCKED");
  std::printf("  end reason        %s at t = %.1f s\n", r.end_reason.c_str(), r.sim_time_s);
  std::printf("  propellant        %.3f kg   delta-V %.4f m/s\n", r.propellant_kg, r.delta_v_mps);
  if (r.contact.happened) {
    const auto& c = r.contact.at;
    std::printf("  contact           closing %.4f m/s, lateral %.4f m/s, offset %.4f m,\n",
                c.closing_speed_mps, c.lateral_speed_mps, c.lateral_m);
    std::printf("                    attitude %.3f deg, rate %.4f deg/s\n",
                c.angular_misalignment_deg, c.angular_rate_deg_s);
  }
  std::printf("  %-22s %10s %10s %12s %14s\n", "phase", "start_s", "end_s", "delta_v_mps",
              "propellant_kg");
  for (const auto& p : r.phases) {
    std::printf("  %-22s %10.1f %10.1f %12.4f %14.3f\n", p.name.c_str(), p.start_s, p.end_s,
                p.delta_v_mps, p.propellant_kg);
  }
  std::printf("  wall time         %.2f s for %lld steps\n", r.wall_time_s,
              static_cast<long long>(r.steps));
  if (!dir.empty()) std::printf("  run folder        %s (summary.json)\n", dir.c_str());
}

// The plotting tool lives in tools/ of the source tree; RVDSIM_TOOLS_DIR in
// the environment overrides where to look.
int make_plots(const std::string& dir) {
  const char* env = std::getenv("RVDSIM_TOOLS_DIR");
  const std::string tools = env ? env : RVDSIM_DEFAULT_TOOLS_DIR;
  for (const char* name : {"plot_run.py", "plot_sensors.py", "plot_nav.py"}) {
    const std::string script = tools + "/" + name;
    if (!std::filesystem::exists(script)) {
      std::fprintf(stderr, "rvdsim: plot tool not found at %s (set RVDSIM_TOOLS_DIR)\n",
                   script.c_str());
      return 3;
    }
    const std::string command = "/usr/bin/python3 '" + script + "' '" + dir + "'";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "rvdsim: plotting failed (%s); the run folder is complete otherwise\n",
                   command.c_str());
      return 3;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rvdsim: rendezvous and docking simulator and flight software"};
  app.require_subcommand(1);

  std::string scenario_file;
  std::string output_dir;
  std::vector<std::string> overrides;
  bool no_plot = false;
  CLI::App* run = app.add_subcommand("run", "run one mission in one process");
  run->add_option("scenario", scenario_file, "scenario YAML file")->required();
  run->add_option("-o,--output", output_dir, "run folder (default out/<scenario name>)");
  run->add_option("--set", overrides, "override a scenario key: path.to.key=value")
      ->take_all()
      ->allow_extra_args(false);
  run->add_flag("--no-plot", no_plot, "do not make the plots");

  CLI11_PARSE(app, argc, argv);

  try {
    if (run->parsed()) {
      const rvd::Scenario scenario = rvd::load_scenario(scenario_file, overrides);
      if (output_dir.empty()) {
        output_dir = "out/" + std::filesystem::path(scenario_file).stem().string();
      }
      const rvd::RunResult result = rvd::run_mission(scenario, {output_dir});
      int rc = no_plot ? 0 : make_plots(output_dir);
      print_summary(result, output_dir);
      return rc;
    }
  } catch (const rvd::ConfigError& e) {
    std::fprintf(stderr, "rvdsim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rvdsim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

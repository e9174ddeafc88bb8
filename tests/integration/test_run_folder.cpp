// The run folder as a transaction (mission/run_folder.h, mission/run.h):
// prepared before a run, refused when it holds anything else, and whole
// with a summary that says why when a run stops on a signal.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "common/interrupt.h"
#include "mission/gnc_endpoint.h"
#include "mission/run.h"
#include "mission/run_folder.h"
#include "mission/scenario.h"
#include "support/test_support.h"

namespace rvd {
namespace {

namespace fs = std::filesystem;

const std::string kNominal = std::string(RVDSIM_SOURCE_DIR) + "/config/nominal.yaml";

fs::path fresh_dir() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path dir = fs::temp_directory_path() / ("rvdsim_run_folder_" + test);
  fs::remove_all(dir);
  return dir;
}

using test::slurp;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "old\n";
}

using test::expect_complete_csv;

TEST(RunFolder, TheOutputsAreKnownByName) {
  for (const char* name : {"truth.csv", "sensors.csv", "gnc.csv", "nav.csv", "events.log",
                           "summary.json", "scenario.yaml", "timing.json", "report.html",
                           "mission.png", "summary.json.tmp.1234", "truth.csv.tmp.7"}) {
    EXPECT_TRUE(is_run_output(name)) << name;
  }
  for (const char* name : {"notes.txt", "truth.csv.bak", "summary.json.tmp.", "summary.json.tmp.x",
                           ".png", "compare.md", "run.py"}) {
    EXPECT_FALSE(is_run_output(name)) << name;
  }
  EXPECT_TRUE(is_compare_output("compare.json"));
  EXPECT_TRUE(is_compare_output("compare_trajectory.png"));
  EXPECT_FALSE(is_compare_output("truth.csv"));
}

TEST(RunFolder, PreparingCreatesOrClearsAnEarlierRun) {
  const fs::path dir = fresh_dir();
  prepare_run_folder(dir / "new" / "run");
  EXPECT_TRUE(fs::is_directory(dir / "new" / "run"));
  for (const char* name : {"truth.csv", "nav.csv", "mission.png", "summary.json",
                           "summary.json.tmp.99", "timing.json"}) {
    touch(dir / "old" / name);
  }
  prepare_run_folder(dir / "old");
  EXPECT_TRUE(fs::is_directory(dir / "old"));
  EXPECT_TRUE(fs::is_empty(dir / "old"));
  fs::remove_all(dir);
}

TEST(RunFolder, AFolderWithAnythingElseIsRefusedAndLeftAlone) {
  const fs::path dir = fresh_dir();
  touch(dir / "truth.csv");
  touch(dir / "notes.txt");
  try {
    prepare_run_folder(dir);
    FAIL() << "not refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'notes.txt' is not an rvdsim output"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "truth.csv"));  // nothing removed
  fs::remove(dir / "notes.txt");
  fs::create_directories(dir / "runs");
  EXPECT_THROW(prepare_run_folder(dir), ConfigError);  // a subfolder (a campaign's, say)
  EXPECT_TRUE(fs::exists(dir / "truth.csv"));
  fs::remove_all(dir / "runs");
  EXPECT_THROW(prepare_run_folder(dir / "truth.csv"), ConfigError);  // not a folder
  fs::remove_all(dir);
}

TEST(RunFolder, ACompareFolderClearsItsLawFolders) {
  const fs::path dir = fresh_dir();
  touch(dir / "compare.md");
  touch(dir / "compare_force.png");
  touch(dir / "lqr" / "truth.csv");
  touch(dir / "zemzev" / "nav.csv");
  prepare_compare_folder(dir);
  EXPECT_TRUE(fs::is_empty(dir));
  // A law folder holding something else, or another subfolder: refused.
  touch(dir / "lqr" / "notes.txt");
  EXPECT_THROW(prepare_compare_folder(dir), ConfigError);
  EXPECT_TRUE(fs::exists(dir / "lqr" / "notes.txt"));
  fs::remove_all(dir / "lqr");
  touch(dir / "mine" / "truth.csv");
  EXPECT_THROW(prepare_compare_folder(dir), ConfigError);
  fs::remove_all(dir);
}

TEST(RunFolder, AReusedFolderHoldsOnlyTheNewRun) {
  // A filter-navigation run writes nav.csv; an ideal-navigation run into the
  // same folder does not, and must not leave the old one beside its files.
  const fs::path dir = fresh_dir();
  run_mission(load_scenario(kNominal, {"sim.duration_s=3"}), {dir.string()});
  ASSERT_TRUE(fs::exists(dir / "nav.csv"));
  touch(dir / "mission.png");
  run_mission(load_scenario(kNominal, {"sim.duration_s=3", "gnc.navigation=ideal"}),
              {dir.string()});
  EXPECT_FALSE(fs::exists(dir / "nav.csv"));
  EXPECT_FALSE(fs::exists(dir / "mission.png"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

// The in-process flight software, with a signal recorded when the frame of
// a given tick is handed over (as if SIGTERM came in the middle of that step).
class SignalAtTick final : public GncEndpoint {
 public:
  SignalAtTick(const Scenario& s, const std::string& dir, Ticks tick)
      : inner_(s, dir), tick_(tick) {}
  void request(const SensorFrame& frame) override {
    if (frame.tick == tick_) request_interrupt(SIGTERM);
    inner_.request(frame);
  }
  GncAnswer answer() override { return inner_.answer(); }
  void finish(Ticks t) override { inner_.finish(t); }
  void abort(Ticks t) noexcept override {
    aborted_ = true;
    inner_.abort(t);
  }
  bool aborted_ = false;

 private:
  InProcessGnc inner_;
  Ticks tick_;
};

TEST(RunFolder, ASignalEndsTheRunWithAWholeFolderAndASummary) {
  const fs::path dir = fresh_dir();
  const Scenario s = load_scenario(kNominal, {"sim.duration_s=20", "sim.log_rate_hz=10"});
  prepare_run_folder(dir);
  SignalAtTick gnc(s, dir.string(), 300);
  try {
    run_mission(s, {dir.string()}, gnc);
    clear_interrupt();
    FAIL() << "not interrupted";
  } catch (const Interrupted& e) {
    clear_interrupt();
    EXPECT_EQ(e.exit_code(), 143);
    // Seen at the start of the next step.
    EXPECT_STREQ(e.what(), "interrupted by SIGTERM at t = 3.01 s");
  }
  EXPECT_TRUE(gnc.aborted_);
  for (const char* f : {"truth.csv", "sensors.csv", "gnc.csv", "nav.csv"}) {
    expect_complete_csv(dir / f);
  }
  const std::string events = slurp(dir / "events.log");
  EXPECT_NE(events.find("        3.01 end: interrupted (interrupted by SIGTERM at t = 3.01 s)\n"),
            std::string::npos)
      << events;
  const std::string text = slurp(dir / "summary.json");
  // "error" right after "end_reason".
  EXPECT_NE(text.find("\"end_reason\": \"interrupted\",\n  \"error\": \"interrupted by SIGTERM at "
                      "t = 3.01 s\",\n"),
            std::string::npos)
      << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["docked"], false);
  EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 3.01);
  EXPECT_EQ(j["steps"], 301);
  EXPECT_EQ(slurp(dir / "scenario.yaml"), s.resolved_yaml + "\n");
  // The truth log up to the stop: the 10 Hz row of t = 3.0 s is the last.
  const std::string truth = slurp(dir / "truth.csv");
  const std::string last_row = truth.substr(truth.rfind('\n', truth.size() - 2) + 1);
  EXPECT_EQ(last_row.substr(0, last_row.find(',')), "3");
  fs::remove_all(dir);
}

TEST(RunFolder, ACompletedRunHasNoErrorKey) {
  const fs::path dir = fresh_dir();
  run_mission(load_scenario(kNominal, {"sim.duration_s=2"}), {dir.string()});
  const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(j["end_reason"], "timeout");
  EXPECT_FALSE(j.contains("error"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rvd

// libFuzzer target for the scenario loader: the text goes through
// ConfigDocument::parse (the bounds, the one-document check, the tree checks,
// the overrides) and then every scenario reader, as `rvdsim run` would read
// a file. Comment lines "#set key=value" in the input are applied as --set
// overrides (they are comments to YAML, so the document itself is unchanged),
// which lets the fuzzer reach the override code with the same input.
//
// A ConfigError is the expected answer to a bad input; it must be one line
// and short. Anything else escaping (another exception, a crash, a sanitizer
// report, a hang past -timeout, memory past -rss_limit_mb) is a finding.
// A RuntimeError from a reader is a finding too: it is a configuration
// problem reported as a runtime one (exit 1 instead of 2, without the key).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/error.h"
#include "mission/scenario.h"

namespace {

// At most a few overrides per input: each one rebuilds the key path.
constexpr std::size_t kMaxOverrides = 4;

std::vector<std::string> overrides_in(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size() && out.size() < kMaxOverrides) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (text.compare(start, 5, "#set ") == 0)
      out.push_back(text.substr(start + 5, end - start - 5));
    start = end + 1;
  }
  return out;
}

[[noreturn]] void finding(const char* what, const std::string& message) {
  std::fprintf(stderr, "scenario_fuzzer: %s: %.2000s\n", what, message.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rvd::ConfigDocument doc =
        rvd::ConfigDocument::parse(text, "fuzz.yaml", overrides_in(text));
    const rvd::Scenario scenario = rvd::read_scenario(doc);
    // The dump is what the run folder's scenario.yaml holds and what the
    // link's handshake hashes: it must read back.
    (void)rvd::ConfigDocument::parse(scenario.resolved_yaml, "dump.yaml");
  } catch (const rvd::ConfigError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos) finding("message is not one line", message);
    if (message.size() > 1000) finding("message longer than 1000 characters", message);
  } catch (const rvd::RuntimeError& e) {
    finding("a reader threw RuntimeError (exit 1) for a configuration", e.what());
  }
  return 0;
}

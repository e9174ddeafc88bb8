// The one validating layer between scenario YAML and the models.
//
// Every value is read through a ConfigNode, which knows its key path and its
// place in the file, so every problem is reported as
//   config/nominal.yaml:42:7: sensors.lidar.range_max_m must be > 0 (got -3)
// Keys that no reader asked for are reported by ConfigDocument::check_unused()
// as unknown. Command-line overrides (--set a.b.c=value) are applied to the
// tree before reading and are validated the same way; problems in them are
// located as "--set a.b.c=value".
//
// The text is bounded before anything else looks at it (docs/scenario.md,
// "Limits"): its size, its nodes and scalar text once aliases are expanded,
// its nesting, one document only, no recursive aliases, no merge keys, and
// the length of override key paths. Anchors and aliases are allowed; an
// override of a key reached through an alias changes that key alone.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/types.h"

namespace rvd {

// Allowed interval of a number. Inclusive unless flagged otherwise.
//
// Every number read through a ConfigNode must be finite whatever its range:
// an infinity (".inf", "-.inf") is refused like a value outside the bounds,
// so Range::positive() means "finite and > 0" (NaN and numbers beyond a
// double, such as 1e999, are not numbers at all). A few model parameters give
// +infinity a meaning of its own (no saturation, a random constant); only
// their ranges allow it, with or_infinity().
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  bool infinity_allowed = false;  // +inf accepted besides [min, max]

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  // (lo, hi]: a quantity that must be above lo (usually 0) and at most hi.
  static Range above(double lo, double hi) { return {lo, hi, true, false}; }
  // The same interval, and +inf too.
  Range or_infinity() const {
    Range r = *this;
    r.infinity_allowed = true;
    return r;
  }
};

// What a scenario (or campaign) document may hold. The shipped configs need
// at most 9.7 KB, 473 nodes, 3.5 KB of scalar text and 6 levels of nesting:
// the bounds below are 50 to 150 times that, the depth 5 times. The text
// size is what keeps the worst input quick: yaml-cpp holds every token of
// an unclosed flow collection (512 KiB of '[' take 0.4 s and 140 MB to
// refuse; 1 MiB twice that). docs/scenario.md, "Limits".
namespace config_limits {
inline constexpr std::size_t kDocumentBytes = 512 * 1024;  // the file or --set text
inline constexpr std::size_t kNodes = 50000;               // after alias expansion
inline constexpr std::size_t kScalarBytes = 512 * 1024;    // after alias expansion
inline constexpr std::size_t kDepth = 32;                  // nested mappings and lists
inline constexpr std::size_t kKeyPathChars = 256;          // --set key path
inline constexpr std::size_t kKeyPathSteps = 32;           // --set key path levels
}  // namespace config_limits

// Key paths: "sim.step_s", "plan.legs[2].duration_s" (or "plan.legs.2..."),
// the syntax of --set overrides and of a campaign's dispersion paths, parsed
// here only.
//
// One step: a key name, or a list index written "[2]" (a bracketed step
// must index a list; a bare step of digits indexes a list too, or names a
// key of a mapping).
struct KeyPathStep {
  std::string text;
  bool bracketed = false;
};
// The steps of a key path; nullopt when it is not one (an empty step as in
// "a..b" or ".a", a trailing dot, "[]", "[x]", anything after "]" but "."
// or "[").
std::optional<std::vector<KeyPathStep>> parse_key_path(const std::string& path);
// The node at a key path of a tree; an undefined node when the path is not
// valid or leads nowhere.
YAML::Node find_key_path(const YAML::Node& root, const std::string& path);

// Shortest text that reads back as the same double ("0" for -0, "inf",
// "nan"); whole numbers of magnitude below fixed_below without an exponent,
// so bounds like 100000 stay readable.
std::string shortest_number_text(double v, double fixed_below = 1e16);

class ConfigDocument;

class ConfigNode {
 public:
  // Key path of this node ("" for the root, "sim", "plan.legs[2]").
  const std::string& path() const { return path_; }
  // "file:line:column" of this node, or "--set key=value" if it came from an override.
  std::string where() const;
  // Throws ConfigError "where(key): path.key problem".
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  [[noreturn]] void fail_here(const std::string& problem) const;

  bool has(const std::string& key) const;
  // True when key is present and holds a list.
  bool is_list(const std::string& key) const;

  // Nested mappings.
  ConfigNode child(const std::string& key) const;
  std::optional<ConfigNode> optional_child(const std::string& key) const;
  // A sequence of mappings (or scalars) under key.
  std::vector<ConfigNode> items(const std::string& key) const;

  // Scalars. The overloads with a default make the key optional.
  double number(const std::string& key, Range range = Range::any()) const;
  double number(const std::string& key, double fallback, Range range) const;
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max) const;
  // A non-negative integer up to max, the whole unsigned 64-bit range by
  // default (seeds): 0 .. 18446744073709551615.
  std::uint64_t unsigned_integer(
      const std::string& key, std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const;
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  // One of the allowed words.
  std::string choice(const std::string& key, std::initializer_list<const char*> allowed) const;
  std::string choice(const std::string& key, const std::vector<const char*>& allowed) const;
  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed) const;

  // Fixed-size numeric lists: [x, y, z]; matrices as lists of rows.
  Vec3 vec3(const std::string& key, Range each = Range::any()) const;
  Vec3 vec3(const std::string& key, const Vec3& fallback, Range each) const;
  Mat3 mat3(const std::string& key, Range each = Range::any()) const;
  std::vector<double> numbers(const std::string& key, std::size_t count,
                              Range each = Range::any()) const;

  // This node's own value when it is a scalar item of a sequence.
  double as_number(Range range = Range::any()) const;
  // This node's own value when it is a string item of a sequence.
  std::string as_text() const;
  // This node's own value when it is a list of 3 numbers inside a sequence.
  Vec3 as_vec3(Range each = Range::any()) const;

 private:
  friend class ConfigDocument;
  ConfigNode(const ConfigDocument* doc, YAML::Node node, std::string path);
  YAML::Node require(const std::string& key) const;
  std::string key_path(const std::string& key) const;
  std::string where_of(const YAML::Node& node, const std::string& full_path) const;
  double to_number(const YAML::Node& node, const std::string& full_path) const;

  const ConfigDocument* doc_;
  YAML::Node node_;
  std::string path_;
};

class ConfigDocument {
 public:
  // Loads a YAML file and applies "a.b.c=value" overrides in order.
  // Throws ConfigError for unreadable files, YAML syntax errors (with the
  // file's line and column) and malformed overrides.
  static ConfigDocument load(const std::string& file,
                             const std::vector<std::string>& overrides = {});
  // Same, from text (the name is used in messages).
  static ConfigDocument parse(const std::string& text, const std::string& name,
                              const std::vector<std::string>& overrides = {});

  ConfigNode root() const;
  const std::string& file() const { return file_; }

  // Throws ConfigError naming the first key present in the tree that no
  // reader asked for: "file:line:col: sim.stpe_s is not a known key".
  void check_unused() const;

  // The whole tree (after overrides) as YAML text, for the run folder.
  std::string dump() const;

 private:
  friend class ConfigNode;
  ConfigDocument() = default;
  void apply_override(const std::string& assignment);
  void mark_used(const std::string& path) const;
  void check_unused_in(const YAML::Node& node, const std::string& path) const;

  std::string file_;
  YAML::Node tree_;
  std::map<std::string, std::string> override_origin_;  // key path -> "--set k=v"
  // An override rebuilds the mappings and lists on its path (so a key reached
  // through an alias changes alone); the copies have no position of their
  // own, so the original's is kept here by key path.
  std::map<std::string, YAML::Mark> copied_mark_;
  std::shared_ptr<std::set<std::string>> used_ = std::make_shared<std::set<std::string>>();
};

}  // namespace rvd

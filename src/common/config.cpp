#include "common/config.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string_view>
#include <utility>

namespace rvd {
namespace {

// A key and its value inside a mapping, found without going through the
// non-const operator[] (which would insert a null entry for a missing key).
struct Entry {
  YAML::Node key;
  YAML::Node value;
};

std::string key_text(const YAML::Node& key) {
  if (key.IsScalar()) return key.Scalar();
  if (key.IsNull()) return "~";
  return "<complex key>";
}

std::optional<Entry> find_entry(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return Entry{it->first, it->second};
  }
  return std::nullopt;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string item_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// "a.b[2].c" -> "a.b[2]" -> "a.b" -> "a" -> "".
std::string parent_path(const std::string& path) {
  const auto pos = path.find_last_of(".[");
  return pos == std::string::npos ? std::string() : path.substr(0, pos);
}

bool is_below(const std::string& path, const std::string& ancestor) {
  if (path.size() <= ancestor.size() || path.compare(0, ancestor.size(), ancestor) != 0) {
    return false;
  }
  const char next = path[ancestor.size()];
  return next == '.' || next == '[';
}

std::string mark_text(const std::string& file, const YAML::Mark& mark) {
  // Nodes built in code (not parsed) have no position; the file name alone
  // is still better than a bogus "0:0".
  if (mark.is_null() || mark.line < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

[[noreturn]] void throw_at(const std::string& where, const std::string& path,
                           const std::string& problem) {
  std::string message = where + ": ";
  if (!path.empty()) message += path + " ";
  throw ConfigError(message + problem);
}

// Shortest text that reads back as the same double; integral values are
// written without an exponent so bounds like 100000 stay readable.
std::string format_number(double v) {
  if (v == 0.0) return "0";  // also folds -0
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::to_chars_result res;
  if (v == std::floor(v) && std::fabs(v) < 1e16) {
    res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  } else {
    res = std::to_chars(buf, buf + sizeof buf, v);
  }
  return std::string(buf, res.ptr);
}

// What a value looked like, for "(got ...)". Kept to one short line so the
// whole message stays a single line even for block scalars.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  std::string out;
  for (char c : node.Scalar()) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      out += c;
    }
  }
  constexpr std::size_t kMaxShown = 60;
  if (out.size() > kMaxShown) out = out.substr(0, kMaxShown) + "...";
  return "'" + out + "'";
}

std::string_view strip_sign(std::string_view s, bool& negative) {
  negative = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  return s;
}

// YAML 1.2 core-schema integers: decimal, 0x hex, 0o octal, optional sign.
// nullopt when the text is not an integer or does not fit in 64 bits.
std::optional<std::int64_t> parse_integer(std::string_view text) {
  bool negative = false;
  std::string_view s = strip_sign(text, negative);
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  } else if (s.size() > 2 && s[0] == '0' && (s[1] == 'o' || s[1] == 'O')) {
    base = 8;
    s.remove_prefix(2);
  }
  if (s.empty()) return std::nullopt;
  // Parse the magnitude unsigned so INT64_MIN is reachable.
  std::uint64_t magnitude = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), magnitude, base);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  constexpr std::uint64_t kMaxPositive = std::numeric_limits<std::int64_t>::max();
  if (negative) {
    if (magnitude > kMaxPositive + 1) return std::nullopt;
    return magnitude == kMaxPositive + 1 ? std::numeric_limits<std::int64_t>::min()
                                         : -static_cast<std::int64_t>(magnitude);
  }
  if (magnitude > kMaxPositive) return std::nullopt;
  return static_cast<std::int64_t>(magnitude);
}

// YAML 1.2 core-schema floats plus the integer forms above. NaN is refused on
// purpose: no parameter of a simulation is meaningfully "not a number", and
// NaN would slip through every range check.
std::optional<double> parse_double(std::string_view text) {
  if (const auto i = parse_integer(text)) return static_cast<double>(*i);
  bool negative = false;
  const std::string_view s = strip_sign(text, negative);
  if (s == ".inf" || s == ".Inf" || s == ".INF") {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  // from_chars also takes "inf", "nan" and "infinity"; YAML spells those
  // differently, so insist on a digit or a point up front.
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '.')) {
    return std::nullopt;
  }
  double value = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), value);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size() || std::isnan(value)) {
    return std::nullopt;
  }
  return negative ? -value : value;
}

std::optional<double> number_of(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  return parse_double(node.Scalar());
}

// Why a value is not a number, for "key must be ...". Decimal text beyond
// a double (1e999, 1e-400) is a number the simulator cannot hold: say so
// rather than "not a number".
std::string not_a_number(const YAML::Node& node) {
  if (node.IsScalar()) {
    bool negative = false;
    const std::string_view s = strip_sign(node.Scalar(), negative);
    double value = 0.0;
    if (!s.empty() && (std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '.')) {
      const auto res = std::from_chars(s.data(), s.data() + s.size(), value);
      if (res.ec == std::errc::result_out_of_range && res.ptr == s.data() + s.size()) {
        // Which end: the text's own exponent decides (strtod would say too).
        const double coarse = std::strtod(std::string(s).c_str(), nullptr);
        if (coarse == 0.0) {
          return "must be a number a double can hold (got " + describe(node) +
                 ", below the smallest double 4.9e-324: write 0 if zero is meant)";
        }
        return "must be a finite number (got " + describe(node) +
               ", beyond the largest double 1.8e308)";
      }
    }
  }
  return "must be a number (got " + describe(node) + ")";
}

// "> 0", ">= 0", "in [a, b]", "<= b", ... or "" for an unbounded range.
std::string range_text(const Range& r) {
  const bool has_min = std::isfinite(r.min);
  const bool has_max = std::isfinite(r.max);
  if (has_min && has_max) {
    return std::string("in ") + (r.min_exclusive ? "(" : "[") + format_number(r.min) + ", " +
           format_number(r.max) + (r.max_exclusive ? ")" : "]");
  }
  if (has_min) return (r.min_exclusive ? "> " : ">= ") + format_number(r.min);
  if (has_max) return (r.max_exclusive ? "< " : "<= ") + format_number(r.max);
  return "";
}

// The problem with v under r, or nullopt when v is fine. Infinities are
// refused whatever the bounds (unless the range allows +inf): no parameter
// of a run keeps its arithmetic finite with an infinite value, and an
// infinite duration or mass fails much later with an unrelated message.
std::optional<std::string> range_problem(double v, const Range& r) {
  const double inf = std::numeric_limits<double>::infinity();
  if (r.infinity_allowed && v == inf) return std::nullopt;
  const bool finite = std::isfinite(v);
  const bool low_ok = r.min_exclusive ? v > r.min : v >= r.min;
  const bool high_ok = r.max_exclusive ? v < r.max : v <= r.max;
  if (finite && low_ok && high_ok) return std::nullopt;
  std::string bound = range_text(r);
  if (bound.empty()) {
    bound = "finite";
  } else if (!std::isfinite(r.min) || !std::isfinite(r.max)) {
    // "> 0" alone would read as if inf were fine.
    if (!finite) bound = "finite and " + bound;
  }
  if (r.infinity_allowed) bound += " or .inf";
  return "must be " + bound + " (got " + format_number(v) + ")";
}

// The allowed integers. A range open on one side (up to the int64 limit)
// is said by the bound the value broke: a seed of 1e20 "must be <=
// 9223372036854775807", not "must be >= 0".
std::string int_range_text(std::int64_t min, std::int64_t max, bool too_high) {
  constexpr auto kLo = std::numeric_limits<std::int64_t>::min();
  constexpr auto kHi = std::numeric_limits<std::int64_t>::max();
  if (min == kLo && max == kHi) return "a 64-bit integer";
  if (min == kLo || max == kHi) {
    return too_high ? "<= " + std::to_string(max) : ">= " + std::to_string(min);
  }
  return "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

// Non-negative integer text (decimal, 0x, 0o; "+" allowed, "-0" is 0) of
// the full unsigned 64-bit range; nullopt otherwise.
std::optional<std::uint64_t> parse_unsigned(std::string_view text) {
  bool negative = false;
  std::string_view s = strip_sign(text, negative);
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  } else if (s.size() > 2 && s[0] == '0' && (s[1] == 'o' || s[1] == 'O')) {
    base = 8;
    s.remove_prefix(2);
  }
  if (s.empty()) return std::nullopt;
  std::uint64_t value = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), value, base);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  if (negative && value != 0) return std::nullopt;
  return value;
}

std::string list_of(std::size_t count) {
  return "must be a list of " + std::to_string(count) + (count == 1 ? " number" : " numbers");
}

// yaml-cpp keeps every occurrence of a repeated key and lookups return the
// first, so "step_s: 0.1 ... step_s: 0.2" would silently read 0.1. Refuse it.
// `where` locates a key; `lines` says whether marks are lines of the file
// (an override's value has its own, meaningless, line numbers).
void check_duplicates(const YAML::Node& node, const std::string& path,
                      const std::function<std::string(const YAML::Node&)>& where, bool lines) {
  if (node.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = key_text(it->first);
      const std::string p = join(path, key);
      const auto [prev, inserted] = seen.emplace(key, it->first.Mark());
      if (!inserted) {
        std::string first = "earlier";
        if (lines && !prev->second.is_null())
          first = "at line " + std::to_string(prev->second.line + 1);
        throw_at(where(it->first), p, "is given twice (first " + first + ")");
      }
      check_duplicates(it->second, p, where, lines);
    }
  } else if (node.IsSequence()) {
    std::size_t i = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++i) {
      check_duplicates(*it, item_path(path, i), where, lines);
    }
  }
}

// One step of an override key path: "legs" or "2" from "legs.2", or an
// explicit "[2]" (bracketed steps must index a list).
struct PathStep {
  std::string text;
  bool bracketed = false;
};

std::optional<std::vector<PathStep>> split_key_path(const std::string& key) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  const std::size_t n = key.size();
  while (i < n) {
    if (key[i] == '[') {
      const auto close = key.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::nullopt;
      const std::string index = key.substr(i + 1, close - i - 1);
      for (char c : index) {
        if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
      }
      steps.push_back({index, true});
      i = close + 1;
    } else {
      const auto end = key.find_first_of(".[", i);
      const std::size_t stop = end == std::string::npos ? n : end;
      if (stop == i) return std::nullopt;  // empty name: "a..b", ".a"
      steps.push_back({key.substr(i, stop - i), false});
      i = stop;
    }
    if (i < n && key[i] == '.') {
      ++i;
      if (i == n) return std::nullopt;  // trailing dot
    } else if (i < n && key[i] != '[') {
      return std::nullopt;  // junk after "]"
    }
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::optional<std::size_t> index_of(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::size_t value = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), value);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// Writes the tree keeping quoted scalars quoted: yaml-cpp's own Dump drops
// the quotes, so "007" or "yes" would come back as a different type.
void emit(YAML::Emitter& out, const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      if (node.Style() == YAML::EmitterStyle::Flow) out << YAML::Flow;
      out << YAML::BeginMap;
      for (auto it = node.begin(); it != node.end(); ++it) {
        out << YAML::Key;
        emit(out, it->first);
        out << YAML::Value;
        emit(out, it->second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      if (node.Style() == YAML::EmitterStyle::Flow) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (auto it = node.begin(); it != node.end(); ++it) emit(out, *it);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (node.Tag() == "!") out << YAML::DoubleQuoted;
      out << node.Scalar();
      break;
    default:
      out << YAML::Null;
      break;
  }
}

}  // namespace

// ---------------------------------------------------------------- ConfigNode

ConfigNode::ConfigNode(const ConfigDocument* doc, YAML::Node node, std::string path)
    : doc_(doc), node_(std::move(node)), path_(std::move(path)) {}

std::string ConfigNode::where() const {
  return where_of(node_, path_);
}

std::string ConfigNode::where_of(const YAML::Node& node, const std::string& full_path) const {
  // A value set by --set (or anything inside one) has no meaningful place in
  // the file; the nearest override at or above the path is where it came from.
  for (std::string p = full_path;; p = parent_path(p)) {
    const auto it = doc_->override_origin_.find(p);
    if (it != doc_->override_origin_.end()) return it->second;
    if (p.empty()) break;
  }
  return mark_text(doc_->file_, node.Mark());
}

void ConfigNode::fail(const std::string& key, const std::string& problem) const {
  const std::string full = key_path(key);
  if (const auto entry = find_entry(node_, key)) {
    // An empty value ("key:") is positioned by yaml-cpp at the next token,
    // often on the following line; the key itself is the better place.
    const YAML::Node& at = entry->value.IsNull() ? entry->key : entry->value;
    throw_at(where_of(at, full), full, problem);
  }
  throw_at(where(), full, problem);
}

void ConfigNode::fail_here(const std::string& problem) const {
  throw_at(where(), path_, problem);
}

bool ConfigNode::has(const std::string& key) const {
  return find_entry(node_, key).has_value();
}

bool ConfigNode::is_list(const std::string& key) const {
  const auto entry = find_entry(node_, key);
  return entry && entry->value.IsSequence();
}

std::string ConfigNode::key_path(const std::string& key) const {
  return join(path_, key);
}

YAML::Node ConfigNode::require(const std::string& key) const {
  if (!node_.IsMap()) fail_here("must be a mapping");
  const auto entry = find_entry(node_, key);
  if (!entry) throw_at(where(), key_path(key), "is required");
  doc_->mark_used(key_path(key));
  return entry->value;
}

double ConfigNode::to_number(const YAML::Node& node, const std::string& full_path) const {
  const auto value = number_of(node);
  if (!value) throw_at(where_of(node, full_path), full_path, not_a_number(node));
  return *value;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  const YAML::Node value = require(key);
  if (!value.IsMap()) fail(key, "must be a mapping");
  return ConfigNode(doc_, value, key_path(key));
}

std::optional<ConfigNode> ConfigNode::optional_child(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<ConfigNode> ConfigNode::items(const std::string& key) const {
  const YAML::Node value = require(key);
  if (!value.IsSequence()) fail(key, "must be a list");
  const std::string base = key_path(key);
  std::vector<ConfigNode> out;
  out.reserve(value.size());
  std::size_t i = 0;
  for (auto it = value.begin(); it != value.end(); ++it, ++i) {
    const std::string p = item_path(base, i);
    doc_->mark_used(p);
    out.push_back(ConfigNode(doc_, *it, p));
  }
  return out;
}

double ConfigNode::number(const std::string& key, Range range) const {
  const YAML::Node value = require(key);
  const auto v = number_of(value);
  if (!v) fail(key, not_a_number(value));
  if (const auto problem = range_problem(*v, range)) fail(key, *problem);
  return *v;
}

double ConfigNode::number(const std::string& key, double fallback, Range range) const {
  return has(key) ? number(key, range) : fallback;
}

std::int64_t ConfigNode::integer(const std::string& key, std::int64_t min, std::int64_t max) const {
  const YAML::Node value = require(key);
  std::int64_t result = 0;
  if (const auto i = value.IsScalar() ? parse_integer(value.Scalar()) : std::nullopt) {
    result = *i;
  } else {
    // Not integer text: maybe a number that happens to be whole ("1e3",
    // "2.0"), maybe a fraction, maybe something else entirely.
    const auto d = number_of(value);
    if (!d) fail(key, "must be an integer (got " + describe(value) + ")");
    if (!std::isfinite(*d) || *d != std::floor(*d)) {
      fail(key, "must be an integer (got " + format_number(*d) + ")");
    }
    // 2^63 is exactly representable; anything at or beyond it cannot be an
    // int64 (and -2^63 itself is INT64_MIN, which is fine).
    constexpr double kTwo63 = 9223372036854775808.0;
    if (*d >= kTwo63 || *d < -kTwo63) {
      fail(key, "must be " + int_range_text(min, max, *d > 0) + " (got " + format_number(*d) + ")");
    }
    result = static_cast<std::int64_t>(*d);
  }
  if (result < min || result > max) {
    fail(key, "must be " + int_range_text(min, max, result > max) + " (got " +
                  std::to_string(result) + ")");
  }
  return result;
}

std::int64_t ConfigNode::integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                                 std::int64_t max) const {
  return has(key) ? integer(key, min, max) : fallback;
}

std::uint64_t ConfigNode::unsigned_integer(const std::string& key, std::uint64_t max) const {
  const YAML::Node value = require(key);
  const std::string range = "in [0, " + std::to_string(max) + "]";
  std::uint64_t result = 0;
  if (const auto u = value.IsScalar() ? parse_unsigned(value.Scalar()) : std::nullopt) {
    result = *u;
  } else {
    const auto d = number_of(value);
    if (!d) fail(key, "must be an integer (got " + describe(value) + ")");
    if (!std::isfinite(*d) || *d != std::floor(*d)) {
      fail(key, "must be an integer (got " + format_number(*d) + ")");
    }
    // 2^64 is exactly representable; whole doubles below it convert exactly.
    constexpr double kTwo64 = 18446744073709551616.0;
    if (*d < 0.0 || *d >= kTwo64)
      fail(key, "must be " + range + " (got " + format_number(*d) + ")");
    result = static_cast<std::uint64_t>(*d);
  }
  if (result > max) fail(key, "must be " + range + " (got " + std::to_string(result) + ")");
  return result;
}

bool ConfigNode::boolean(const std::string& key) const {
  const YAML::Node value = require(key);
  // Only the YAML 1.2 spellings: yaml-cpp would also take yes/no/on/off/y/n,
  // which are too easy to write by accident ("n" as a name, "no" as Norway).
  if (value.IsScalar()) {
    const std::string& s = value.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(key, "must be true or false (got " + describe(value) + ")");
}

bool ConfigNode::boolean(const std::string& key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string ConfigNode::text(const std::string& key) const {
  const YAML::Node value = require(key);
  if (!value.IsScalar()) fail(key, "must be a string (got " + describe(value) + ")");
  return value.Scalar();
}

std::string ConfigNode::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string ConfigNode::choice(const std::string& key,
                               std::initializer_list<const char*> allowed) const {
  const YAML::Node value = require(key);
  if (value.IsScalar()) {
    for (const char* word : allowed) {
      if (value.Scalar() == word) return value.Scalar();
    }
  }
  std::string words;
  for (const char* word : allowed) {
    if (!words.empty()) words += ", ";
    words += word;
  }
  fail(key, "must be one of: " + words + " (got " + describe(value) + ")");
}

std::string ConfigNode::choice(const std::string& key, const std::string& fallback,
                               std::initializer_list<const char*> allowed) const {
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> ConfigNode::numbers(const std::string& key, std::size_t count,
                                        Range each) const {
  const YAML::Node value = require(key);
  if (!value.IsSequence() || value.size() != count) fail(key, list_of(count));
  const std::string base = key_path(key);
  std::vector<double> out;
  out.reserve(count);
  std::size_t i = 0;
  for (auto it = value.begin(); it != value.end(); ++it, ++i) {
    const std::string p = item_path(base, i);
    const double v = to_number(*it, p);
    if (const auto problem = range_problem(v, each)) throw_at(where_of(*it, p), p, *problem);
    out.push_back(v);
  }
  return out;
}

Vec3 ConfigNode::vec3(const std::string& key, Range each) const {
  const auto v = numbers(key, 3, each);
  return Vec3(v[0], v[1], v[2]);
}

Vec3 ConfigNode::vec3(const std::string& key, const Vec3& fallback, Range each) const {
  return has(key) ? vec3(key, each) : fallback;
}

Mat3 ConfigNode::mat3(const std::string& key, Range each) const {
  const YAML::Node value = require(key);
  if (!value.IsSequence() || value.size() != 3) fail(key, "must be a list of 3 rows of 3 numbers");
  const std::string base = key_path(key);
  Mat3 m;
  std::size_t row = 0;
  for (auto r = value.begin(); r != value.end(); ++r, ++row) {
    const std::string row_path = item_path(base, row);
    if (!r->IsSequence() || r->size() != 3) throw_at(where_of(*r, row_path), row_path, list_of(3));
    std::size_t col = 0;
    for (auto c = r->begin(); c != r->end(); ++c, ++col) {
      const std::string p = item_path(row_path, col);
      const double v = to_number(*c, p);
      if (const auto problem = range_problem(v, each)) throw_at(where_of(*c, p), p, *problem);
      m(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)) = v;
    }
  }
  return m;
}

Vec3 ConfigNode::as_vec3(Range each) const {
  doc_->mark_used(path_);
  if (!node_.IsSequence() || node_.size() != 3) fail_here(list_of(3));
  Vec3 v;
  std::size_t i = 0;
  for (auto c = node_.begin(); c != node_.end(); ++c, ++i) {
    const std::string p = item_path(path_, i);
    v[static_cast<Eigen::Index>(i)] = to_number(*c, p);
    if (const auto problem = range_problem(v[static_cast<Eigen::Index>(i)], each)) {
      throw_at(where_of(*c, p), p, *problem);
    }
  }
  return v;
}

std::string ConfigNode::as_text() const {
  doc_->mark_used(path_);
  if (!node_.IsScalar()) fail_here("must be a string (got " + describe(node_) + ")");
  return node_.Scalar();
}

double ConfigNode::as_number(Range range) const {
  doc_->mark_used(path_);
  const double v = to_number(node_, path_);
  if (const auto problem = range_problem(v, range)) fail_here(*problem);
  return v;
}

// ------------------------------------------------------------ ConfigDocument

ConfigDocument ConfigDocument::load(const std::string& file,
                                    const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ConfigError(file + ": cannot read file (it is a directory)");
  }
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    std::string why = err != 0 ? std::string(" (") + std::strerror(err) + ")" : std::string();
    throw ConfigError(file + ": cannot read file" + why);
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(file + ": cannot read file");
  return parse(text.str(), file, overrides);
}

ConfigDocument ConfigDocument::parse(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides) {
  ConfigDocument doc;
  doc.file_ = name;
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_text(name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) {
    // A second document would be silently ignored by a plain Load.
    throw ConfigError(mark_text(name, docs[1].Mark()) + ": only one YAML document is allowed");
  }
  if (docs.empty() || !docs[0].IsMap()) {
    const YAML::Mark mark = docs.empty() ? YAML::Mark::null_mark() : docs[0].Mark();
    throw ConfigError(mark_text(name, mark) + ": the top level must be a mapping");
  }
  doc.tree_.reset(docs[0]);
  check_duplicates(
      doc.tree_, "", [&](const YAML::Node& key) { return mark_text(name, key.Mark()); }, true);
  for (const auto& o : overrides) doc.apply_override(o);
  return doc;
}

ConfigNode ConfigDocument::root() const {
  return ConfigNode(this, tree_, "");
}

void ConfigDocument::mark_used(const std::string& path) const {
  used_->insert(path);
}

void ConfigDocument::apply_override(const std::string& assignment) {
  const std::string origin = "--set " + assignment;
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? "" : trim(assignment.substr(0, eq));
  if (key.empty()) throw ConfigError(origin + ": override must look like key.path=value");
  const auto steps = split_key_path(key);
  if (!steps) throw ConfigError(origin + ": '" + key + "' is not a valid key path");

  YAML::Node value;
  try {
    value.reset(YAML::Load(assignment.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error: " + e.msg);
  }
  // Walk down with reset(): assigning one Node handle to another would
  // overwrite the node it points at instead of moving the handle.
  YAML::Node cur;
  cur.reset(tree_);
  std::string path;
  std::vector<std::string> created;
  for (std::size_t i = 0; i < steps->size(); ++i) {
    const PathStep& step = (*steps)[i];
    const bool last = i + 1 == steps->size();
    if (cur.IsSequence()) {
      const auto index = index_of(step.text);
      if (!index) throw_at(origin, path, "is a list; '" + step.text + "' is not an index");
      if (*index >= cur.size()) {
        throw_at(origin, path,
                 "has " + std::to_string(cur.size()) + " items, no index " + step.text);
      }
      path = item_path(path, *index);
      // Const lookup: never grows the list.
      YAML::Node item = static_cast<const YAML::Node&>(cur)[*index];
      if (last) {
        item = value;  // rebinds the list element to the new value
      } else {
        cur.reset(item);
      }
    } else {
      if (step.bracketed) throw_at(origin, path, "is not a list");
      path = join(path, step.text);
      if (last) {
        cur[step.text] = value;
      } else {
        const auto entry = find_entry(cur, step.text);
        if (!entry || entry->value.IsNull()) {
          // Make the missing level; check_unused reports it if nobody reads it.
          cur[step.text] = YAML::Node(YAML::NodeType::Map);
          created.push_back(path);
        }
        YAML::Node next = find_entry(cur, step.text)->value;
        cur.reset(next);
      }
    }
    if (!last && !cur.IsMap() && !cur.IsSequence()) {
      throw_at(origin, path, "is not a mapping or a list, cannot set " + key);
    }
  }

  // This override now owns the path and everything under it; earlier origins
  // below it are stale.
  for (auto it = override_origin_.begin(); it != override_origin_.end();) {
    if (it->first == path || is_below(it->first, path)) {
      it = override_origin_.erase(it);
    } else {
      ++it;
    }
  }
  override_origin_[path] = origin;
  for (const auto& p : created) override_origin_[p] = origin;
  check_duplicates(
      value, path, [&](const YAML::Node&) { return origin; }, false);
}

void ConfigDocument::check_unused() const {
  check_unused_in(tree_, "");
}

void ConfigDocument::check_unused_in(const YAML::Node& node, const std::string& path) const {
  if (node.IsMap()) {
    const ConfigNode locator = root();
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string p = join(path, key_text(it->first));
      if (used_->count(p) == 0) throw_at(locator.where_of(it->first, p), p, "is not a known key");
      check_unused_in(it->second, p);
    }
  } else if (node.IsSequence()) {
    std::size_t i = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++i) {
      check_unused_in(*it, item_path(path, i));
    }
  }
}

std::string ConfigDocument::dump() const {
  YAML::Emitter out;
  emit(out, tree_);
  if (!out.good()) return YAML::Dump(tree_) + "\n";
  return std::string(out.c_str()) + "\n";
}

}  // namespace rvd

#include "common/config.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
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

// Control characters written as escapes and overlong text cut in the middle,
// so a message stays one short line whatever the input's keys hold.
std::string printable(const std::string& text, std::size_t max_chars) {
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += '?';
    } else {
      out += c;
    }
  }
  if (out.size() > max_chars) {
    const std::size_t head = max_chars * 2 / 3;
    const std::size_t tail = max_chars - head;
    out = out.substr(0, head) + "..." + out.substr(out.size() - tail);
  }
  return out;
}

[[noreturn]] void throw_at(const std::string& where, const std::string& path,
                           const std::string& problem) {
  std::string message = printable(where, 200) + ": ";
  if (!path.empty()) message += printable(path, 200) + " ";
  throw ConfigError(message + printable(problem, 400));
}

std::string format_number(double v) {
  return shortest_number_text(v);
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
      // yaml-cpp 0.7 reads "<<: *base" as a key named "<<"; say so rather
      // than report an unknown key.
      if (key == "<<" && it->first.Tag() == "?") {
        throw_at(where(it->first), p,
                 "is a merge key, which rvdsim does not support: write the keys out "
                 "(an alias can give a whole mapping: key: *name)");
      }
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

// ------------------------------------------------------ the first pass
//
// Before yaml-cpp builds a tree, its parser is run over the text once with
// this handler, which sees every node as an event and stops at the first
// bound passed. Aliases are counted, not followed: an anchor's expanded size
// (nodes, scalar bytes, height) is known when its node closes, and an alias
// adds that size. So the pass is linear in the text and a 300-byte "billion
// laughs" stops at the node budget, and an alias inside its own anchor
// (`a: &x [*x]`, which would make the tree a cycle) is seen as an alias to a
// node still open.

// Places a mark: "file:line:col" for a file, the --set text for an override.
using Locate = std::function<std::string(const YAML::Mark&)>;

class BoundedScan final : public YAML::EventHandler {
 public:
  explicit BoundedScan(Locate locate) : locate_(std::move(locate)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnAnchor(const YAML::Mark&, const std::string& name) override { pending_name_ = name; }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 0); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, value.size());
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (anchor >= anchors_.size()) fail(mark, "is an alias to an unknown anchor");
    const Anchor& a = anchors_[anchor];
    if (a.open) {
      fail(mark, "*" + a.name +
                     " is an alias inside the node it names (a recursive alias): give the "
                     "value itself");
    }
    add(mark, a.nodes, a.scalar_bytes, a.height);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Anchor {
    std::string name;
    bool open = false;
    std::size_t nodes = 0;
    std::size_t scalar_bytes = 0;
    std::size_t height = 0;  // 0 a scalar, 1 a flat list or mapping, ...
  };
  struct Open {
    YAML::anchor_t anchor;
    std::size_t nodes_before;
    std::size_t scalar_bytes_before;
    std::size_t child_height;  // the tallest child so far
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& problem) const {
    throw_at(locate_(mark), "", problem);
  }

  void define(YAML::anchor_t anchor) {
    if (anchor == YAML::NullAnchor) return;
    if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
    anchors_[anchor] = Anchor{pending_name_, true, 0, 0, 0};
  }

  // A node of `nodes` nodes, `bytes` of scalar text and `height` levels of
  // nesting below it, placed inside the open containers.
  void add(const YAML::Mark& mark, std::size_t nodes, std::size_t bytes, std::size_t height) {
    nodes_ += nodes;
    scalar_bytes_ += bytes;
    if (nodes_ > config_limits::kNodes) {
      fail(mark, "the document holds more than " + std::to_string(config_limits::kNodes) +
                     " values once its aliases are expanded (a scenario holds about 500)");
    }
    if (scalar_bytes_ > config_limits::kScalarBytes) {
      fail(mark, "the document holds more than " + std::to_string(config_limits::kScalarBytes) +
                     " bytes of text once its aliases are expanded");
    }
    if (stack_.size() + height > config_limits::kDepth) too_deep(mark);
    if (!stack_.empty()) stack_.back().child_height = std::max(stack_.back().child_height, height);
  }

  [[noreturn]] void too_deep(const YAML::Mark& mark) const {
    fail(mark, "the document nests mappings and lists more than " +
                   std::to_string(config_limits::kDepth) + " levels deep (a scenario needs 6)");
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, std::size_t bytes) {
    add(mark, 1, bytes, 0);
    if (anchor == YAML::NullAnchor) return;
    if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
    anchors_[anchor] = Anchor{pending_name_, false, 1, bytes, 0};
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    define(anchor);
    const std::size_t nodes_before = nodes_;
    add(mark, 1, 0, 1);
    // Stopping here also keeps yaml-cpp's recursive descent shallow.
    if (stack_.size() >= config_limits::kDepth) too_deep(mark);
    stack_.push_back(Open{anchor, nodes_before, scalar_bytes_, 0});
  }

  void close() {
    const Open done = stack_.back();
    stack_.pop_back();
    const std::size_t height = done.child_height + 1;
    if (!stack_.empty()) stack_.back().child_height = std::max(stack_.back().child_height, height);
    if (done.anchor != YAML::NullAnchor) {
      Anchor& a = anchors_[done.anchor];
      a.open = false;
      a.nodes = nodes_ - done.nodes_before;
      a.scalar_bytes = scalar_bytes_ - done.scalar_bytes_before;
      a.height = height;
    }
  }

  Locate locate_;
  std::string pending_name_;
  std::vector<Anchor> anchors_;  // by yaml-cpp's anchor number (from 1)
  std::vector<Open> stack_;
  std::size_t nodes_ = 0;
  std::size_t scalar_bytes_ = 0;
};

// Stops a parse at the first node of a second document, to say where it is.
struct FoundSecondDocument {
  YAML::Mark start;  // the document's first token ("---" when there is one)
  YAML::Mark node;   // its first node
};

class SecondDocumentProbe final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { start_ = mark; }
  void OnDocumentEnd() override { found(start_); }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { found(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { found(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    found(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    found(mark);
  }
  void OnSequenceEnd() override { found(start_); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    found(mark);
  }
  void OnMapEnd() override { found(start_); }

 private:
  [[noreturn]] void found(const YAML::Mark& mark) const { throw FoundSecondDocument{start_, mark}; }
  YAML::Mark start_ = YAML::Mark::null_mark();
};

// Checks the bounds of a YAML text before it is loaded: its size, one
// document only, no recursive alias, the node and text budget after alias
// expansion and the nesting depth. Throws ConfigError located by `locate`
// (or prefixed by `what` when there is no place).
void check_bounded(const std::string& text, const std::string& what, const Locate& locate) {
  if (text.size() > config_limits::kDocumentBytes) {
    throw ConfigError(what + ": is larger than " + std::to_string(config_limits::kDocumentBytes) +
                      " bytes (512 KiB), the limit for a scenario or campaign");
  }
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    BoundedScan scan(locate);
    if (!parser.HandleNextDocument(scan)) return;  // no document at all
    // yaml-cpp's LoadAll would loop here for ever on a token the document
    // parser does not consume (a lone ','): only one more document is
    // started, and it is stopped at its first event.
    if (!parser) return;
    try {
      SecondDocumentProbe probe;
      parser.HandleNextDocument(probe);
    } catch (const FoundSecondDocument& second) {
      const auto at = static_cast<std::size_t>(second.start.pos);
      const char c = second.start.pos >= 0 && at < text.size() ? text[at] : '\0';
      if (c == ',' || c == ']' || c == '}') {
        throw ConfigError(locate(second.start) + ": YAML syntax error: unexpected '" +
                          std::string(1, c) + "' outside a flow list or mapping");
      }
      throw ConfigError(locate(second.node) + ": only one YAML document is allowed");
    } catch (const YAML::Exception& e) {
      throw ConfigError(locate(e.mark) + ": only one YAML document is allowed");
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(locate(e.mark) + ": YAML syntax error: " + printable(e.msg, 200));
  }
}

// Nodes, scalar bytes and depth of a loaded tree (aliases counted at every
// place they appear), stopping past the bounds. For the tree after an
// override: each piece was bounded, their sum is checked here.
struct TreeSize {
  std::size_t nodes = 0;
  std::size_t scalar_bytes = 0;
  bool too_deep = false;
  bool over = false;  // past a bound: the counts are partial
};

void measure(const YAML::Node& node, std::size_t depth, TreeSize& size) {
  if (size.over) return;
  ++size.nodes;
  if (node.IsScalar()) size.scalar_bytes += node.Scalar().size();
  if (size.nodes > config_limits::kNodes || size.scalar_bytes > config_limits::kScalarBytes) {
    size.over = true;
    return;
  }
  if (!node.IsMap() && !node.IsSequence()) return;
  if (depth + 1 > config_limits::kDepth) {
    size.too_deep = size.over = true;
    return;
  }
  for (auto it = node.begin(); it != node.end() && !size.over; ++it) {
    if (node.IsMap()) {
      measure(it->first, depth + 1, size);
      measure(it->second, depth + 1, size);
    } else {
      measure(*it, depth + 1, size);
    }
  }
}

// An empty mapping or list with the style and tag of `like`.
YAML::Node empty_like(const YAML::Node& like) {
  YAML::Node copy(like.IsMap() ? YAML::NodeType::Map : YAML::NodeType::Sequence);
  copy.SetStyle(like.Style());
  copy.SetTag(like.Tag());
  return copy;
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
  YAML::Mark mark = node.Mark();
  if (mark.is_null()) {
    const auto copied = doc_->copied_mark_.find(full_path);
    if (copied != doc_->copied_mark_.end()) mark = copied->second;
  }
  return mark_text(doc_->file_, mark);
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
  return choice(key, std::vector<const char*>(allowed));
}

std::string ConfigNode::choice(const std::string& key,
                               const std::vector<const char*>& allowed) const {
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
  // Read at most one byte past the limit: a huge file (or /dev/zero) is
  // refused without being read whole.
  std::string text;
  char buffer[1 << 16];
  while (text.size() <= config_limits::kDocumentBytes && in.read(buffer, sizeof buffer).gcount()) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ConfigError(file + ": cannot read file");
  return parse(text, file, overrides);
}

ConfigDocument ConfigDocument::parse(const std::string& text, const std::string& name,
                                     const std::vector<std::string>& overrides) {
  ConfigDocument doc;
  doc.file_ = name;
  // Bounds first: yaml-cpp's tree and the walks below follow aliases.
  check_bounded(text, name, [&](const YAML::Mark& mark) { return mark_text(name, mark); });
  YAML::Node root;
  try {
    // One document, as check_bounded made sure (not LoadAll: it never
    // returns on some inputs).
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(mark_text(name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) {
    throw ConfigError(mark_text(name, root.Mark()) + ": the top level must be a mapping");
  }
  doc.tree_.reset(root);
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

namespace {

// "--set key=value" for messages: one line, and short even when the
// override is not (a 60 000-level key path is 120 KB).
std::string override_origin(const std::string& assignment) {
  return "--set " + printable(assignment, 160);
}

// Applies one override by rebuilding the mappings and lists on its key path
// (copy on write) instead of assigning through yaml-cpp's shared nodes: a
// key reached through an alias is a node shared with the anchor and every
// other alias, and assigning to it would change all of them. The copies
// keep the originals' style, tag, order and children, so the dumped tree is
// unchanged but for the one value.
class OverrideWriter {
 public:
  OverrideWriter(const std::string& origin, const std::string& key,
                 const std::vector<KeyPathStep>& steps, const YAML::Node& value)
      : origin_(origin), key_(key), steps_(steps), value_(value) {}

  // The new root (a mapping).
  YAML::Node apply(const YAML::Node& root) {
    copied_.emplace_back("", root.Mark());
    return rebuilt(root, 0, "");
  }

  const std::string& path() const { return path_; }  // of the value set
  const std::vector<std::string>& created() const { return created_; }
  const std::vector<std::pair<std::string, YAML::Mark>>& copied() const { return copied_; }

 private:
  // A copy of `container` (a mapping or list at `path`) with step i of the
  // key path and everything below it replaced.
  YAML::Node rebuilt(const YAML::Node& container, std::size_t i, const std::string& path) {
    const KeyPathStep& step = steps_[i];
    YAML::Node copy = empty_like(container);
    if (container.IsSequence()) {
      const auto index = index_of(step.text);
      if (!index) throw_at(origin_, path, "is a list; '" + step.text + "' is not an index");
      if (*index >= container.size()) {
        throw_at(origin_, path,
                 "has " + std::to_string(container.size()) + " items, no index " + step.text);
      }
      const std::string item = item_path(path, *index);
      std::size_t k = 0;
      for (auto it = container.begin(); it != container.end(); ++it, ++k) {
        if (k == *index) {
          copy.push_back(below(*it, i, item, false));
        } else {
          copy.push_back(*it);
        }
      }
      return copy;
    }
    if (step.bracketed) throw_at(origin_, path, "is not a list");
    const std::string child = join(path, step.text);
    bool found = false;
    for (auto it = container.begin(); it != container.end(); ++it) {
      if (!found && it->first.IsScalar() && it->first.Scalar() == step.text) {
        found = true;
        copy.force_insert(it->first, below(it->second, i, child, true));
      } else {
        copy.force_insert(it->first, it->second);
      }
    }
    if (!found) copy.force_insert(step.text, below(YAML::Node(), i, child, true));
    return copy;
  }

  // What goes at step i (path `path`) in place of `current`.
  YAML::Node below(const YAML::Node& current, std::size_t i, const std::string& path,
                   bool in_mapping) {
    if (i + 1 == steps_.size()) {
      path_ = path;
      return value_;
    }
    if (in_mapping && (!current.IsDefined() || current.IsNull())) {
      // Make the missing level; check_unused reports it if nobody reads it.
      created_.push_back(path);
      return rebuilt(YAML::Node(YAML::NodeType::Map), i + 1, path);
    }
    if (!current.IsMap() && !current.IsSequence()) {
      throw_at(origin_, path, "is not a mapping or a list, cannot set " + key_);
    }
    copied_.emplace_back(path, current.Mark());
    return rebuilt(current, i + 1, path);
  }

  const std::string& origin_;
  const std::string& key_;
  const std::vector<KeyPathStep>& steps_;
  const YAML::Node& value_;
  std::string path_;
  std::vector<std::string> created_;
  std::vector<std::pair<std::string, YAML::Mark>> copied_;
};

}  // namespace

void ConfigDocument::apply_override(const std::string& assignment) {
  const std::string origin = override_origin(assignment);
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? "" : trim(assignment.substr(0, eq));
  if (key.empty()) throw ConfigError(origin + ": override must look like key.path=value");
  // Bounded before it is split: a path's steps become nested mappings.
  if (key.size() > config_limits::kKeyPathChars) {
    throw ConfigError(origin + ": the key path is " + std::to_string(key.size()) +
                      " characters long; at most " + std::to_string(config_limits::kKeyPathChars));
  }
  const auto steps = parse_key_path(key);
  if (!steps) throw ConfigError(origin + ": '" + printable(key, 80) + "' is not a valid key path");
  if (steps->size() > config_limits::kKeyPathSteps) {
    throw ConfigError(origin + ": the key path has " + std::to_string(steps->size()) +
                      " levels; at most " + std::to_string(config_limits::kKeyPathSteps));
  }

  const std::string value_text = assignment.substr(eq + 1);
  check_bounded(value_text, origin, [&](const YAML::Mark&) { return origin; });
  YAML::Node value;
  try {
    value.reset(YAML::Load(value_text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error: " + e.msg);
  }

  OverrideWriter writer(origin, key, *steps, value);
  YAML::Node root = writer.apply(tree_);
  const std::string& path = writer.path();
  check_duplicates(
      value, path, [&](const YAML::Node&) { return origin; }, false);
  TreeSize size;
  measure(root, 0, size);
  if (size.too_deep) {
    throw ConfigError(origin + ": the scenario would nest mappings and lists more than " +
                      std::to_string(config_limits::kDepth) + " levels deep");
  }
  if (size.over) {
    throw ConfigError(origin + ": the scenario would hold more than " +
                      std::to_string(config_limits::kNodes) + " values or " +
                      std::to_string(config_limits::kScalarBytes) + " bytes of text");
  }
  tree_.reset(root);
  for (const auto& [path, mark] : writer.copied()) {
    if (!copied_mark_.count(path)) copied_mark_[path] = mark;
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
  for (const auto& p : writer.created()) override_origin_[p] = origin;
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

// ------------------------------------------------------------- key paths

std::optional<std::vector<KeyPathStep>> parse_key_path(const std::string& key) {
  std::vector<KeyPathStep> steps;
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

YAML::Node find_key_path(const YAML::Node& root, const std::string& path) {
  const auto steps = parse_key_path(path);
  if (!steps) return YAML::Node();
  YAML::Node cur;
  cur.reset(root);
  for (const KeyPathStep& step : *steps) {
    const YAML::Node& c = cur;
    YAML::Node next;
    const bool digits = std::all_of(step.text.begin(), step.text.end(), [](char ch) {
      return std::isdigit(static_cast<unsigned char>(ch));
    });
    if (c.IsSequence() && (step.bracketed || digits)) {
      const auto k = index_of(step.text);
      if (!k || *k >= c.size()) return YAML::Node();
      next.reset(c[*k]);
    } else if (c.IsMap() && !step.bracketed) {
      const auto entry = find_entry(c, step.text);
      if (!entry) return YAML::Node();
      next.reset(entry->value);
    } else {
      return YAML::Node();
    }
    cur.reset(next);
  }
  return cur;
}

std::string shortest_number_text(double v, double fixed_below) {
  if (v == 0.0) return "0";  // also folds -0
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::to_chars_result res;
  if (v == std::floor(v) && std::fabs(v) < fixed_below) {
    res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  } else {
    res = std::to_chars(buf, buf + sizeof buf, v);
  }
  return std::string(buf, res.ptr);
}

}  // namespace rvd

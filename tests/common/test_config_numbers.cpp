// Numbers that a YAML file can spell but a run cannot use: infinities,
// NaN, numbers beyond a double, integers beyond 64 bits. Each is refused
// by the reader that reads it, with the key and its place.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "common/config.h"

namespace rvd {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    return what;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

const char* const kNonFinite =
    "a: .inf\n"                                   // 1
    "b: -.inf\n"                                  // 2
    "c: 1e999\n"                                  // 3
    "d: -1e999\n"                                 // 4
    "e: 1e-400\n"                                 // 5
    "f: .nan\n"                                   // 6
    "v: [1, .inf, 3]\n"                           // 7
    "m: [[1, 0, 0], [0, -.inf, 0], [0, 0, 1]]\n"  // 8
    "l: [2, .Inf]\n"                              // 9
    "g: 1.7976931348623157e308\n"                 // 10
    "h: 4.9e-324\n";                              // 11

TEST(ConfigNumbers, InfinitiesAreRefusedWhateverTheRange) {
  const ConfigDocument doc = ConfigDocument::parse(kNonFinite, "t.yaml");
  const ConfigNode r = doc.root();
  EXPECT_EQ(error_of([&] { r.number("a"); }), "t.yaml:1:4: a must be finite (got inf)");
  EXPECT_EQ(error_of([&] { r.number("a", Range::positive()); }),
            "t.yaml:1:4: a must be finite and > 0 (got inf)");
  EXPECT_EQ(error_of([&] { r.number("b", Range::any()); }),
            "t.yaml:2:4: b must be finite (got -inf)");
  EXPECT_EQ(error_of([&] { r.number("a", Range::between(0, 10)); }),
            "t.yaml:1:4: a must be in [0, 10] (got inf)");
  // The optional form too.
  EXPECT_EQ(error_of([&] { r.number("a", 1.0, Range::non_negative()); }),
            "t.yaml:1:4: a must be finite and >= 0 (got inf)");
}

TEST(ConfigNumbers, NumbersBeyondADoubleAndNanAreNotNumbers) {
  const ConfigDocument doc = ConfigDocument::parse(kNonFinite, "t.yaml");
  const ConfigNode r = doc.root();
  EXPECT_EQ(error_of([&] { r.number("c"); }),
            "t.yaml:3:4: c must be a finite number (got '1e999', beyond the largest double "
            "1.8e308)");
  EXPECT_EQ(error_of([&] { r.number("d"); }),
            "t.yaml:4:4: d must be a finite number (got '-1e999', beyond the largest double "
            "1.8e308)");
  EXPECT_EQ(error_of([&] { r.number("e"); }),
            "t.yaml:5:4: e must be a number a double can hold (got '1e-400', below the smallest "
            "double 4.9e-324: write 0 if zero is meant)");
  EXPECT_EQ(error_of([&] { r.number("f"); }), "t.yaml:6:4: f must be a number (got '.nan')");
  // The largest and the smallest doubles are numbers.
  EXPECT_EQ(r.number("g"), std::numeric_limits<double>::max());
  EXPECT_EQ(r.number("h"), std::numeric_limits<double>::denorm_min());
}

TEST(ConfigNumbers, ListsMatricesAndItemsAreCheckedPerElement) {
  const ConfigDocument doc = ConfigDocument::parse(kNonFinite, "t.yaml");
  const ConfigNode r = doc.root();
  EXPECT_EQ(error_of([&] { r.vec3("v"); }), "t.yaml:7:8: v[1] must be finite (got inf)");
  EXPECT_EQ(error_of([&] { r.numbers("v", 3, Range::positive()); }),
            "t.yaml:7:8: v[1] must be finite and > 0 (got inf)");
  EXPECT_EQ(error_of([&] { r.mat3("m"); }), "t.yaml:8:20: m[1][1] must be finite (got -inf)");
  const auto items = r.items("l");
  EXPECT_DOUBLE_EQ(items[0].as_number(), 2.0);
  EXPECT_EQ(error_of([&] { items[1].as_number(); }), "t.yaml:9:8: l[1] must be finite (got inf)");
  EXPECT_EQ(error_of([&] { r.items("v")[1].as_number(Range::positive()); }),
            "t.yaml:7:8: v[1] must be finite and > 0 (got inf)");
}

TEST(ConfigNumbers, Mat3TakesARangeForEachEntry) {
  const ConfigDocument doc =
      ConfigDocument::parse("m: [[1, 0, 0], [0, 2e9, 0], [0, 0, 1]]\n", "t.yaml");
  EXPECT_EQ(error_of([&] { doc.root().mat3("m", Range::between(-1e9, 1e9)); }),
            "t.yaml:1:20: m[1][1] must be in [-1000000000, 1000000000] (got 2000000000)");
  EXPECT_EQ(doc.root().mat3("m")(1, 1), 2e9);
}

TEST(ConfigNumbers, InfinityOnlyWhereTheRangeAllowsIt) {
  const ConfigDocument doc = ConfigDocument::parse(kNonFinite, "t.yaml");
  const ConfigNode r = doc.root();
  const Range tau = Range::above(0.0, 1e9).or_infinity();
  EXPECT_EQ(r.number("a", tau), std::numeric_limits<double>::infinity());
  EXPECT_EQ(error_of([&] { r.number("b", tau); }),
            "t.yaml:2:4: b must be in (0, 1000000000] or .inf (got -inf)");
  const ConfigDocument big = ConfigDocument::parse("a: 2e9\n", "t.yaml");
  EXPECT_EQ(error_of([&] { big.root().number("a", tau); }),
            "t.yaml:1:4: a must be in (0, 1000000000] or .inf (got 2000000000)");
}

TEST(ConfigNumbers, InfinityThroughAnOverrideIsLocatedAtTheOverride) {
  const ConfigDocument doc =
      ConfigDocument::parse("sim:\n  duration_s: 100\n", "t.yaml", {"sim.duration_s=.inf"});
  EXPECT_EQ(error_of([&] { doc.root().child("sim").number("duration_s", Range::positive()); }),
            "--set sim.duration_s=.inf: sim.duration_s must be finite and > 0 (got inf)");
}

TEST(ConfigNumbers, IntegersRefuseInfinitiesAndSayWhichBoundIsBroken) {
  const ConfigDocument doc = ConfigDocument::parse("a: .inf\nb: 1e999\nc: 1e20\nd: -1e20\n", "t");
  const ConfigNode r = doc.root();
  EXPECT_EQ(error_of([&] { r.integer("a", 0, 10); }), "t:1:4: a must be an integer (got inf)");
  EXPECT_EQ(error_of([&] { r.integer("b", 0, 10); }), "t:2:4: b must be an integer (got '1e999')");
  constexpr auto kLo = std::numeric_limits<std::int64_t>::min();
  constexpr auto kHi = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(error_of([&] { r.integer("c", 0, kHi); }),
            "t:3:4: c must be <= 9223372036854775807 (got 1e+20)");
  EXPECT_EQ(error_of([&] { r.integer("d", 0, kHi); }), "t:4:4: d must be >= 0 (got -1e+20)");
  EXPECT_EQ(error_of([&] { r.integer("d", kLo, 0); }),
            "t:4:4: d must be >= -9223372036854775808 (got -1e+20)");
}

TEST(ConfigNumbers, UnsignedIntegersCoverTheWhole64BitRange) {
  const ConfigDocument doc = ConfigDocument::parse(
      "a: 0\nb: 18446744073709551615\nc: 0xFFFFFFFFFFFFFFFF\nd: 1e3\ne: 9223372036854775808\n"
      "f: +7\ng: -0\nh: 0o17\n",
      "t");
  const ConfigNode r = doc.root();
  EXPECT_EQ(r.unsigned_integer("a"), 0u);
  EXPECT_EQ(r.unsigned_integer("b"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(r.unsigned_integer("c"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(r.unsigned_integer("d"), 1000u);
  EXPECT_EQ(r.unsigned_integer("e"), 9223372036854775808u);
  EXPECT_EQ(r.unsigned_integer("f"), 7u);
  EXPECT_EQ(r.unsigned_integer("g"), 0u);
  EXPECT_EQ(r.unsigned_integer("h"), 15u);
}

TEST(ConfigNumbers, UnsignedIntegerErrors) {
  const ConfigDocument doc = ConfigDocument::parse(
      "a: -1\nb: 18446744073709551616\nc: 1e20\nd: 2.5\ne: abc\nf: .inf\ng: [1]\n"
      "h: 9223372036854775808\n",
      "t");
  const ConfigNode r = doc.root();
  const std::string all = "in [0, 18446744073709551615]";
  EXPECT_EQ(error_of([&] { r.unsigned_integer("a"); }), "t:1:4: a must be " + all + " (got -1)");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("b"); }),
            "t:2:4: b must be " + all + " (got 18446744073709551616)");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("c"); }), "t:3:4: c must be " + all + " (got 1e+20)");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("d"); }), "t:4:4: d must be an integer (got 2.5)");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("e"); }), "t:5:4: e must be an integer (got 'abc')");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("f"); }), "t:6:4: f must be an integer (got inf)");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("g"); }), "t:7:4: g must be an integer (got a list)");
  // A stated limit below 2^64 - 1.
  EXPECT_EQ(error_of([&] { r.unsigned_integer("h", 9223372036854775807u); }),
            "t:8:4: h must be in [0, 9223372036854775807] (got 9223372036854775808)");
  EXPECT_EQ(error_of([&] { r.unsigned_integer("missing"); }), "t:1:1: missing is required");
}

}  // namespace
}  // namespace rvd

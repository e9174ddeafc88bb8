#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/config.h"

namespace rvd {
namespace {

using Overrides = std::vector<std::string>;

// Line numbers in the expectations below refer to this text (1-based).
const char* const kScenario =
    "sim:\n"                                          // 1
    "  duration_s: 600\n"                             // 2
    "  step_s: 0.1\n"                                 // 3
    "  seed: 42\n"                                    // 4
    "  realtime: false\n"                             // 5
    "chaser:\n"                                       // 6
    "  name: \"Soyuz\"\n"                             // 7
    "  mass_kg: 7200\n"                               // 8
    "  r0_m: [-100, 0, 5]\n"                          // 9
    "  inertia: [[1, 0, 0], [0, 2, 0], [0, 0, 3]]\n"  // 10
    "gnc:\n"                                          // 11
    "  guidance:\n"                                   // 12
    "    law: zemzev\n"                               // 13
    "plan:\n"                                         // 14
    "  legs:\n"                                       // 15
    "    - {speed_mps: 0.5, hold_s: 10}\n"            // 16
    "    - speed_mps: 0.2\n"                          // 17
    "      hold_s: 0\n"                               // 18
    "    - speed_mps: 0.05\n"                         // 19
    "  weights: [1, 2.5, 3]\n";                       // 20

ConfigDocument scenario(const Overrides& overrides = {}) {
  return ConfigDocument::parse(kScenario, "test.yaml", overrides);
}

// The what() of the ConfigError thrown by f; fails the test if none is thrown.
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

// Reads every key of kScenario, so check_unused() is quiet afterwards.
void read_all(const ConfigDocument& doc) {
  const ConfigNode root = doc.root();
  const ConfigNode sim = root.child("sim");
  sim.number("duration_s");
  sim.number("step_s");
  sim.integer("seed", 0, 1000);
  sim.boolean("realtime");
  const ConfigNode chaser = root.child("chaser");
  chaser.text("name");
  chaser.number("mass_kg");
  chaser.vec3("r0_m");
  chaser.mat3("inertia");
  root.child("gnc").child("guidance").choice("law", {"lambert", "zemzev"});
  const ConfigNode plan = root.child("plan");
  for (const ConfigNode& leg : plan.items("legs")) {
    leg.number("speed_mps");
    leg.number("hold_s", 0.0, Range::non_negative());
  }
  for (const ConfigNode& w : plan.items("weights")) w.as_number();
}

// ------------------------------------------------------------- happy paths

TEST(ConfigHappy, ReadsScalarsOfEveryKind) {
  const ConfigDocument doc = scenario();
  const ConfigNode sim = doc.root().child("sim");
  EXPECT_DOUBLE_EQ(sim.number("duration_s", Range::positive()), 600.0);
  EXPECT_DOUBLE_EQ(sim.number("step_s", Range::between(0.001, 1.0)), 0.1);
  EXPECT_EQ(sim.integer("seed", 0, 100), 42);
  EXPECT_FALSE(sim.boolean("realtime"));
  const ConfigNode chaser = doc.root().child("chaser");
  EXPECT_EQ(chaser.text("name"), "Soyuz");
  EXPECT_EQ(doc.root().child("gnc").child("guidance").choice("law", {"lambert", "zemzev"}),
            "zemzev");
  EXPECT_EQ(doc.file(), "test.yaml");
}

TEST(ConfigHappy, ChildrenAndItemsCarryKeyPaths) {
  const ConfigDocument doc = scenario();
  EXPECT_EQ(doc.root().path(), "");
  EXPECT_EQ(doc.root().child("gnc").child("guidance").path(), "gnc.guidance");
  const auto legs = doc.root().child("plan").items("legs");
  ASSERT_EQ(legs.size(), 3u);
  EXPECT_EQ(legs[2].path(), "plan.legs[2]");
  EXPECT_DOUBLE_EQ(legs[0].number("speed_mps"), 0.5);
  EXPECT_DOUBLE_EQ(legs[1].number("hold_s"), 0.0);
  EXPECT_DOUBLE_EQ(legs[2].number("speed_mps"), 0.05);
  EXPECT_EQ(legs[1].where(), "test.yaml:17:7");
  EXPECT_EQ(doc.root().child("sim").where(), "test.yaml:2:3");
}

TEST(ConfigHappy, ScalarItemsReadWithAsNumber) {
  const ConfigDocument doc = scenario();
  std::vector<double> weights;
  for (const ConfigNode& w : doc.root().child("plan").items("weights")) {
    weights.push_back(w.as_number(Range::positive()));
  }
  EXPECT_EQ(weights, (std::vector<double>{1.0, 2.5, 3.0}));
}

TEST(ConfigHappy, Vec3Mat3AndNumbers) {
  const ConfigDocument doc = scenario();
  const ConfigNode chaser = doc.root().child("chaser");
  EXPECT_EQ(chaser.vec3("r0_m"), Vec3(-100, 0, 5));
  Mat3 expected;
  expected << 1, 0, 0, 0, 2, 0, 0, 0, 3;
  EXPECT_EQ(chaser.mat3("inertia"), expected);
  const ConfigDocument rows = ConfigDocument::parse("m: [[1, 2, 3], [4, 5, 6], [7, 8, 9]]\n", "t");
  const Mat3 m = rows.root().mat3("m");
  EXPECT_EQ(m(0, 1), 2.0);  // rows of the YAML are rows of the matrix
  EXPECT_EQ(m(1, 0), 4.0);
  EXPECT_EQ(m(2, 2), 9.0);
  EXPECT_EQ(doc.root().child("plan").numbers("weights", 3, Range::positive()),
            (std::vector<double>{1.0, 2.5, 3.0}));
}

TEST(ConfigHappy, DefaultsWhenAbsent) {
  const ConfigDocument doc = scenario();
  const ConfigNode sim = doc.root().child("sim");
  EXPECT_DOUBLE_EQ(sim.number("warmup_s", 5.0, Range::non_negative()), 5.0);
  EXPECT_EQ(sim.integer("threads", 4, 1, 64), 4);
  EXPECT_TRUE(sim.boolean("log", true));
  EXPECT_EQ(sim.text("label", "run"), "run");
  EXPECT_EQ(sim.choice("mode", "fast", {"fast", "exact"}), "fast");
  EXPECT_EQ(sim.vec3("offset_m", Vec3(1, 2, 3), Range::any()), Vec3(1, 2, 3));
  EXPECT_FALSE(doc.root().optional_child("sensors").has_value());
  // Present keys win over the fallback.
  EXPECT_DOUBLE_EQ(sim.number("step_s", 9.0, Range::positive()), 0.1);
  EXPECT_EQ(sim.integer("seed", 1, 0, 100), 42);
  EXPECT_FALSE(sim.boolean("realtime", true));
}

TEST(ConfigHappy, AbsentOptionalKeysAreNotCreated) {
  const ConfigDocument doc = scenario();
  const ConfigNode sim = doc.root().child("sim");
  sim.number("warmup_s", 5.0, Range::any());
  sim.text("label", "x");
  sim.vec3("offset_m", Vec3::Zero(), Range::any());
  doc.root().optional_child("sensors");
  EXPECT_FALSE(sim.has("warmup_s"));
  EXPECT_FALSE(doc.root().has("sensors"));
  const std::string dumped = doc.dump();
  EXPECT_EQ(dumped.find("warmup_s"), std::string::npos);
  EXPECT_EQ(dumped.find("sensors"), std::string::npos);
  EXPECT_EQ(dumped.find("label"), std::string::npos);
}

TEST(ConfigHappy, OptionalChildWhenPresent) {
  const ConfigDocument doc = scenario();
  const auto gnc = doc.root().optional_child("gnc");
  ASSERT_TRUE(gnc.has_value());
  EXPECT_EQ(gnc->path(), "gnc");
  EXPECT_TRUE(gnc->has("guidance"));
}

TEST(ConfigHappy, CheckUnusedQuietWhenEverythingRead) {
  const ConfigDocument doc = scenario();
  read_all(doc);
  EXPECT_NO_THROW(doc.check_unused());
}

TEST(ConfigHappy, NumberSpellings) {
  // .inf and -.inf are numbers of YAML, refused as values (test_config_numbers.cpp)
  // unless a range allows +inf.
  const ConfigDocument doc =
      ConfigDocument::parse("a: 1e-3\nb: +2\nc: -.5\nd: .inf\nf: 0x10\ng: 5.\n", "t");
  const ConfigNode r = doc.root();
  EXPECT_DOUBLE_EQ(r.number("a"), 1e-3);
  EXPECT_DOUBLE_EQ(r.number("b"), 2.0);
  EXPECT_DOUBLE_EQ(r.number("c"), -0.5);
  EXPECT_EQ(r.number("d", Range::positive().or_infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(r.number("f"), 16.0);
  EXPECT_DOUBLE_EQ(r.number("g"), 5.0);
}

TEST(ConfigHappy, IntegerSpellings) {
  const ConfigDocument doc = ConfigDocument::parse(
      "a: 0x1F\nb: -5\nc: 1e3\nd: 2.0\ne: 0o17\nf: 9223372036854775807\n", "t");
  const ConfigNode r = doc.root();
  constexpr auto kLo = std::numeric_limits<std::int64_t>::min();
  constexpr auto kHi = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(r.integer("a", kLo, kHi), 31);
  EXPECT_EQ(r.integer("b", kLo, kHi), -5);
  EXPECT_EQ(r.integer("c", kLo, kHi), 1000);
  EXPECT_EQ(r.integer("d", kLo, kHi), 2);
  EXPECT_EQ(r.integer("e", kLo, kHi), 15);
  EXPECT_EQ(r.integer("f", kLo, kHi), kHi);  // exact, not via double
}

TEST(ConfigHappy, BooleanSpellings) {
  const ConfigDocument doc = ConfigDocument::parse("a: true\nb: True\nc: FALSE\nd: false\n", "t");
  EXPECT_TRUE(doc.root().boolean("a"));
  EXPECT_TRUE(doc.root().boolean("b"));
  EXPECT_FALSE(doc.root().boolean("c"));
  EXPECT_FALSE(doc.root().boolean("d"));
}

TEST(ConfigHappy, TextAcceptsAnyScalar) {
  const ConfigDocument doc = ConfigDocument::parse("a: 12\nb: \"\"\nc: 'x: y'\n", "t");
  EXPECT_EQ(doc.root().text("a"), "12");
  EXPECT_EQ(doc.root().text("b"), "");
  EXPECT_EQ(doc.root().text("c"), "x: y");
}

TEST(ConfigHappy, DumpRoundTripsAndKeepsQuotes) {
  const ConfigDocument doc = scenario({"sim.seed=7"});
  const std::string dumped = doc.dump();
  EXPECT_NE(dumped.find("seed: 7"), std::string::npos) << dumped;
  EXPECT_NE(dumped.find("\"Soyuz\""), std::string::npos) << dumped;
  const ConfigDocument again = ConfigDocument::parse(dumped, "dump.yaml");
  read_all(again);
  EXPECT_NO_THROW(again.check_unused());
  EXPECT_EQ(again.root().child("sim").integer("seed", 0, 100), 7);
  EXPECT_EQ(again.root().child("chaser").vec3("r0_m"), Vec3(-100, 0, 5));

  // A quoted word that would otherwise read back as another type.
  const ConfigDocument quoted = ConfigDocument::parse("id: \"007\"\nflag: \"~\"\n", "t");
  const ConfigDocument back = ConfigDocument::parse(quoted.dump(), "t");
  EXPECT_EQ(back.root().text("flag"), "~");
  EXPECT_NE(quoted.dump().find("\"007\""), std::string::npos);
}

// ----------------------------------------------------------- missing key

TEST(ConfigErrors, MissingKeyLocatedAtParentMapping) {
  const ConfigDocument doc = scenario();
  EXPECT_EQ(error_of([&] { doc.root().child("sim").number("rate_hz"); }),
            "test.yaml:2:3: sim.rate_hz is required");
  EXPECT_EQ(error_of([&] { doc.root().child("sensors"); }), "test.yaml:1:1: sensors is required");
  const auto legs = doc.root().child("plan").items("legs");
  EXPECT_EQ(error_of([&] { legs[2].number("hold_s"); }),
            "test.yaml:19:7: plan.legs[2].hold_s is required");
}

TEST(ConfigErrors, MissingKeyForEveryRequiredAccessor) {
  const ConfigDocument doc = scenario();
  const ConfigNode sim = doc.root().child("sim");
  const std::string suffix = " is required";
  for (const auto& f : std::vector<std::function<void()>>{
           [&] { sim.integer("x", 0, 1); },
           [&] { sim.boolean("x"); },
           [&] { sim.text("x"); },
           [&] { sim.choice("x", {"a"}); },
           [&] { sim.vec3("x"); },
           [&] { sim.mat3("x"); },
           [&] { sim.numbers("x", 2); },
           [&] { sim.items("x"); },
       }) {
    EXPECT_EQ(error_of(f), "test.yaml:2:3: sim.x" + suffix);
  }
}

// ----------------------------------------------------------- unknown key

TEST(ConfigErrors, UnknownKeyExactMessage) {
  const ConfigDocument doc = ConfigDocument::parse(
      "sim:\n"
      "  duration_s: 10\n"
      "  stpe_s: 0.1\n",
      "test.yaml");
  doc.root().child("sim").number("duration_s");
  EXPECT_EQ(error_of([&] { doc.check_unused(); }), "test.yaml:3:3: sim.stpe_s is not a known key");
}

TEST(ConfigErrors, UnknownKeyFirstInDocumentOrder) {
  const ConfigDocument doc = scenario();
  // Only sim is read: chaser (line 6) comes before gnc and plan.
  const ConfigNode sim = doc.root().child("sim");
  sim.number("duration_s");
  sim.number("step_s");
  sim.integer("seed", 0, 100);
  EXPECT_EQ(error_of([&] { doc.check_unused(); }),
            "test.yaml:5:3: sim.realtime is not a known key");
  sim.boolean("realtime");
  EXPECT_EQ(error_of([&] { doc.check_unused(); }), "test.yaml:6:1: chaser is not a known key");
}

TEST(ConfigErrors, UnknownKeyInsideSequenceItem) {
  const ConfigDocument partial = scenario();
  const ConfigNode root = partial.root();
  root.child("sim").number("duration_s");
  root.child("sim").number("step_s");
  root.child("sim").integer("seed", 0, 100);
  root.child("sim").boolean("realtime");
  const ConfigNode chaser = root.child("chaser");
  chaser.text("name");
  chaser.number("mass_kg");
  chaser.vec3("r0_m");
  chaser.mat3("inertia");
  root.child("gnc").child("guidance").text("law");
  for (const ConfigNode& leg : root.child("plan").items("legs")) leg.number("speed_mps");
  EXPECT_EQ(error_of([&] { partial.check_unused(); }),
            "test.yaml:16:24: plan.legs[0].hold_s is not a known key");
}

TEST(ConfigErrors, HasDoesNotCountAsReading) {
  const ConfigDocument doc = ConfigDocument::parse("a: 1\n", "t.yaml");
  EXPECT_TRUE(doc.root().has("a"));
  EXPECT_EQ(error_of([&] { doc.check_unused(); }), "t.yaml:1:1: a is not a known key");
}

// ------------------------------------------------------------ wrong type

TEST(ConfigErrors, NumberWrongType) {
  const ConfigDocument doc = ConfigDocument::parse(
      "chaser:\n"
      "  mass_kg: heavy\n"
      "  r0_m: [1, 2, 3]\n"
      "  nan: .nan\n",
      "test.yaml");
  const ConfigNode chaser = doc.root().child("chaser");
  EXPECT_EQ(error_of([&] { chaser.number("mass_kg"); }),
            "test.yaml:2:12: chaser.mass_kg must be a number (got 'heavy')");
  EXPECT_EQ(error_of([&] { chaser.number("r0_m"); }),
            "test.yaml:3:9: chaser.r0_m must be a number (got a list)");
  EXPECT_EQ(error_of([&] { chaser.number("nan"); }),
            "test.yaml:4:8: chaser.nan must be a number (got '.nan')");
  EXPECT_EQ(error_of([&] { doc.root().number("chaser"); }),
            "test.yaml:2:3: chaser must be a number (got a mapping)");
}

TEST(ConfigErrors, EmptyValueLocatedAtItsKey) {
  // yaml-cpp puts an empty value at the next token (line 3); the key is on line 2.
  const ConfigDocument doc = ConfigDocument::parse("a:\n  mass_kg:\n  other: 1\n", "test.yaml");
  EXPECT_EQ(error_of([&] { doc.root().child("a").number("mass_kg"); }),
            "test.yaml:2:3: a.mass_kg must be a number (got null)");
}

TEST(ConfigErrors, IntegerWrongType) {
  const ConfigDocument doc =
      ConfigDocument::parse("a: 1.5\nb: abc\nc: .inf\nd: [1]\n", "test.yaml");
  EXPECT_EQ(error_of([&] { doc.root().integer("a", 0, 10); }),
            "test.yaml:1:4: a must be an integer (got 1.5)");
  EXPECT_EQ(error_of([&] { doc.root().integer("b", 0, 10); }),
            "test.yaml:2:4: b must be an integer (got 'abc')");
  EXPECT_EQ(error_of([&] { doc.root().integer("c", 0, 10); }),
            "test.yaml:3:4: c must be an integer (got inf)");
  EXPECT_EQ(error_of([&] { doc.root().integer("d", 0, 10); }),
            "test.yaml:4:4: d must be an integer (got a list)");
}

TEST(ConfigErrors, BooleanAcceptsOnlyTrueFalse) {
  const ConfigDocument doc = ConfigDocument::parse("a: yes\nb: 1\nc: off\n", "test.yaml");
  EXPECT_EQ(error_of([&] { doc.root().boolean("a"); }),
            "test.yaml:1:4: a must be true or false (got 'yes')");
  EXPECT_EQ(error_of([&] { doc.root().boolean("b"); }),
            "test.yaml:2:4: b must be true or false (got '1')");
  EXPECT_NE(error_of([&] { doc.root().boolean("c", true); }).find("must be true or false"),
            std::string::npos);
}

TEST(ConfigErrors, TextWrongType) {
  const ConfigDocument doc = ConfigDocument::parse("a: [x]\nb: {c: 1}\nn: ~\n", "test.yaml");
  EXPECT_EQ(error_of([&] { doc.root().text("a"); }),
            "test.yaml:1:4: a must be a string (got a list)");
  EXPECT_EQ(error_of([&] { doc.root().text("b"); }),
            "test.yaml:2:4: b must be a string (got a mapping)");
  EXPECT_EQ(error_of([&] { doc.root().text("n"); }),
            "test.yaml:3:1: n must be a string (got null)");
}

TEST(ConfigErrors, ChildMustBeMapping) {
  const ConfigDocument doc = scenario();
  EXPECT_EQ(error_of([&] { doc.root().child("sim").child("step_s"); }),
            "test.yaml:3:11: sim.step_s must be a mapping");
  EXPECT_EQ(error_of([&] { doc.root().child("plan").child("legs"); }),
            "test.yaml:16:5: plan.legs must be a mapping");
  EXPECT_EQ(error_of([&] { doc.root().optional_child("chaser")->optional_child("name"); }),
            "test.yaml:7:9: chaser.name must be a mapping");
}

TEST(ConfigErrors, ItemsMustBeList) {
  const ConfigDocument doc = scenario();
  EXPECT_EQ(error_of([&] { doc.root().items("sim"); }), "test.yaml:2:3: sim must be a list");
  EXPECT_EQ(error_of([&] { doc.root().child("sim").items("seed"); }),
            "test.yaml:4:9: sim.seed must be a list");
}

TEST(ConfigErrors, AsNumberWrongTypeLocatedAtItem) {
  const ConfigDocument doc = ConfigDocument::parse("w: [1, two, 3]\n", "test.yaml");
  const auto items = doc.root().items("w");
  EXPECT_DOUBLE_EQ(items[0].as_number(), 1.0);
  EXPECT_EQ(error_of([&] { items[1].as_number(); }),
            "test.yaml:1:8: w[1] must be a number (got 'two')");
}

TEST(ConfigErrors, BadChoiceListsAllowedWords) {
  const ConfigDocument doc = ConfigDocument::parse(
      "gnc:\n"
      "  guidance:\n"
      "    law: foo\n",
      "test.yaml");
  const ConfigNode g = doc.root().child("gnc").child("guidance");
  EXPECT_EQ(error_of([&] {
              g.choice("law", {"lambert", "zemzev"});
            }),
            "test.yaml:3:10: gnc.guidance.law must be one of: lambert, zemzev (got 'foo')");
  EXPECT_EQ(error_of([&] {
              g.choice("law", "lambert", {"lambert", "zemzev"});
            }),
            "test.yaml:3:10: gnc.guidance.law must be one of: lambert, zemzev (got 'foo')");
}

TEST(ConfigErrors, Vec3WrongLengthOrShape) {
  const ConfigDocument doc = ConfigDocument::parse(
      "chaser:\n"
      "  r0_m: [1, 2]\n"
      "  v0_mps: 3\n"
      "  w0: [1, x, 3]\n"
      "  a0: [1, 2, 3, 4]\n",
      "test.yaml");
  const ConfigNode c = doc.root().child("chaser");
  EXPECT_EQ(error_of([&] { c.vec3("r0_m"); }),
            "test.yaml:2:9: chaser.r0_m must be a list of 3 numbers");
  EXPECT_EQ(error_of([&] { c.vec3("v0_mps"); }),
            "test.yaml:3:11: chaser.v0_mps must be a list of 3 numbers");
  EXPECT_EQ(error_of([&] { c.vec3("a0", Vec3::Zero(), Range::any()); }),
            "test.yaml:5:7: chaser.a0 must be a list of 3 numbers");
  EXPECT_EQ(error_of([&] { c.vec3("w0"); }),
            "test.yaml:4:11: chaser.w0[1] must be a number (got 'x')");
}

TEST(ConfigErrors, Mat3WrongShape) {
  const ConfigDocument doc = ConfigDocument::parse(
      "a: [[1, 0, 0], [0, 1, 0]]\n"
      "b: [[1, 0, 0], [0, 1], [0, 0, 1]]\n"
      "c: [[1, 0, 0], [0, 1, 0], [0, 0, z]]\n"
      "d: [1, 2, 3]\n",
      "test.yaml");
  const ConfigNode r = doc.root();
  EXPECT_EQ(error_of([&] { r.mat3("a"); }),
            "test.yaml:1:4: a must be a list of 3 rows of 3 numbers");
  EXPECT_EQ(error_of([&] { r.mat3("b"); }), "test.yaml:2:16: b[1] must be a list of 3 numbers");
  EXPECT_EQ(error_of([&] { r.mat3("c"); }), "test.yaml:3:34: c[2][2] must be a number (got 'z')");
  EXPECT_EQ(error_of([&] { r.mat3("d"); }), "test.yaml:4:5: d[0] must be a list of 3 numbers");
}

TEST(ConfigErrors, NumbersEnforcesCount) {
  const ConfigDocument doc = scenario();
  const ConfigNode plan = doc.root().child("plan");
  EXPECT_EQ(error_of([&] { plan.numbers("weights", 4); }),
            "test.yaml:20:12: plan.weights must be a list of 4 numbers");
  EXPECT_EQ(error_of([&] { plan.numbers("weights", 1); }),
            "test.yaml:20:12: plan.weights must be a list of 1 number");
  EXPECT_EQ(error_of([&] { plan.numbers("legs", 3); }),
            "test.yaml:16:7: plan.legs[0] must be a number (got a mapping)");
}

// ----------------------------------------------------------- out of range

TEST(ConfigErrors, RangeMessagesForEveryBoundKind) {
  const ConfigDocument doc = ConfigDocument::parse(
      "sim:\n"
      "  step_s: -0.01\n"
      "  x: -1\n"
      "  y: 1.5\n"
      "  z: 5\n"
      "  w: 6\n"
      "  big: 1e20\n"
      "  tiny: 1e-7\n",
      "test.yaml");
  const ConfigNode s = doc.root().child("sim");
  EXPECT_EQ(error_of([&] { s.number("step_s", Range::positive()); }),
            "test.yaml:2:11: sim.step_s must be > 0 (got -0.01)");
  EXPECT_EQ(error_of([&] { s.number("x", Range::non_negative()); }),
            "test.yaml:3:6: sim.x must be >= 0 (got -1)");
  EXPECT_EQ(error_of([&] { s.number("y", Range::between(0, 1)); }),
            "test.yaml:4:6: sim.y must be in [0, 1] (got 1.5)");
  EXPECT_EQ(error_of([&] { s.number("z", Range::at_least(10)); }),
            "test.yaml:5:6: sim.z must be >= 10 (got 5)");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of([&] {
              s.number("w", Range{-inf, 5.0});
            }),
            "test.yaml:6:6: sim.w must be <= 5 (got 6)");
  EXPECT_EQ(error_of([&] {
              s.number("w", Range{-inf, 6.0, false, true});
            }),
            "test.yaml:6:6: sim.w must be < 6 (got 6)");
  EXPECT_EQ(error_of([&] {
              s.number("x", Range{-1.0, 1.0, true, false});
            }),
            "test.yaml:3:6: sim.x must be in (-1, 1] (got -1)");
  EXPECT_EQ(error_of([&] { s.number("big", Range::between(0, 100000)); }),
            "test.yaml:7:8: sim.big must be in [0, 100000] (got 1e+20)");
  EXPECT_EQ(error_of([&] { s.number("tiny", Range::at_least(0.001)); }),
            "test.yaml:8:9: sim.tiny must be >= 0.001 (got 1e-07)");
  // Fallback overloads check the range of a present value too.
  EXPECT_EQ(error_of([&] { s.number("step_s", 1.0, Range::positive()); }),
            "test.yaml:2:11: sim.step_s must be > 0 (got -0.01)");
  // Bounds themselves are accepted when inclusive.
  EXPECT_DOUBLE_EQ(s.number("z", Range::between(5, 5)), 5.0);
}

TEST(ConfigErrors, IntegerRangeMessages) {
  const ConfigDocument doc = ConfigDocument::parse("a: 11\nb: -1\nc: 4\nd: 1e20\n", "test.yaml");
  constexpr auto kLo = std::numeric_limits<std::int64_t>::min();
  constexpr auto kHi = std::numeric_limits<std::int64_t>::max();
  const ConfigNode r = doc.root();
  EXPECT_EQ(error_of([&] { r.integer("a", 1, 10); }),
            "test.yaml:1:4: a must be in [1, 10] (got 11)");
  EXPECT_EQ(error_of([&] { r.integer("b", 0, kHi); }), "test.yaml:2:4: b must be >= 0 (got -1)");
  EXPECT_EQ(error_of([&] { r.integer("c", kLo, 3); }), "test.yaml:3:4: c must be <= 3 (got 4)");
  // Too large is too large, not "must be >= 0".
  EXPECT_EQ(error_of([&] { r.integer("d", 0, kHi); }),
            "test.yaml:4:4: d must be <= 9223372036854775807 (got 1e+20)");
  EXPECT_EQ(error_of([&] { r.integer("a", 0, 0, 10); }),
            "test.yaml:1:4: a must be in [0, 10] (got 11)");
}

TEST(ConfigErrors, ElementRangeLocatedAtElement) {
  const ConfigDocument doc = scenario();
  EXPECT_EQ(error_of([&] { doc.root().child("chaser").vec3("r0_m", Range::non_negative()); }),
            "test.yaml:9:10: chaser.r0_m[0] must be >= 0 (got -100)");
  EXPECT_EQ(error_of([&] { doc.root().child("plan").numbers("weights", 3, Range::at_least(2)); }),
            "test.yaml:20:13: plan.weights[0] must be >= 2 (got 1)");
  const auto w = doc.root().child("plan").items("weights");
  EXPECT_EQ(error_of([&] { w[1].as_number(Range::between(0, 2)); }),
            "test.yaml:20:16: plan.weights[1] must be in [0, 2] (got 2.5)");
}

// ------------------------------------------------- document-level errors

TEST(ConfigErrors, YamlSyntaxErrorCarriesLine) {
  const std::string what =
      error_of([] { ConfigDocument::parse("sim:\n  a: 1\n\tb: 2\n", "test.yaml"); });
  EXPECT_EQ(what.rfind("test.yaml:3:", 0), 0u) << what;
  EXPECT_NE(what.find(": YAML syntax error: "), std::string::npos) << what;
  const std::string flow = error_of([] { ConfigDocument::parse("a: [1, 2\n", "f.yaml"); });
  EXPECT_EQ(flow.rfind("f.yaml:2:1: YAML syntax error: ", 0), 0u) << flow;
}

TEST(ConfigErrors, RootMustBeMapping) {
  EXPECT_EQ(error_of([] { ConfigDocument::parse("- 1\n- 2\n", "test.yaml"); }),
            "test.yaml:1:1: the top level must be a mapping");
  EXPECT_EQ(error_of([] { ConfigDocument::parse("", "test.yaml"); }),
            "test.yaml: the top level must be a mapping");
  EXPECT_EQ(error_of([] { ConfigDocument::parse("just words\n", "test.yaml"); }),
            "test.yaml:1:1: the top level must be a mapping");
}

TEST(ConfigErrors, SecondDocumentRefused) {
  EXPECT_EQ(error_of([] { ConfigDocument::parse("a: 1\n---\nb: 2\n", "test.yaml"); }),
            "test.yaml:3:1: only one YAML document is allowed");
}

TEST(ConfigErrors, DuplicateKeyRefused) {
  EXPECT_EQ(
      error_of([] { ConfigDocument::parse("sim:\n  step_s: 0.1\n  step_s: 0.2\n", "test.yaml"); }),
      "test.yaml:3:3: sim.step_s is given twice (first at line 2)");
}

TEST(ConfigErrors, BlockScalarStaysOnOneLine) {
  const ConfigDocument doc = ConfigDocument::parse("a: |\n  one\n  two\n", "test.yaml");
  const std::string what = error_of([&] { doc.root().number("a"); });
  EXPECT_NE(what.find("(got 'one\\ntwo\\n')"), std::string::npos) << what;
}

TEST(ConfigErrors, PublicFailHelpers) {
  const ConfigDocument doc = scenario();
  const ConfigNode chaser = doc.root().child("chaser");
  EXPECT_EQ(error_of([&] { chaser.fail("mass_kg", "must be below the dry mass"); }),
            "test.yaml:8:12: chaser.mass_kg must be below the dry mass");
  EXPECT_EQ(error_of([&] { chaser.fail("dry_kg", "is needed with mass_kg"); }),
            "test.yaml:7:3: chaser.dry_kg is needed with mass_kg");
  EXPECT_EQ(error_of([&] { chaser.fail_here("has too many thrusters"); }),
            "test.yaml:7:3: chaser has too many thrusters");
}

// ----------------------------------------------------------------- load()

class ConfigLoad : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("rvdsim_config_") + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigLoad, ReadsFileAndAppliesOverrides) {
  const std::string path = write("nominal.yaml", kScenario);
  const ConfigDocument doc = ConfigDocument::load(path, {"sim.seed=9"});
  EXPECT_EQ(doc.file(), path);
  EXPECT_EQ(doc.root().child("sim").integer("seed", 0, 100), 9);
  EXPECT_EQ(error_of([&] { doc.root().child("sim").text("nope"); }),
            path + ":2:3: sim.nope is required");
}

TEST_F(ConfigLoad, UnreadableFile) {
  const std::string missing = (dir_ / "missing.yaml").string();
  const std::string what = error_of([&] { ConfigDocument::load(missing); });
  EXPECT_EQ(what.rfind(missing + ": cannot read file", 0), 0u) << what;
  const std::string dir = dir_.string();
  const std::string dir_what = error_of([&] { ConfigDocument::load(dir); });
  EXPECT_EQ(dir_what.rfind(dir + ": cannot read file", 0), 0u) << dir_what;
}

TEST_F(ConfigLoad, SyntaxErrorNamesFileAndLine) {
  const std::string path = write("broken.yaml", "sim:\n  a: 1\n\tb: 2\n");
  const std::string what = error_of([&] { ConfigDocument::load(path); });
  EXPECT_EQ(what.rfind(path + ":3:", 0), 0u) << what;
  EXPECT_NE(what.find("YAML syntax error"), std::string::npos);
}

// -------------------------------------------------------------- overrides

TEST(ConfigOverrides, SetScalarListAndWord) {
  const ConfigDocument doc =
      scenario({"sim.seed=7", "chaser.r0_m=[1,2,3]", "gnc.guidance.law=lambert"});
  EXPECT_EQ(doc.root().child("sim").integer("seed", 0, 100), 7);
  EXPECT_EQ(doc.root().child("chaser").vec3("r0_m"), Vec3(1, 2, 3));
  EXPECT_EQ(doc.root().child("gnc").child("guidance").choice("law", {"lambert", "zemzev"}),
            "lambert");
  read_all(doc);
  EXPECT_NO_THROW(doc.check_unused());
}

TEST(ConfigOverrides, SplitsOnFirstEquals) {
  const ConfigDocument doc = scenario({"chaser.name=a=b", " sim.seed = 8"});
  EXPECT_EQ(doc.root().child("chaser").text("name"), "a=b");
  EXPECT_EQ(doc.root().child("sim").integer("seed", 0, 100), 8);
}

TEST(ConfigOverrides, TypeErrorLocatedAtSet) {
  const ConfigDocument doc = scenario({"sim.step_s=abc"});
  EXPECT_EQ(error_of([&] { doc.root().child("sim").number("step_s"); }),
            "--set sim.step_s=abc: sim.step_s must be a number (got 'abc')");
  // Siblings from the file keep their file location.
  EXPECT_EQ(error_of([&] { doc.root().child("sim").child("seed"); }),
            "test.yaml:4:9: sim.seed must be a mapping");
}

TEST(ConfigOverrides, RangeErrorLocatedAtSet) {
  const ConfigDocument doc = scenario({"chaser.r0_m=[1, -2, 3]"});
  EXPECT_EQ(error_of([&] { doc.root().child("chaser").vec3("r0_m", Range::non_negative()); }),
            "--set chaser.r0_m=[1, -2, 3]: chaser.r0_m[1] must be >= 0 (got -2)");
}

TEST(ConfigOverrides, UnknownKeyLocatedAtSet) {
  const ConfigDocument doc = scenario({"sim.stpe_s=0.1"});
  read_all(doc);
  EXPECT_EQ(error_of([&] { doc.check_unused(); }),
            "--set sim.stpe_s=0.1: sim.stpe_s is not a known key");
}

TEST(ConfigOverrides, CreatesMissingMaps) {
  const ConfigDocument doc = scenario({"extra.deep.x=1"});
  EXPECT_DOUBLE_EQ(doc.root().child("extra").child("deep").number("x"), 1.0);
  EXPECT_EQ(error_of([&] { doc.root().child("extra").number("y"); }),
            "--set extra.deep.x=1: extra.y is required");

  const ConfigDocument unread = scenario({"extra.deep.x=1"});
  read_all(unread);
  EXPECT_EQ(error_of([&] { unread.check_unused(); }),
            "--set extra.deep.x=1: extra is not a known key");
}

TEST(ConfigOverrides, SequenceIndex) {
  const ConfigDocument doc =
      scenario({"plan.legs.2.speed_mps=0.1", "plan.legs[0].hold_s=3", "plan.weights.1=7"});
  const auto legs = doc.root().child("plan").items("legs");
  EXPECT_DOUBLE_EQ(legs[2].number("speed_mps"), 0.1);
  EXPECT_DOUBLE_EQ(legs[0].number("hold_s"), 3.0);
  EXPECT_DOUBLE_EQ(legs[0].number("speed_mps"), 0.5);  // untouched neighbour
  EXPECT_EQ(doc.root().child("plan").numbers("weights", 3), (std::vector<double>{1, 7, 3}));
  EXPECT_EQ(legs.size(), 3u);  // indexing never grows the list
}

TEST(ConfigOverrides, SequenceIndexErrorLocatedAtSet) {
  const ConfigDocument doc = scenario({"plan.legs.1.speed_mps=fast"});
  const auto legs = doc.root().child("plan").items("legs");
  EXPECT_EQ(error_of([&] { legs[1].number("speed_mps"); }),
            "--set plan.legs.1.speed_mps=fast: plan.legs[1].speed_mps must be a number (got "
            "'fast')");
  // The item itself still comes from the file.
  EXPECT_EQ(error_of([&] { legs[1].number("nope"); }),
            "test.yaml:17:7: plan.legs[1].nope is required");
}

TEST(ConfigOverrides, AddsKeyInsideSequenceItem) {
  const ConfigDocument doc = scenario({"plan.legs.2.hold_s=4"});
  EXPECT_DOUBLE_EQ(doc.root().child("plan").items("legs")[2].number("hold_s"), 4.0);
}

TEST(ConfigOverrides, BadSequenceIndex) {
  EXPECT_EQ(error_of([] { scenario({"plan.legs.5.speed_mps=1"}); }),
            "--set plan.legs.5.speed_mps=1: plan.legs has 3 items, no index 5");
  EXPECT_EQ(error_of([] { scenario({"plan.legs.first.speed_mps=1"}); }),
            "--set plan.legs.first.speed_mps=1: plan.legs is a list; 'first' is not an index");
  EXPECT_EQ(error_of([] { scenario({"sim[0]=1"}); }), "--set sim[0]=1: sim is not a list");
}

TEST(ConfigOverrides, MalformedOverride) {
  EXPECT_EQ(error_of([] { scenario({"sim.step_s"}); }),
            "--set sim.step_s: override must look like key.path=value");
  EXPECT_EQ(error_of([] { scenario({"=5"}); }), "--set =5: override must look like key.path=value");
  EXPECT_EQ(error_of([] { scenario({"a..b=1"}); }), "--set a..b=1: 'a..b' is not a valid key path");
  EXPECT_EQ(error_of([] { scenario({"a.=1"}); }), "--set a.=1: 'a.' is not a valid key path");
  EXPECT_EQ(error_of([] { scenario({"a[x]=1"}); }), "--set a[x]=1: 'a[x]' is not a valid key path");
  const std::string syntax = error_of([] { scenario({"sim.step_s=[1,"}); });
  EXPECT_EQ(syntax.rfind("--set sim.step_s=[1,: YAML syntax error: ", 0), 0u) << syntax;
  EXPECT_EQ(error_of([] { scenario({"sim.step_s.x=1"}); }),
            "--set sim.step_s.x=1: sim.step_s is not a mapping or a list, cannot set "
            "sim.step_s.x");
  EXPECT_EQ(error_of([] { scenario({"sim={a: 1, a: 2}"}); }),
            "--set sim={a: 1, a: 2}: sim.a is given twice (first earlier)");
}

TEST(ConfigOverrides, SubtreeOverrideLocatesEverythingBelow) {
  const ConfigDocument doc = scenario({"chaser={mass_kg: -1, r0_m: [1, 2]}"});
  const ConfigNode chaser = doc.root().child("chaser");
  const std::string origin = "--set chaser={mass_kg: -1, r0_m: [1, 2]}";
  EXPECT_EQ(error_of([&] { chaser.number("mass_kg", Range::positive()); }),
            origin + ": chaser.mass_kg must be > 0 (got -1)");
  EXPECT_EQ(error_of([&] { chaser.text("name"); }), origin + ": chaser.name is required");
  EXPECT_EQ(error_of([&] { chaser.vec3("r0_m"); }),
            origin + ": chaser.r0_m must be a list of 3 numbers");
}

TEST(ConfigOverrides, LaterOverridesWin) {
  const ConfigDocument doc = scenario({"sim.step_s=x", "sim.step_s=y"});
  EXPECT_EQ(error_of([&] { doc.root().child("sim").number("step_s"); }),
            "--set sim.step_s=y: sim.step_s must be a number (got 'y')");
  // Replacing a parent hands everything below it to the newer override.
  const ConfigDocument parent = scenario({"sim.step_s=x", "sim={step_s: z}"});
  EXPECT_EQ(error_of([&] { parent.root().child("sim").number("step_s"); }),
            "--set sim={step_s: z}: sim.step_s must be a number (got 'z')");
}

TEST(ConfigOverrides, EmptyValueIsNull) {
  const ConfigDocument doc = scenario({"sim.seed="});
  EXPECT_EQ(error_of([&] { doc.root().child("sim").integer("seed", 0, 10); }),
            "--set sim.seed=: sim.seed must be an integer (got null)");
}

TEST(ConfigOverrides, DumpShowsOverriddenTree) {
  const ConfigDocument doc = scenario({"plan.legs.1.speed_mps=0.3", "extra.k=v"});
  const ConfigDocument again = ConfigDocument::parse(doc.dump(), "dump.yaml");
  EXPECT_DOUBLE_EQ(again.root().child("plan").items("legs")[1].number("speed_mps"), 0.3);
  EXPECT_EQ(again.root().child("extra").text("k"), "v");
}

// ------------------------------------------------- hostile documents
//
// Each of these crashed, hung or ran out of memory before the document was
// bounded (docs/scenario.md, "Limits"); each must now be one located line.

// "a: &a [x, x, ...]\nb: &b [*a, *a, ...]\n..." : 9^levels values from a few
// hundred bytes.
std::string laughs(int levels) {
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < levels; ++i) {
    // (Appended piece by piece: g++ 12 warns, wrongly, on "*l" + to_string.)
    const std::string name = std::to_string(i);
    std::string prev = "*l";
    prev += std::to_string(i - 1);
    text += "l";
    text += name;
    text += ": &l";
    text += name;
    text += " [";
    for (int k = 0; k < 9; ++k) {
      if (k > 0) text += ", ";
      text += prev;
    }
    text += "]\n";
  }
  return text;
}

std::string nested_lists(std::size_t levels) {
  return std::string(levels, '[') + std::string(levels, ']');
}

TEST(ConfigHostile, RecursiveAliasRefused) {
  EXPECT_EQ(error_of([] { ConfigDocument::parse("a: &x [*x]\n", "test.yaml"); }),
            "test.yaml:1:8: *x is an alias inside the node it names (a recursive alias): give "
            "the value itself");
  EXPECT_EQ(error_of([] { ConfigDocument::parse("a:\n  b: &m\n    c: *m\n", "test.yaml"); }),
            "test.yaml:3:8: *m is an alias inside the node it names (a recursive alias): give "
            "the value itself");
  EXPECT_EQ(error_of([] { scenario({"chaser.r0_m=&x [1, *x]"}); }),
            "--set chaser.r0_m=&x [1, *x]: *x is an alias inside the node it names (a recursive "
            "alias): give the value itself");
}

TEST(ConfigHostile, AliasExpansionBounded) {
  // 9^4 values: fine. 9^9: refused at the alias where the budget runs out.
  EXPECT_NO_THROW(ConfigDocument::parse(laughs(4), "test.yaml"));
  const std::string what = error_of([] { ConfigDocument::parse(laughs(9), "test.yaml"); });
  EXPECT_EQ(what,
            "test.yaml:5:35: the document holds more than 50000 values once its aliases are "
            "expanded (a scenario holds about 500)");
  // Long text repeated by aliases counts by its expanded size too.
  const std::string text = "a: &t " + std::string(100000, 'z') + "\nb: [" +
                           std::string("*t, *t, *t, *t, *t, *t, *t, *t, *t, *t, *t") + "]\n";
  EXPECT_EQ(error_of([&] { ConfigDocument::parse(text, "test.yaml"); }),
            "test.yaml:2:21: the document holds more than 524288 bytes of text once its "
            "aliases are expanded");
}

TEST(ConfigHostile, DocumentSizeBounded) {
  // Exactly at the limit is fine, one byte more is not.
  std::string text = "a: 1\n#";
  text += std::string(config_limits::kDocumentBytes - text.size(), 'c');
  EXPECT_NO_THROW(ConfigDocument::parse(text, "big.yaml"));
  text += 'c';
  EXPECT_EQ(error_of([&] { ConfigDocument::parse(text, "big.yaml"); }),
            "big.yaml: is larger than 524288 bytes (512 KiB), the limit for a scenario or "
            "campaign");
}

TEST(ConfigHostile, NestingBounded) {
  // The root mapping and 31 lists: 32 levels.
  EXPECT_NO_THROW(ConfigDocument::parse("a: " + nested_lists(31) + "\n", "test.yaml"));
  EXPECT_EQ(error_of([] { ConfigDocument::parse("a: " + nested_lists(32) + "\n", "test.yaml"); }),
            "test.yaml:1:35: the document nests mappings and lists more than 32 levels deep (a "
            "scenario needs 6)");
  // yaml-cpp's own guard said "bad file" after a second of scanning.
  EXPECT_EQ(
      error_of([] { ConfigDocument::parse("a: " + nested_lists(100000) + "\n", "test.yaml"); }),
      "test.yaml:1:35: the document nests mappings and lists more than 32 levels deep (a "
      "scenario needs 6)");
  // Depth after expansion: two shallow halves joined by an alias.
  const std::string halves = "a: &h " + nested_lists(20) + "\nb: " + std::string(20, '[') + "*h" +
                             std::string(20, ']') + "\n";
  EXPECT_EQ(error_of([&] { ConfigDocument::parse(halves, "test.yaml"); }),
            "test.yaml:2:24: the document nests mappings and lists more than 32 levels deep (a "
            "scenario needs 6)");
}

TEST(ConfigHostile, LoneCommaIsASyntaxError) {
  // yaml-cpp's LoadAll never returns on these (memory grows without end).
  EXPECT_EQ(error_of([] { ConfigDocument::parse(",", "test.yaml"); }),
            "test.yaml:1:1: YAML syntax error: unexpected ',' outside a flow list or mapping");
  EXPECT_EQ(error_of([] { ConfigDocument::parse(",\nsim: 1\n", "test.yaml"); }),
            "test.yaml:1:1: YAML syntax error: unexpected ',' outside a flow list or mapping");
  EXPECT_EQ(error_of([] { scenario({"sim.seed=,"}); }),
            "--set sim.seed=,: YAML syntax error: unexpected ',' outside a flow list or mapping");
}

TEST(ConfigHostile, SecondDocumentFoundWithoutLoadAll) {
  EXPECT_EQ(error_of([] { ConfigDocument::parse("a: 1\n...\nb: 2\n", "test.yaml"); }),
            "test.yaml:3:1: only one YAML document is allowed");
  EXPECT_EQ(error_of([] { ConfigDocument::parse("a: 1\n--- [x]\n", "test.yaml"); }),
            "test.yaml:2:5: only one YAML document is allowed");
  // One document with its markers is fine.
  EXPECT_NO_THROW(ConfigDocument::parse("---\na: 1\n...\n", "test.yaml"));
}

TEST(ConfigHostile, MergeKeyRefusedByName) {
  EXPECT_EQ(error_of([] { ConfigDocument::parse("base: &b {k: 1}\nx:\n  <<: *b\n", "t.yaml"); }),
            "t.yaml:3:3: x.<< is a merge key, which rvdsim does not support: write the keys out "
            "(an alias can give a whole mapping: key: *name)");
  EXPECT_EQ(error_of([] { scenario({"chaser={<<: {mass_kg: 1}}"}); }),
            "--set chaser={<<: {mass_kg: 1}}: chaser.<< is a merge key, which rvdsim does not "
            "support: write the keys out (an alias can give a whole mapping: key: *name)");
}

TEST(ConfigHostile, KeyPathBounded) {
  // 60 000 levels took 95 s and 14 GB and gave a 120 KB message.
  std::string deep = "a";
  for (int i = 1; i < 60000; ++i) deep += ".a";
  const std::string what = error_of([&] { scenario({deep + "=1"}); });
  EXPECT_LT(what.size(), 300u) << what;
  EXPECT_NE(what.find(": the key path is 119999 characters long; at most 256"), std::string::npos)
      << what;
  std::string levels = "a";
  for (int i = 1; i < 33; ++i) levels += ".a";
  EXPECT_EQ(error_of([&] { scenario({levels + "=1"}); }),
            "--set " + levels + "=1: the key path has 33 levels; at most 32");
  // The value nests too: the created levels count.
  EXPECT_EQ(error_of([] { scenario({"x.y=" + nested_lists(31)}); }),
            "--set x.y=" + nested_lists(31) +
                ": the scenario would nest mappings and lists more than 32 levels deep");
}

TEST(ConfigHostile, OverridesTogetherBounded) {
  // Each value alone is within the budget; the tree they make is not.
  std::string many = "[1";
  for (int i = 1; i < 30000; ++i) many += ",1";
  many += "]";
  EXPECT_NO_THROW(scenario({"x=" + many}));
  const std::string what = error_of([&] { scenario({"x=" + many, "y=" + many}); });
  EXPECT_EQ(what.rfind("--set y=[1,1,1", 0), 0u) << what.substr(0, 200);
  const std::string tail =
      ": the scenario would hold more than 50000 values or 524288 bytes of text";
  ASSERT_GT(what.size(), tail.size());
  EXPECT_EQ(what.substr(what.size() - tail.size()), tail);
  EXPECT_LT(what.size(), 300u);
}

TEST(ConfigHostile, ControlCharactersStayOnOneLine) {
  const ConfigDocument doc = ConfigDocument::parse("\"a\\nb\": 1\n", "test.yaml");
  EXPECT_EQ(error_of([&] { doc.check_unused(); }), "test.yaml:1:1: a\\nb is not a known key");
  EXPECT_EQ(error_of([] { scenario({"sim.seed=\"x\ny\"\n---\nz"}); }),
            "--set sim.seed=\"x\\ny\"\\n---\\nz: only one YAML document is allowed");
}

// ------------------------------------------------------- anchors, aliases

const char* const kAliased =
    "defaults: &d {k: 1, list: [1, 2]}\n"  // 1
    "a: *d\n"                              // 2
    "b: *d\n"                              // 3
    "s: &s 5\n"                            // 4
    "t: *s\n";                             // 5

TEST(ConfigAliases, ReadThroughAliases) {
  const ConfigDocument doc = ConfigDocument::parse(kAliased, "test.yaml");
  EXPECT_DOUBLE_EQ(doc.root().child("b").number("k"), 1.0);
  EXPECT_DOUBLE_EQ(doc.root().number("t"), 5.0);
  // A problem inside an aliased value is placed at the anchored text.
  EXPECT_EQ(error_of([&] { doc.root().child("b").text("nope"); }),
            "test.yaml:1:11: b.nope is required");
  // The dump writes every alias out.
  EXPECT_EQ(doc.dump(),
            "defaults: {k: 1, list: [1, 2]}\na: {k: 1, list: [1, 2]}\nb: {k: 1, list: [1, 2]}\ns: "
            "5\nt: 5\n");
}

TEST(ConfigAliases, OverrideThroughAliasChangesThatKeyAlone) {
  // Before, each of these changed defaults, a and b (or s and t) together.
  const ConfigDocument doc =
      ConfigDocument::parse(kAliased, "test.yaml", {"b.k=2", "a.list.1=7", "t=6"});
  const ConfigNode root = doc.root();
  EXPECT_DOUBLE_EQ(root.child("defaults").number("k"), 1.0);
  EXPECT_DOUBLE_EQ(root.child("a").number("k"), 1.0);
  EXPECT_DOUBLE_EQ(root.child("b").number("k"), 2.0);
  EXPECT_EQ(root.child("defaults").numbers("list", 2), (std::vector<double>{1, 2}));
  EXPECT_EQ(root.child("a").numbers("list", 2), (std::vector<double>{1, 7}));
  EXPECT_EQ(root.child("b").numbers("list", 2), (std::vector<double>{1, 2}));
  EXPECT_DOUBLE_EQ(root.number("s"), 5.0);
  EXPECT_DOUBLE_EQ(root.number("t"), 6.0);
  // The anchor itself is a key like any other.
  const ConfigDocument anchor = ConfigDocument::parse(kAliased, "test.yaml", {"defaults.k=3"});
  EXPECT_DOUBLE_EQ(anchor.root().child("defaults").number("k"), 3.0);
  EXPECT_DOUBLE_EQ(anchor.root().child("a").number("k"), 1.0);
  // The copies made on the way keep their places in the file.
  EXPECT_EQ(error_of([&] { root.child("b").text("nope"); }), "test.yaml:1:11: b.nope is required");
  EXPECT_EQ(error_of([&] { root.child("a").numbers("list", 3); }),
            "test.yaml:1:27: a.list must be a list of 3 numbers");
  EXPECT_EQ(error_of([&] { root.text("nope"); }), "test.yaml:1:1: nope is required");
  EXPECT_EQ(error_of([&] { root.child("b").child("k"); }), "--set b.k=2: b.k must be a mapping");
}

TEST(ConfigAliases, OverrideKeepsStyleAndOrder) {
  // The path's mappings and lists are rebuilt; the dump must not change but
  // for the value.
  const ConfigDocument plain = scenario();
  const ConfigDocument set = scenario({"plan.legs.0.hold_s=10", "plan.weights.1=2.5"});
  EXPECT_EQ(set.dump(), plain.dump());
}

}  // namespace
}  // namespace rvd

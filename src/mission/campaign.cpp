#include "mission/campaign.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>
#ifdef RVDSIM_HAVE_MPI
#include <mpi.h>
#endif
#ifdef RVDSIM_HAVE_HDF5
#include <hdf5.h>
#endif

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "common/config.h"
#include "common/error.h"
#include "common/interrupt.h"
#include "common/line_file.h"
#include "common/rng.h"
#include "common/rotation.h"

namespace rvd {
namespace {

namespace fs = std::filesystem;

constexpr const char* kClasses[] = {"orbital", "configuration", "actuators", "sensors", "buffers"};

// Whole numbers below 1e15 without an exponent (an integer key accepts them).
std::string number_text(double v) {
  return shortest_number_text(v, 1e15);
}

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

// Bounds of a distribution's parameters (min, max, mean, sigma, round_to):
// far beyond every scenario key's range (docs/scenario.md, "Validation"),
// and near enough to zero that max - min and every draw stay finite.
constexpr double kMaxDistributionValue = 1e15;

// One scalar distribution from the keys of `node` (component `axis` of
// per-axis lists, or the scalar). `axis` < 0: scalars only.
ScalarDistribution read_scalar(const ConfigNode& node, const std::string& kind, int axis) {
  const Range bounded = Range::between(-kMaxDistributionValue, kMaxDistributionValue);
  auto value = [&](const std::string& key) -> double {
    if (axis >= 0 && node.is_list(key)) {
      return node.numbers(key, 3, bounded)[static_cast<std::size_t>(axis)];
    }
    return node.number(key, bounded);
  };
  auto value_or = [&](const std::string& key, double fallback) {
    return node.has(key) ? value(key) : fallback;
  };
  ScalarDistribution d;
  const std::string at = axis >= 0 ? " (axis " + std::to_string(axis) + ")" : "";
  if (kind == "uniform" || kind == "uniform_integer") {
    d.kind = kind == "uniform" ? ScalarDistribution::Kind::kUniform
                               : ScalarDistribution::Kind::kUniformInteger;
    d.min = value("min");
    d.max = value("max");
    if (d.max < d.min) node.fail("max", "must be >= min" + at);
    if (d.kind == ScalarDistribution::Kind::kUniformInteger &&
        (d.min != std::floor(d.min) || d.max != std::floor(d.max))) {
      node.fail("min", "min and max of uniform_integer must be whole numbers" + at);
    }
  } else if (kind == "normal" || kind == "truncated_normal") {
    d.kind = kind == "normal" ? ScalarDistribution::Kind::kNormal
                              : ScalarDistribution::Kind::kTruncatedNormal;
    d.mean = value_or("mean", 0.0);
    d.sigma = value("sigma");
    if (d.sigma < 0.0) node.fail("sigma", "must be >= 0" + at);
    if (d.kind == ScalarDistribution::Kind::kTruncatedNormal) {
      d.min = value("min");
      d.max = value("max");
      if (!(d.min < d.max)) node.fail("max", "must be > min" + at);
      if (d.sigma <= 0.0) node.fail("sigma", "must be > 0 for truncated_normal" + at);
      // Rejection sampling: the kept interval must hold a usable share of the
      // normal's mass.
      const double mass =
          normal_cdf((d.max - d.mean) / d.sigma) - normal_cdf((d.min - d.mean) / d.sigma);
      if (mass < 0.01) {
        node.fail("min", "[min, max] keeps less than 1 % of the normal distribution" + at);
      }
    }
  } else {
    node.fail("distribution", "'" + kind + "' is not a distribution of one number");
  }
  return d;
}

// magnitude / angle_deg: a nested mapping with its own distribution.
ScalarDistribution read_length(const ConfigNode& parent, const std::string& key) {
  const ConfigNode n = parent.child(key);
  const std::string kind =
      n.choice("distribution", {"uniform", "normal", "truncated_normal", "uniform_integer"});
  ScalarDistribution d = read_scalar(n, kind, -1);
  if (d.kind == ScalarDistribution::Kind::kNormal) {
    n.fail("distribution", "must be bounded below by 0 (uniform or truncated_normal)");
  }
  if (d.min < 0.0) n.fail("min", "must be >= 0");
  return d;
}

std::optional<double> scalar_number(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

// The nominal value of a dispersed key: 1, 3 or 9 numbers, or empty when
// the key is absent (or not numeric).
std::vector<double> numbers_of(const YAML::Node& n) {
  std::vector<double> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (const auto v = scalar_number(n)) return {*v};
  if (!n.IsSequence() || n.size() != 3) return out;
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node item = n[i];
    if (const auto v = scalar_number(item)) {
      out.push_back(*v);
    } else if (item.IsSequence() && item.size() == 3) {
      for (std::size_t j = 0; j < 3; ++j) {
        const auto w = scalar_number(item[j]);
        if (!w) return {};
        out.push_back(*w);
      }
    } else {
      return {};
    }
  }
  if (out.size() != 3 && out.size() != 9) return {};
  return out;
}

Vec3 random_direction(Rng& rng) {
  for (;;) {
    const Vec3 v(rng.normal(), rng.normal(), rng.normal());
    const double n = v.norm();
    if (n > 1e-12) return v / n;
  }
}

nlohmann::ordered_json json_of(const std::vector<double>& v) {
  if (v.size() == 1) return v[0];
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  if (v.size() == 9) {
    for (int r = 0; r < 3; ++r) a.push_back({v[3 * r], v[3 * r + 1], v[3 * r + 2]});
    return a;
  }
  for (double x : v) a.push_back(x);
  return a;
}

std::string yaml_of(const std::vector<double>& v) {
  if (v.size() == 1) return number_text(v[0]);
  std::string s = "[";
  if (v.size() == 9) {
    for (int r = 0; r < 3; ++r) {
      s += (r ? ", [" : "[") + number_text(v[3 * r]) + ", " + number_text(v[3 * r + 1]) + ", " +
           number_text(v[3 * r + 2]) + "]";
    }
  } else {
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number_text(v[i]);
  }
  return s + "]";
}

}  // namespace

// ------------------------------------------------------------ distributions

double ScalarDistribution::draw(Rng& rng) const {
  switch (kind) {
    case Kind::kUniform:
      return rng.uniform(min, max);
    case Kind::kNormal:
      return rng.normal(mean, sigma);
    case Kind::kTruncatedNormal:
      for (;;) {
        const double x = rng.normal(mean, sigma);
        if (x >= min && x <= max) return x;
      }
    case Kind::kUniformInteger: {
      const auto span = static_cast<std::uint64_t>(max - min) + 1;
      // Lemire-free but unbiased enough: reject the top partial block.
      const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;
      for (;;) {
        const std::uint64_t u = rng.next_u64();
        if (u < limit) return min + static_cast<double>(u % span);
      }
    }
  }
  return 0.0;
}

// ----------------------------------------------------------------- loading

Campaign load_campaign(const std::string& file,
                       const std::vector<std::string>& scenario_overrides) {
  const ConfigDocument doc = ConfigDocument::load(file);
  const ConfigNode root = doc.root();
  Campaign c;
  c.file = file;
  const ConfigNode head = root.child("campaign");
  c.name = head.text("name", fs::path(file).stem().string());
  const fs::path scenario(head.text("scenario"));
  c.scenario_file = scenario.is_absolute()
                        ? scenario.string()
                        : (fs::path(file).parent_path() / scenario).lexically_normal().string();
  // Stated limit 2^63 - 1: campaign.h5 stores the seed as a signed 64-bit
  // attribute (each run's own sim.seed is drawn below 2^63 as well).
  c.seed = head.unsigned_integer("seed", INT64_MAX);
  c.runs = head.integer("runs", 1, 100000000);
  if (head.has("set")) {
    for (const ConfigNode& item : head.items("set")) c.overrides.push_back(item.as_text());
  }
  for (const auto& o : scenario_overrides) c.overrides.push_back(o);

  const ConfigNode dispersions = root.child("dispersions");
  std::set<std::string> paths;
  for (const char* klass : kClasses) {
    if (!dispersions.has(klass)) continue;
    for (const ConfigNode& e : dispersions.items(klass)) {
      Dispersion d;
      d.klass = klass;
      d.where = e.where();
      d.path = e.text("path");
      if (d.path == "sim.seed") e.fail("path", "sim.seed is drawn by the campaign for every run");
      if (!paths.insert(d.path).second) e.fail("path", "'" + d.path + "' is dispersed twice");
      d.distribution = e.choice("distribution", {"uniform", "normal", "truncated_normal",
                                                 "uniform_integer", "direction", "rotation"});
      const std::string apply = e.choice("apply", "add", {"add", "scale", "set"});
      d.apply = apply == "add"     ? Dispersion::Apply::kAdd
                : apply == "scale" ? Dispersion::Apply::kScale
                                   : Dispersion::Apply::kSet;
      d.round_to = e.number("round_to", 0.0, Range::between(0.0, kMaxDistributionValue));
      if (d.distribution == "direction") {
        d.form = Dispersion::Form::kDirection;
        d.magnitude = read_length(e, "magnitude");
        if (d.apply == Dispersion::Apply::kScale)
          e.fail("apply", "must be add or set for direction");
      } else if (d.distribution == "rotation") {
        d.form = Dispersion::Form::kRotation;
        d.magnitude = read_length(e, "angle_deg");
        if (d.apply != Dispersion::Apply::kAdd) e.fail("apply", "must be add for rotation");
      } else {
        bool per_axis = false;
        for (const char* k : {"min", "max", "mean", "sigma"}) per_axis |= e.is_list(k);
        if (per_axis) {
          d.form = Dispersion::Form::kPerAxis;
          for (int a = 0; a < 3; ++a) d.axes.push_back(read_scalar(e, d.distribution, a));
        } else {
          d.form = Dispersion::Form::kScalar;
          d.axes.push_back(read_scalar(e, d.distribution, -1));
        }
      }
      c.dispersions.push_back(std::move(d));
    }
  }
  doc.check_unused();

  // Against the scenario: shapes, then run 0 as a whole.
  const ConfigDocument sdoc = ConfigDocument::load(c.scenario_file, c.overrides);
  const YAML::Node tree = YAML::Load(sdoc.dump());
  for (Dispersion& d : c.dispersions) {
    const std::vector<double> nominal = numbers_of(find_key_path(tree, d.path));
    d.nominal = nominal;
    auto bad = [&](const std::string& why) {
      throw ConfigError(d.where + ": dispersion of " + d.path + ": " + why);
    };
    if (nominal.empty() && d.apply != Dispersion::Apply::kSet) {
      bad("the scenario has no numeric value there to " +
          std::string(d.apply == Dispersion::Apply::kAdd ? "add to" : "scale") +
          " (give its nominal value in campaign.set, or use apply: set)");
    }
    const std::size_t n = nominal.empty() ? 0 : nominal.size();
    switch (d.form) {
      case Dispersion::Form::kScalar:
        if (n == 9) {
          if (d.apply != Dispersion::Apply::kScale) bad("a 3x3 matrix can only be scaled");
          d.form = Dispersion::Form::kMatrixScale;
        } else if (n == 3) {
          // One distribution for each of the three components.
          d.form = Dispersion::Form::kPerAxis;
          d.axes = {d.axes[0], d.axes[0], d.axes[0]};
        }
        break;
      case Dispersion::Form::kPerAxis:
        if (n != 0 && n != 3) bad("per-axis parameters need a list of 3 numbers in the scenario");
        break;
      case Dispersion::Form::kDirection:
        if (n != 0 && n != 3) bad("direction needs a list of 3 numbers in the scenario");
        break;
      case Dispersion::Form::kRotation:
        if (n != 3) bad("rotation needs a rotation vector [x, y, z] in the scenario");
        if (d.path.size() < 4 || d.path.compare(d.path.size() - 4, 4, "_deg") != 0) {
          bad("rotation applies to rotation vectors in degrees (keys ending in _deg)");
        }
        break;
      case Dispersion::Form::kMatrixScale:
        break;
    }
  }
  try {
    (void)dispersed_scenario(c, draw_run(c, 0));
  } catch (const ConfigError& e) {
    throw ConfigError(file + ": run 0's dispersed scenario is invalid: " + e.what());
  }
  return c;
}

// ------------------------------------------------------------------- draws

std::uint64_t run_sim_seed(std::uint64_t campaign_seed, std::int64_t index) {
  Rng rng(campaign_seed, "mc.run." + std::to_string(index));
  return rng.next_u64() >> 1;  // sim.seed is a non-negative 64-bit integer
}

std::vector<std::string> RunDraw::overrides() const {
  std::vector<std::string> out{"sim.seed=" + std::to_string(sim_seed)};
  for (const DrawnValue& v : values) out.push_back(v.override_text);
  return out;
}

RunDraw draw_run(const Campaign& c, std::int64_t index) {
  RunDraw r;
  r.index = index;
  r.sim_seed = run_sim_seed(c.seed, index);
  for (const Dispersion& d : c.dispersions) {
    Rng rng(c.seed, "mc.dispersion." + std::to_string(index) + "." + d.path);
    const std::vector<double>& nominal = d.nominal;
    std::vector<double> drawn;  // offsets, factors or the set value
    std::vector<double> value;
    switch (d.form) {
      case Dispersion::Form::kScalar:
      case Dispersion::Form::kMatrixScale:
        drawn = {d.axes[0].draw(rng)};
        break;
      case Dispersion::Form::kPerAxis:
        for (const auto& a : d.axes) drawn.push_back(a.draw(rng));
        break;
      case Dispersion::Form::kDirection: {
        const Vec3 u = random_direction(rng);
        const double m = d.magnitude.draw(rng);
        drawn = {m * u.x(), m * u.y(), m * u.z()};
        break;
      }
      case Dispersion::Form::kRotation: {
        const Vec3 u = random_direction(rng);
        const double a = d.magnitude.draw(rng);
        drawn = {a * u.x(), a * u.y(), a * u.z()};
        break;
      }
    }
    if (d.form == Dispersion::Form::kRotation) {
      const Vec3 nom(nominal[0], nominal[1], nominal[2]);
      const Vec3 dr(drawn[0], drawn[1], drawn[2]);
      // The nominal rotation followed by the drawn one about the rotated axes.
      const Quat q =
          quat_from_rotation_vector(nom * kDegToRad) * quat_from_rotation_vector(dr * kDegToRad);
      const Vec3 v = rotation_vector(q.normalized()) * kRadToDeg;
      value = {v.x(), v.y(), v.z()};
    } else if (d.form == Dispersion::Form::kMatrixScale) {
      for (double x : nominal) value.push_back(x * (1.0 + drawn[0]));
    } else {
      value = drawn;
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (d.apply == Dispersion::Apply::kAdd) value[i] = nominal[i] + drawn[i];
        if (d.apply == Dispersion::Apply::kScale) value[i] = nominal[i] * (1.0 + drawn[i]);
      }
    }
    if (d.round_to > 0.0) {
      for (double& x : value) x = std::round(x / d.round_to) * d.round_to;
    }
    DrawnValue v;
    v.klass = d.klass;
    v.path = d.path;
    v.override_text = d.path + "=" + yaml_of(value);
    v.value = json_of(value);
    v.offset = json_of(drawn);
    r.values.push_back(std::move(v));
  }
  return r;
}

Scenario dispersed_scenario(const Campaign& c, const RunDraw& draw) {
  std::vector<std::string> truth = c.overrides;
  std::vector<std::string> design = c.overrides;
  truth.push_back("sim.seed=" + std::to_string(draw.sim_seed));
  design.push_back(truth.back());
  bool truth_only = false;
  for (const DrawnValue& v : draw.values) {
    truth.push_back(v.override_text);
    if (v.path.rfind("gnc.", 0) == 0) {
      design.push_back(v.override_text);
    } else {
      truth_only = true;
    }
  }
  Scenario s = load_scenario(c.scenario_file, truth);
  if (truth_only) {
    // The flight software's knowledge is the as-designed vehicle.
    const Scenario as_designed = load_scenario(c.scenario_file, design);
    s.gnc = as_designed.gnc;
  }
  return s;
}

std::string dispersions_json(const Campaign& c, const RunDraw& draw) {
  nlohmann::ordered_json j;
  j["campaign"] = c.name;
  j["run"] = draw.index;
  j["campaign_seed"] = c.seed;
  j["sim_seed"] = draw.sim_seed;
  j["campaign_overrides"] = c.overrides;
  nlohmann::ordered_json values = nlohmann::ordered_json::array();
  for (const DrawnValue& v : draw.values) {
    values.push_back(
        {{"class", v.klass}, {"path", v.path}, {"value", v.value}, {"drawn", v.offset}});
  }
  j["dispersions"] = values;
  j["overrides"] = draw.overrides();
  return j.dump(2) + "\n";
}

// ------------------------------------------------------------------ runner

std::string run_folder_name(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06lld", static_cast<long long>(index));
  return buf;
}

namespace {

// A file of a run folder still under its temporary name (the folder is
// renamed when complete): written and closed, checked (IoError).
void write_text(const fs::path& file, const std::string& text) {
  write_file(file, text);
}

// Write to a temporary name, then rename: readers never see half a file.
void write_atomically(const fs::path& file, const std::string& text) {
  write_file_atomically(file, text);
}

bool run_finished(const fs::path& runs_dir, std::int64_t index) {
  std::error_code ec;
  return fs::exists(runs_dir / run_folder_name(index) / "summary.json", ec);
}

// Summary of a run that could not fly (its dispersed scenario is invalid,
// or the run stopped on an error): a failure with its cause.
std::string failed_summary(const Campaign& c, const RunDraw& draw, const std::string& reason,
                           const std::string& message) {
  nlohmann::ordered_json j;
  j["scenario"] = c.scenario_file;
  j["seed"] = draw.sim_seed;
  j["docked"] = false;
  j["end_reason"] = reason;
  j["error"] = message;
  j["propellant_kg"] = nullptr;
  j["contact"] = {{"happened", false}};
  return j.dump(2) + "\n";
}

// trajectory.csv of a run folder: the true relative trajectory every 10 s,
// nine significant digits (0.1 mm at 30 km), for the bundle plots.
constexpr double kTrajectoryPeriodS = 10.0;

std::string trajectory_csv(const RunResult& r) {
  std::string out =
      "time_s,r_CT_H_x_m,r_CT_H_y_m,r_CT_H_z_m,v_CT_H_x_mps,v_CT_H_y_mps,v_CT_H_z_mps,"
      "propellant_kg\n";
  char buf[256];
  for (const auto& p : r.trajectory) {
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", p.time_s,
                  p.r_CT_H_m.x(), p.r_CT_H_m.y(), p.r_CT_H_m.z(), p.v_CT_H_mps.x(),
                  p.v_CT_H_mps.y(), p.v_CT_H_mps.z(), p.propellant_kg);
    out += buf;
  }
  return out;
}

struct RunFiles {
  std::string trajectory;
  std::string summary;
  std::string dispersions;
  std::string scenario_yaml;
  bool docked = false;
  double wall_time_s = 0.0;
};

RunFiles execute_run(const Campaign& c, std::int64_t index) {
  RunFiles f;
  const RunDraw draw = draw_run(c, index);
  f.dispersions = dispersions_json(c, draw);
  try {
    const Scenario s = dispersed_scenario(c, draw);
    f.scenario_yaml = s.resolved_yaml + "\n";
    RunOptions options;
    options.trajectory_period_s = kTrajectoryPeriodS;
    const RunResult r = run_mission(s, options);
    f.summary = summary_json(s, r);
    f.trajectory = trajectory_csv(r);
    f.docked = r.docked;
    f.wall_time_s = r.wall_time_s;
  } catch (const ConfigError& e) {
    f.summary = failed_summary(c, draw, "invalid scenario", e.what());
  } catch (const Interrupted&) {
    // Not a result of the run: it is not stored, and a resume flies it.
    throw;
  } catch (const std::exception& e) {
    f.summary = failed_summary(c, draw, "error", e.what());
  }
  return f;
}

void store_run(const fs::path& runs_dir, std::int64_t index, const RunFiles& f) {
  const std::string name = run_folder_name(index);
  const std::string tag = ".tmp." + std::to_string(::getpid());
  const fs::path tmp = runs_dir / ("." + name + tag);
  // Leftovers of an interrupted process for this run (one index is flown by
  // one process at a time).
  const std::string stale = "." + name + ".";
  std::vector<fs::path> leftovers;
  for (const auto& e : fs::directory_iterator(runs_dir)) {
    if (e.path().filename().string().rfind(stale, 0) == 0) leftovers.push_back(e.path());
  }
  for (const auto& p : leftovers) fs::remove_all(p);
  fs::create_directories(tmp);
  write_text(tmp / "dispersions.json", f.dispersions);
  if (!f.scenario_yaml.empty()) write_text(tmp / "scenario.yaml", f.scenario_yaml);
  if (!f.trajectory.empty()) write_text(tmp / "trajectory.csv", f.trajectory);
  write_text(tmp / "summary.json", f.summary);
  const fs::path final_dir = runs_dir / name;
  std::error_code ec;
  if (fs::exists(final_dir, ec)) {
    // A forced re-run replaces the old folder; the old one is moved aside
    // first, so the name always holds a complete run.
    const fs::path old = runs_dir / ("." + name + ".old" + tag);
    fs::remove_all(old);
    fs::rename(final_dir, old);
    fs::rename(tmp, final_dir);
    fs::remove_all(old);
  } else {
    fs::rename(tmp, final_dir);
  }
}

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", t);
  }
  return buf;
}

class Progress {
 public:
  Progress(bool enabled, std::int64_t total, std::int64_t skipped)
      : enabled_(enabled), total_(total), skipped_(skipped), tty_(::isatty(2) != 0) {
    start_ = std::chrono::steady_clock::now();
    last_ = start_;
  }
  void done(bool failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (failed) ++failed_;
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool last = done_ == total_;
    if (!tty_ && !last && now - last_ < std::chrono::seconds(10)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
    const double left = rate > 0 ? static_cast<double>(total_ - done_) / rate : NAN;
    std::fprintf(
        stderr,
        "%srvdsim mc: %lld/%lld runs done (%lld skipped), %lld failed, %.2f runs/min, %s left%s",
        tty_ ? "\r" : "", static_cast<long long>(done_), static_cast<long long>(total_),
        static_cast<long long>(skipped_), static_cast<long long>(failed_), rate * 60.0,
        duration_text(left).c_str(), tty_ && !last ? "   " : "\n");
    std::fflush(stderr);
  }
  std::int64_t failed() const { return failed_; }

 private:
  std::mutex mutex_;
  bool enabled_;
  std::int64_t total_, skipped_;
  bool tty_;
  std::int64_t done_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

namespace {

struct Plan {
  std::vector<std::int64_t> todo;
  std::int64_t skipped = 0;
};

// The runs of the range still to fly; a finished run of the folder must be
// a run of this campaign.
Plan plan_runs(const Campaign& c, const CampaignOptions& o, const fs::path& runs_dir) {
  Plan p;
  for (std::int64_t i = o.first; i < o.last; ++i) {
    if (!o.force && run_finished(runs_dir, i)) {
      const fs::path file = runs_dir / run_folder_name(i) / "dispersions.json";
      std::ifstream in(file, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      if (text.str() != dispersions_json(c, draw_run(c, i))) {
        throw ConfigError(file.string() +
                          ": this run was made by another campaign, seed or --set options; "
                          "give another output folder (-o) or remove it");
      }
      ++p.skipped;
    } else {
      p.todo.push_back(i);
    }
  }
  return p;
}

struct Flown {
  std::int64_t ran = 0;
  double wall_sum_s = 0.0;
};

// Flies the runs `next` hands out (nullopt: no more) on `jobs` threads;
// `done` is told each run's outcome. The first exception stops every thread
// after its current run and is rethrown.
Flown fly(const Campaign& c, const fs::path& runs_dir, int jobs,
          const std::function<std::optional<std::int64_t>()>& next,
          const std::function<void(bool docked)>& done) {
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr error;
  Flown flown;
  auto worker = [&] {
    // A signal stops the dispatch of new runs; the runs in flight stop at
    // their next step (run_mission), are not stored, and a resume flies them.
    while (!stop && !interrupt_requested()) {
      try {
        const std::optional<std::int64_t> i = next();
        if (!i) return;
        const RunFiles f = execute_run(c, *i);
        store_run(runs_dir, *i, f);
        {
          std::lock_guard<std::mutex> lock(mutex);
          ++flown.ran;
          flown.wall_sum_s += f.wall_time_s;
        }
        done(f.docked);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  if (jobs <= 1) {
    worker();
  } else {
    std::vector<std::thread> threads;
    for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
    for (auto& t : threads) t.join();
  }
  const int signal = interrupt_signal();
  bool interrupted = signal != 0;
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const Interrupted&) {
      interrupted = true;
    } catch (...) {
      if (!interrupted) throw;
    }
  }
  if (interrupted) {
    throw Interrupted(signal, "interrupted by " + signal_name(signal) + " after " +
                                  std::to_string(flown.ran) +
                                  " runs of this session; the runs not finished are flown again "
                                  "by the same command");
  }
  return flown;
}

}  // namespace

CampaignOutcome run_campaign(const Campaign& c, const CampaignOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path runs_dir = fs::path(o.output_dir) / "runs";
  fs::create_directories(runs_dir);
  const Plan plan = plan_runs(c, o, runs_dir);
  Progress progress(o.progress, static_cast<std::int64_t>(plan.todo.size()), plan.skipped);
  std::atomic<std::size_t> k{0};
  const Flown flown = fly(
      c, runs_dir, std::max(1, std::min<int>(o.jobs, static_cast<int>(plan.todo.size()))),
      [&]() -> std::optional<std::int64_t> {
        const std::size_t i = k.fetch_add(1);
        if (i >= plan.todo.size()) return std::nullopt;
        return plan.todo[i];
      },
      [&](bool docked) { progress.done(!docked); });
  write_campaign_aggregate(c, o.output_dir);
  CampaignOutcome out;
  out.ran = flown.ran;
  out.skipped = plan.skipped;
  out.failed = progress.failed();
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.mean_run_wall_time_s = out.ran > 0 ? flown.wall_sum_s / static_cast<double>(out.ran) : 0.0;
  return out;
}

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

#ifdef RVDSIM_HAVE_MPI
namespace {

// Waits for a request without MPI's busy polling, which would take a core
// from the runs.
void wait_quietly(MPI_Request& request) {
  int flag = 0;
  for (;;) {
    MPI_Test(&request, &flag, MPI_STATUS_IGNORE);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// On the other ranks: what the thread's previous run gave, sent with its
// next request (0 none, 1 docked, 2 not docked) for rank 0's progress line.
thread_local std::int64_t previous_outcome = 0;

CampaignOutcome run_campaign_ranks(const Campaign& c, const CampaignOptions& o, int rank,
                                   int size) {
  constexpr int kRequest = 1, kReply = 2;
  const auto start = std::chrono::steady_clock::now();
  const fs::path runs_dir = fs::path(o.output_dir) / "runs";
  CampaignOutcome out;
  const int jobs = std::max(1, o.jobs);
  if (rank == 0) {
    fs::create_directories(runs_dir);
    const Plan plan = plan_runs(c, o, runs_dir);
    Progress progress(o.progress, static_cast<std::int64_t>(plan.todo.size()), plan.skipped);
    std::mutex mutex;
    std::size_t k = 0;
    auto take = [&]() -> std::optional<std::int64_t> {
      std::lock_guard<std::mutex> lock(mutex);
      if (k >= plan.todo.size() || interrupt_requested()) return std::nullopt;
      return plan.todo[k++];
    };
    Flown local;
    std::exception_ptr error;
    std::thread flying([&] {
      try {
        local = fly(c, runs_dir, jobs, take, [&](bool docked) { progress.done(!docked); });
      } catch (...) {
        error = std::current_exception();
      }
    });
    // Dynamic assignment: every thread of every other rank asks rank 0 for
    // its next run; rank 0 serves until each of them has been told "none".
    std::int64_t remote_threads = static_cast<std::int64_t>(size - 1) * jobs;
    while (remote_threads > 0) {
      std::int64_t message = 0;
      MPI_Status status;
      MPI_Request request;
      MPI_Irecv(&message, 1, MPI_INT64_T, MPI_ANY_SOURCE, kRequest, MPI_COMM_WORLD, &request);
      int flag = 0;
      for (;;) {
        MPI_Test(&request, &flag, &status);
        if (flag) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      if (message != 0) progress.done(message == 2);
      const std::optional<std::int64_t> i = take();
      const std::int64_t reply = i ? *i : -1;
      if (!i) --remote_threads;
      MPI_Send(&reply, 1, MPI_INT64_T, status.MPI_SOURCE, kReply, MPI_COMM_WORLD);
    }
    flying.join();
    if (error) std::rethrow_exception(error);
    MPI_Request barrier;
    MPI_Ibarrier(MPI_COMM_WORLD, &barrier);
    wait_quietly(barrier);
    write_campaign_aggregate(c, o.output_dir);
    out.ran = static_cast<std::int64_t>(plan.todo.size());
    out.skipped = plan.skipped;
    out.failed = progress.failed();
    out.mean_run_wall_time_s =
        local.ran > 0 ? local.wall_sum_s / static_cast<double>(local.ran) : 0.0;
  } else {
    std::mutex mpi;  // MPI_THREAD_SERIALIZED: one call at a time
    auto ask = [&]() -> std::optional<std::int64_t> {
      std::lock_guard<std::mutex> lock(mpi);
      std::int64_t message = previous_outcome, reply = -1;
      previous_outcome = 0;
      MPI_Send(&message, 1, MPI_INT64_T, 0, kRequest, MPI_COMM_WORLD);
      MPI_Request request;
      MPI_Irecv(&reply, 1, MPI_INT64_T, 0, kReply, MPI_COMM_WORLD, &request);
      wait_quietly(request);
      if (reply < 0) return std::nullopt;
      return reply;
    };
    fly(c, runs_dir, jobs, ask, [](bool docked) { previous_outcome = docked ? 1 : 2; });
    MPI_Request barrier;
    MPI_Ibarrier(MPI_COMM_WORLD, &barrier);
    wait_quietly(barrier);
    out.primary = false;
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

CampaignOutcome run_campaign_mpi(const Campaign& c, const CampaignOptions& o) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  try {
    if (provided < MPI_THREAD_SERIALIZED) {
      throw RuntimeError("the MPI library does not offer MPI_THREAD_SERIALIZED");
    }
    CampaignOutcome out = size == 1 ? run_campaign(c, o) : run_campaign_ranks(c, o, rank, size);
    MPI_Finalize();
    return out;
  } catch (const std::exception& e) {
    // The other ranks would wait for this one for ever: stop them all.
    const bool config = dynamic_cast<const ConfigError*>(&e) != nullptr;
    const auto* interrupted = dynamic_cast<const Interrupted*>(&e);
    std::fprintf(stderr, "rvdsim: %s%s (MPI rank %d)\n",
                 config || interrupted ? "" : "error: ", e.what(), rank);
    MPI_Abort(MPI_COMM_WORLD, config        ? 2
                              : interrupted ? interrupted->exit_code()
                              : dynamic_cast<const IoError*>(&e) != nullptr ? 4
                                                                            : 1);
  }
  return {};
}
#else
CampaignOutcome run_campaign_mpi(const Campaign&, const CampaignOptions&) {
  throw RuntimeError(
      "started by mpirun, but this rvdsim was built without MPI "
      "(install libopenmpi-dev and rebuild)");
}
#endif

// ---------------------------------------------------------------- aggregate

std::pair<double, double> wilson_interval(std::int64_t k, std::int64_t n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double percentile_sorted(const std::vector<double>& v, double p) {
  if (v.empty()) return NAN;
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

namespace {

struct Sample {
  std::int64_t run;
  std::uint64_t seed;
  double value;
};

// mean, sigma, percentiles and the worst runs (largest values) of a metric.
nlohmann::ordered_json stats_of(std::vector<Sample> s, std::size_t worst = 5) {
  nlohmann::ordered_json j;
  j["samples"] = s.size();
  if (s.empty()) return j;
  std::vector<double> v;
  double sum = 0.0;
  for (const auto& x : s) {
    v.push_back(x.value);
    sum += x.value;
  }
  std::sort(v.begin(), v.end());
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  j["mean"] = mean;
  j["sigma"] = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  j["min"] = v.front();
  j["p5"] = percentile_sorted(v, 5);
  j["p50"] = percentile_sorted(v, 50);
  j["p95"] = percentile_sorted(v, 95);
  j["p99"] = percentile_sorted(v, 99);
  j["max"] = v.back();
  std::stable_sort(s.begin(), s.end(), [](const Sample& a, const Sample& b) {
    return a.value != b.value ? a.value > b.value : a.run < b.run;
  });
  nlohmann::ordered_json w = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < std::min(worst, s.size()); ++i) {
    w.push_back({{"run", s[i].run}, {"seed", s[i].seed}, {"value", s[i].value}});
  }
  j["worst"] = w;
  return j;
}

std::string fmt(const nlohmann::ordered_json& j, const char* key, const char* format) {
  if (!j.contains(key) || !j[key].is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, j[key].get<double>());
  return buf;
}

}  // namespace

namespace {

#ifdef RVDSIM_HAVE_HDF5
// campaign.h5 is built in memory (HDF5's core driver, no backing store) and
// written by write_file_atomically: HDF5 itself never writes to the disk, so
// a full disk is one checked write (IoError) instead of a half-flushed file
// that HDF5's own clean-up at exit then crashes on. Every call is checked;
// HDF5's error-stack printing is off, the message says what failed. Every
// object is without its creation time, so the same runs give the same bytes.
class H5Writer {
 public:
  explicit H5Writer(const std::string& name) : name_(name) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    fcpl_ = check(H5Pcreate(H5P_FILE_CREATE), "H5Pcreate");
    fapl_ = check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
    gcpl_ = check(H5Pcreate(H5P_GROUP_CREATE), "H5Pcreate");
    dcpl_ = check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate");
    check(H5Pset_obj_track_times(fcpl_, 0), "H5Pset_obj_track_times");
    check(H5Pset_obj_track_times(gcpl_, 0), "H5Pset_obj_track_times");
    check(H5Pset_obj_track_times(dcpl_, 0), "H5Pset_obj_track_times");
    check(H5Pset_fapl_core(fapl_, 1 << 20, 0), "H5Pset_fapl_core");
    file_ = check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl_, fapl_), "H5Fcreate");
  }
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  ~H5Writer() {
    if (file_ >= 0) H5Fclose(file_);
    for (hid_t p : {dcpl_, gcpl_, fapl_, fcpl_}) {
      if (p >= 0) H5Pclose(p);
    }
  }
  hid_t group(hid_t parent, const std::string& name) {
    return check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl_, H5P_DEFAULT),
                 "create group " + name);
  }
  void close_group(hid_t g) { check(H5Gclose(g), "close a group"); }
  void data(hid_t parent, const std::string& name, hid_t type, const void* values,
            std::initializer_list<hsize_t> shape) {
    const std::vector<hsize_t> dims(shape);
    const hid_t space =
        check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "H5Screate");
    const hid_t d = H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, dcpl_, H5P_DEFAULT);
    herr_t written = 0;
    if (d >= 0 && dims[0] > 0) written = H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
    const herr_t closed = d >= 0 ? H5Dclose(d) : 0;
    H5Sclose(space);
    check(d, "create dataset " + name);
    check(written, "write dataset " + name);
    check(closed, "close dataset " + name);
  }
  void text(hid_t parent, const std::string& name, const std::string& value) {
    const hid_t type = check(H5Tcopy(H5T_C_S1), "H5Tcopy");
    H5Tset_size(type, value.size() + 1);
    attribute(parent, name, type, value.c_str());
    H5Tclose(type);
  }
  void number(hid_t parent, const std::string& name, std::int64_t value) {
    attribute(parent, name, H5T_NATIVE_INT64, &value);
  }
  hid_t file() const { return file_; }
  // The whole file as bytes, after flushing HDF5's caches into the image.
  std::string image() {
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "H5Fflush");
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    check(size, "H5Fget_file_image");
    std::string bytes(static_cast<std::size_t>(size), '\0');
    check(H5Fget_file_image(file_, bytes.data(), bytes.size()), "H5Fget_file_image");
    return bytes;
  }

 private:
  template <class Id>
  Id check(Id id, const std::string& what) const {
    if (id < 0) throw RuntimeError(name_ + ": HDF5 could not " + what);
    return id;
  }
  void attribute(hid_t parent, const std::string& name, hid_t type, const void* value) {
    const hid_t space = check(H5Screate(H5S_SCALAR), "H5Screate");
    const hid_t a = H5Acreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t written = a >= 0 ? H5Awrite(a, type, value) : 0;
    const herr_t closed = a >= 0 ? H5Aclose(a) : 0;
    H5Sclose(space);
    check(a, "create attribute " + name);
    check(written, "write attribute " + name);
    check(closed, "close attribute " + name);
  }

  std::string name_;
  hid_t fcpl_ = -1, fapl_ = -1, gcpl_ = -1, dcpl_ = -1, file_ = -1;
};

// campaign.h5 (layout in docs/montecarlo.md) from the finished runs.
void write_hdf5(const Campaign& c, const fs::path& output_dir, const nlohmann::ordered_json& runs) {
  const fs::path final_file = output_dir / "campaign.h5";
  H5Writer h(final_file.string());
  h.text(h.file(), "campaign", c.name);
  h.text(h.file(), "scenario", c.scenario_file);
  h.number(h.file(), "campaign_seed", static_cast<std::int64_t>(c.seed));
  h.number(h.file(), "runs_planned", c.runs);
  std::vector<std::int64_t> index;
  std::vector<std::uint64_t> seed;
  std::vector<std::int8_t> docked;
  std::vector<double> propellant;
  for (const auto& r : runs) {
    index.push_back(r["run"].get<std::int64_t>());
    seed.push_back(r["seed"].get<std::uint64_t>());
    docked.push_back(r["docked"].get<bool>() ? 1 : 0);
    propellant.push_back(r.contains("propellant_kg") ? r["propellant_kg"].get<double>() : NAN);
  }
  const hsize_t n = index.size();
  const hid_t g = h.group(h.file(), "runs");
  h.data(g, "run", H5T_NATIVE_INT64, index.data(), {n});
  h.data(g, "seed", H5T_NATIVE_UINT64, seed.data(), {n});
  h.data(g, "docked", H5T_NATIVE_INT8, docked.data(), {n});
  h.data(g, "propellant_kg", H5T_NATIVE_DOUBLE, propellant.data(), {n});
  h.close_group(g);
  const hid_t t = h.group(h.file(), "trajectories");
  for (std::int64_t i : index) {
    std::ifstream in(output_dir / "runs" / run_folder_name(i) / "trajectory.csv");
    if (!in) continue;
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> time, r, v, p;
    while (std::getline(in, line)) {
      double x[8];
      if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &x[0], &x[1], &x[2], &x[3],
                      &x[4], &x[5], &x[6], &x[7]) != 8) {
        throw RuntimeError("runs/" + run_folder_name(i) + "/trajectory.csv: bad line");
      }
      time.push_back(x[0]);
      r.insert(r.end(), {x[1], x[2], x[3]});
      v.insert(v.end(), {x[4], x[5], x[6]});
      p.push_back(x[7]);
    }
    const hsize_t m = time.size();
    const hid_t run = h.group(t, run_folder_name(i));
    h.data(run, "time_s", H5T_NATIVE_DOUBLE, time.data(), {m});
    h.data(run, "r_CT_H_m", H5T_NATIVE_DOUBLE, r.data(), {m, 3});
    h.data(run, "v_CT_H_mps", H5T_NATIVE_DOUBLE, v.data(), {m, 3});
    h.data(run, "propellant_kg", H5T_NATIVE_DOUBLE, p.data(), {m});
    h.close_group(run);
  }
  h.close_group(t);
  write_file_atomically(final_file, h.image());
}
#endif

}  // namespace

namespace {

// A finished run's summary.json as the aggregate reads it: an object with
// "docked" (boolean) and "end_reason" (string), and, where present, "seed"
// an unsigned integer, "propellant_kg" a number or null, "contact" an object
// of booleans and numbers, "envelope" an object. Anything else (a file
// edited by hand, written by another program, cut short) is refused with
// the file and the remedy instead of a bare json exception in the middle
// of the aggregate. nullopt when there is no file.
std::optional<nlohmann::json> read_run_summary(const fs::path& file, std::int64_t index) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  auto refuse = [&](const std::string& why) {
    return RuntimeError(
        file.string() + ": " + why + "; delete the run folder " + file.parent_path().string() +
        " (the same command then flies it again) or re-run it with --run " + std::to_string(index));
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw refuse(std::string("unreadable summary: ") + e.what());
  }
  const std::string bad = "not a run summary: ";
  if (!j.is_object()) throw refuse(bad + "a JSON object expected, got " + j.type_name());
  auto require = [&](const nlohmann::json& o, const std::string& key, bool optional,
                     bool (nlohmann::json::*is)() const noexcept, const char* what) {
    if (!o.contains(key)) {
      if (optional) return;
      throw refuse(bad + "\"" + key + "\" is missing");
    }
    if (!(o[key].*is)()) {
      throw refuse(bad + "\"" + key + "\" must be " + what + ", got " + o[key].type_name());
    }
  };
  require(j, "docked", false, &nlohmann::json::is_boolean, "true or false");
  require(j, "end_reason", false, &nlohmann::json::is_string, "a string");
  require(j, "seed", true, &nlohmann::json::is_number_unsigned, "a non-negative integer");
  if (j.contains("propellant_kg") && !j["propellant_kg"].is_null()) {
    require(j, "propellant_kg", true, &nlohmann::json::is_number, "a number or null");
  }
  require(j, "envelope", true, &nlohmann::json::is_object, "an object");
  require(j, "contact", true, &nlohmann::json::is_object, "an object");
  if (j.contains("contact")) {
    const nlohmann::json& contact = j["contact"];
    require(contact, "happened", true, &nlohmann::json::is_boolean, "true or false");
    require(contact, "inside_envelope", true, &nlohmann::json::is_boolean, "true or false");
    for (const char* m : {"closing_speed_mps", "lateral_speed_mps", "lateral_misalignment_m",
                          "angular_misalignment_deg", "angular_rate_deg_s"}) {
      require(contact, m, true, &nlohmann::json::is_number, "a number");
    }
  }
  return j;
}

}  // namespace

std::string write_campaign_aggregate(const Campaign& c, const std::string& output_dir) {
  const fs::path runs_dir = fs::path(output_dir) / "runs";
  std::int64_t finished = 0, docked = 0;
  std::vector<Sample> propellant, propellant_docked;
  std::map<std::string, std::vector<Sample>> contact;
  std::int64_t contacts = 0, inside = 0;
  std::map<std::string, std::vector<std::int64_t>> causes;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  nlohmann::ordered_json envelope;
  const char* metrics[] = {"closing_speed_mps", "lateral_speed_mps", "lateral_misalignment_m",
                           "angular_misalignment_deg", "angular_rate_deg_s"};
  for (std::int64_t i = 0; i < c.runs; ++i) {
    const fs::path file = runs_dir / run_folder_name(i) / "summary.json";
    const std::optional<nlohmann::json> summary = read_run_summary(file, i);
    if (!summary) continue;
    const nlohmann::json& j = *summary;
    ++finished;
    const bool ok = j.value("docked", false);
    const std::uint64_t seed = j.value("seed", std::uint64_t{0});
    const std::string reason = j.value("end_reason", std::string("?"));
    if (ok) ++docked;
    if (!ok) causes[reason].push_back(i);
    nlohmann::ordered_json r = {{"run", i}, {"seed", seed}, {"docked", ok}, {"end_reason", reason}};
    if (j.contains("propellant_kg") && j["propellant_kg"].is_number()) {
      const double p = j["propellant_kg"].get<double>();
      propellant.push_back({i, seed, p});
      if (ok) propellant_docked.push_back({i, seed, p});
      r["propellant_kg"] = p;
    }
    if (j.contains("contact") && j["contact"].value("happened", false)) {
      ++contacts;
      if (j["contact"].value("inside_envelope", false)) ++inside;
      for (const char* m : metrics) {
        const double v = j["contact"].value(m, 0.0);
        contact[m].push_back({i, seed, v});
        r[m] = v;
      }
    }
    if (envelope.empty() && j.contains("envelope")) envelope = j["envelope"];
    runs.push_back(r);
  }
  nlohmann::ordered_json a;
  a["campaign"] = c.name;
  a["scenario"] = c.scenario_file;
  a["campaign_seed"] = c.seed;
  a["runs_planned"] = c.runs;
  a["runs_finished"] = finished;
  a["docked"] = docked;
  a["success_rate"] =
      finished > 0 ? static_cast<double>(docked) / static_cast<double>(finished) : 0.0;
  const auto [lo, hi] = wilson_interval(docked, finished);
  a["success_rate_ci95"] = {{"method", "wilson"}, {"low", lo}, {"high", hi}};
  a["propellant_kg"] = stats_of(propellant);
  a["propellant_kg_docked"] = stats_of(propellant_docked);
  nlohmann::ordered_json cj;
  cj["contacts"] = contacts;
  cj["inside_envelope"] = inside;
  for (const char* m : metrics) cj[m] = stats_of(contact[m], 3);
  cj["envelope"] = envelope;
  a["contact"] = cj;
  nlohmann::ordered_json f = nlohmann::ordered_json::object();
  for (const auto& [reason, list] : causes) f[reason] = {{"count", list.size()}, {"runs", list}};
  a["failures_by_cause"] = f;
  a["runs"] = runs;
  const std::string text = a.dump(2) + "\n";
  fs::create_directories(output_dir);
  write_atomically(fs::path(output_dir) / "campaign.json", text);
#ifdef RVDSIM_HAVE_HDF5
  write_hdf5(c, fs::path(output_dir), runs);
#endif

  // report.md: the same numbers for people.
  std::ostringstream md;
  char buf[256];
  md << "# Monte Carlo campaign " << c.name << "\n\n";
  md << "Scenario `" << fs::path(c.scenario_file).filename().string() << "`, campaign seed "
     << c.seed << ", " << finished << " of " << c.runs << " runs finished.\n\n";
  std::snprintf(buf, sizeof buf,
                "**Docked: %lld of %lld (%.1f %%), 95 %% confidence interval %.1f-%.1f %% "
                "(Wilson).**\n\n",
                static_cast<long long>(docked), static_cast<long long>(finished),
                100.0 * a["success_rate"].get<double>(), 100.0 * lo, 100.0 * hi);
  md << buf;
  md << "| metric | samples | mean | sigma | min | p5 | p50 | p95 | p99 | max | worst run |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const nlohmann::ordered_json& s, const char* f) {
    std::string worst = "-";
    if (s.contains("worst") && !s["worst"].empty()) {
      worst = std::to_string(s["worst"][0]["run"].get<std::int64_t>()) + " (seed " +
              std::to_string(s["worst"][0]["seed"].get<std::uint64_t>()) + ")";
    }
    md << "| " << name << " | " << s["samples"].get<std::size_t>() << " | " << fmt(s, "mean", f)
       << " | " << fmt(s, "sigma", f) << " | " << fmt(s, "min", f) << " | " << fmt(s, "p5", f)
       << " | " << fmt(s, "p50", f) << " | " << fmt(s, "p95", f) << " | " << fmt(s, "p99", f)
       << " | " << fmt(s, "max", f) << " | " << worst << " |\n";
  };
  row("propellant (kg), all runs", a["propellant_kg"], "%.3f");
  row("propellant (kg), docked runs", a["propellant_kg_docked"], "%.3f");
  for (const char* m : metrics) row(std::string("contact ") + m, cj[m], "%.4f");
  md << "\nContacts: " << contacts << ", inside the envelope: " << inside << ".\n\n";
  md << "## Failures by cause\n\n";
  if (causes.empty()) md << "None.\n";
  for (const auto& [reason, list] : causes) {
    md << "- " << reason << ": " << list.size() << " (runs";
    for (std::size_t k = 0; k < std::min<std::size_t>(list.size(), 20); ++k) md << " " << list[k];
    if (list.size() > 20) md << " ...";
    md << ")\n";
  }
  md << "\n## Worst runs by propellant\n\n| run | seed | propellant (kg) |\n|---|---|---|\n";
  for (const auto& w : a["propellant_kg"].value("worst", nlohmann::ordered_json::array())) {
    std::snprintf(buf, sizeof buf, "| %lld | %llu | %.3f |\n",
                  static_cast<long long>(w["run"].get<std::int64_t>()),
                  static_cast<unsigned long long>(w["seed"].get<std::uint64_t>()),
                  w["value"].get<double>());
    md << buf;
  }
  md << "\nRe-run one: `rvdsim mc CAMPAIGN --run N` (docs/montecarlo.md).\n";
  write_atomically(fs::path(output_dir) / "report.md", md.str());
  return text;
}

}  // namespace rvd

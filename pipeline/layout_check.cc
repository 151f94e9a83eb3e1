#include "pipeline/layout_check.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/text_table.h"
#include "core/estimate_csv.h"
#include "core/hash.h"
#include "core/text.h"
#include "localization/error_statistics.h"
#include "localization/method.h"
#include "model/classifier.h"
#include "pipeline/generate.h"
#include "pipeline/internal/json_numbers.h"
#include "pipeline/localize.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kKind = "layout-check";
constexpr const char* kSummaryFormat = "uwbsim-layout-check";
constexpr int kDims = 2;         // a ground robot's tag height is known: 2-D fixes
constexpr int kMinAnchors = 3;   // anchors a 2-D fix needs

using internal::NumberOr;
using internal::NumberOrNull;

std::string SeedId(uint64_t seed) { return "seed-" + std::to_string(seed); }
std::string RunRel(uint64_t seed) { return "runs/" + SeedId(seed) + ".csv"; }
std::string ResultsRel(uint64_t seed) { return "results/" + SeedId(seed) + ".csv"; }

// The ticks a run simulated: the tick schedule generate records in the sidecar.
long TickCount(const io::RunMetadata& meta) {
  if (meta.tick_count) return *meta.tick_count;
  return std::max<long>(1, static_cast<long>(std::floor(meta.duration_s * meta.rate_hz + 1e-9)));
}

// ---- the plan --------------------------------------------------------------------------------------

// What the jobs and the summary need, resolved and checked once. `config` is everything the summary is
// built from (stored in partials, so merge needs neither the scene nor the files).
struct Plan {
  sim::AnchorLayout layout;
  bool planned_layout = false;  // from an anchors file
  std::string trajectory;
  std::vector<uint64_t> seeds;
  Json config;
  JobsPlan jobs_plan;
};

// The checked methods' statistics of a baseline (an earlier --json), or throws naming the file.
Json LoadBaseline(const std::string& path, const std::vector<core::Method>& methods) {
  const std::string text = core::ReadConfigFile(path, "cannot open the baseline");
  const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("format", "") != kSummaryFormat || !j.contains("methods") || !j["methods"].is_array()) {
    core::ThrowInputError(path, std::string("baseline: expected the JSON of an earlier layout-check (--json or its "
                                            "summary.json, format ") + kSummaryFormat + ")");
  }
  Json stats = Json::object();
  for (const core::Method m : methods) {
    const std::string name = core::MethodName(m);
    const Json* found = nullptr;
    for (const Json& e : j["methods"]) {
      if (e.is_object() && e.value("method", "") == name) found = &e;
    }
    if (found == nullptr) {
      core::ThrowInputError(path, "baseline: has no method " + name + " (run the baseline with --method " + name + ")");
    }
    for (const char* key : {"mean_m", "p95_m"}) {
      if (!found->contains(key) || !((*found)[key].is_number() || (*found)[key].is_null())) {
        core::ThrowInputError(path, "baseline: methods." + name + "." + key + ": expected a number or null");
      }
    }
    stats[name] = {{"mean_m", (*found)["mean_m"]}, {"p95_m", (*found)["p95_m"]}};
  }
  return {{"file", path},
          {"scene", j.value("scene", "")},
          {"layout", j.value("layout", "")},
          {"trajectory", j.value("trajectory", "")},
          {"methods", stats}};
}

Json LimitsJson(const LayoutLimits& l) {
  return {{"max_mean_m", NumberOrNull(l.max_mean_m)},
          {"max_p95_m", NumberOrNull(l.max_p95_m)},
          {"min_coverage", NumberOrNull(l.min_coverage)},
          {"min_availability", NumberOrNull(l.min_availability)},
          {"max_regression_pct", NumberOrNull(l.max_regression_pct)}};
}

Plan MakePlan(const LayoutCheckOptions& options) {
  Plan plan;
  const sim::Scene scene = sim::LoadScene(options.scene);
  std::string anchors_yaml;
  if (!options.anchors_file.empty()) {
    plan.layout = sim::LoadAnchorLayoutFile(options.anchors_file, scene);
    anchors_yaml = core::ReadConfigFile(options.anchors_file, "cannot read the anchors file");
    plan.planned_layout = true;
  } else {
    plan.layout = scene.Layout(options.layout);
  }
  plan.trajectory = scene.FindTrajectory(options.trajectory.empty() ? scene.default_trajectory : options.trajectory).name;
  const std::string model_bytes =
      options.model.empty() ? std::string() : core::ReadWholeFile(options.model, "cannot open the model file");
  if (!options.model.empty()) model::Classifier::Load(options.model);  // refuses a file that is not a model
  for (int i = 0; i < options.seeds; ++i) plan.seeds.push_back(options.first_seed + static_cast<uint64_t>(i));

  Json anchors = Json::array();
  for (const core::Anchor& a : plan.layout.anchors) {
    anchors.push_back({{"id", a.id}, {"position", {a.p_WA.x(), a.p_WA.y(), a.p_WA.z()}}});
  }
  Json methods = Json::array();
  for (const core::Method m : options.methods) methods.push_back(core::MethodName(m));
  Json& c = plan.config;
  c["scene"] = options.scene;
  c["scene_name"] = scene.name;
  c["layout"] = plan.layout.name;
  c["anchors_file"] = options.anchors_file.empty() ? Json() : Json(options.anchors_file);
  // The planned layout's text, so that a changed file is a different plan (merge and resume refuse it).
  c["anchors_file_fnv1a64"] = options.anchors_file.empty() ? Json() : Json(core::Hex64(core::Fnv1a64(anchors_yaml)));
  c["anchors"] = anchors;
  c["trajectory"] = plan.trajectory;
  c["model"] = options.model;
  c["model_fnv1a64"] = core::Hex64(core::Fnv1a64(model_bytes));
  c["methods"] = methods;
  c["seeds"] = plan.seeds;
  c["duration_s"] = options.duration_s;
  c["rate_hz"] = options.rate_hz;
  c["limits"] = LimitsJson(options.limits);
  // Zone limits carry the zone's polygon and the trajectory's path, so the summary (and a merge) can tell
  // which ticks the robot spent in the zone without the scene.
  Json zones = Json::array();
  for (const ZoneLimits& z : options.zone_limits) {
    const sim::Zone& zone = scene.FindZone(z.zone);
    Json polygon = Json::array();
    for (const Eigen::Vector2d& p : zone.polygon_W) polygon.push_back({p.x(), p.y()});
    zones.push_back({{"zone", z.zone},
                     {"polygon", polygon},
                     {"max_mean_m", NumberOrNull(z.max_mean_m)},
                     {"max_p95_m", NumberOrNull(z.max_p95_m)},
                     {"min_availability", NumberOrNull(z.min_availability)}});
  }
  c["zone_limits"] = zones;
  if (!options.zone_limits.empty()) {
    const sim::Trajectory& t = scene.FindTrajectory(plan.trajectory);
    Json waypoints = Json::array();
    for (const Eigen::Vector2d& p : t.waypoints_W) waypoints.push_back({p.x(), p.y()});
    c["trajectory_path"] = {{"waypoints", waypoints}, {"speed_mps", t.speed_mps}, {"loop", t.loop}};
  }
  c["baseline"] = options.baseline.empty() ? Json() : LoadBaseline(options.baseline, options.methods);

  plan.jobs_plan.kind = kKind;
  plan.jobs_plan.config_json = c.dump();
  for (const uint64_t s : plan.seeds) plan.jobs_plan.job_ids.push_back(SeedId(s));
  plan.jobs_plan.Fingerprint();
  return plan;
}

// ---- one job: one seed -----------------------------------------------------------------------------

Json RunSeed(const LayoutCheckOptions& options, const Plan& plan, uint64_t seed, const std::string& out,
             JobFiles& files) {
  const std::string run = (fs::path(out) / RunRel(seed)).string();
  const std::string results = (fs::path(out) / ResultsRel(seed)).string();
  fs::create_directories(fs::path(run).parent_path());
  fs::create_directories(fs::path(results).parent_path());
  GenerateOptions g;
  g.scene = options.scene;
  g.layout = plan.layout.name;
  if (plan.planned_layout) g.extra_layout = plan.layout;
  g.trajectory = plan.trajectory;
  g.duration_s = options.duration_s;
  g.rate_hz = options.rate_hz;
  g.seed = seed;
  g.out = run;
  const GenerateReport generated = Generate(g, Messages{});
  LocalizeJobOptions l;
  l.data = run;
  l.model = options.model;
  l.methods = options.methods;
  l.localize.solver.dims = kDims;
  l.out = results;
  LocalizeAndEvaluate(l, Messages{});
  files.Add(run);
  files.Add(generated.metadata_path);
  files.Add(results);
  // No wall time in the result: job files must be the same bytes whichever host or shard ran them.
  return {{"seed", seed}, {"ticks", TickCount(generated.metadata)}, {"results", ResultsRel(seed)}};
}

// ---- the summary -----------------------------------------------------------------------------------

struct MethodPool {
  long epochs = 0;
  std::array<long, core::kNumSolveStatuses> status{};
  std::vector<double> errors_m;
};


std::string Signed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  if (v == 0.0) v = 0.0;  // no "+-0"
  return (v >= 0 ? "+" : "") + core::FormatFixed(v, decimals);
}

// Value text in the limit's unit: metres with 3 decimals, shares as percent, percent with 1 decimal.
std::string WithUnit(double v, const std::string& unit, bool sign = false) {
  if (!std::isfinite(v)) return "-";
  if (unit == "m") return (sign ? Signed(v, 3) : core::FormatFixed(v, 3)) + " m";
  if (unit == "share") return (sign ? Signed(100.0 * v, 2) : core::FormatFixed(100.0 * v, 2)) + " %";
  return (sign ? Signed(v, 1) : core::FormatFixed(v, 1)) + " %";
}

LayoutLimitResult Check(const std::string& name, const std::string& comparison, double value, double threshold,
                        const std::string& unit) {
  LayoutLimitResult r;
  r.name = name;
  r.comparison = comparison;
  r.value = value;
  r.threshold = threshold;
  r.unit = unit;
  r.margin = comparison == "<=" ? threshold - value : value - threshold;
  r.pass = std::isfinite(value) && r.margin >= 0.0;
  return r;
}

std::string FailureMessage(const LayoutLimitResult& r) {
  if (!std::isfinite(r.value)) {
    return r.name + ": no value (no epoch was solved, or the baseline has none), expected " + r.comparison + " " +
           WithUnit(r.threshold, r.unit);
  }
  return r.name + " = " + WithUnit(r.value, r.unit, r.unit == "%") + ", expected " + r.comparison + " " + WithUnit(r.threshold, r.unit) +
         " (margin " + WithUnit(r.margin, r.unit, true) + ")";
}

std::string LimitTable(const std::vector<LayoutLimitResult>& limits) {
  if (limits.empty()) return "no limits given: nothing checked\n";
  std::vector<std::vector<std::string>> rows = {{"limit", "value", "threshold", "margin", "result"}};
  for (const LayoutLimitResult& r : limits) {
    // A regression is a change: shown with its sign.
    rows.push_back({r.name, WithUnit(r.value, r.unit, r.unit == "%"), r.comparison + " " + WithUnit(r.threshold, r.unit),
                    WithUnit(r.margin, r.unit, true), r.pass ? "pass" : "FAIL"});
  }
  return core::FormatTextTable(rows, 1);
}

// Per zone with limits: the ticks the robot base spent inside it (its true position on the trajectory at
// each tick time), and each method's availability and error statistics over those ticks; the zone's
// limits are appended to *limits.
Json ZoneStatistics(const Json& config, const std::vector<std::string>& result_texts, const std::string& out,
                    const std::vector<std::string>& methods, std::vector<LayoutLimitResult>* limits) {
  Json zones = Json::array();
  if (!config.contains("zone_limits") || config.at("zone_limits").empty()) return zones;
  const Json& path = config.at("trajectory_path");
  sim::Trajectory t;
  for (const Json& p : path.at("waypoints")) t.waypoints_W.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  t.speed_mps = path.at("speed_mps").get<double>();
  t.loop = path.at("loop").get<bool>();
  const sim::TrajectoryFollower follower(t);
  const double rate_hz = config.at("rate_hz").get<double>();
  for (const Json& zl : config.at("zone_limits")) {
    sim::Zone zone;
    zone.name = zl.at("zone").get<std::string>();
    for (const Json& p : zl.at("polygon")) zone.polygon_W.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    long zone_ticks = 0;
    std::map<std::string, MethodPool> pools;
    for (const std::string& text : result_texts) {
      const Json r = Json::parse(text);
      const long seed_ticks = r.at("ticks").get<long>();
      // Tick k is at k / rate (the generator's schedule starts at 0).
      std::vector<char> inside(static_cast<size_t>(seed_ticks));
      for (long k = 0; k < seed_ticks; ++k) {
        const Eigen::Vector2d p = follower.PoseAt(static_cast<double>(k) / rate_hz).p_W;
        inside[k] = zone.Contains(p.x(), p.y());
        zone_ticks += inside[k];
      }
      const std::string results = (fs::path(out) / r.at("results").get<std::string>()).string();
      for (const core::EpochEstimate& e : core::ReadEstimatesCsv(results)) {
        const long k = std::lround(e.t_s * rate_hz);
        if (k < 0 || k >= seed_ticks || !inside[k]) continue;
        MethodPool& p = pools[core::MethodName(e.method)];
        ++p.status[static_cast<int>(e.status)];
        if (e.status == core::SolveStatus::kOk && std::isfinite(e.error_m)) p.errors_m.push_back(e.error_m);
      }
    }
    Json mj = Json::array();
    for (const std::string& m : methods) {
      const MethodPool& p = pools[m];
      const localization::ErrorStatistics s = localization::ComputeErrorStatistics(p.errors_m);
      const long ok = p.status[static_cast<int>(core::SolveStatus::kOk)];
      const double availability = zone_ticks > 0 ? static_cast<double>(ok) / zone_ticks : core::kNaN;
      mj.push_back({{"method", m}, {"ok", ok}, {"availability", NumberOrNull(availability)}, {"errors", s.n},
                    {"mean_m", NumberOrNull(s.mean_m)}, {"p95_m", NumberOrNull(s.p95_m)}});
      const std::string name = "zone." + zone.name + "." + m;
      const double max_mean = NumberOr(zl, "max_mean_m"), max_p95 = NumberOr(zl, "max_p95_m");
      const double min_avail = NumberOr(zl, "min_availability");
      if (std::isfinite(max_mean)) limits->push_back(Check(name + ".mean_m", "<=", s.mean_m, max_mean, "m"));
      if (std::isfinite(max_p95)) limits->push_back(Check(name + ".p95_m", "<=", s.p95_m, max_p95, "m"));
      if (std::isfinite(min_avail)) limits->push_back(Check(name + ".availability", ">=", availability, min_avail, "share"));
    }
    zones.push_back({{"zone", zone.name}, {"ticks", zone_ticks}, {"methods", mj}});
  }
  return zones;
}

struct Summary {
  Json json;
  std::vector<LayoutLimitResult> limits;
  bool pass = true;
  std::string table;
  std::string junit;
};

Summary BuildSummary(const Json& config, const std::vector<std::string>& result_texts, const std::string& out) {
  const std::vector<std::string> methods = config.at("methods").get<std::vector<std::string>>();
  std::map<std::string, MethodPool> pools;
  Json per_seed = Json::array();
  long ticks = 0, covered = 0;
  // JUnit's time attribute stays 0: the XML is the same bytes for a sharded and an unsharded run.
  const double seconds = 0.0;
  for (const std::string& text : result_texts) {
    const Json r = Json::parse(text);
    const std::string results = (fs::path(out) / r.at("results").get<std::string>()).string();
    const std::vector<core::EpochEstimate> estimates = core::ReadEstimatesCsv(results);
    std::map<std::string, MethodPool> seed_pools;
    for (const core::EpochEstimate& e : estimates) {
      MethodPool& p = seed_pools[core::MethodName(e.method)];
      ++p.epochs;
      ++p.status[static_cast<int>(e.status)];
      if (e.status == core::SolveStatus::kOk && std::isfinite(e.error_m)) p.errors_m.push_back(e.error_m);
    }
    // Every tick is an epoch: a tick at which no anchor was heard has no row in the results but counts
    // (uncovered, unsolved).
    const MethodPool& first = seed_pools[methods.front()];
    const long seed_ticks = std::max(r.at("ticks").get<long>(), first.epochs);
    long seed_covered = 0;
    for (const core::EpochEstimate& e : estimates) {
      seed_covered += core::MethodName(e.method) == methods.front() && e.n_anchors >= kMinAnchors;
    }
    ticks += seed_ticks;
    covered += seed_covered;
    Json sj = {{"seed", r.at("seed")}, {"ticks", seed_ticks}, {"coverage", static_cast<double>(seed_covered) / seed_ticks}};
    Json sm = Json::array();
    for (const std::string& m : methods) {
      MethodPool& p = seed_pools[m];
      const localization::ErrorStatistics s = localization::ComputeErrorStatistics(p.errors_m);
      const long ok = p.status[static_cast<int>(core::SolveStatus::kOk)];
      sm.push_back({{"method", m}, {"ok", ok}, {"availability", static_cast<double>(ok) / seed_ticks},
                    {"mean_m", NumberOrNull(s.mean_m)}, {"p95_m", NumberOrNull(s.p95_m)}});
      MethodPool& pool = pools[m];
      pool.epochs += seed_ticks;
      for (int k = 0; k < core::kNumSolveStatuses; ++k) pool.status[k] += p.status[k];
      // A tick with no row is one with too few anchors.
      pool.status[static_cast<int>(core::SolveStatus::kTooFewAnchors)] += seed_ticks - p.epochs;
      pool.errors_m.insert(pool.errors_m.end(), p.errors_m.begin(), p.errors_m.end());
    }
    sj["methods"] = sm;
    per_seed.push_back(sj);
  }

  Summary sum;
  std::vector<LayoutLimitResult> zone_checks;
  const Json zone_stats = ZoneStatistics(config, result_texts, out, methods, &zone_checks);
  const double coverage = ticks > 0 ? static_cast<double>(covered) / ticks : core::kNaN;
  const Json& limits = config.at("limits");
  const Json& baseline = config.at("baseline");
  const double max_mean = NumberOr(limits, "max_mean_m"), max_p95 = NumberOr(limits, "max_p95_m");
  const double min_cov = NumberOr(limits, "min_coverage"), min_avail = NumberOr(limits, "min_availability");
  const double max_reg = NumberOr(limits, "max_regression_pct");
  if (std::isfinite(min_cov)) sum.limits.push_back(Check("coverage", ">=", coverage, min_cov, "share"));

  Json methods_json = Json::array();
  for (const std::string& m : methods) {
    const MethodPool& p = pools[m];
    const localization::ErrorStatistics s = localization::ComputeErrorStatistics(p.errors_m);
    const long ok = p.status[static_cast<int>(core::SolveStatus::kOk)];
    const double availability = p.epochs > 0 ? static_cast<double>(ok) / p.epochs : core::kNaN;
    Json statuses = Json::object();
    for (int k = 0; k < core::kNumSolveStatuses; ++k) {
      statuses[core::SolveStatusName(static_cast<core::SolveStatus>(k))] = p.status[k];
    }
    Json mj = {{"method", m},
               {"epochs", p.epochs},
               {"status_counts", statuses},
               {"availability", NumberOrNull(availability)},
               {"errors", s.n},
               {"mean_m", NumberOrNull(s.mean_m)},
               {"median_m", NumberOrNull(s.median_m)},
               {"sd_m", NumberOrNull(s.sd_m)},
               {"rmse_m", NumberOrNull(s.rmse_m)},
               {"p90_m", NumberOrNull(s.p90_m)},
               {"p95_m", NumberOrNull(s.p95_m)}};
    double mean_pct = core::kNaN, p95_pct = core::kNaN;
    if (!baseline.is_null()) {
      const Json& b = baseline.at("methods").at(m);
      const double base_mean = NumberOr(b, "mean_m"), base_p95 = NumberOr(b, "p95_m");
      const auto pct = [](double v, double base) { return base > 0.0 ? 100.0 * (v - base) / base : core::kNaN; };
      mean_pct = pct(s.mean_m, base_mean);
      p95_pct = pct(s.p95_m, base_p95);
      mj["regression"] = {{"baseline_mean_m", NumberOrNull(base_mean)},
                          {"baseline_p95_m", NumberOrNull(base_p95)},
                          {"mean_pct", NumberOrNull(mean_pct)},
                          {"p95_pct", NumberOrNull(p95_pct)}};
    }
    methods_json.push_back(mj);
    // Coverage first (above), then per method: errors, availability, regression.
    if (std::isfinite(max_mean)) sum.limits.push_back(Check(m + ".mean_m", "<=", s.mean_m, max_mean, "m"));
    if (std::isfinite(max_p95)) sum.limits.push_back(Check(m + ".p95_m", "<=", s.p95_m, max_p95, "m"));
    if (std::isfinite(min_avail)) sum.limits.push_back(Check(m + ".availability", ">=", availability, min_avail, "share"));
    if (!baseline.is_null() && std::isfinite(max_reg)) {
      sum.limits.push_back(Check(m + ".mean_regression_pct", "<=", mean_pct, max_reg, "%"));
      sum.limits.push_back(Check(m + ".p95_regression_pct", "<=", p95_pct, max_reg, "%"));
    }
  }

  sum.limits.insert(sum.limits.end(), zone_checks.begin(), zone_checks.end());  // the zones' limits last
  Json limits_json = Json::array();
  for (const LayoutLimitResult& r : sum.limits) {
    sum.pass = sum.pass && r.pass;
    limits_json.push_back({{"name", r.name}, {"comparison", r.comparison}, {"value", NumberOrNull(r.value)},
                           {"threshold", r.threshold}, {"margin", NumberOrNull(r.margin)}, {"unit", r.unit},
                           {"pass", r.pass}});
  }

  Json& j = sum.json;
  j["format"] = kSummaryFormat;
  j["version"] = 1;
  j["uwbsim_version"] = Version();
  for (const char* key : {"scene", "scene_name", "layout", "anchors_file", "anchors_file_fnv1a64", "anchors", "trajectory",
                          "model", "model_fnv1a64", "seeds", "duration_s", "rate_hz"}) {
    j[key] = config.at(key);
  }
  j["dims"] = kDims;
  j["rule"] = "Every tick is an epoch. coverage = ticks with >= 3 anchors heard / ticks; availability = ticks solved "
              "with status ok / ticks; the error statistics pool the solved epochs of every seed (a tick that was "
              "not solved has no error). Regression = (value - baseline) / baseline * 100.";
  j["ticks"] = ticks;
  j["coverage"] = NumberOrNull(coverage);
  j["methods"] = methods_json;
  j["per_seed"] = per_seed;
  j["baseline"] = baseline;
  j["zones"] = zone_stats;
  j["limits"] = limits_json;
  j["pass"] = sum.pass;

  const std::string where = config.at("scene_name").get<std::string>() + " / " + config.at("layout").get<std::string>() +
                            ", trajectory " + config.at("trajectory").get<std::string>();
  sum.table = "layout-check " + where + ", " + std::to_string(result_texts.size()) + " seed(s), " +
              std::to_string(ticks) + " ticks, coverage " + WithUnit(coverage, "share") + "\n";
  for (const Json& mj : methods_json) {
    sum.table += "  " + mj["method"].get<std::string>() + ": mean " + WithUnit(NumberOr(mj, "mean_m"), "m") +
                 ", median " + WithUnit(NumberOr(mj, "median_m"), "m") + ", p95 " + WithUnit(NumberOr(mj, "p95_m"), "m") +
                 ", availability " + WithUnit(NumberOr(mj, "availability"), "share") + " (" +
                 std::to_string(mj["errors"].get<int>()) + " solved epochs)\n";
  }
  sum.table += LimitTable(sum.limits);
  int failed = 0;
  for (const LayoutLimitResult& r : sum.limits) failed += !r.pass;
  sum.table += sum.limits.empty() ? "" : sum.pass ? "PASS: every limit holds\n"
                                                  : "FAIL: " + std::to_string(failed) + " of " +
                                                        std::to_string(sum.limits.size()) + " limit(s) failed\n";
  sum.junit = FormatLayoutJunit("layout-check " + where,
                                "layout-check." + config.at("scene_name").get<std::string>() + "." +
                                    config.at("layout").get<std::string>(),
                                sum.limits, seconds);
  return sum;
}

LayoutCheckReport WriteSummary(const Summary& summary, const std::string& out, const std::string& json_copy,
                               const std::string& junit_copy) {
  LayoutCheckReport report;
  report.summary_json = (fs::path(out) / "summary.json").string();
  report.junit_xml = (fs::path(out) / "junit.xml").string();
  const std::string json_text = summary.json.dump(2) + "\n";
  core::WriteFileAtomically(report.summary_json, json_text);
  core::WriteFileAtomically(report.junit_xml, summary.junit);
  if (!json_copy.empty()) core::WriteFileAtomically(json_copy, json_text);
  if (!junit_copy.empty()) core::WriteFileAtomically(junit_copy, summary.junit);
  report.limits = summary.limits;
  report.pass = summary.pass;
  report.table = summary.table;
  return report;
}

// XML 1.0 text: the five markup characters as entities, tabs and newlines kept in text but as character
// references in attributes (which would otherwise be normalized to spaces), and the control characters
// XML cannot carry as '?'.
std::string EscapeXml(const std::string& s, bool attribute) {
  std::string e;
  e.reserve(s.size());
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&': e += "&amp;"; break;
      case '<': e += "&lt;"; break;
      case '>': e += "&gt;"; break;
      case '"': e += "&quot;"; break;
      case '\'': e += "&apos;"; break;
      case '\n': e += attribute ? "&#10;" : "\n"; break;
      case '\r': e += "&#13;"; break;
      case '\t': e += attribute ? "&#9;" : "\t"; break;
      default: e += c < 0x20 || c == 0x7f ? '?' : ch;
    }
  }
  return e;
}

}  // namespace

bool LayoutCheckOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& reason) {
    *why = reason;
    return false;
  };
  if (scene.empty()) return fail("scene: expected a built-in scene name or a scene YAML file");
  if (layout.empty() == anchors_file.empty()) {
    return fail("anchors: expected one layout, either a layout of the scene (--anchors) or a planned one "
                "(--anchors-file), not " + std::string(layout.empty() ? "neither" : "both"));
  }
  if (methods.empty()) return fail("methods: expected at least one method");
  const bool needs_model = std::any_of(methods.begin(), methods.end(), localization::MethodNeedsModel);
  if (needs_model && model.empty()) return fail("model: expected a classifier model file (wls and wls-paper need P(LOS))");
  if (seeds < 1) return fail("seeds: expected at least 1 seed, got " + std::to_string(seeds));
  if (!std::isfinite(duration_s) || duration_s < 0.0) return fail("duration_s: expected a number >= 0 (0 = one lap)");
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) return fail("rate_hz: expected a positive number");
  const struct {
    const char* name;
    double value;
    double max;
  } checks[] = {{"max_mean_m", limits.max_mean_m, HUGE_VAL},
                {"max_p95_m", limits.max_p95_m, HUGE_VAL},
                {"min_coverage", limits.min_coverage, 1.0},
                {"min_availability", limits.min_availability, 1.0},
                {"max_regression_pct", limits.max_regression_pct, HUGE_VAL}};
  for (const auto& c : checks) {
    if (std::isnan(c.value)) continue;
    if (!std::isfinite(c.value) || c.value < 0.0 || c.value > c.max) {
      return fail(std::string(c.name) + ": expected a number " +
                  (c.max == 1.0 ? "in [0, 1] (a share)" : ">= 0") + ", got " + std::to_string(c.value));
    }
  }
  if (!std::isnan(limits.max_regression_pct) && baseline.empty()) {
    return fail("max_regression_pct: needs a baseline to compare with (--baseline FILE.json)");
  }
  for (size_t i = 0; i < zone_limits.size(); ++i) {
    const ZoneLimits& z = zone_limits[i];
    if (z.zone.empty()) return fail("zone_limits: expected a zone name");
    for (size_t j = 0; j < i; ++j) {
      if (zone_limits[j].zone == z.zone) return fail("zone_limits: zone '" + z.zone + "' is given twice");
    }
    if (std::isnan(z.max_mean_m) && std::isnan(z.max_p95_m) && std::isnan(z.min_availability)) {
      return fail("zone_limits: zone '" + z.zone + "' has no limit (max_mean_m, max_p95_m or min_availability)");
    }
    for (const auto& [name, value, max] : {std::tuple<const char*, double, double>{"max_mean_m", z.max_mean_m, HUGE_VAL},
                                           {"max_p95_m", z.max_p95_m, HUGE_VAL},
                                           {"min_availability", z.min_availability, 1.0}}) {
      if (!std::isnan(value) && (!std::isfinite(value) || value < 0.0 || value > max)) {
        return fail("zone_limits: zone '" + z.zone + "' " + name + ": expected a number " +
                    (max == 1.0 ? "in [0, 1] (a share)" : ">= 0") + ", got " + std::to_string(value));
      }
    }
  }
  if (out.empty()) return fail("out: expected an output folder");
  return true;
}

ZoneLimits ParseZoneLimits(const std::string& text, const std::string& flag) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) {
    core::ThrowInputError(flag, "expected ZONE:key=value[,key=value] (keys max_mean_m, max_p95_m, min_availability), "
                                "got '" + text + "'");
  }
  ZoneLimits z;
  z.zone = text.substr(0, colon);
  std::vector<std::string> seen;
  for (const std::string& item : core::SplitList(text.substr(colon + 1))) {
    const size_t eq = item.find('=');
    double v = 0.0;
    if (eq == std::string::npos || !core::ParseFiniteDouble(item.substr(eq + 1), &v)) {
      core::ThrowInputError(flag, "zone " + z.zone + ": expected key=number, got '" + item + "'");
    }
    const std::string key = item.substr(0, eq);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      core::ThrowInputError(flag, "zone " + z.zone + ": '" + key + "' is given twice, expected each limit once");
    }
    seen.push_back(key);
    if (key == "max_mean_m") {
      z.max_mean_m = v;
    } else if (key == "max_p95_m") {
      z.max_p95_m = v;
    } else if (key == "min_availability") {
      z.min_availability = v;
    } else {
      core::ThrowInputError(flag, "zone " + z.zone + ": unknown limit '" + key +
                                      "', expected max_mean_m, max_p95_m or min_availability");
    }
  }
  return z;
}

std::string FormatLayoutJunit(const std::string& suite_name, const std::string& classname,
                              const std::vector<LayoutLimitResult>& limits, double time_s) {
  int failures = 0;
  for (const LayoutLimitResult& r : limits) failures += !r.pass;
  const std::string time = core::FormatFixed(std::isfinite(time_s) && time_s > 0 ? time_s : 0.0, 3);
  const std::string counts = " tests=\"" + std::to_string(limits.size()) + "\" failures=\"" + std::to_string(failures) +
                             "\" errors=\"0\"";
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"uwbsim layout-check\"" + counts + " time=\"" + time + "\">\n";
  x += "  <testsuite name=\"" + EscapeXml(suite_name, true) + "\"" + counts + " skipped=\"0\" time=\"" + time + "\">\n";
  for (const LayoutLimitResult& r : limits) {
    x += "    <testcase classname=\"" + EscapeXml(classname, true) + "\" name=\"" + EscapeXml(r.name, true) +
         "\" time=\"0.000\"";
    if (r.pass) {
      x += "/>\n";
      continue;
    }
    const std::string message = FailureMessage(r);
    x += ">\n      <failure message=\"" + EscapeXml(message, true) + "\" type=\"LimitFailed\">" +
         EscapeXml(message + "\nvalue " + WithUnit(r.value, r.unit) + ", threshold " + r.comparison + " " +
                       WithUnit(r.threshold, r.unit) + ", margin " + WithUnit(r.margin, r.unit, true),
                   false) +
         "</failure>\n    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

LayoutCheckReport RunLayoutCheck(const LayoutCheckOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("layout-check options", why);
  const Plan plan = MakePlan(options);
  JobsOptions jobs_options;
  jobs_options.out = options.out;
  jobs_options.shard = options.shard;
  jobs_options.resume = options.resume;
  const JobsRun run = RunJobs(
      plan.jobs_plan, jobs_options,
      [&](size_t i, const std::string& out, JobFiles& files) {
        return RunSeed(options, plan, plan.seeds[i], out, files).dump();
      },
      messages);
  LayoutCheckReport report;
  if (options.shard.whole()) {
    report = WriteSummary(BuildSummary(plan.config, run.results, options.out), options.out, options.json, options.junit);
  } else if (!options.json.empty() || !options.junit.empty()) {
    messages.Warn("layout-check: a shard writes no summary: --json and --junit apply to `uwbsim merge`'s summary.json "
                  "and junit.xml in its --out");
  }
  report.jobs_planned = static_cast<int>(plan.seeds.size());
  report.jobs_run = run.run;
  report.jobs_kept = run.kept;
  report.partial = run.partial;
  return report;
}

LayoutCheckReport FinishMergedLayoutCheck(const MergedJobs& merged, const std::string& out, const Messages& messages) {
  Json config = Json::parse(merged.config_json, nullptr, /*allow_exceptions=*/false);
  if (!config.is_object() || !config.contains("limits") || !config.contains("methods") || !config.contains("seeds")) {
    core::ThrowInputError(out, "the layout-check partials hold no configuration this uwbsim can read");
  }
  // The plan again from the stored configuration: the same jobs in this version.
  JobsPlan plan;
  plan.kind = kKind;
  plan.config_json = merged.config_json;
  for (const uint64_t s : config.at("seeds").get<std::vector<uint64_t>>()) plan.job_ids.push_back(SeedId(s));
  plan.Fingerprint();
  if (plan.fingerprint != merged.fingerprint) {
    core::ThrowInputError(out, "the partials' configuration does not plan the same jobs in this uwbsim version");
  }
  messages.Note("layout-check: summary of " + std::to_string(merged.results.size()) + " seed(s)");
  LayoutCheckReport report = WriteSummary(BuildSummary(config, merged.results, out), out, "", "");
  report.jobs_planned = static_cast<int>(merged.results.size());
  return report;
}

}  // namespace uwb::pipeline

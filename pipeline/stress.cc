#include "pipeline/stress.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/plain_name.h"
#include "core/text.h"
#include "io/run_metadata.h"
#include "localization/method.h"
#include "model/classifier.h"
#include "pipeline/generate.h"
#include "pipeline/internal/json_numbers.h"
#include "pipeline/localize.h"
#include "renders/sweep_plots.h"
#include "sim/channel_model.h"
#include "sim/scene.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kKind = "stress";
constexpr const char* kSummaryFormat = "uwbsim-stress-summary";

using internal::NumberOr;
using internal::NumberOrNull;

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  std::string s;
  core::AppendFixed(&s, v, decimals);
  return s;
}

std::string FixedOrDash(double v, int decimals) { return std::isfinite(v) ? Fixed(v, decimals) : "–"; }

// The axis label of a parameter, with its unit: the knobs by name, the channel keys by their suffix
// (the channel options put units in their names: sim/README.md).
std::string ParameterLabel(const std::string& key) {
  if (key == kStressPeople) return "Walking people (count)";
  if (key == kStressAnchorError) return "Anchor position error [m]";
  if (key == kStressPacketLoss) return "Packet loss probability";
  auto ends = [&](const char* suffix) {
    const std::string s = suffix;
    return key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_dbm")) return key + " [dBm]";
  if (ends("_db_per_m")) return key + " [dB/m]";
  if (ends("_db")) return key + " [dB]";
  if (ends("_mps")) return key + " [m/s]";
  if (ends("_m")) return key + " [m]";
  if (ends("_s")) return key + " [s]";
  if (ends("_probability")) return key + " (probability)";
  return key + " (unitless)";
}

// ---- the plan ------------------------------------------------------------------------------------

struct Job {
  size_t point = 0;
  int seed_index = 0;
  std::string id;
};

struct Plan {
  Json config;                             // the resolved configuration (stored in partials)
  std::vector<StressVary> vary;
  std::vector<std::vector<double>> points;  // first key outer, second inner
  std::vector<std::string> methods;
  int seeds = 1;
  uint64_t seed = 1;
  std::vector<Job> jobs;
  JobsPlan jobs_plan;
};

int Digits(size_t n) { return n < 10 ? 1 : 1 + Digits(n / 10); }

std::string Padded(size_t v, int width) {
  std::string s = std::to_string(v);
  return std::string(static_cast<size_t>(std::max(0, width - static_cast<int>(s.size()))), '0') + s;
}

// The plan from the resolved configuration (also what merge rebuilds it from).
Plan MakePlan(const Json& config) {
  Plan plan;
  plan.config = config;
  for (const Json& v : config.at("vary")) {
    StressVary s;
    s.key = v.at("key").get<std::string>();
    // A key names the plot files; merge rebuilds the plan from a partial's config, which is input.
    if (!core::IsPlainName(s.key)) core::ThrowInputError("vary " + s.key, core::PlainNameProblem(s.key));
    s.start = v.at("start").get<double>();
    s.stop = v.at("stop").get<double>();
    s.steps = v.at("steps").get<int>();
    plan.vary.push_back(s);
  }
  plan.methods = config.at("methods").get<std::vector<std::string>>();
  plan.seeds = config.at("seeds").get<int>();
  plan.seed = config.at("seed").get<uint64_t>();
  const std::vector<double> first = plan.vary.at(0).Values();
  const std::vector<double> second = plan.vary.size() > 1 ? plan.vary[1].Values() : std::vector<double>{};
  for (double a : first) {
    if (second.empty()) {
      plan.points.push_back({a});
    } else {
      for (double b : second) plan.points.push_back({a, b});
    }
  }
  const int pw = std::max(2, Digits(plan.points.size() - 1));
  const int sw = Digits(static_cast<size_t>(plan.seeds - 1));
  for (size_t p = 0; p < plan.points.size(); ++p) {
    for (int s = 0; s < plan.seeds; ++s) {
      plan.jobs.push_back({p, s, "p" + Padded(p, pw) + "-s" + Padded(static_cast<size_t>(s), sw)});
    }
  }
  plan.jobs_plan.kind = kKind;
  plan.jobs_plan.config_json = config.dump();
  for (const Job& j : plan.jobs) plan.jobs_plan.job_ids.push_back(j.id);
  plan.jobs_plan.Fingerprint();
  return plan;
}

// A set as Generate checks it, rethrown as the --vary (or --set) it came from: "vary <key>=<value>: why".
void CheckOneSet(const sim::Scene& scene, const std::string& flag, const std::string& key, const std::string& set_key,
                 const std::string& value) {
  try {
    CheckSet(scene, set_key, value);
  } catch (const core::InputError& e) {
    std::string why = e.what();
    for (const std::string& prefix : {"set " + set_key + "=" + value + ": ", std::string("set: ")}) {
      if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
    }
    if (why.find("unknown channel parameter") != std::string::npos) {
      why = "unknown key '" + key + "': expected " +
            (flag == "vary" ? std::string("a stress knob (people, anchor_position_error_m, packet_loss), ") : "") +
            "material.<name>.<field>, diffraction or a channel parameter (" + core::JoinList(sim::ChannelOptions::Keys(), ", ") +
            "; sim/README.md)";
    }
    core::ThrowInputError(flag + " " + key + "=" + value, why);
  }
}

// A per-anchor channel key (anchor_offset.<id>, anchor_gain_db.<id>) must name an anchor of the layout;
// Generate would refuse it only when the first job runs.
void CheckAnchorKey(const sim::AnchorLayout& layout, const std::string& flag, const std::string& key) {
  for (const char* prefix : {"anchor_offset.", "anchor_gain_db."}) {
    if (key.rfind(prefix, 0) != 0) continue;
    std::string ids;
    for (const core::Anchor& a : layout.anchors) {
      if (key == prefix + std::to_string(a.id)) return;
      ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
    }
    core::ThrowInputError(flag + " " + key, "no such anchor in layout " + layout.name + " (anchors: " + ids + ")");
  }
}

void CheckVaried(const sim::Scene& scene, const StressVary& v) {
  for (double value : v.Values()) {
    const std::string text = FormatStressValue(value);
    if (v.key == kStressPeople) {
      if (value < 0.0 || value != std::floor(value)) {
        core::ThrowInputError("vary people=" + text, "expected whole numbers of walking people >= 0");
      }
      const size_t available = scene.people.size();
      if (value > static_cast<double>(available)) {
        core::ThrowInputError("vary people=" + text,
                              "scene " + scene.name + " has " + std::to_string(available) + " walking " +
                                  (available == 1 ? "person" : "people") + "; expected 0.." + std::to_string(available));
      }
    } else if (v.key == kStressAnchorError) {
      if (!(value >= 0.0 && value <= 1000.0)) {
        core::ThrowInputError("vary " + v.key + "=" + text, "expected a survey error in [0, 1000] m");
      }
    } else if (v.key == kStressPacketLoss) {
      CheckOneSet(scene, "vary", v.key, "packet_loss_probability", text);
    } else {
      CheckOneSet(scene, "vary", v.key, v.key, text);
    }
  }
}

// ---- one job -------------------------------------------------------------------------------------

Json RunJob(const StressOptions& options, const Plan& plan, const Job& job, const std::string& out,
            const Messages& messages, JobFiles& files) {
  const std::vector<double>& values = plan.points[job.point];
  GenerateOptions g;
  g.scene = options.scene;
  g.layout = options.layout;
  g.trajectory = options.trajectory;
  g.duration_s = options.duration_s;
  g.rate_hz = options.rate_hz;
  g.seed = plan.seed + static_cast<uint64_t>(job.seed_index);
  g.sets = options.sets;
  Json values_json = Json::array();
  for (size_t k = 0; k < plan.vary.size(); ++k) {
    const std::string& key = plan.vary[k].key;
    const std::string text = FormatStressValue(values[k]);
    values_json.push_back(values[k]);
    if (key == kStressPeople) {
      g.people = static_cast<int>(std::lround(values[k]));
    } else if (key == kStressAnchorError) {
      g.anchor_position_error_m = values[k];
    } else if (key == kStressPacketLoss) {
      g.sets.emplace_back("packet_loss_probability", text);
    } else {
      g.sets.emplace_back(key, text);
    }
  }
  fs::create_directories(fs::path(out) / "runs");
  fs::create_directories(fs::path(out) / "results");
  g.out = (fs::path(out) / "runs" / (job.id + ".csv")).string();
  const std::string results_path = (fs::path(out) / "results" / (job.id + ".csv")).string();
  // Without keep_runs the run and its results are scratch, removed when the job is done: until then they are
  // registered like temporaries, so SIGTERM, SIGINT or SIGHUP mid-job removes them too (core/atomic_file.h).
  struct Scratch {
    std::vector<int> slots;
    ~Scratch() {
      for (const int slot : slots) core::UnregisterTemporary(slot);
    }
  } scratch;
  if (!options.keep_runs) {
    for (const std::string& path : {g.out, io::RunMetadataPath(g.out), results_path}) {
      scratch.slots.push_back(core::RegisterTemporary(path, /*is_directory=*/false));
    }
  }
  const GenerateReport generated = Generate(g, Messages{});

  Json methods = Json::array();
  if (generated.rows == 0) {
    // Nothing heard all run (packet_loss 1, say): no method solves anything. An expected outcome of a
    // sweep, not bad input, so it is a row of availability 0 rather than the empty-log error of localize.
    for (const std::string& name : plan.methods) {
      methods.push_back({{"method", name}, {"epochs", 0}, {"ok", 0}, {"availability", 0.0}, {"errors", 0},
                         {"mean_m", nullptr}, {"median_m", nullptr}, {"p95_m", nullptr}});
    }
    if (!options.keep_runs) {
      std::error_code ec;
      fs::remove(g.out, ec);
      fs::remove(generated.metadata_path, ec);
    } else {
      files.Add(g.out);
      files.Add(generated.metadata_path);
    }
    return {{"point", job.point}, {"seed", g.seed}, {"values", values_json}, {"ranges", 0}, {"methods", methods}};
  }

  LocalizeJobOptions l;
  l.data = g.out;
  l.model = options.model;
  for (const std::string& name : plan.methods) {
    core::Method m;
    core::ParseMethodName(name, &m);
    l.methods.push_back(m);
  }
  l.out = results_path;
  Messages warnings;
  warnings.warning = messages.warning;
  const LocalizeReport r = LocalizeAndEvaluate(l, warnings);

  for (const localization::MethodSummary& s : r.summaries) {
    const int ok = s.status_counts[static_cast<int>(core::SolveStatus::kOk)];
    methods.push_back({{"method", core::MethodName(s.method)},
                       {"epochs", s.n_epochs},
                       {"ok", ok},
                       {"availability", s.n_epochs > 0 ? static_cast<double>(ok) / s.n_epochs : 0.0},
                       {"errors", s.error.n},
                       {"mean_m", NumberOrNull(s.error.mean_m)},
                       {"median_m", NumberOrNull(s.error.median_m)},
                       {"p95_m", NumberOrNull(s.error.p95_m)}});
  }
  if (!options.keep_runs) {
    std::error_code ec;
    fs::remove(g.out, ec);
    fs::remove(generated.metadata_path, ec);
    fs::remove(l.out, ec);
  } else {
    files.Add(g.out);
    files.Add(generated.metadata_path);
    files.Add(l.out);
  }
  return {{"point", job.point}, {"seed", g.seed}, {"values", values_json}, {"ranges", generated.rows},
          {"methods", methods}};
}

// ---- the table -----------------------------------------------------------------------------------

struct Spread {
  int n = 0;
  double mean = core::kNaN, sd = core::kNaN, min = core::kNaN, max = core::kNaN;
};

Spread SpreadOf(const std::vector<double>& v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::vector<StressRow> BuildRows(const Plan& plan, const std::vector<std::string>& result_texts) {
  // results by point, in seed order
  std::vector<std::vector<Json>> by_point(plan.points.size());
  for (size_t i = 0; i < plan.jobs.size(); ++i) by_point[plan.jobs[i].point].push_back(Json::parse(result_texts.at(i)));
  std::vector<StressRow> rows;
  for (size_t p = 0; p < plan.points.size(); ++p) {
    for (const std::string& method : plan.methods) {
      std::vector<double> means, p95s, availability;
      for (const Json& r : by_point[p]) {
        for (const Json& m : r.at("methods")) {
          if (m.at("method").get<std::string>() != method) continue;
          availability.push_back(NumberOr(m, "availability"));
          const double mean = NumberOr(m, "mean_m"), p95 = NumberOr(m, "p95_m");
          if (std::isfinite(mean)) means.push_back(mean);
          if (std::isfinite(p95)) p95s.push_back(p95);
        }
      }
      const Spread mean = SpreadOf(means), p95 = SpreadOf(p95s), av = SpreadOf(availability);
      StressRow row;
      row.values = plan.points[p];
      row.method = method;
      row.seeds = mean.n;
      row.mean_m = mean.mean;
      row.mean_sd_m = mean.sd;
      row.mean_min_m = mean.min;
      row.mean_max_m = mean.max;
      row.p95_m = p95.mean;
      row.p95_sd_m = p95.sd;
      row.p95_min_m = p95.min;
      row.p95_max_m = p95.max;
      // A run whose method never solved an epoch counts with availability 0.
      row.availability = std::isfinite(av.mean) ? av.mean : 0.0;
      row.availability_min = std::isfinite(av.min) ? av.min : 0.0;
      rows.push_back(row);
    }
  }
  return rows;
}

std::string TableCsv(const Plan& plan, const std::vector<StressRow>& rows) {
  std::string csv;
  for (const StressVary& v : plan.vary) csv += v.key + ",";
  csv += "method,seeds,mean_m,mean_sd_m,mean_min_m,mean_max_m,p95_m,p95_sd_m,p95_min_m,p95_max_m,availability,"
         "availability_min\n";
  for (const StressRow& r : rows) {
    for (double v : r.values) csv += FormatStressValue(v) + ",";
    csv += r.method + "," + std::to_string(r.seeds);
    for (double v : {r.mean_m, r.mean_sd_m, r.mean_min_m, r.mean_max_m, r.p95_m, r.p95_sd_m, r.p95_min_m, r.p95_max_m,
                     r.availability, r.availability_min}) {
      csv += "," + Fixed(v, 4);
    }
    csv += "\n";
  }
  return csv;
}

std::string Cell(double mean, double sd, double lo, double hi) {
  if (!std::isfinite(mean)) return "–";
  return Fixed(mean, 3) + " ± " + Fixed(sd, 3) + " [" + Fixed(lo, 2) + ", " + Fixed(hi, 2) + "]";
}

std::string Describe(const Json& c) {
  return "scene " + c.at("scene_name").get<std::string>() + ", anchors " + c.at("layout").get<std::string>() +
         ", trajectory " + c.at("trajectory").get<std::string>();
}

std::string TableMd(const Plan& plan, const std::vector<StressRow>& rows) {
  const Json& c = plan.config;
  std::string md = "# uwbsim stress sweep\n\n";
  md += Describe(c) + "; model " + (c.at("model").is_null() ? std::string("none") : c.at("model").get<std::string>()) + "; " + std::to_string(plan.seeds) +
        " seed(s) per point (" + std::to_string(plan.seed) + ".." + std::to_string(plan.seed + plan.seeds - 1) +
        "), " + (c.at("duration_s").get<double>() > 0 ? FixedOrDash(c.at("duration_s").get<double>(), 1) + " s" : "one lap") +
        " at " + FixedOrDash(c.at("rate_hz").get<double>(), 0) + " Hz per run";
  const Json& sets = c.at("sets");
  if (!sets.empty()) {
    md += "; fixed sets";
    for (const Json& s : sets) md += " " + s.at(0).get<std::string>() + "=" + s.at(1).get<std::string>();
  }
  md += ".\n\nEach cell: the mean over seeds of each run's statistic ± its SD over seeds [smallest, largest run], in "
        "metres, over the solved epochs; availability is the mean share of epochs solved (the smallest run's in "
        "brackets).\n\n|";
  for (const StressVary& v : plan.vary) md += " " + v.key + " |";
  md += " method | seeds | mean error (m) | p95 error (m) | availability |\n|";
  for (size_t k = 0; k < plan.vary.size(); ++k) md += "---|";
  md += "---|---|---|---|---|\n";
  for (const StressRow& r : rows) {
    md += "|";
    for (double v : r.values) md += " " + FormatStressValue(v) + " |";
    md += " " + r.method + " | " + std::to_string(r.seeds) + " | " + Cell(r.mean_m, r.mean_sd_m, r.mean_min_m, r.mean_max_m) +
          " | " + Cell(r.p95_m, r.p95_sd_m, r.p95_min_m, r.p95_max_m) + " | " + Fixed(100.0 * r.availability, 1) +
          " % [" + Fixed(100.0 * r.availability_min, 1) + " %] |\n";
  }
  return md;
}

Json SummaryJson(const Plan& plan, const std::vector<StressRow>& rows) {
  Json j;
  j["format"] = kSummaryFormat;
  j["version"] = 1;
  j["uwbsim_version"] = Version();
  j["config"] = plan.config;
  j["points"] = plan.points.size();
  j["jobs"] = plan.jobs.size();
  j["statistics"] = "mean_m (p95_m): mean over seeds of each run's mean (p95) error over its solved epochs; _sd: SD "
                    "over seeds (n - 1); _min/_max: smallest and largest run; availability: mean over seeds of the "
                    "share of epochs solved with status ok";
  Json rj = Json::array();
  for (const StressRow& r : rows) {
    Json values = Json::object();
    for (size_t k = 0; k < plan.vary.size(); ++k) values[plan.vary[k].key] = r.values[k];
    rj.push_back({{"values", values},
                  {"method", r.method},
                  {"seeds", r.seeds},
                  {"mean_m", NumberOrNull(r.mean_m)},
                  {"mean_sd_m", NumberOrNull(r.mean_sd_m)},
                  {"mean_min_m", NumberOrNull(r.mean_min_m)},
                  {"mean_max_m", NumberOrNull(r.mean_max_m)},
                  {"p95_m", NumberOrNull(r.p95_m)},
                  {"p95_sd_m", NumberOrNull(r.p95_sd_m)},
                  {"p95_min_m", NumberOrNull(r.p95_min_m)},
                  {"p95_max_m", NumberOrNull(r.p95_max_m)},
                  {"availability", r.availability},
                  {"availability_min", r.availability_min}});
  }
  j["rows"] = rj;
  return j;
}

// ---- the figures ---------------------------------------------------------------------------------

std::vector<std::string> WritePlots(const Plan& plan, const std::vector<StressRow>& rows, const std::string& out) {
  const fs::path dir = fs::path(out) / "plots";
  fs::create_directories(dir);
  renders::PlotOptions o;
  o.out_dir = dir.string();
  o.width_px = 1500;
  o.height_px = 560;
  renders::RequireGnuplot(o);
  const size_t methods = plan.methods.size();
  const std::string seeds = std::to_string(plan.seeds) + " seed" + (plan.seeds == 1 ? "" : "s");
  std::vector<std::string> pngs;
  for (size_t k = 0; k < plan.vary.size(); ++k) {
    renders::SweepPlot plot;
    plot.stem = "sweep-" + plan.vary[k].key;
    plot.x_label = ParameterLabel(plan.vary[k].key);
    plot.title = "Stress sweep of " + plan.vary[k].key + " - " + Describe(plan.config);
    plot.note = "points: mean over " + seeds + "; bars: smallest..largest run";
    // With two keys, the other one held at its first value.
    const size_t other = 1 - k;
    double held = 0.0;
    if (plan.vary.size() == 2) {
      held = plan.vary[other].Values().front();
      plot.note += "; " + plan.vary[other].key + " = " + FormatStressValue(held);
    }
    for (size_t m = 0; m < methods; ++m) {
      renders::SweepCurve c;
      c.method = plan.methods[m];
      for (size_t i = m; i < rows.size(); i += methods) {
        const StressRow& r = rows[i];
        if (plan.vary.size() == 2 && r.values[other] != held) continue;
        c.x.push_back(r.values[k]);
        c.mean_m.push_back(r.mean_m);
        c.mean_lo_m.push_back(r.mean_min_m);
        c.mean_hi_m.push_back(r.mean_max_m);
        c.p95_m.push_back(r.p95_m);
        c.p95_lo_m.push_back(r.p95_min_m);
        c.p95_hi_m.push_back(r.p95_max_m);
        c.availability.push_back(r.availability);
      }
      plot.curves.push_back(c);
    }
    pngs.push_back(renders::PlotSweep(plot, o));
  }
  if (plan.vary.size() == 2) {
    const std::vector<double> xs = plan.vary[1].Values(), ys = plan.vary[0].Values();
    renders::PlotOptions ho = o;
    ho.width_px = 1000;
    ho.height_px = 760;
    for (size_t m = 0; m < methods; ++m) {
      renders::SweepHeatmap h;
      h.stem = "heatmap-" + plan.methods[m];
      h.title = plan.methods[m] + " mean error (over " + seeds + ") - " + Describe(plan.config);
      h.x_label = ParameterLabel(plan.vary[1].key);
      h.y_label = ParameterLabel(plan.vary[0].key);
      h.value_label = "Mean localization error [m]";
      h.x = xs;
      h.y = ys;
      h.value = Eigen::MatrixXd::Constant(static_cast<int>(ys.size()), static_cast<int>(xs.size()), core::kNaN);
      // Rows are point-major (first key outer), `methods` rows per point.
      for (size_t p = 0; p < plan.points.size(); ++p) {
        h.value(static_cast<int>(p / xs.size()), static_cast<int>(p % xs.size())) = rows[p * methods + m].mean_m;
      }
      pngs.push_back(renders::PlotSweepHeatmap(h, ho));
    }
  }
  return pngs;
}

StressReport Finish(const Plan& plan, const std::vector<std::string>& results, const std::string& out, bool plots) {
  StressReport report;
  report.points = static_cast<int>(plan.points.size());
  report.jobs_planned = static_cast<int>(plan.jobs.size());
  report.rows = BuildRows(plan, results);
  report.table_csv = (fs::path(out) / "table.csv").string();
  report.table_md = (fs::path(out) / "table.md").string();
  report.summary_json = (fs::path(out) / "summary.json").string();
  if (plots) report.plots = WritePlots(plan, report.rows, out);
  std::string md = TableMd(plan, report.rows);
  if (!report.plots.empty()) {
    md += "\n";
    for (const std::string& png : report.plots) {
      md += "![" + fs::path(png).stem().string() + "](plots/" + fs::path(png).filename().string() + ")\n";
    }
  }
  core::WriteFileAtomically(report.table_csv, TableCsv(plan, report.rows));
  core::WriteFileAtomically(report.table_md, md);
  // summary.json last: its presence means the sweep's outputs are complete.
  core::WriteFileAtomically(report.summary_json, SummaryJson(plan, report.rows).dump(2) + "\n");
  return report;
}

}  // namespace

std::vector<double> StressVary::Values() const {
  std::vector<double> v;
  for (int i = 0; i < steps; ++i) {
    const double x = steps == 1 ? start : start + (stop - start) * static_cast<double>(i) / (steps - 1);
    v.push_back(std::strtod(FormatStressValue(x).c_str(), nullptr));
  }
  return v;
}

std::string FormatStressValue(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.12g", value == 0.0 ? 0.0 : value);  // no "-0"
  return buffer;
}

StressVary ParseVary(const std::string& text) {
  const std::string where = "vary " + text;
  const std::string expected = "expected KEY=START:STOP:STEPS (e.g. people=0:3:4)";
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) core::ThrowInputError(where, expected);
  StressVary v;
  v.key = text.substr(0, eq);
  for (char c : v.key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) {
      core::ThrowInputError(where, expected + "; KEY '" + v.key + "' has a character other than A-Z a-z 0-9 _ .");
    }
  }
  const std::vector<std::string> parts = core::SplitList(text.substr(eq + 1), ':');
  if (parts.size() != 3) core::ThrowInputError(where, expected);
  if (!core::ParseFiniteDouble(parts[0], &v.start)) {
    core::ThrowInputError(where, expected + "; START '" + parts[0] + "' is not a finite number");
  }
  if (!core::ParseFiniteDouble(parts[1], &v.stop)) {
    core::ThrowInputError(where, expected + "; STOP '" + parts[1] + "' is not a finite number");
  }
  long steps = 0;
  if (!core::ParseInteger(parts[2], &steps) || steps < 1 || steps > kMaxVarySteps) {
    core::ThrowInputError(where, "STEPS: expected an integer in 1.." + std::to_string(kMaxVarySteps) + ", got '" +
                                     parts[2] + "'");
  }
  v.steps = static_cast<int>(steps);
  if (v.steps == 1 && v.start != v.stop) {
    core::ThrowInputError(where, "STEPS = 1 is one point: expected START = STOP (or more steps)");
  }
  return v;
}

bool StressOptions::IsValid(std::string* why) const {
  if (scene.empty()) {
    *why = "scene: expected a built-in scene name or a scene YAML file";
    return false;
  }
  if (model.empty() && std::any_of(methods.begin(), methods.end(), localization::MethodNeedsModel)) {
    *why = "model: wls-paper and wls weigh ranges by a classifier's P(LOS): expected a model file, or methods "
           "without one (nwls, robust, oracle)";
    return false;
  }
  if (out.empty()) {
    *why = "out: expected an output folder";
    return false;
  }
  if (vary.empty() || vary.size() > 2) {
    *why = "vary: expected one or two --vary KEY=START:STOP:STEPS, got " + std::to_string(vary.size());
    return false;
  }
  if (vary.size() == 2 && vary[0].key == vary[1].key) {
    *why = "vary: key " + vary[0].key + " is varied twice";
    return false;
  }
  for (const StressVary& v : vary) {
    if (v.steps < 1 || v.steps > kMaxVarySteps) {
      *why = "vary " + v.key + ": STEPS: expected an integer in 1.." + std::to_string(kMaxVarySteps);
      return false;
    }
  }
  if (seeds < 1 || seeds > kMaxStressJobs) {
    *why = "seeds: expected 1.." + std::to_string(kMaxStressJobs) + " runs per point, got " + std::to_string(seeds);
    return false;
  }
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    *why = "duration_s: expected a duration >= 0 s (0 = one lap)";
    return false;
  }
  if (methods.empty()) {
    *why = "methods: expected at least one method";
    return false;
  }
  long points = 1;
  for (const StressVary& v : vary) points *= v.steps;
  if (points * seeds > kMaxStressJobs) {
    *why = "vary: " + std::to_string(points) + " points x " + std::to_string(seeds) + " seeds = " +
           std::to_string(points * seeds) + " jobs; expected at most " + std::to_string(kMaxStressJobs);
    return false;
  }
  return true;
}

StressReport RunStress(const StressOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("stress options", why);
  // Everything is checked before the first job: a sweep of hours must not fail at its last point.
  const sim::Scene scene = sim::LoadScene(options.scene);
  const sim::AnchorLayout& layout = scene.Layout(options.layout.empty() ? scene.default_layout : options.layout);
  const sim::Trajectory& trajectory =
      scene.FindTrajectory(options.trajectory.empty() ? scene.default_trajectory : options.trajectory);
  if (!options.model.empty()) model::Classifier::Load(options.model);
  for (const auto& [key, value] : options.sets) {
    CheckOneSet(scene, "set", key, key, value);
    CheckAnchorKey(layout, "set", key);
  }
  for (const StressVary& v : options.vary) {
    CheckVaried(scene, v);
    CheckAnchorKey(layout, "vary", v.key);
  }
  if (options.plots) {
    renders::PlotOptions p;
    renders::RequireGnuplot(p);
  }

  Json config;
  config["scene"] = options.scene;
  config["scene_name"] = scene.name;
  config["layout"] = layout.name;
  config["trajectory"] = trajectory.name;
  // The model by name and content, so partials run on hosts with the model at another path still match.
  config["model"] = options.model.empty() ? Json() : Json(fs::path(options.model).filename().string());
  config["model_fnv1a64"] = options.model.empty()
                                ? Json()
                                : Json(core::Hex64(core::Fnv1a64(core::ReadWholeFile(options.model, "cannot read the model file"))));
  Json vary = Json::array();
  for (const StressVary& v : options.vary) {
    vary.push_back({{"key", v.key}, {"start", v.start}, {"stop", v.stop}, {"steps", v.steps}, {"values", v.Values()}});
  }
  config["vary"] = vary;
  config["seeds"] = options.seeds;
  config["seed"] = options.seed;
  config["duration_s"] = options.duration_s;
  config["rate_hz"] = options.rate_hz;
  Json sets = Json::array();
  for (const auto& [key, value] : options.sets) sets.push_back({key, value});
  config["sets"] = sets;
  Json methods = Json::array();
  for (core::Method m : options.methods) methods.push_back(core::MethodName(m));
  config["methods"] = methods;
  const Plan plan = MakePlan(config);

  JobsOptions jobs_options;
  jobs_options.out = options.out;
  jobs_options.shard = options.shard;
  jobs_options.resume = options.resume;
  const JobsRun run = RunJobs(
      plan.jobs_plan, jobs_options,
      [&](size_t i, const std::string& out, JobFiles& files) {
        return RunJob(options, plan, plan.jobs[i], out, messages, files).dump();
      },
      messages);
  if (!options.keep_runs) {
    std::error_code ec;
    fs::remove(fs::path(options.out) / "runs", ec);  // only when empty
    fs::remove(fs::path(options.out) / "results", ec);
  }
  StressReport report;
  if (options.shard.whole()) report = Finish(plan, run.results, options.out, options.plots);
  report.points = static_cast<int>(plan.points.size());
  report.jobs_planned = static_cast<int>(plan.jobs.size());
  report.jobs_run = run.run;
  report.jobs_kept = run.kept;
  report.partial = run.partial;
  return report;
}

StressReport FinishMergedStress(const MergedJobs& merged, const std::string& out, const Messages& messages) {
  const Plan plan = MakePlan(Json::parse(merged.config_json));
  if (plan.jobs_plan.fingerprint != merged.fingerprint) {
    core::ThrowInputError(out, "the partials' configuration does not plan the same jobs in this uwbsim version");
  }
  (void)messages;
  return Finish(plan, merged.results, out, /*plots=*/true);
}

}  // namespace uwb::pipeline

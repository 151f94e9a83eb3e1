#include "pipeline/experiment.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/estimate_csv.h"
#include "core/measurement_csv.h"
#include "core/text.h"
#include "io/run_metadata.h"
#include "localization/error_statistics.h"
#include "model/classifier.h"
#include "model/features.h"
#include "model/metrics.h"
#include "model/mlp.h"
#include "model/sweep.h"
#include "pipeline/generate.h"
#include "pipeline/internal/json_numbers.h"
#include "pipeline/localize.h"
#include "pipeline/models.h"
#include "pipeline/render.h"
#include "sim/scene.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using core::Method;

constexpr const char* kKind = "experiment";
constexpr const char* kSummaryFormat = "uwbsim-experiment-summary";

using internal::NumberOr;
using internal::NumberOrNull;

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  std::string s;
  core::AppendFixed(&s, v, decimals);
  return s;
}

std::string SignedPct(double v) {
  if (!std::isfinite(v)) return "–";
  return (v >= 0 ? "+" : "−") + Fixed(std::fabs(v), 1) + " %";
}

// ---- the plan ------------------------------------------------------------------------------------

enum class JobKind { kBaseline, kModel, kSweep, kVideo };

struct Job {
  JobKind kind;
  std::string id;
  std::string test;                // baseline
  std::string training;            // model, sweep
  std::string feature_set;         // model, sweep
  std::vector<std::string> tests;  // model: the tests its tables pair it with
  model::SweepConfig sweep;        // sweep
};

// Everything a job or the summary needs, resolved from the config, the profile and the options.
struct Plan {
  io::ExperimentConfig config;
  io::ExperimentProfile profile;
  std::string config_dir;  // relative scene paths resolve against it
  uint64_t seed = 1;
  bool video = false;
  DataFormat runs_format = DataFormat::kCsv;  // the test runs' (training recordings are always CSV)
  std::string video_test, video_training, video_feature_set;
  std::vector<Job> jobs;
  JobsPlan jobs_plan;
  int parallel = 1;  // jobs at once (not part of the plan's identity: any count gives the same bytes)
};

std::string SceneSource(const Plan& plan, const std::string& scene) {
  for (const std::string& b : sim::BuiltInSceneNames()) {
    if (scene == b) return scene;
  }
  if (!scene.empty() && scene[0] == '/') return scene;
  return (fs::path(plan.config_dir) / scene).lexically_normal().string();
}

// A test run's file, relative to the output folder: runs/<test>.csv or runs/<test>.mcap.
std::string TestRunRel(const Plan& plan, const std::string& test) {
  return "runs/" + test + "." + DataFormatName(plan.runs_format);
}

std::string ModelName(const std::string& training, const std::string& feature_set) {
  return training + "-" + feature_set;
}

std::string SweepName(const model::SweepConfig& c) {
  return std::to_string(c.layers) + "x" + std::to_string(c.neurons) + "x" + std::to_string(c.epochs);
}

// Checks that a scene loads and has the layout and trajectories; `where` is the config's key.
void CheckSceneRefs(const Plan& plan, const std::string& where, int line, const std::string& scene_name,
                    const std::string& layout, const std::vector<std::string>& trajectories) {
  const std::string at = line > 0 ? plan.config.source + ":" + std::to_string(line) : plan.config.source;
  sim::Scene scene;
  try {
    scene = sim::LoadScene(SceneSource(plan, scene_name));
  } catch (const core::InputError& e) {
    core::ThrowInputError(at, where + ".scene: " + e.what());
  }
  try {
    scene.Layout(layout.empty() ? scene.default_layout : layout);
  } catch (const core::InputError& e) {
    core::ThrowInputError(at, where + ".layout: " + e.what());
  }
  for (const std::string& t : trajectories) {
    try {
      scene.FindTrajectory(t.empty() ? scene.default_trajectory : t);
    } catch (const core::InputError& e) {
      core::ThrowInputError(at, where + ".trajectory: " + e.what());
    }
  }
}

Plan MakePlan(const io::ExperimentConfig& config, const std::string& yaml_text, const ExperimentOptions& options) {
  Plan plan;
  plan.config = config;
  const std::string source = config.source;
  const size_t slash = source.find_last_of('/');
  plan.config_dir = slash == std::string::npos ? "." : source.substr(0, slash == 0 ? 1 : slash);
  const io::ExperimentProfile* profile = config.Profile(options.profile);
  if (profile == nullptr) {
    std::string names;
    for (const io::ExperimentProfile& p : config.profiles) names += (names.empty() ? "" : ", ") + p.name;
    core::ThrowInputError("profile", "no profile '" + options.profile + "' in " + source + " (it has " + names + ")");
  }
  plan.profile = *profile;
  model::ParseHidden(plan.profile.hidden, plan.profile.hidden_where.empty()
                                             ? source + ": profiles." + plan.profile.name + ".hidden"
                                             : plan.profile.hidden_where);
  plan.seed = options.seed.value_or(config.seed);
  plan.video = options.video;
  plan.runs_format = options.runs_format.value_or(RunFileFormat(config.runs_format));

  for (const io::ExperimentTraining& t : config.trainings) {
    CheckSceneRefs(plan, "training." + t.name, t.line, t.scene, t.layout, {t.los_trajectory, t.nlos_trajectory});
  }
  for (const io::ExperimentTest& t : config.tests) {
    CheckSceneRefs(plan, "tests." + t.name, t.line, t.scene, t.layout, {t.trajectory});
  }
  for (const io::ExperimentFeatureSet& f : config.feature_sets) {
    try {
      model::ResolveFeatureNames(f.features, "features");
    } catch (const core::InputError& e) {
      core::ThrowInputError(source + ":" + std::to_string(f.line), "feature_sets." + f.name + ".features: " + e.what());
    }
  }

  // Baselines first (cheap), then one job per model, then the grid, then the video.
  std::vector<std::string> tests;
  for (const io::ExperimentTable& t : config.tables) {
    for (const std::string& te : t.tests) {
      if (std::find(tests.begin(), tests.end(), te) == tests.end()) tests.push_back(te);
    }
  }
  for (const std::string& te : tests) plan.jobs.push_back(Job{JobKind::kBaseline, "baseline-" + te, te, "", "", {}, {}});
  std::map<std::string, size_t> model_job;
  for (const io::ExperimentTable& t : config.tables) {
    for (const std::string& f : t.feature_sets) {
      const std::string name = ModelName(t.training, f);
      auto it = model_job.find(name);
      if (it == model_job.end()) {
        it = model_job.emplace(name, plan.jobs.size()).first;
        plan.jobs.push_back(Job{JobKind::kModel, "model-" + name, "", t.training, f, {}, {}});
      }
      std::vector<std::string>& mt = plan.jobs[it->second].tests;
      for (const std::string& te : t.tests) {
        if (std::find(mt.begin(), mt.end(), te) == mt.end()) mt.push_back(te);
      }
    }
  }
  if (plan.profile.hyperparameters && config.has_hyperparameters) {
    std::vector<model::SweepConfig> grid;
    try {
      grid = model::ParseSweepConfigs(config.hyperparameters.grid);
    } catch (const core::InputError& e) {
      core::ThrowInputError(source + ":" + std::to_string(config.hyperparameters.line), std::string("hyperparameters.grid: ") + e.what());
    }
    for (const model::SweepConfig& c : grid) {
      plan.jobs.push_back(Job{JobKind::kSweep, "sweep-" + SweepName(c), "", config.hyperparameters.training,
                              config.hyperparameters.feature_set, {}, c});
    }
  }
  if (plan.video) {
    // The corridor 9-anchor test when the config has one, else the last test of the first table; drawn
    // with the first model its first table pairs with it.
    const io::ExperimentTable* table = &config.tables.front();
    plan.video_test = table->tests.back();
    for (const io::ExperimentTable& t : config.tables) {
      if (std::find(t.tests.begin(), t.tests.end(), "corridor_9") != t.tests.end()) {
        table = &t;
        plan.video_test = "corridor_9";
        break;
      }
    }
    plan.video_training = table->training;
    plan.video_feature_set = table->feature_sets.front();
    plan.jobs.push_back(Job{JobKind::kVideo, "video", plan.video_test, plan.video_training, plan.video_feature_set, {}, {}});
  }

  // The identity of the run: the config text, the profile, the seed and the options that change outputs.
  Json identity = {{"config_yaml", yaml_text}, {"config_dir", plan.config_dir}, {"profile", plan.profile.name},
                   {"seed", plan.seed}, {"video", plan.video}};
  // Only when not CSV, so the identity (and fingerprint) of a CSV experiment is what it always was.
  if (plan.runs_format != DataFormat::kCsv) identity["runs_format"] = DataFormatName(plan.runs_format);
  plan.jobs_plan.kind = kKind;
  plan.jobs_plan.config_json = identity.dump();
  for (const Job& j : plan.jobs) plan.jobs_plan.job_ids.push_back(j.id);
  plan.jobs_plan.Fingerprint();
  return plan;
}

// The plan again from a partial's stored identity (merge).
Plan PlanFromIdentity(const std::string& identity_json, const std::string& source_for_messages) {
  const Json id = Json::parse(identity_json);
  ExperimentOptions options;
  options.profile = id.at("profile").get<std::string>();
  options.seed = id.at("seed").get<uint64_t>();
  options.video = id.at("video").get<bool>();
  options.runs_format = RunFileFormat(id.value("runs_format", "csv"));
  const std::string yaml = id.at("config_yaml").get<std::string>();
  const std::string dir = id.at("config_dir").get<std::string>();
  io::ExperimentConfig config = io::ParseExperimentConfig(yaml, (fs::path(dir) / source_for_messages).string());
  return MakePlan(config, yaml, options);
}

// "  train office-all: epoch 3/10 [######              ]" for the terminal's status line.
std::string EpochBar(const std::string& what, int epoch, int epochs) {
  constexpr int kWidth = 30;
  const int filled = epochs > 0 ? kWidth * epoch / epochs : kWidth;
  return "  train " + what + ": epoch " + std::to_string(epoch) + "/" + std::to_string(epochs) + " [" +
         std::string(filled, '#') + std::string(kWidth - filled, ' ') + "]";
}

// The progress line of the trainings running now: one bar, or "a 12/300 | b 40/300" when jobs run at once.
class EpochBars {
 public:
  explicit EpochBars(const Messages& messages) : messages_(messages) {}
  void Show(const std::string& name, int epoch, int epochs) {
    std::lock_guard<std::mutex> lock(mu_);
    now_[name] = {epoch, epochs};
    if (now_.size() == 1) {
      messages_.Progress(EpochBar(name, epoch, epochs));
      return;
    }
    std::string line = "  train";
    for (const auto& [n, e] : now_) {
      line += (line.size() > 7 ? " | " : " ") + n + " " + std::to_string(e.first) + "/" + std::to_string(e.second);
    }
    messages_.Progress(line);
  }
  void Done(const std::string& name) {
    std::lock_guard<std::mutex> lock(mu_);
    now_.erase(name);
  }

 private:
  const Messages& messages_;
  std::mutex mu_;
  std::map<std::string, std::pair<int, int>> now_;
};

// `messages` behind one lock, for jobs that report at once.
Messages Serialized(const Messages& messages) {
  auto mu = std::make_shared<std::mutex>();
  const auto locked = [mu](const std::function<void(const std::string&)>& f) -> std::function<void(const std::string&)> {
    if (!f) return nullptr;
    return [mu, f](const std::string& text) {
      std::lock_guard<std::mutex> lock(*mu);
      f(text);
    };
  };
  return {locked(messages.note), locked(messages.warning), locked(messages.progress)};
}

// ---- running one job -----------------------------------------------------------------------------

class Runner {
 public:
  Runner(const Plan& plan, const std::string& out, bool resume, const Messages& messages)
      : plan_(plan), out_(out), resume_(resume), messages_(messages) {}

  // Runs `job`; every file it writes or uses goes into `files`, which its record vouches for.
  std::string Run(const Job& job, JobFiles& files) {
    switch (job.kind) {
      case JobKind::kBaseline: return Baseline(job, files).dump();
      case JobKind::kModel: return ModelJob(job, files).dump();
      case JobKind::kSweep: return SweepJob(job, files).dump();
      case JobKind::kVideo: return VideoJob(job, files).dump();
    }
    return "{}";
  }

  std::string TestRunPath(const std::string& test) const { return Path(TestRunRel(plan_, test)); }
  std::string ResultsPath(const std::string& test, const std::string& what) const {
    return Path("results/" + test + "--" + what + ".csv");
  }

 private:
  std::string Path(const std::string& rel) const { return (fs::path(out_) / rel).string(); }

  // Whether `path` may be reused: made earlier in this process, or (--resume) vouched for by a job record
  // of this plan and still of the size and SHA-256 recorded, with its sidecar when it needs one. A file no
  // record vouches for (its job was killed), or a damaged one, is made again.
  bool Reusable(const std::string& path, bool needs_sidecar, const JobFiles& files) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (made_.count(path)) return true;
    }
    if (!resume_) return false;
    return files.Verified(path) && (!needs_sidecar || files.Verified(io::RunMetadataPath(path)));
  }

  // The lock of one file that jobs running at once may both need (a training run, a test run, a model):
  // the first makes it while the others wait, then finds it made.
  std::mutex& FileLock(const std::string& path) {
    std::lock_guard<std::mutex> lock(mu_);
    return file_locks_[path];
  }
  void MarkMade(const std::string& path) {
    std::lock_guard<std::mutex> lock(mu_);
    made_.insert(path);
  }

  void EnsureRun(const std::string& path, const std::string& scene, const std::string& layout,
                 const std::string& trajectory, double duration_s, uint64_t seed, DataFormat format,
                 JobFiles& files) {
    files.Add(path);
    files.Add(io::RunMetadataPath(path));
    std::lock_guard<std::mutex> file_lock(FileLock(path));
    if (Reusable(path, true, files)) return;
    fs::create_directories(fs::path(path).parent_path());
    GenerateOptions g;
    g.scene = SceneSource(plan_, scene);
    g.layout = layout;
    g.trajectory = trajectory;
    g.duration_s = duration_s;
    g.rate_hz = plan_.config.rate_hz;
    g.seed = seed;
    g.format = format;
    g.out = path;
    messages_.Note("  generate " + fs::path(path).filename().string());
    Generate(g, Messages{});
    MarkMade(path);
  }

  std::pair<std::string, std::string> EnsureTrainingData(const std::string& training, JobFiles& files) {
    const io::ExperimentTraining& t = *plan_.config.Training(training);
    const std::string los = Path("data/" + training + "-los.csv");
    const std::string nlos = Path("data/" + training + "-nlos.csv");
    EnsureRun(los, t.scene, t.layout, t.los_trajectory, plan_.profile.train_duration_s, plan_.seed, DataFormat::kCsv,
              files);
    EnsureRun(nlos, t.scene, t.layout, t.nlos_trajectory, plan_.profile.train_duration_s, plan_.seed, DataFormat::kCsv,
              files);
    return {los, nlos};
  }

  std::string EnsureTestRun(const std::string& test, JobFiles& files) {
    const io::ExperimentTest& t = *plan_.config.Test(test);
    const std::string path = TestRunPath(test);
    EnsureRun(path, t.scene, t.layout, t.trajectory, plan_.profile.test_duration_s, plan_.seed + 1,
              plan_.runs_format, files);
    return path;
  }

  TrainJobOptions TrainOptionsFor(const std::string& training, const std::string& feature_set, JobFiles& files) {
    const auto [los, nlos] = EnsureTrainingData(training, files);
    TrainJobOptions t;
    t.data = {los, nlos};
    t.file_labels = {1, 0};
    t.features.names = model::ResolveFeatureNames(plan_.config.FeatureSet(feature_set)->features, "features");
    t.train.hidden = model::ParseHidden(plan_.profile.hidden, "hidden");
    t.train.epochs = plan_.profile.epochs;
    t.train.seed = plan_.seed;
    t.train.workers = plan_.parallel > 1 ? 1 : 0;  // one core per job when jobs run at once; same bytes
    t.max_rows = plan_.profile.max_rows;
    return t;
  }

  // Trains the model unless it is reusable; returns its path and its validation accuracy as the model file
  // stores it (so a kept model reports the same figure as a new one).
  std::string EnsureModel(const std::string& training, const std::string& feature_set, double* val_accuracy,
                          JobFiles& files) {
    const std::string path = Path("models/" + ModelName(training, feature_set) + ".uwbmodel");
    files.Add(path);
    std::lock_guard<std::mutex> file_lock(FileLock(path));
    if (!Reusable(path, false, files)) {
      fs::create_directories(fs::path(path).parent_path());
      TrainJobOptions t = TrainOptionsFor(training, feature_set, files);
      t.out = path;
      messages_.Note("  train " + ModelName(training, feature_set) + " (" + plan_.profile.hidden + ", " +
                     std::to_string(plan_.profile.epochs) + " epochs)");
      const std::string name = ModelName(training, feature_set);
      Train(t, [this, name](const model::EpochStats& e) { bars_.Show(name, e.epoch, e.epochs); }, Messages{});
      bars_.Done(name);
      MarkMade(path);
    }
    if (val_accuracy) *val_accuracy = model::Classifier::Load(path).provenance().val_accuracy;
    return path;
  }

  // Localizes a test run with `methods` (and the model, for the weighted ones) into `results`.
  Json Localize(const std::string& run, const std::string& model_path, const std::vector<Method>& methods,
                const std::string& results, JobFiles& files) {
    fs::create_directories(fs::path(results).parent_path());
    files.Add(results);
    LocalizeJobOptions l;
    l.data = run;
    l.model = model_path;
    l.methods = methods;
    l.out = results;
    const LocalizeReport r = LocalizeAndEvaluate(l, Messages{});
    Json methods_json = Json::array();
    for (const localization::MethodSummary& s : r.summaries) {
      const int ok = s.status_counts[static_cast<int>(core::SolveStatus::kOk)];
      methods_json.push_back({{"method", core::MethodName(s.method)},
                              {"epochs", s.n_epochs},
                              {"ok", ok},
                              {"too_few_anchors", s.status_counts[static_cast<int>(core::SolveStatus::kTooFewAnchors)]},
                              {"degenerate", s.status_counts[static_cast<int>(core::SolveStatus::kDegenerate)]},
                              {"not_converged", s.status_counts[static_cast<int>(core::SolveStatus::kNotConverged)]},
                              {"availability", NumberOrNull(s.availability)},
                              {"errors", s.error.n},
                              {"mean_m", NumberOrNull(s.error.mean_m)},
                              {"median_m", NumberOrNull(s.error.median_m)},
                              {"sd_m", NumberOrNull(s.error.sd_m)},
                              {"p95_m", NumberOrNull(s.error.p95_m)}});
    }
    return methods_json;
  }

  Json Baseline(const Job& job, JobFiles& files) {
    const std::string run = EnsureTestRun(job.test, files);
    return {{"test", job.test},
            {"results", "results/" + job.test + "--baseline.csv"},
            {"methods", Localize(run, "", {Method::kNwls, Method::kRobust, Method::kOracle},
                                 ResultsPath(job.test, "baseline"), files)}};
  }

  // How often the recording-level labels disagree with the rows' geometric labels.
  Json LabelAgreement(const std::string& los, const std::string& nlos) {
    long rows[2] = {0, 0}, disagree[2] = {0, 0};
    const std::string files[2] = {nlos, los};
    for (int label = 0; label < 2; ++label) {
      core::MeasurementCsvCallbacks callbacks;
      callbacks.row = [&](const core::Measurement&, const core::GroundTruth& g, double) {
        ++rows[label];
        disagree[label] += g.los != label;
      };
      core::ReadMeasurementCsvRows(files[label], callbacks, core::MeasurementCsvScope::kFeaturesAndLabels);
    }
    return {{"los_recording_rows", rows[1]},
            {"los_recording_geometric_nlos_rows", disagree[1]},
            {"nlos_recording_rows", rows[0]},
            {"nlos_recording_geometric_los_rows", disagree[0]}};
  }

  // The test run at `run`, loaded once (std::map nodes stay put, so the reference outlives the lock).
  const core::MeasurementLog& Log(const std::string& run) {
    std::lock_guard<std::mutex> file_lock(FileLock(run + " (loaded)"));
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (auto it = logs_.find(run); it != logs_.end()) return it->second;
    }
    core::MeasurementLog log = LoadLog(run, Messages{});
    std::lock_guard<std::mutex> lock(mu_);
    return logs_.emplace(run, std::move(log)).first->second;
  }

  Json ClassifierMetrics(const std::string& model_path, const std::string& run) {
    const model::Classifier classifier = model::Classifier::Load(model_path);
    const core::MeasurementLog& log = Log(run);
    const std::vector<double> p = classifier.PredictLos(log);
    std::vector<float> y(log.truth.size());
    for (size_t i = 0; i < y.size(); ++i) y[i] = log.truth[i].los == 1 ? 1.0f : 0.0f;
    const model::BinaryMetrics m = model::EvaluateBinary(p, y);
    return {{"rows", static_cast<long>(y.size())},
            {"accuracy", m.accuracy},
            {"precision", NumberOrNull(m.precision)},  // null where undefined (model/metrics.h)
            {"recall", NumberOrNull(m.recall)},
            {"f1", NumberOrNull(m.f1)},
            {"roc_auc", NumberOrNull(m.roc_auc)},
            {"confusion", {{"los_as_los", m.tp}, {"nlos_as_los", m.fp}, {"nlos_as_nlos", m.tn}, {"los_as_nlos", m.fn}}}};
  }

  Json ModelJob(const Job& job, JobFiles& files) {
    double val_accuracy = core::kNaN;
    const std::string model_path = EnsureModel(job.training, job.feature_set, &val_accuracy, files);
    const auto [los, nlos] = EnsureTrainingData(job.training, files);
    Json tests = Json::object();
    for (const std::string& test : job.tests) {
      const std::string run = EnsureTestRun(test, files);
      const std::string what = ModelName(job.training, job.feature_set);
      messages_.Note("  localize " + test + " with " + what);
      tests[test] = {{"results", "results/" + test + "--" + what + ".csv"},
                     {"methods", Localize(run, model_path, {Method::kWlsPaper, Method::kWls}, ResultsPath(test, what), files)},
                     {"classifier", ClassifierMetrics(model_path, run)}};
    }
    return {{"training", job.training},
            {"feature_set", job.feature_set},
            {"model", "models/" + ModelName(job.training, job.feature_set) + ".uwbmodel"},
            {"val_accuracy", NumberOrNull(val_accuracy)},
            {"labels", LabelAgreement(los, nlos)},
            {"tests", tests}};
  }

  Json SweepJob(const Job& job, JobFiles& files) {
    TrainJobOptions t = TrainOptionsFor(job.training, job.feature_set, files);
    SweepJobOptions s;
    s.data = t.data;
    s.file_labels = t.file_labels;
    s.features = t.features;
    s.max_rows = t.max_rows;
    s.sweep.configs = {job.sweep};
    s.sweep.train = t.train;
    s.sweep.epoch_scale = 1.0;
    messages_.Note("  sweep " + SweepName(job.sweep));
    const std::string name = "sweep " + SweepName(job.sweep);
    const SweepReport r =
        Sweep(s, [this, name](const model::EpochStats& e) { messages_.Progress(EpochBar(name, e.epoch, e.epochs)); },
              Messages{});
    const model::SweepRow& row = r.result.rows.at(0);
    return {{"layers", row.config.layers}, {"neurons", row.config.neurons}, {"epochs", row.epochs_run},
            {"train_rows", r.result.train_rows}, {"test_rows", r.result.test_rows},
            {"accuracy", row.accuracy}, {"precision", NumberOrNull(row.precision)}};
  }

  Json VideoJob(const Job& job, JobFiles& files) {
    const std::string run = EnsureTestRun(job.test, files);
    const std::string model_path = EnsureModel(job.training, job.feature_set, nullptr, files);
    const std::string results = ResultsPath(job.test, "video");
    Localize(run, model_path, {Method::kNwls, Method::kWls}, results, files);
    // The run with the model's P(LOS) per range, so the video shows what the classifier said.
    ClassifyOptions c;
    c.model = model_path;
    c.data = run;
    c.out = Path("video/" + job.test + "-p_los.csv");
    fs::create_directories(fs::path(c.out).parent_path());
    Classify(c, Messages{});
    files.Add(c.out);
    if (fs::exists(io::RunMetadataPath(c.out))) files.Add(io::RunMetadataPath(c.out));
    const io::ExperimentTest& t = *plan_.config.Test(job.test);
    RenderJobOptions r;
    r.scene = SceneSource(plan_, t.scene);
    r.layout = t.layout;
    r.data = c.out;
    r.results = results;
    r.playback.out_path = Path("video/" + job.test + ".mp4");
    fs::create_directories(fs::path(r.playback.out_path).parent_path());
    messages_.Note("  render " + fs::path(r.playback.out_path).filename().string());
    const renders::PlaybackSummary summary = Render(r, Messages{});
    files.Add(r.playback.out_path);
    return {{"test", job.test}, {"video", "video/" + job.test + ".mp4"}, {"frames", summary.n_frames}};
  }

  const Plan& plan_;
  std::string out_;
  bool resume_;
  const Messages& messages_;  // safe to call from jobs running at once (RunExperiment serializes it)
  EpochBars bars_{messages_};
  std::mutex mu_;  // guards made_, logs_ and file_locks_
  std::set<std::string> made_;  // runs and models made in this process, so jobs sharing one make it once
  // Test runs loaded for the classifier metrics, by path: every model of a test is scored on the same log.
  std::map<std::string, core::MeasurementLog> logs_;
  std::map<std::string, std::mutex> file_locks_;
};

// ---- the summary and the report ------------------------------------------------------------------

const Json* FindMethod(const Json& methods, const char* name) {
  for (const Json& m : methods) {
    if (m.at("method").get<std::string>() == name) return &m;
  }
  return nullptr;
}

struct TableRow {
  std::string label;
  std::string method;
  std::string model;  // empty for the model-free methods
  const Json* stats = nullptr;
};

Json RowJson(const TableRow& row, double nwls_mean) {
  const Json& s = *row.stats;
  const double mean = NumberOr(s, "mean_m");
  const double improvement = row.method == "nwls" ? core::kNaN : (nwls_mean - mean) / nwls_mean * 100.0;
  return {{"row", row.label},
          {"method", row.method},
          {"model", row.model.empty() ? Json() : Json(row.model)},
          {"mean_m", NumberOrNull(mean)},
          {"median_m", s.at("median_m")},
          {"sd_m", s.at("sd_m")},
          {"p95_m", s.at("p95_m")},
          {"improvement_vs_nwls_pct", NumberOrNull(improvement)},
          {"epochs", s.at("epochs")},
          {"solved", s.at("ok")},
          {"too_few_anchors", s.at("too_few_anchors")},
          {"availability", s.at("availability")}};
}

// The CDF, trajectory and error-over-time figures of one table's test: the baseline methods and the
// table's first model's wls, drawn on the test scene's floor plan. Returns the PNGs written.
std::vector<std::string> WritePlots(const Plan& plan, const std::string& out, const io::ExperimentTable& table,
                                    const std::string& test, const std::string& baseline_rel,
                                    const std::string& model_rel) {
  const fs::path dir = fs::path(out) / "plots" / (table.id + "-" + test);
  fs::create_directories(dir);
  std::vector<core::EpochEstimate> estimates = core::ReadEstimatesCsv((fs::path(out) / baseline_rel).string());
  for (const core::EpochEstimate& e : core::ReadEstimatesCsv((fs::path(out) / model_rel).string())) {
    if (e.method == Method::kWls) estimates.push_back(e);
  }
  std::stable_sort(estimates.begin(), estimates.end(),
                   [](const core::EpochEstimate& a, const core::EpochEstimate& b) { return a.t_s < b.t_s; });
  const std::string combined = (dir / "results.csv").string();
  core::WriteEstimatesCsv(combined, estimates, false);
  const io::ExperimentTest& te = *plan.config.Test(test);
  PlotJobOptions p;
  p.results = combined;
  p.data = (fs::path(out) / TestRunRel(plan, test)).string();
  p.scene = SceneSource(plan, te.scene);
  p.layout = te.layout;
  p.spearman_from_data = false;
  p.title_scene = te.scene + " (Table " + table.id + ")";
  p.plot.out_dir = dir.string();
  return Plot(p);
}

// The report's figures: each gnuplot run waits mostly on gnuplot itself (about 1 s a figure), so they run
// two at a time after the text is built; the markdown holds a placeholder per figure set until then.
class PlotQueue {
 public:
  // Queues a figure set; returns its placeholder. `alt` names the images (empty: the file stem).
  std::string Add(std::function<std::vector<std::string>()> task, const std::string& alt) {
    tasks_.push_back(std::move(task));
    alts_.push_back(alt);
    return Placeholder(tasks_.size() - 1);
  }

  // Runs every queued set and replaces each placeholder in `md` by its image lines (paths relative to out).
  std::string RunAndFill(std::string md, const std::string& out) {
    std::vector<std::vector<std::string>> pngs(tasks_.size());
    std::vector<std::exception_ptr> errors(tasks_.size());
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t i = next++; i < tasks_.size(); i = next++) {
        try {
          pngs[i] = tasks_[i]();
        } catch (...) {
          errors[i] = std::current_exception();
        }
      }
    };
    std::thread other(worker);
    worker();
    other.join();
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    for (size_t i = 0; i < tasks_.size(); ++i) {
      std::string lines;
      for (const std::string& png : pngs[i]) {
        lines += "![" + (alts_[i].empty() ? fs::path(png).stem().string() : alts_[i]) + "](" +
                 fs::relative(png, out).string() + ")\n";
      }
      const std::string token = Placeholder(i);
      md.replace(md.find(token), token.size(), lines);
    }
    return md;
  }

 private:
  static std::string Placeholder(size_t i) { return "\x01plots " + std::to_string(i) + "\x01"; }
  std::vector<std::function<std::vector<std::string>()>> tasks_;
  std::vector<std::string> alts_;
};

struct Summary {
  Json json;
  std::string markdown;
  std::string headline;
};

std::string MdTableHeader() {
  return "| row | mean (m) | median (m) | SD (m) | improvement vs NWLS | p95 (m) | solved / epochs | too few anchors | "
         "availability |\n|---|---|---|---|---|---|---|---|---|\n";
}

Summary BuildSummary(const Plan& plan, const std::vector<std::string>& result_texts, const std::string& out) {
  std::map<std::string, Json> results;
  for (size_t i = 0; i < plan.jobs.size(); ++i) results[plan.jobs[i].id] = Json::parse(result_texts.at(i));
  const io::ExperimentConfig& config = plan.config;
  Summary sum;
  Json& j = sum.json;
  j["format"] = kSummaryFormat;
  j["version"] = 1;
  j["uwbsim_version"] = Version();
  j["profile"] = plan.profile.name;
  j["seed"] = plan.seed;
  j["network"] = {{"hidden", plan.profile.hidden}, {"epochs", plan.profile.epochs},
                  {"max_rows", plan.profile.max_rows}};
  j["durations"] = {{"train_recording_s", plan.profile.train_duration_s},
                    {"test_run_s", plan.profile.test_duration_s}, {"rate_hz", config.rate_hz}};
  j["availability_rule"] = "availability = epochs solved with status ok / epochs; a fix needs >= 3 anchors (2-D). "
                           "mean, median, SD and p95 cover the solved epochs only.";

  PlotQueue plots;
  std::string md;
  md += "# uwbsim experiment: the paper's Section IV on synthetic data\n\n";
  md += "Profile `" + plan.profile.name + "`, seed " + std::to_string(plan.seed) + ". Network " + plan.profile.hidden +
        ", " + std::to_string(plan.profile.epochs) + " epochs" +
        (plan.profile.max_rows > 0 ? ", at most " + std::to_string(plan.profile.max_rows) + " training rows" : "") +
        ". Training recordings " + Fixed(plan.profile.train_duration_s, 0) + " s each; test runs " +
        (plan.profile.test_duration_s > 0 ? Fixed(plan.profile.test_duration_s, 0) + " s" : std::string("one lap")) +
        ", " + Fixed(config.rate_hz, 0) + " Hz. Test runs use seed " + std::to_string(plan.seed + 1) + ".\n\n";
  md += "Rows: the paper's `wls-paper` (Σ(βᵢd̂ᵢ − ‖x − Xᵢ‖)²) first, then uwbsim's `wls` (weights P(LOS) with a "
        "floor), `robust` (Huber, no model) and `oracle` (the true labels: NLOS weight 0 whenever enough LOS ranges "
        "remain). Error statistics and the CDFs cover the solved epochs only; *availability* is the share of "
        "epochs solved, every tick of a run counted (ticks where no anchor was heard are *too few anchors*). "
        "Improvement is of the mean over NWLS. The paper's figures beside each table were measured on its real "
        "data, not on these scenes.\n\n";

  // Training labels.
  Json training = Json::object();
  std::set<std::string> trainings_seen;
  for (const Job& job : plan.jobs) {
    if (job.kind != JobKind::kModel || trainings_seen.count(job.training)) continue;
    trainings_seen.insert(job.training);
    const Json& labels = results[job.id].at("labels");
    const long rows = labels.at("los_recording_rows").get<long>() + labels.at("nlos_recording_rows").get<long>();
    const long disagree = labels.at("los_recording_geometric_nlos_rows").get<long>() +
                          labels.at("nlos_recording_geometric_los_rows").get<long>();
    Json t = labels;
    t["disagreeing_rows"] = disagree;
    t["disagreeing_share"] = rows > 0 ? static_cast<double>(disagree) / rows : 0.0;
    training[job.training] = t;
  }
  j["training_labels"] = training;
  md += "## Training labels\n\nEach training recording is labelled as a whole (the paper's protocol); uwbsim's "
        "per-row geometric labels are kept beside it.\n\n| training | LOS recording: rows, geometric NLOS | NLOS "
        "recording: rows, geometric LOS | disagreeing |\n|---|---|---|---|\n";
  for (const auto& [name, t] : training.items()) {
    md += "| " + name + " | " + std::to_string(t["los_recording_rows"].get<long>()) + ", " +
          std::to_string(t["los_recording_geometric_nlos_rows"].get<long>()) + " | " +
          std::to_string(t["nlos_recording_rows"].get<long>()) + ", " +
          std::to_string(t["nlos_recording_geometric_los_rows"].get<long>()) + " | " +
          Fixed(100.0 * t["disagreeing_share"].get<double>(), 1) + " % |\n";
  }
  md += "\n";
  for (const auto& [name, t] : training.items()) {
    // Fig. 3: the features' Spearman correlation with the ranging error, on the NLOS recording (it holds both
    // classes).
    const fs::path dir = fs::path(out) / "plots" / ("training-" + name);
    PlotJobOptions p;
    p.spearman = (fs::path(out) / "data" / (name + "-nlos.csv")).string();
    p.title_scene = name + ", NLOS";  // the title must fit the 1000 px figure
    p.plot.out_dir = dir.string();
    md += plots.Add([p] { return Plot(p); }, "Fig. 3, " + name);
  }
  md += "\n";

  // The tables.
  Json tables = Json::array();
  for (const io::ExperimentTable& table : config.tables) {
    Json tj = {{"id", table.id}, {"caption", table.caption}, {"training", table.training}};
    md += "## Table " + table.id + (table.caption.empty() ? "" : ": " + table.caption) + "\n\n";
    Json tests = Json::array();
    for (const std::string& test : table.tests) {
      const Json& base = results.at("baseline-" + test).at("methods");
      std::vector<TableRow> rows;
      rows.push_back({"NWLS", "nwls", "", FindMethod(base, "nwls")});
      for (const char* method : {"wls-paper", "wls"}) {
        for (const std::string& f : table.feature_sets) {
          const std::string model = ModelName(table.training, f);
          const Json& methods = results.at("model-" + model).at("tests").at(test).at("methods");
          const std::string label = std::string(method == std::string("wls") ? "wls " : "WLS-paper ") +
                                    config.FeatureSet(f)->label;
          rows.push_back({label, method, model, FindMethod(methods, method)});
        }
      }
      rows.push_back({"robust (Huber)", "robust", "", FindMethod(base, "robust")});
      rows.push_back({"oracle (true labels)", "oracle", "", FindMethod(base, "oracle")});
      const double nwls_mean = NumberOr(*rows.front().stats, "mean_m");
      Json rj = Json::array();
      for (const TableRow& r : rows) {
        if (r.stats == nullptr) core::ThrowInputError("experiment", "job results lack method " + r.method);
        rj.push_back(RowJson(r, nwls_mean));
      }
      const io::ExperimentTest& te = *config.Test(test);
      tests.push_back({{"test", test}, {"label", te.label}, {"rows", rj}});
      md += "**" + te.label + "** (" + test + ")\n\n" + MdTableHeader();
      for (const Json& r : rj) {
        md += "| " + r["row"].get<std::string>() + " | " + Fixed(NumberOr(r, "mean_m"), 2) + " | " +
              Fixed(NumberOr(r, "median_m"), 2) + " | " + Fixed(NumberOr(r, "sd_m"), 2) + " | " +
              (r["method"] == "nwls" ? std::string("–") : SignedPct(NumberOr(r, "improvement_vs_nwls_pct"))) + " | " +
              Fixed(NumberOr(r, "p95_m"), 2) + " | " + std::to_string(r["solved"].get<int>()) + " / " +
              std::to_string(r["epochs"].get<int>()) + " | " + std::to_string(r["too_few_anchors"].get<int>()) + " | " +
              Fixed(100.0 * NumberOr(r, "availability"), 1) + " % |\n";
      }
      md += "\n";
      // Headline: NWLS vs wls with the table's first feature set.
      const Json& first_wls = rj[1 + table.feature_sets.size()];
      sum.headline += "  Table " + table.id + " " + te.label + ": NWLS mean " + Fixed(NumberOr(rj[0], "mean_m"), 2) +
                      " m, " + first_wls["row"].get<std::string>() + " " + Fixed(NumberOr(first_wls, "mean_m"), 2) +
                      " m (" + SignedPct(NumberOr(first_wls, "improvement_vs_nwls_pct")) + ")\n";
      // Plots: NWLS, robust and oracle with the first model's wls, on the test's floor plan.
      const std::string baseline_rel = results.at("baseline-" + test).at("results").get<std::string>();
      const std::string model_rel = results.at("model-" + ModelName(table.training, table.feature_sets.front()))
                                        .at("tests").at(test).at("results").get<std::string>();
      md += plots.Add([&plan, out, &table, test, baseline_rel, model_rel] {
        return WritePlots(plan, out, table, test, baseline_rel, model_rel);
      }, "") + "\n";
    }
    tj["tests"] = tests;
    Json paper = Json::array();
    if (!table.paper.empty()) {
      md += "The paper's Table " + table.id + " (measured on its real data):\n\n| row | mean (m) | median (m) | SD (m) | "
            "improvement |\n|---|---|---|---|---|\n";
    }
    for (const io::PaperRow& p : table.paper) {
      paper.push_back({{"row", p.label}, {"mean_m", p.mean_m}, {"median_m", p.median_m}, {"sd_m", p.sd_m},
                       {"improvement_pct", NumberOrNull(p.improvement_pct)}});
      md += "| " + p.label + " | " + Fixed(p.mean_m, 2) + " | " + Fixed(p.median_m, 2) + " | " + Fixed(p.sd_m, 2) +
            " | " + (std::isfinite(p.improvement_pct) ? "+" + Fixed(p.improvement_pct, 2) + " %" : std::string("–")) +
            " |\n";
    }
    if (!table.paper.empty()) md += "\n";
    tj["paper"] = paper;
    tables.push_back(tj);
  }
  j["tables"] = tables;

  // Classifiers.
  Json classifiers = Json::array();
  md += "## Classifiers on the test runs (geometric labels)\n\n| model | validation accuracy | test | accuracy | "
        "precision | recall | ROC AUC | LOS→LOS | NLOS→LOS | NLOS→NLOS | LOS→NLOS |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Job& job : plan.jobs) {
    if (job.kind != JobKind::kModel) continue;
    const Json& r = results[job.id];
    for (const auto& [test, tr] : r.at("tests").items()) {
      const Json& c = tr.at("classifier");
      classifiers.push_back({{"model", ModelName(job.training, job.feature_set)},
                             {"features", config.FeatureSet(job.feature_set)->features},
                             {"val_accuracy", r.at("val_accuracy")},
                             {"test", test},
                             {"metrics", c}});
      const Json& cm = c.at("confusion");
      md += "| " + ModelName(job.training, job.feature_set) + " | " + Fixed(NumberOr(r, "val_accuracy"), 3) + " | " +
            test + " | " + Fixed(c["accuracy"].get<double>(), 3) + " | " + Fixed(NumberOr(c, "precision"), 3) +
            " | " + Fixed(NumberOr(c, "recall"), 3) + " | " + Fixed(NumberOr(c, "roc_auc"), 3) + " | " +
            std::to_string(cm["los_as_los"].get<long>()) + " | " + std::to_string(cm["nlos_as_los"].get<long>()) +
            " | " + std::to_string(cm["nlos_as_nlos"].get<long>()) + " | " +
            std::to_string(cm["los_as_nlos"].get<long>()) + " |\n";
    }
  }
  md += "\n";
  j["classifiers"] = classifiers;

  // Table I.
  Json sweep = Json::array();
  bool any_sweep = false;
  for (const Job& job : plan.jobs) any_sweep = any_sweep || job.kind == JobKind::kSweep;
  if (any_sweep) {
    md += "## Table I: hyperparameters (trained on " + config.hyperparameters.training + ", held-out 20 %)\n\n"
          "| layers | neurons | epochs | accuracy (%) | precision | paper: accuracy (%) | paper: precision |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const Job& job : plan.jobs) {
      if (job.kind != JobKind::kSweep) continue;
      Json r = results[job.id];
      sweep.push_back(r);
      const io::PaperSweepRow* paper = nullptr;
      for (const io::PaperSweepRow& p : config.hyperparameters.paper) {
        if (p.layers == job.sweep.layers && p.neurons == job.sweep.neurons && p.epochs == job.sweep.epochs) paper = &p;
      }
      md += "| " + std::to_string(job.sweep.layers) + " | " + std::to_string(job.sweep.neurons) + " | " +
            std::to_string(r["epochs"].get<int>()) + " | " + Fixed(100.0 * r["accuracy"].get<double>(), 2) + " | " +
            Fixed(NumberOr(r, "precision"), 4) + " | " + (paper ? Fixed(paper->accuracy_pct, 2) : "–") + " | " +
            (paper ? Fixed(paper->precision, 4) : "–") + " |\n";
    }
    md += "\n";
  }
  j["hyperparameters"] = sweep;
  if (results.count("video")) {
    j["video"] = results["video"].at("video");
    md += "## Video\n\n[" + results["video"].at("video").get<std::string>() + "](" +
          results["video"].at("video").get<std::string>() + "): the " + plan.video_test +
          " test run with the NWLS and WLS (" + ModelName(plan.video_training, plan.video_feature_set) +
          ") estimates, the rays coloured by condition and each anchor's P(LOS).\n\n";
  }
  sum.markdown = plots.RunAndFill(md, out);
  return sum;
}

// The report's "Cost" section: the wall time of the jobs, by kind (report.md only: summary.json holds no
// timings, so it is the same bytes on any host, sharded or not).
std::string CostSection(const Plan& plan, const std::vector<double>& seconds) {
  const char* names[] = {"test-run baselines", "models (train + localize every test)", "Table I grid rows", "video"};
  double by_kind[4] = {0, 0, 0, 0};
  int count[4] = {0, 0, 0, 0};
  int unknown = 0;
  double total = 0.0;
  for (size_t i = 0; i < plan.jobs.size(); ++i) {
    const int k = static_cast<int>(plan.jobs[i].kind);
    if (i < seconds.size() && std::isfinite(seconds[i])) {
      by_kind[k] += seconds[i];
      total += seconds[i];
      ++count[k];
    } else {
      ++unknown;
    }
  }
  std::string md = "## Cost\n\nWall time of the jobs on this machine (`--profile " + plan.profile.name + "`, " +
                   plan.profile.hidden + ", " + std::to_string(plan.profile.epochs) + " epochs): " + Fixed(total, 1) +
                   " s in all";
  md += unknown > 0 ? " for the " + std::to_string(plan.jobs.size() - unknown) + " jobs run now (" +
                          std::to_string(unknown) + " kept from an earlier run or not timed).\n\n"
                    : ".\n\n";
  md += "| jobs | count | wall time (s) |\n|---|---|---|\n";
  for (int k = 0; k < 4; ++k) {
    if (count[k] > 0) md += std::string("| ") + names[k] + " | " + std::to_string(count[k]) + " | " + Fixed(by_kind[k], 1) + " |\n";
  }
  return md + "\n";
}

}  // namespace

bool ExperimentOptions::IsValid(std::string* why) const {
  if (out.empty()) {
    *why = "out: expected an output folder";
    return false;
  }
  if (profile.empty()) {
    *why = "profile: expected a profile name (quick, paper)";
    return false;
  }
  return JobsValid(jobs, why);
}

std::string BuiltInExperimentConfig() { return sim::DataDir() + "/scenes/experiments/paper.yaml"; }

ExperimentReport RunExperiment(const ExperimentOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("experiment options", why);
  const std::string path = options.config.empty() ? BuiltInExperimentConfig() : options.config;
  const std::string text = core::ReadConfigFile(path, "cannot open the experiment config");
  const io::ExperimentConfig config = io::ParseExperimentConfig(text, path);
  Plan plan = MakePlan(config, text, options);
  plan.parallel = ThreadsForJobs(options.jobs);
  const Messages serialized = Serialized(messages);
  Runner runner(plan, options.out, options.resume, serialized);
  JobsOptions jobs_options;
  jobs_options.out = options.out;
  jobs_options.shard = options.shard;
  jobs_options.resume = options.resume;
  jobs_options.parallel = plan.parallel;
  const JobsRun run = RunJobs(
      plan.jobs_plan, jobs_options, [&](size_t i, const std::string&, JobFiles& files) { return runner.Run(plan.jobs[i], files); },
      serialized);
  ExperimentReport report;
  report.jobs_planned = static_cast<int>(plan.jobs.size());
  report.jobs_run = run.run;
  report.jobs_kept = run.kept;
  report.partial = run.partial;
  if (!options.shard.whole()) return report;
  Summary summary = BuildSummary(plan, run.results, options.out);
  summary.markdown += CostSection(plan, run.seconds);
  report.summary_json = (fs::path(options.out) / "summary.json").string();
  report.report_md = (fs::path(options.out) / "report.md").string();
  core::WriteFileAtomically(report.summary_json, summary.json.dump(2) + "\n");
  core::WriteFileAtomically(report.report_md, summary.markdown);
  report.headline = summary.headline;
  return report;
}

ExperimentReport FinishMergedExperiment(const MergedJobs& merged, const std::string& out, const Messages& messages) {
  const Plan plan = PlanFromIdentity(merged.config_json, "experiment.yaml");
  if (plan.jobs_plan.fingerprint != merged.fingerprint) {
    core::ThrowInputError(out, "the partials' configuration does not plan the same jobs in this uwbsim version");
  }
  messages.Note("experiment: the report of " + std::to_string(plan.jobs.size()) + " merged job(s)");
  Summary summary = BuildSummary(plan, merged.results, out);
  summary.markdown += CostSection(plan, merged.seconds);
  ExperimentReport report;
  report.jobs_planned = static_cast<int>(plan.jobs.size());
  report.summary_json = (fs::path(out) / "summary.json").string();
  report.report_md = (fs::path(out) / "report.md").string();
  core::WriteFileAtomically(report.summary_json, summary.json.dump(2) + "\n");
  core::WriteFileAtomically(report.report_md, summary.markdown);
  report.headline = summary.headline;
  return report;
}

}  // namespace uwb::pipeline

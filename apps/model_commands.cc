// uwbsim features / train / classify: the NLOS classifier's commands (issue 4). Wiring only: the work
// is in model/.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_input.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "model/classifier.h"
#include "model/features.h"
#include "model/metrics.h"
#include "model/mlp.h"
#include "model/trainer.h"

namespace uwb::apps {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

core::MeasurementLog LoadNonEmpty(const std::string& path) {
  core::MeasurementLog log = LoadMeasurementLog(path);
  if (log.measurements.empty()) core::ThrowInputError(path, "no measurements in the file, expected at least one row");
  return log;
}

std::string Fixed(double v, int decimals) {
  std::string s;
  if (std::isnan(v)) return "nan";
  core::AppendFixed(&s, v, decimals);
  return s;
}

void PrintEpoch(const model::EpochStats& s) {
  std::fprintf(stderr, "epoch %*d/%d  loss %.4f", s.epochs >= 100 ? 3 : 2, s.epoch, s.epochs, s.train_loss);
  if (s.val_loss >= 0) std::fprintf(stderr, "  val_loss %.4f  val_acc %.4f", s.val_loss, s.val_accuracy);
  std::fprintf(stderr, "  %.0f samples/s  %.2f s\n", s.samples_per_s, s.seconds);
}

void PrintMetrics(const model::BinaryMetrics& m, const char* title) {
  std::printf("%s (positive class = LOS, threshold 0.5)\n", title);
  std::printf("  accuracy  %.4f\n  precision %.4f\n  recall    %.4f\n  F1        %.4f\n  ROC AUC   %.4f\n", m.accuracy,
              m.precision, m.recall, m.f1, m.roc_auc);
  std::printf("  confusion matrix      predicted LOS  predicted NLOS\n");
  std::printf("    actual LOS  %14ld  %14ld\n", m.tp, m.fn);
  std::printf("    actual NLOS %14ld  %14ld\n", m.fp, m.tn);
}

// ---------------------------------------------------------------- features

struct FeaturesArgs {
  std::string data;
  std::string features;  // empty: every feature the file can provide
  double std_window_s = 0.5;
  std::string out;
};

void RunFeatures(const FeaturesArgs& args) {
  const core::MeasurementLog log = LoadNonEmpty(args.data);
  const std::vector<double> error = model::RangingErrors(log);  // refuses before any work without truth
  model::FeatureSpec spec;
  spec.std_window_s = args.std_window_s;
  std::vector<std::string> skipped;
  if (!args.features.empty()) {
    spec.names = model::ParseFeatureList(args.features, "--features");
    model::CheckFeaturesAvailable(log, spec);
  } else {
    spec.names.clear();
    for (const std::string& f : model::AllFeatureNames()) {
      model::FeatureSpec one = spec;
      one.names = {f};
      try {
        model::CheckFeaturesAvailable(log, one);
        spec.names.push_back(f);
      } catch (const core::InputError&) {
        skipped.push_back(f);
      }
    }
  }
  const model::FeatureMatrix x = model::ComputeFeatures(log, spec);
  std::string csv = "feature,spearman_rho,n\n";
  std::printf("Spearman correlation with the ranging error (range_m - true_range_m), %s, %d rows\n",
              log.source.c_str(), x.rows);
  std::printf("  %-6s  %8s  %8s\n", "feature", "rho", "n");
  for (int j = 0; j < x.cols; ++j) {
    std::vector<double> column(x.rows);
    for (int i = 0; i < x.rows; ++i) column[i] = x.at(i, j);
    long n = 0;
    const double rho = model::Spearman(column, error, &n);
    std::printf("  %-6s  %+8.4f  %8ld\n", spec.names[j].c_str(), rho, n);
    csv += spec.names[j] + "," + (std::isnan(rho) ? std::string() : Fixed(rho, 6)) + "," + std::to_string(n) + "\n";
  }
  for (const std::string& f : skipped) std::printf("  %-6s  (not available in this file)\n", f.c_str());
  if (!args.out.empty()) {
    core::WriteFileAtomically(args.out, csv);
    std::printf("wrote %s\n", args.out.c_str());
  }
}

// ---------------------------------------------------------------- train

struct TrainArgs {
  std::vector<std::string> data;
  std::string features = "rx,fp,rssd,std";
  std::string hidden = "3x100";
  model::TrainOptions options;
  double std_window_s = 0.5;
  bool recompute_std = false;
  std::string out;
  bool sweep = false;
  double sweep_epoch_scale = 0.1;
  std::string sweep_configs = "3x100x100,3x300x50,15x100x100,10x300x50,10x300x300";
  double test_fraction = 0.2;
  long max_rows = 0;
};

std::vector<core::MeasurementLog> LoadAll(const std::vector<std::string>& paths) {
  if (paths.empty()) core::ThrowInputError("--data", "expected at least one file");
  std::vector<core::MeasurementLog> logs;
  for (const std::string& p : paths) logs.push_back(LoadNonEmpty(p));
  return logs;
}

// The paper's Table I: hidden layers / neurons / epochs against accuracy and precision on held-out rows.
void RunSweep(const TrainArgs& args, const model::LabelledData& data, const model::FeatureSpec& spec) {
  struct Config {
    int layers, neurons, epochs;
  };
  std::vector<Config> configs;
  size_t start = 0;
  while (start < args.sweep_configs.size()) {
    size_t comma = args.sweep_configs.find(',', start);
    if (comma == std::string::npos) comma = args.sweep_configs.size();
    const std::string item = args.sweep_configs.substr(start, comma - start);
    Config c{};
    char tail = 0;
    if (std::sscanf(item.c_str(), "%dx%dx%d%c", &c.layers, &c.neurons, &c.epochs, &tail) != 3 || c.layers < 0 ||
        c.neurons < 1 || c.epochs < 1) {
      core::ThrowInputError("--sweep-configs", "expected LAYERSxNEURONSxEPOCHS items like 3x100x100, got '" + item + "'");
    }
    configs.push_back(c);
    start = comma + 1;
  }
  const model::RowSplit split = model::SplitRows(data.x.rows, args.test_fraction, args.options.seed);
  std::printf("Table I sweep on %d training / %zu held-out rows, features %s, epochs x %.3g\n",
              static_cast<int>(split.train.size()), split.val.size(), model::JoinNames(spec.names).c_str(),
              args.sweep_epoch_scale);
  std::string csv = "hidden_layers,neurons,epochs,accuracy,precision,seconds\n";
  std::vector<std::string> lines;
  for (const Config& c : configs) {
    model::TrainOptions options = args.options;
    options.hidden.assign(c.layers, c.neurons);
    options.epochs = std::max(1, static_cast<int>(std::lround(c.epochs * args.sweep_epoch_scale)));
    options.val_fraction = args.test_fraction;
    options.early_stop_patience = 0;
    std::fprintf(stderr, "sweep: %d x %d, %d epochs\n", c.layers, c.neurons, options.epochs);
    model::TrainResult result;
    const auto t0 = Clock::now();
    const model::Classifier clf =
        model::TrainClassifier(data, split.train, split.val, spec, options, PrintEpoch, &result);
    const double seconds = SecondsSince(t0);
    model::FeatureMatrix xt;
    xt.cols = data.x.cols;
    xt.rows = static_cast<int>(split.val.size());
    std::vector<float> yt;
    for (int i : split.val) {
      xt.data.insert(xt.data.end(), data.x.data.begin() + static_cast<size_t>(i) * xt.cols,
                     data.x.data.begin() + static_cast<size_t>(i + 1) * xt.cols);
      yt.push_back(data.y[i]);
    }
    const std::vector<float> p = clf.PredictFeatures(xt);
    const model::BinaryMetrics m = model::EvaluateBinary(std::vector<double>(p.begin(), p.end()), yt);
    char line[160];
    std::snprintf(line, sizeof(line), "  %13d  %7d  %6d  %8.2f  %9.4f  %7.2f", c.layers, c.neurons, options.epochs,
                  100.0 * m.accuracy, m.precision, seconds);
    lines.push_back(line);
    csv += std::to_string(c.layers) + "," + std::to_string(c.neurons) + "," + std::to_string(options.epochs) + "," +
           Fixed(100.0 * m.accuracy, 2) + "," + Fixed(m.precision, 4) + "," + Fixed(seconds, 2) + "\n";
  }
  std::printf("  %13s  %7s  %6s  %8s  %9s  %7s\n", "hidden layers", "neurons", "epochs", "accuracy", "precision", "seconds");
  for (const std::string& l : lines) std::printf("%s\n", l.c_str());
  if (!args.out.empty()) {
    core::WriteFileAtomically(args.out, csv);
    std::printf("wrote %s\n", args.out.c_str());
  }
}

void RunTrain(TrainArgs args) {
  args.options.hidden = model::ParseHidden(args.hidden, "--hidden");
  std::string why;
  if (!args.options.IsValid(&why)) core::ThrowInputError("options", why);
  if (!(args.test_fraction > 0.0 && args.test_fraction < 0.9)) core::ThrowInputError("--test-fraction", "expected 0 < f < 0.9");
  if (!args.sweep && args.out.empty()) core::ThrowInputError("--out", "expected a model file to write (or --sweep)");
  model::FeatureSpec spec;
  spec.names = model::ParseFeatureList(args.features, "--features");
  spec.std_window_s = args.std_window_s;
  spec.recompute_std = args.recompute_std;
  if (!spec.IsValid(&why)) core::ThrowInputError("--features", why);
  const std::vector<core::MeasurementLog> logs = LoadAll(args.data);
  model::LabelledData data = model::BuildLabelledData(logs, spec);
  if (args.max_rows > 0 && data.x.rows > args.max_rows) {
    // Keep a seeded random subset (both classes stay represented in proportion).
    const model::RowSplit keep = model::SplitRows(data.x.rows, 0.0, args.options.seed ^ 0x77);
    model::LabelledData sub;
    sub.sources = data.sources;
    sub.x.cols = data.x.cols;
    for (long k = 0; k < args.max_rows; ++k) {
      const int i = keep.train[k];
      sub.x.data.insert(sub.x.data.end(), data.x.data.begin() + static_cast<size_t>(i) * data.x.cols,
                        data.x.data.begin() + static_cast<size_t>(i + 1) * data.x.cols);
      sub.y.push_back(data.y[i]);
    }
    sub.x.rows = static_cast<int>(args.max_rows);
    data = std::move(sub);
  }
  long los = 0;
  for (float v : data.y) los += v > 0.5f;
  std::fprintf(stderr, "data: %d rows (%ld LOS, %ld NLOS) from %zu file(s), features %s\n", data.x.rows, los,
               data.x.rows - los, data.sources.size(), model::JoinNames(spec.names).c_str());
  if (args.sweep) {
    RunSweep(args, data, spec);
    return;
  }
  const model::RowSplit split = model::SplitRows(data.x.rows, args.options.val_fraction, args.options.seed);
  std::fprintf(stderr, "train: %s, %zu training / %zu validation rows, %zu parameters\n",
               args.options.Describe().c_str(), split.train.size(), split.val.size(),
               model::Mlp(data.x.cols, args.options.hidden).params().size());
  model::TrainResult result;
  const model::Classifier clf =
      model::TrainClassifier(data, split.train, split.val, spec, args.options, PrintEpoch, &result);
  clf.Save(args.out);
  std::printf("wrote %s: %s MLP on %s, epoch %d kept, %.1f s training", args.out.c_str(),
              model::FormatHidden(args.options.hidden).c_str(), model::JoinNames(spec.names).c_str(), result.kept_epoch,
              result.train_seconds);
  if (!split.val.empty()) std::printf(", validation accuracy %.4f", result.val_accuracy);
  std::printf("\n");
}

// ---------------------------------------------------------------- classify

struct ClassifyArgs {
  std::string model;
  std::string data;
  std::string out;
};

// Copies a CSV's lines (blank lines skipped, as the reader does) with a p_los column appended.
std::string PassThroughCsv(const std::string& path, const std::vector<double>& p) {
  std::ifstream in(path, std::ios::binary);
  if (!in) core::ThrowInputError(path, "cannot reopen the file to copy its rows");
  std::string out, line;
  size_t row = 0;
  bool header = true;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
    if (header) {
      if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
      if (("," + line + ",").find(",p_los,") != std::string::npos) {
        core::ThrowInputError(path + ":1", "already has a 'p_los' column; classify the original file instead");
      }
      out += line + ",p_los\n";
      header = false;
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (row >= p.size()) core::ThrowInputError(path, "changed while being classified (more rows than read)");
    out += line + ",";
    core::AppendFixed(&out, p[row++], 6);
    out += '\n';
  }
  if (row != p.size()) core::ThrowInputError(path, "changed while being classified (fewer rows than read)");
  return out;
}

void RunClassify(const ClassifyArgs& args) {
  const model::Classifier clf = model::Classifier::Load(args.model);
  const core::MeasurementLog log = LoadMeasurementLog(args.data);
  clf.CheckCompatible(log);
  const auto t0 = Clock::now();
  const std::vector<double> p = clf.PredictLos(log);
  const double seconds = SecondsSince(t0);
  std::fprintf(stderr, "classified %zu rows with %s (%s MLP on %s) in %.3f s (%.0f samples/s)\n", p.size(),
               args.model.c_str(), model::FormatHidden(clf.mlp().hidden()).c_str(),
               model::JoinNames(clf.feature_names()).c_str(), seconds, p.size() / std::max(seconds, 1e-9));
  std::string out;
  if (!IsLinkTrackFile(args.data)) {
    out = PassThroughCsv(args.data, p);
  } else {
    out = std::string(core::kMeasurementCsvHeader) + ",p_los\n";
    for (size_t i = 0; i < p.size(); ++i) {
      core::AppendMeasurementRow(&out, log.measurements[i], log.truth[i]);
      out += ',';
      core::AppendFixed(&out, p[i], 6);
      out += '\n';
    }
  }
  core::WriteFileAtomically(args.out, out);
  std::printf("wrote %s (%zu rows, p_los column added)\n", args.out.c_str(), p.size());
  bool labelled = log.columns.los && !p.empty();
  std::vector<float> y;
  for (const auto& g : log.truth) {
    labelled = labelled && g.los >= 0;
    y.push_back(static_cast<float>(g.los));
  }
  if (labelled) PrintMetrics(model::EvaluateBinary(p, y), ("labelled data: " + log.source).c_str());
}

}  // namespace

void AddFeaturesCommand(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  CLI::App* cmd = app.add_subcommand("features", "Spearman table of classifier features vs ranging error (paper Fig. 3)");
  cmd->footer(
      "Spearman correlation of each classifier feature with the ranging error (range_m - true_range_m), the\n"
      "paper's Fig. 3. Needs a true_range_m or gt_range_m column. Features: rx, fp, rssd = rx - fp, std (range\n"
      "STD over a causal window, recomputed from t_s/anchor_id when there is no range_std_m column), range.\n"
      "Example: uwbsim features --data ../shared/data/hanyang_los_trajA_case1.csv --out spearman.csv");
  cmd->add_option("--data", args->data, "measurement CSV (or LinkTrack .bin) with true ranges")->required();
  cmd->add_option("--features", args->features,
                  "comma-separated subset of rx,fp,rssd,std,range (default: all the file can provide)");
  cmd->add_option("--std-window", args->std_window_s, "STD window in seconds when recomputing std")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "write the table as CSV (feature,spearman_rho,n), atomically");
  cmd->callback([args] { RunFeatures(*args); });
}

void AddTrainCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train", "Train the NLOS classifier (MLP -> P(LOS)) and write a model file");
  cmd->footer(
      "Train the NLOS classifier: an MLP (ReLU hidden layers, sigmoid P(LOS) output) on labelled logs, with\n"
      "input standardization, He init, Adam, binary cross-entropy and shuffled mini-batches. Same seed and\n"
      "thread count give the same model bytes. One progress line per epoch goes to stderr.\n"
      "The paper's best model: --hidden 10x300 --epochs 300.\n"
      "Examples:\n"
      "  uwbsim train --data ../shared/data/ewine_features.csv --features rx,fp,rssd --hidden 3x100 \\\n"
      "      --epochs 20 --out ewine.uwbmodel\n"
      "  uwbsim train --data los.csv,nlos.csv --features rx,fp,rssd,std --out office.uwbmodel\n"
      "  uwbsim train --sweep --data ../shared/data/ewine_features.csv --features rx,fp,rssd");
  cmd->add_option("--data", args->data, "labelled CSV file(s): comma-separated or repeated (LOS and NLOS may be separate files)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--features", args->features, "comma-separated, in input order: rx,fp,rssd,std,range (or 'all')")
      ->capture_default_str();
  cmd->add_option("--hidden", args->hidden, "hidden layers: LxN (e.g. 10x300) or widths (e.g. 64,32)")->capture_default_str();
  cmd->add_option("--epochs", args->options.epochs, "training epochs")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--batch", args->options.batch, "mini-batch size")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--lr", args->options.lr, "Adam learning rate")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->options.seed, "seed for init, split and shuffling")->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "training threads (part of the determinism key)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--val-fraction", args->options.val_fraction, "share of rows held out for validation (0..0.9)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--patience", args->options.early_stop_patience,
                  "early stopping: stop after N epochs without a better validation loss and keep the best (0 = off)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--std-window", args->std_window_s, "STD feature window, seconds (stored in the model)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--recompute-std", args->recompute_std, "recompute std even when the file has range_std_m");
  cmd->add_option("--max-rows", args->max_rows, "use a seeded random subset of at most N rows (0 = all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->out, "model file to write (atomically); with --sweep, the table as CSV");
  cmd->add_flag("--sweep", args->sweep,
                "reproduce the shape of the paper's Table I: train each --sweep-configs row and report accuracy and "
                "precision on a held-out split");
  cmd->add_option("--sweep-configs", args->sweep_configs, "LAYERSxNEURONSxEPOCHS rows for --sweep")->capture_default_str();
  cmd->add_option("--sweep-epoch-scale", args->sweep_epoch_scale,
                  "multiply the sweep's epochs (1 = the paper's; the default keeps the sweep to a few minutes)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--test-fraction", args->test_fraction, "held-out share for --sweep")->capture_default_str();
  cmd->callback([args] { RunTrain(*args); });
}

void AddClassifyCommand(CLI::App& app) {
  auto args = std::make_shared<ClassifyArgs>();
  CLI::App* cmd = app.add_subcommand("classify", "Add P(LOS) from a trained model to a measurement file");
  cmd->footer(
      "Add a p_los column (P(LOS) from a trained model) to a measurement file. Features are recomputed as the\n"
      "model needs; a file lacking a column the model uses is refused before any work. When the file has\n"
      "labels, prints accuracy, precision, recall, F1, ROC AUC and the confusion matrix.\n"
      "Example: uwbsim classify --model ewine.uwbmodel --data ../shared/data/ewine_features.csv --out ewine_p.csv");
  cmd->add_option("--model", args->model, "model file from `uwbsim train`")->required();
  cmd->add_option("--data", args->data, "measurement CSV (or LinkTrack .bin)")->required();
  cmd->add_option("--out", args->out, "output CSV: the input rows plus p_los (written atomically)")->required();
  cmd->callback([args] { RunClassify(*args); });
}

}  // namespace uwb::apps

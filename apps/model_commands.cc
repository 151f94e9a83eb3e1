// uwbsim features / train / classify: the NLOS classifier's commands. Flags into the options structs,
// then pipeline/models.h.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_flags.h"
#include "core/error.h"
#include "model/mlp.h"
#include "model/sweep.h"
#include "pipeline/dataset.h"
#include "pipeline/models.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

void PrintEpoch(const model::EpochStats& s) {
  char line[256];
  int n = std::snprintf(line, sizeof line, "epoch %*d/%d  loss %.4f", s.epochs >= 100 ? 3 : 2, s.epoch, s.epochs,
                        s.train_loss);
  if (s.val_loss >= 0) n += std::snprintf(line + n, sizeof line - n, "  val_loss %.4f  val_acc %.4f", s.val_loss, s.val_accuracy);
  std::snprintf(line + n, sizeof line - n, "  %.0f samples/s  %.2f s", s.samples_per_s, s.seconds);
  PrintNote(line);
}

// One feature name of --features (or "all").
CLI::Validator FeatureName() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        const auto& all = model::AllFeatureNames();
        const auto& rel = model::RangeCompensatedFeatureNames();
        if (name == "all" || std::find(all.begin(), all.end(), name) != all.end() ||
            std::find(rel.begin(), rel.end(), name) != rel.end()) {
          return "";
        }
        return "unknown feature '" + name + "', expected rx, fp, rssd, std, range, fp_rel, rx_rel, std_dt or all";
      },
      "rx|fp|rssd|std|range|fp_rel|rx_rel|std_dt|all");
}

// ---------------------------------------------------------------- features

void RunFeatures(pipeline::FeaturesOptions& options) {
  if (!options.features.empty()) options.features = model::ResolveFeatureNames(options.features, "features");
  pipeline::CheckOutputFile(options.out, "--out");
  pipeline::CheckOutputsDistinct(pipeline::Uses({{{options.data, "--data"}}, pipeline::Sidecars(options.data, "--data")}),
                                 {{options.out, "--out"}});
  std::fputs(pipeline::Features(options, StderrMessages()).table.c_str(), stdout);
}

// ---------------------------------------------------------------- train

struct TrainArgs {
  pipeline::TrainJobOptions job;
  std::string hidden = model::FormatHidden(model::TrainOptions{}.hidden);
  bool sweep = false;
  std::string sweep_configs = model::kPaperSweepConfigs;
  model::SweepOptions sweep_options;
};

void RunTrain(TrainArgs& args) {
  pipeline::TrainJobOptions& job = args.job;
  job.train.hidden = model::ParseHidden(args.hidden, "hidden");
  job.features.names = model::ResolveFeatureNames(job.features.names, "features");
  pipeline::CheckOutputFile(job.out, "--out");
  // A dataset folder (or its manifest.json) stands for its runs: each is an input too.
  std::vector<pipeline::PathUse> inputs;
  for (const std::string& data : job.data) inputs.push_back({data, "--data"});
  for (const std::string& data : pipeline::ExpandDatasetPaths(job.data)) {
    inputs = pipeline::Uses({inputs, {{data, "--data"}}, pipeline::Sidecars(data, "--data")});
  }
  pipeline::CheckOutputsDistinct(inputs, {{job.out, "--out"}});
  const pipeline::Messages messages = StderrMessages();
  if (args.sweep) {
    pipeline::SweepJobOptions sweep;
    sweep.data = job.data;
    sweep.features = job.features;
    sweep.sweep = args.sweep_options;
    sweep.sweep.configs = model::ParseSweepConfigs(args.sweep_configs);
    sweep.sweep.train = job.train;
    sweep.max_rows = job.max_rows;
    sweep.invalid_rows = job.invalid_rows;
    sweep.out = job.out;
    std::fputs(pipeline::Sweep(sweep, PrintEpoch, messages).table.c_str(), stdout);
    return;
  }
  const pipeline::TrainReport report = pipeline::Train(job, PrintEpoch, messages);
  std::printf("%s\n", report.result.c_str());
}

// ---------------------------------------------------------------- classify

void RunClassify(const pipeline::ClassifyOptions& options) {
  pipeline::CheckOutputFile(options.out, "--out");
  pipeline::CheckOutputsDistinct(pipeline::Uses({{{options.model, "--model"}, {options.data, "--data"},
                                                  {options.source.anchors_path, "--anchors"}},
                                                 pipeline::Sidecars(options.data, "--data")}),
                                 {{options.out, "--out"}});
  const pipeline::ClassifyReport r = pipeline::Classify(options, StderrMessages());
  char rate[96];
  std::snprintf(rate, sizeof rate, ") in %.3f s (%.0f samples/s)", r.seconds, r.rows / std::max(r.seconds, 1e-9));
  std::fprintf(stderr, "%s\n", EscapeNonPrintable("classified " + std::to_string(r.rows) + " rows with " + options.model +
                                                  " (" + r.model_description + rate).c_str());
  std::printf("wrote %s (%ld rows, p_los column added%s)\n", EscapeNonPrintable(options.out).c_str(), r.rows,
              options.with_features ? " with the model's feature columns" : "");
  if (r.labelled) std::fputs(pipeline::FormatMetrics(r.metrics, "labelled data: " + r.source).c_str(), stdout);
}

}  // namespace

void AddFeaturesCommand(CLI::App& app) {
  auto options = std::make_shared<pipeline::FeaturesOptions>();
  CLI::App* cmd = app.add_subcommand("features", "Spearman table of classifier features vs ranging error (paper Fig. 3)");
  cmd->footer(
      "Spearman correlation of each classifier feature with the ranging error (range_m - true_range_m), the\n"
      "paper's Fig. 3. Needs a true_range_m or gt_range_m column. Features: rx, fp, rssd = rx - fp, std (range\n"
      "STD over a causal window, recomputed from t_s/anchor_id when there is no range_std_m column), range.\n"
      "`uwbsim plot --spearman` draws the same numbers as a heatmap.\n"
      "Example: uwbsim features --data ../shared/data/hanyang_los_trajA_case1.csv --out spearman.csv");
  cmd->add_option("--data", options->data, "measurement CSV (or LinkTrack .bin) with true ranges")->required();
  cmd->add_option("--features", options->features,
                  "comma-separated subset of rx,fp,rssd,std,range (default: all the file can provide)")
      ->delimiter(',')
      ->check(FeatureName());
  cmd->add_option("--std-window", options->std_window_s, "STD window in seconds when recomputing std")
      ->capture_default_str()
      ->check(NumberIn(0.0, 3600.0, Lower::kOpen));
  cmd->add_option("--out", options->out, "write the table as CSV (feature,spearman_rho,n), atomically");
  AddInvalidRowFlags(cmd, &options->invalid_rows);
  cmd->callback([options] { RunFeatures(*options); });
}

void AddTrainCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  pipeline::TrainJobOptions& job = args->job;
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
      "  uwbsim train --data data/training --features rx,fp,rssd,std --out training.uwbmodel\n"
      "  uwbsim train --sweep --data ../shared/data/ewine_features.csv --features rx,fp,rssd");
  cmd->add_option("--data", job.data,
                  "labelled CSV file(s), comma-separated or repeated (LOS and NLOS may be separate files); a dataset\n"
                  "folder from `uwbsim dataset` (or its manifest.json) stands for all its runs")
      ->required()
      ->delimiter(',');
  cmd->add_option("--features", job.features.names, "comma-separated, in input order: rx,fp,rssd,std,range (or 'all': the paper's four); range-\n"
                  "compensated: fp_rel, rx_rel (power vs the LOS law fitted on the training data), std_dt\n"
                  "(STD after a linear trend)")
      ->delimiter(',')
      ->check(FeatureName())
      ->default_str(model::JoinNames(job.features.names));
  cmd->add_option("--hidden", args->hidden,
                  "hidden layers: LxN (e.g. 10x300) or widths (e.g. 64,32); 1 to 32 layers of 1..4096 neurons")
      ->capture_default_str();
  cmd->add_option("--epochs", job.train.epochs, "training epochs")
      ->check(IntegerIn(1, model::kMaxEpochs))
      ->capture_default_str();
  cmd->add_option("--batch", job.train.batch, "mini-batch size (more than the training rows: all of them, with a note)")
      ->check(IntegerIn(1, model::kMaxBatch))
      ->capture_default_str();
  cmd->add_option("--lr", job.train.lr, "Adam learning rate")->check(NumberIn(0.0, 1.0, Lower::kOpen))->capture_default_str();
  cmd->add_option("--seed", job.train.seed, "seed for init, split and shuffling")->check(Seed())->capture_default_str();
  cmd->add_option("--threads", job.train.threads, "training threads (part of the determinism key)")
      ->check(IntegerIn(1, 256))
      ->capture_default_str();
  cmd->add_option("--val-fraction", job.train.val_fraction, "share of rows held out for validation")
      ->check(NumberIn(0.0, 0.9))
      ->capture_default_str();
  cmd->add_option("--patience", job.train.early_stop_patience,
                  "early stopping: stop after N epochs without a better validation loss and keep the best (0 = off)")
      ->check(IntegerIn(0, model::kMaxEpochs))
      ->capture_default_str();
  static const std::vector<std::pair<std::string, model::ClassBalance>> kBalanceNames = {
      {model::ClassBalanceName(model::ClassBalance::kNone), model::ClassBalance::kNone},
      {model::ClassBalanceName(model::ClassBalance::kClasses), model::ClassBalance::kClasses}};
  cmd->add_option("--balance", job.train.balance,
                  "class weights of the loss: none (the data's LOS/NLOS share is the model's prior) or classes\n"
                  "(LOS and NLOS weigh alike; recommended for synthetic data, whose share is the layout's)")
      ->transform(EnumNames(kBalanceNames))
      ->default_str(model::ClassBalanceName(job.train.balance));
  cmd->add_option("--std-window", job.features.std_window_s, "STD feature window, seconds (stored in the model)")
      ->check(NumberIn(0.0, 3600.0, Lower::kOpen))
      ->capture_default_str();
  cmd->add_flag("--recompute-std", job.features.recompute_std, "recompute std even when the file has range_std_m");
  cmd->add_option("--max-rows", job.max_rows, "use a seeded random subset of at most N rows (0 = all)")
      ->check(IntegerIn(0, 1000000000));
  cmd->add_option("--out", job.out, "model file to write (atomically); with --sweep, the table as CSV");
  cmd->add_flag("--sweep", args->sweep,
                "reproduce the shape of the paper's Table I: train each --sweep-configs row and report accuracy and "
                "precision on a held-out split");
  cmd->add_option("--sweep-configs", args->sweep_configs, "LAYERSxNEURONSxEPOCHS rows for --sweep")->capture_default_str();
  cmd->add_option("--sweep-epoch-scale", args->sweep_options.epoch_scale,
                  "multiply the sweep's epochs (1 = the paper's; the default keeps the sweep to a few minutes)")
      ->check(NumberIn(0.0, 100.0, Lower::kOpen))
      ->capture_default_str();
  cmd->add_option("--test-fraction", args->sweep_options.test_fraction, "held-out share for --sweep, below 0.9")
      ->check(NumberIn(0.0, 0.9, Lower::kOpen))
      ->capture_default_str();
  AddInvalidRowFlags(cmd, &job.invalid_rows);
  cmd->callback([args] { RunTrain(*args); });
}

void AddClassifyCommand(CLI::App& app) {
  auto options = std::make_shared<pipeline::ClassifyOptions>();
  CLI::App* cmd = app.add_subcommand("classify", "Add P(LOS) from a trained model to a measurement file");
  cmd->footer(
      "Add a p_los column (P(LOS) from a trained model) to a measurement file; every input column is kept.\n"
      "Features are recomputed as the model needs; a file lacking a column the model uses is refused before\n"
      "any work. When the file has labels, prints accuracy, precision, recall, F1, ROC AUC and the confusion\n"
      "matrix. `uwbsim localize` uses the p_los column when no --model is given. With --with-features the rows\n"
      "also get the features the network was fed (feature_rx, feature_fp_rel, ..., in the model's order).\n"
      "Example: uwbsim classify --model ewine.uwbmodel --data ../shared/data/ewine_features.csv --out ewine_p.csv");
  cmd->add_option("--model", options->model, "model file from `uwbsim train`")->required();
  cmd->add_option("--data", options->data, "measurement CSV, LinkTrack .bin or ROS 2 bag (.mcap)")->required();
  cmd->add_option("--out", options->out, "output CSV: the input rows plus p_los (written atomically)")->required();
  cmd->add_flag("--with-features", options->with_features,
                "also write each row's features, the model's input (raw units, model order), as columns\n"
                "feature_<name> after p_los; shortest exact float32 text (what `uwbsim export`'s graph is fed)");
  AddInvalidRowFlags(cmd, &options->invalid_rows);
  AddBagReadFlags(cmd, &options->source);
  cmd->callback([options] { RunClassify(*options); });
}

}  // namespace uwb::apps

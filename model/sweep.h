#pragma once
// The paper's Table I: hidden layers x neurons x epochs against accuracy and precision on held-out rows,
// and the row selection that training on a subset needs.
#include <functional>
#include <string>
#include <vector>

#include "model/features.h"
#include "model/trainer.h"

namespace uwb::model {

// One row of Table I's configuration: `layers` hidden layers of `neurons` each, trained `epochs` epochs.
struct SweepConfig {
  int layers = 3;
  int neurons = 100;
  int epochs = 100;
};

// Parses "3x100x100,10x300x50": LAYERSxNEURONSxEPOCHS items (layers >= 0, neurons >= 1, epochs >= 1).
// Throws core::InputError naming "sweep_configs" and the bad item.
std::vector<SweepConfig> ParseSweepConfigs(const std::string& text);

// The paper's five rows of Table I.
inline constexpr const char* kPaperSweepConfigs = "3x100x100,3x300x50,15x100x100,10x300x50,10x300x300";

struct SweepOptions {
  std::vector<SweepConfig> configs = ParseSweepConfigs(kPaperSweepConfigs);
  TrainOptions train;              // hidden, epochs, val_fraction and early stopping are set per row
  double epoch_scale = 0.1;        // multiplies each row's epochs (1 = the paper's)
  double test_fraction = 0.2;      // held-out share, in (0, 0.9)
  // False with the reason for no rows, a non-positive scale, a test fraction outside (0, 0.9), or invalid
  // training options.
  bool IsValid(std::string* why) const;
};

struct SweepRow {
  SweepConfig config;
  int epochs_run = 0;        // round(config.epochs * epoch_scale), at least 1
  double accuracy = 0.0;     // on the held-out rows, threshold 0.5
  double precision = 0.0;
  double seconds = 0.0;      // wall time of training
};

struct SweepResult {
  int train_rows = 0;
  int test_rows = 0;
  std::vector<SweepRow> rows;
};

// Called before each row trains (for progress lines).
using SweepProgressFn = std::function<void(const SweepConfig& config, int epochs_run)>;

// Trains one classifier per config on the same seeded split of `data` and scores it on the held-out part.
// Throws core::InputError for invalid options.
SweepResult RunSweep(const LabelledData& data, const FeatureSpec& spec, const SweepOptions& options,
                     const SweepProgressFn& on_row, const ProgressFn& on_epoch);

// "hidden_layers,neurons,epochs,accuracy,precision,seconds" CSV (accuracy in %, 2 decimals).
std::string FormatSweepCsv(const SweepResult& result);

// The rows `rows` of data (features and labels), in that order; sources are kept.
LabelledData SelectRows(const LabelledData& data, const std::vector<int>& rows);

// A seeded random subset of at most max_rows rows (both classes stay represented in proportion); the data
// unchanged when max_rows <= 0 or it has no more rows than that.
LabelledData SubsampleRows(const LabelledData& data, long max_rows, uint64_t seed);

}  // namespace uwb::model

#include "model/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/csv.h"
#include "core/error.h"
#include "core/text.h"
#include "model/metrics.h"

namespace uwb::model {

std::vector<SweepConfig> ParseSweepConfigs(const std::string& text) {
  std::vector<SweepConfig> configs;
  for (const std::string& item : core::SplitList(text)) {
    const std::vector<std::string> parts = core::SplitList(item, 'x');
    long v[3] = {0, 0, 0};
    const bool ok = parts.size() == 3 && core::ParseInteger(parts[0], &v[0]) && core::ParseInteger(parts[1], &v[1]) &&
                    core::ParseInteger(parts[2], &v[2]) && v[0] >= 0 && v[0] <= 1000 && v[1] >= 1 &&
                    v[1] <= 100000 && v[2] >= 1 && v[2] <= 1000000;
    if (!ok) {
      core::ThrowInputError("sweep_configs", "expected LAYERSxNEURONSxEPOCHS items like 3x100x100, got '" + item + "'");
    }
    configs.push_back({static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2])});
  }
  return configs;
}

bool SweepOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (configs.empty()) return fail("sweep_configs: expected at least one LAYERSxNEURONSxEPOCHS row");
  if (!(epoch_scale > 0.0) || !std::isfinite(epoch_scale)) return fail("epoch_scale: expected a factor > 0");
  if (!(test_fraction > 0.0 && test_fraction < 0.9)) return fail("test_fraction: expected 0 < f < 0.9");
  for (const SweepConfig& c : configs) {  // each row's network within TrainOptions' limits, before any trains
    TrainOptions row = train;
    row.hidden.assign(static_cast<size_t>(c.layers), c.neurons);
    if (!row.IsValid(why)) return false;
  }
  return train.IsValid(why);
}

LabelledData SelectRows(const LabelledData& data, const std::vector<int>& rows) {
  LabelledData out;
  out.sources = data.sources;
  out.fingerprints = data.fingerprints;
  out.x.cols = data.x.cols;
  out.x.rows = static_cast<int>(rows.size());
  out.x.data.reserve(rows.size() * static_cast<size_t>(data.x.cols));
  out.y.reserve(rows.size());
  for (int i : rows) {
    UWB_CHECK(i >= 0 && i < data.x.rows);
    out.x.data.insert(out.x.data.end(), data.x.data.begin() + static_cast<size_t>(i) * data.x.cols,
                      data.x.data.begin() + static_cast<size_t>(i + 1) * data.x.cols);
    out.y.push_back(data.y[i]);
  }
  return out;
}

LabelledData SubsampleRows(const LabelledData& data, long max_rows, uint64_t seed) {
  if (max_rows <= 0 || data.x.rows <= max_rows) return data;
  // A seeded shuffle of every row; its first max_rows are kept.
  const RowSplit keep = SplitRows(data.x.rows, 0.0, seed ^ 0x77);
  return SelectRows(data, std::vector<int>(keep.train.begin(), keep.train.begin() + max_rows));
}

SweepResult RunSweep(const LabelledData& data, const FeatureSpec& spec, const SweepOptions& options,
                     const SweepProgressFn& on_row, const ProgressFn& on_epoch) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("sweep options", why);
  const RowSplit split = SplitRows(data.x.rows, options.test_fraction, options.train.seed);
  const LabelledData held_out = SelectRows(data, split.val);
  SweepResult result;
  result.train_rows = static_cast<int>(split.train.size());
  result.test_rows = static_cast<int>(split.val.size());
  for (const SweepConfig& c : options.configs) {
    TrainOptions train = options.train;
    train.hidden.assign(c.layers, c.neurons);
    train.epochs = std::max(1, static_cast<int>(std::lround(c.epochs * options.epoch_scale)));
    train.val_fraction = options.test_fraction;
    train.early_stop_patience = 0;
    if (on_row) on_row(c, train.epochs);
    TrainResult trained;
    const auto t0 = std::chrono::steady_clock::now();
    const Classifier clf = TrainClassifier(data, split.train, split.val, spec, train, on_epoch, &trained);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<float> p = clf.PredictFeatures(held_out.x);
    const BinaryMetrics m = EvaluateBinary(std::vector<double>(p.begin(), p.end()), held_out.y);
    result.rows.push_back({c, train.epochs, m.accuracy, m.precision, seconds});
  }
  return result;
}

std::string FormatSweepCsv(const SweepResult& result) {
  std::string csv = "hidden_layers,neurons,epochs,accuracy,precision,seconds\n";
  for (const SweepRow& r : result.rows) {
    csv += std::to_string(r.config.layers) + "," + std::to_string(r.config.neurons) + "," +
           std::to_string(r.epochs_run) + ",";
    core::AppendFixed(&csv, 100.0 * r.accuracy, 2);
    csv += ",";
    core::AppendFixed(&csv, r.precision, 4);
    csv += ",";
    core::AppendFixed(&csv, r.seconds, 2);
    csv += "\n";
  }
  return csv;
}

}  // namespace uwb::model

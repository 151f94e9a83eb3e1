#include "model/trainer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <iterator>
#include <limits>
#include <ctime>
#include <cmath>
#include <random>
#include <sstream>

#include "core/error.h"
#include "model/internal/dense_kernels.h"
#include "core/sha256.h"
#include "model/internal/thread_pool.h"
#include "model/standardizer.h"

namespace uwb::model {
namespace {

// Fisher-Yates on mt19937_64 with our own bounded draw: std::shuffle's algorithm is unspecified, so the
// same seed could give another order with another standard library.
void Shuffle(std::vector<int>* v, std::mt19937_64* rng) {
  for (size_t i = v->size(); i > 1; --i) {
    const uint64_t j = (*rng)() % i;  // modulo bias < 2^-40 for our sizes
    std::swap((*v)[i - 1], (*v)[j]);
  }
}

// Process CPU time (all threads), seconds.
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The LOS rows (label 1) among `rows`.
long LosCount(const std::vector<float>& y, const std::vector<int>& rows) {
  long los = 0;
  for (int i : rows) los += y[i] > 0.5f;
  return los;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

bool TrainOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (const std::string limits = HiddenLimitsWhy(hidden); !limits.empty()) return fail("hidden: " + limits);
  if (epochs < 1 || epochs > kMaxEpochs) {
    return fail("epochs: expected an integer in [1, " + std::to_string(kMaxEpochs) + "], got " + std::to_string(epochs));
  }
  if (batch < 1 || batch > kMaxBatch) {
    return fail("batch: expected an integer in [1, " + std::to_string(kMaxBatch) + "], got " + std::to_string(batch));
  }
  if (!(lr > 0.0) || !std::isfinite(lr)) return fail("lr: expected a positive number");
  if (!(beta1 >= 0.0 && beta1 < 1.0) || !(beta2 >= 0.0 && beta2 < 1.0)) return fail("beta1/beta2: expected [0, 1)");
  if (!(eps > 0.0)) return fail("eps: expected > 0");
  if (!(val_fraction >= 0.0 && val_fraction <= 0.9)) return fail("val_fraction: expected 0..0.9");
  if (early_stop_patience < 0) return fail("patience: expected >= 0");
  if (early_stop_patience > 0 && val_fraction <= 0.0) return fail("patience: early stopping needs a validation split");
  if (threads < 1 || threads > 256) return fail("threads: expected 1..256, got " + std::to_string(threads));
  if (workers < 0 || workers > 256) return fail("workers: expected 0..256, got " + std::to_string(workers));
  return true;
}

std::string TrainOptions::Describe() const {
  std::ostringstream s;
  s << "hidden=" << FormatHidden(hidden) << " epochs=" << epochs << " batch=" << batch << " lr=" << lr
    << " seed=" << seed << " val=" << val_fraction << " patience=" << early_stop_patience << " threads=" << threads;
  if (balance != ClassBalance::kNone) s << " balance=" << ClassBalanceName(balance);
  return s.str();
}

const char* ClassBalanceName(ClassBalance b) {
  switch (b) {
    case ClassBalance::kNone:
      return "none";
    case ClassBalance::kClasses:
      return "classes";
  }
  return "none";
}

ClassBalance ParseClassBalance(const std::string& name, const std::string& where) {
  for (ClassBalance b : {ClassBalance::kNone, ClassBalance::kClasses}) {
    if (name == ClassBalanceName(b)) return b;
  }
  core::ThrowInputError(where, "expected none or classes, got '" + name + "'");
}

long ParameterCount(int inputs, const std::vector<int>& hidden) {
  long params = 0;
  long in = inputs;
  for (int w : hidden) {
    params += (in + 1) * w;
    in = w;
  }
  return params + in + 1;  // the output unit
}

double TrainingMemoryBytes(int inputs, const TrainOptions& options, long train_rows, long val_rows) {
  constexpr double kFloat = sizeof(float);
  const double params = static_cast<double>(ParameterCount(inputs, options.hidden));
  double widths = 0.0, widest = 1.0;
  for (int w : options.hidden) {
    widths += w;
    widest = std::max(widest, static_cast<double>(w));
  }
  // The network, one gradient buffer per slice, Adam's two moments and the best epoch's copy.
  const double network = kFloat * params * (4.0 + options.threads);
  const int workers = options.workers > 0 ? options.workers : options.threads;
  const double batch = std::min<double>(options.batch, std::max<long>(train_rows, 1));
  const double slice = std::ceil(batch / options.threads);
  // Per sample: its features and label, every hidden activation and two gradient rows of the widest layer.
  const double per_sample = inputs + 1.0 + widths + 2.0 * widest + 1.0;
  const double batches = kFloat * workers * slice * per_sample;
  const double validation = kFloat * (val_rows * (inputs + 1.0) + workers * 1024.0 * per_sample);
  const double order = sizeof(int) * static_cast<double>(train_rows);
  return network + batches + validation + order;
}

void CheckLabelledColumns(const std::string& source, const core::MeasurementColumns& columns, const FeatureSpec& spec) {
  core::MeasurementLog header_only;
  header_only.source = source;
  header_only.columns = columns;
  CheckFeaturesAvailable(header_only, spec);
  if (!columns.los) {
    core::ThrowInputError(source, "training needs labels: expected a 'los' (1 = LOS) or 'nlos' (1 = NLOS) column");
  }
}

LabelledDataBuilder::LabelledDataBuilder(FeatureSpec spec) : spec_(std::move(spec)) {
  for (const std::string& name : spec_.names) {
    kinds_.push_back(FeatureKind(name));
    UWB_CHECK_MSG(kinds_.back() >= 0, "feature names are validated before a builder is made");
    if (name == "std") std_col_ = static_cast<int>(kinds_.size()) - 1;
    if (name == "std_dt") dt_col_ = static_cast<int>(kinds_.size()) - 1;
  }
  data_.x.cols = static_cast<int>(spec_.names.size());
}

void LabelledDataBuilder::Reserve(long rows) {
  if (rows <= 0 || keep_mode_) return;
  data_.x.data.reserve(static_cast<size_t>(rows) * data_.x.cols);
  data_.y.reserve(static_cast<size_t>(rows));
}

TrainingDataFingerprint::TrainingDataFingerprint(const core::MeasurementColumns& c)
    : hash_(std::make_unique<core::Sha256>()) {
  const std::pair<bool, const char*> columns[] = {{c.t_s, "t_s"},
                                                  {c.anchor_id, "anchor_id"},
                                                  {c.range_m, "range_m"},
                                                  {c.rx_rssi_dbm, "rx_rssi_dbm"},
                                                  {c.fp_rssi_dbm, "fp_rssi_dbm"},
                                                  {c.range_std_m, "range_std_m"},
                                                  {c.los, "los"}};
  for (const auto& [present, name] : columns) {
    if (present) columns_ += (columns_.empty() ? "" : ",") + std::string(name);
  }
  hash_->Update(columns_);
}

void TrainingDataFingerprint::Add(const core::Measurement& m, const core::GroundTruth& truth) {
  // Absent columns hold the defaults on every row, so hashing all seven keeps this simple and exact.
  const double values[] = {m.t_s,          static_cast<double>(m.anchor_id), m.range_m, m.rx_rssi_dbm,
                           m.fp_rssi_dbm, m.range_std_m, static_cast<double>(truth.los)};
  char row[sizeof values];
  for (size_t i = 0; i < std::size(values); ++i) {
    const double v = std::isnan(values[i]) ? std::numeric_limits<double>::quiet_NaN() : values[i];
    std::memcpy(row + i * sizeof v, &v, sizeof v);  // x86-64 and aarch64 are little-endian
  }
  hash_->Update(std::string_view(row, sizeof row));  // one call per row: a digest update is not free
  ++rows_;
}

std::string TrainingDataFingerprint::Text() const {
  return "rows=" + std::to_string(rows_) + " columns=" + columns_ + " sha256=" + hash_->HexDigest();
}

TrainingDataFingerprint::~TrainingDataFingerprint() = default;
TrainingDataFingerprint::TrainingDataFingerprint(TrainingDataFingerprint&&) noexcept = default;
TrainingDataFingerprint& TrainingDataFingerprint::operator=(TrainingDataFingerprint&&) noexcept = default;

void LabelledDataBuilder::KeepOnly(const std::vector<int>& keep) {
  UWB_CHECK(data_.sources.empty() && !keep_mode_);
  keep_mode_ = true;
  keep_.reserve(keep.size());
  for (size_t slot = 0; slot < keep.size(); ++slot) keep_.emplace_back(keep[slot], static_cast<int>(slot));
  std::sort(keep_.begin(), keep_.end());
  data_.x.rows = static_cast<int>(keep.size());
  data_.x.data.assign(keep.size() * static_cast<size_t>(data_.x.cols), 0.0f);
  data_.y.assign(keep.size(), 0.0f);
}

void LabelledDataBuilder::BeginLog(const std::string& source, const core::MeasurementColumns& columns) {
  CheckLabelledColumns(source, columns, spec_);
  source_ = source.empty() ? "<log>" : source;
  data_.sources.push_back(source);
  data_.fingerprints.emplace_back();
  fingerprint_.emplace(columns);
  row_ = 0;
  first_row_ = data_.x.rows;
  log_first_seen_ = rows_seen_;
  log_keep_cursor_ = keep_cursor_;
  gaps_ = false;
  replay_row_ = 0;
  huge_row_ = -1;
  last_t_.clear();
  tracker_.reset();
  dt_last_t_.clear();
  dt_tracker_.reset();
  if (dt_col_ >= 0) dt_tracker_ = std::make_unique<core::RangeStdTracker>(spec_.std_window_s);
  // The choice ComputeFeatures makes: the range_std_m column, unless it is missing or recompute_std is set
  // (recompute), or it has empty fields and t_s/anchor_id are there (recompute the whole column: EndLog
  // asks for a replay).
  const bool can_recompute = columns.t_s && columns.anchor_id;
  if (std_col_ < 0) {
    std_mode_ = StdMode::kNone;
  } else if (!columns.range_std_m || spec_.recompute_std) {
    std_mode_ = StdMode::kRecompute;
    tracker_ = std::make_unique<core::RangeStdTracker>(spec_.std_window_s);
  } else if (can_recompute) {
    std_mode_ = StdMode::kColumnUnlessGaps;
  } else {
    std_mode_ = StdMode::kColumn;
  }
}

void LabelledDataBuilder::FailFeature(long row, int feature, double v) const {
  core::ThrowInputError(source_, "data row " + std::to_string(row + 1) + ": feature '" + spec_.names[feature] + "' is " +
                                     (std::isnan(v) ? "NaN (empty field?)" : "not finite") + ", expected a finite number");
}

double LabelledDataBuilder::RecomputeStd(long row, const core::Measurement& m) {
  if (std::isnan(m.t_s) || m.anchor_id < 0) {
    core::ThrowInputError(source_, "row " + std::to_string(row + 1) +
                                       ": computing range_std_m needs columns t_s and anchor_id");
  }
  auto [it, inserted] = last_t_.emplace(m.anchor_id, m.t_s);
  if (!inserted) {
    if (m.t_s < it->second) {
      core::ThrowInputError(source_, "row " + std::to_string(row + 1) + ": t_s goes backwards for anchor " +
                                         std::to_string(m.anchor_id) + ", expected rows in time order");
    }
    it->second = m.t_s;
  }
  return tracker_->Update(m.anchor_id, m.t_s, m.range_m);
}

void LabelledDataBuilder::Add(const core::Measurement& m, const core::GroundTruth& truth) {
  UWB_CHECK(std_mode_ != StdMode::kReplay);
  fingerprint_->Add(m, truth);
  double std_m = m.range_std_m;
  if (std_mode_ == StdMode::kRecompute) {
    std_m = RecomputeStd(row_, m);
  } else if (std_mode_ == StdMode::kColumnUnlessGaps) {
    // Whether this column is used is known at EndLog: a NaN means a replay, a huge value an error then.
    gaps_ = gaps_ || std::isnan(std_m);
    if (huge_row_ < 0 && std::fabs(std_m) > 1e30) {
      huge_row_ = row_;
      huge_value_ = std_m;
    }
  }
  double std_dt = 0.0;
  if (dt_col_ >= 0) {
    // core::DetrendedRangeStd's step: rows in time order per anchor, then the window's detrended STD.
    auto [it, inserted] = dt_last_t_.emplace(m.anchor_id, m.t_s);
    if (!inserted) {
      if (m.t_s < it->second) {
        core::ThrowInputError(source_, "row " + std::to_string(row_ + 1) + ": t_s goes backwards for anchor " +
                                           std::to_string(m.anchor_id) + ", expected rows in time order");
      }
      it->second = m.t_s;
    }
    dt_tracker_->Update(m.anchor_id, m.t_s, m.range_m);
    std_dt = dt_tracker_->DetrendedStd(m.anchor_id);
  }
  const int cols = data_.x.cols;
  UWB_CHECK(cols <= 8);
  float values[8];
  for (int j = 0; j < cols; ++j) {
    double v = 0.0;
    switch (kinds_[j]) {
      case 0: v = m.rx_rssi_dbm; break;
      case 1: v = m.fp_rssi_dbm; break;
      case 2: v = m.rssd_db(); break;
      case 3: v = std_m; break;
      case 4: v = m.range_m; break;
      case 5: v = m.fp_rssi_dbm - spec_.fp_law.At(m.range_m); break;
      case 6: v = m.rx_rssi_dbm - spec_.rx_law.At(m.range_m); break;
      default: v = std_dt; break;
    }
    if (!(j == std_col_ && std_mode_ == StdMode::kColumnUnlessGaps) && (!std::isfinite(v) || std::fabs(v) > 1e30)) {
      FailFeature(row_, j, v);
    }
    values[j] = static_cast<float>(v);
  }
  if (truth.los != 0 && truth.los != 1) {
    core::ThrowInputError(source_, "data row " + std::to_string(row_ + 1) + ": label is unknown, expected los 0 or 1");
  }
  los_seen_ += truth.los;
  if (!keep_mode_) {
    data_.x.data.insert(data_.x.data.end(), values, values + cols);
    data_.y.push_back(static_cast<float>(truth.los));
    ++data_.x.rows;
  } else if (keep_cursor_ < keep_.size() && keep_[keep_cursor_].first == rows_seen_) {
    const size_t slot = static_cast<size_t>(keep_[keep_cursor_++].second);
    std::copy_n(values, cols, data_.x.data.data() + slot * cols);
    data_.y[slot] = static_cast<float>(truth.los);
  }
  ++rows_seen_;
  ++row_;
}

void LabelledDataBuilder::ReplayStd(const core::Measurement& m) {
  UWB_CHECK(std_mode_ == StdMode::kReplay && replay_row_ < row_);
  const double v = RecomputeStd(replay_row_, m);
  if (!std::isfinite(v) || std::fabs(v) > 1e30) FailFeature(replay_row_, std_col_, v);
  size_t slot = static_cast<size_t>(first_row_ + replay_row_);
  bool stored = !keep_mode_;
  if (keep_mode_ && log_keep_cursor_ < keep_.size() && keep_[log_keep_cursor_].first == log_first_seen_ + replay_row_) {
    slot = static_cast<size_t>(keep_[log_keep_cursor_++].second);
    stored = true;
  }
  if (stored) data_.x.data[slot * data_.x.cols + std_col_] = static_cast<float>(v);
  ++replay_row_;
}

bool LabelledDataBuilder::EndLog() {
  if (std_mode_ == StdMode::kColumnUnlessGaps && gaps_) {
    std_mode_ = StdMode::kReplay;
    tracker_ = std::make_unique<core::RangeStdTracker>(spec_.std_window_s);
    last_t_.clear();
    replay_row_ = 0;
    return false;
  }
  if (std_mode_ == StdMode::kReplay) UWB_CHECK(replay_row_ == row_);
  if (std_mode_ == StdMode::kColumnUnlessGaps && huge_row_ >= 0) FailFeature(huge_row_, std_col_, huge_value_);
  tracker_.reset();
  last_t_.clear();
  dt_tracker_.reset();
  dt_last_t_.clear();
  std_mode_ = StdMode::kNone;
  data_.fingerprints.back() = fingerprint_->Text();
  return true;
}

LabelledData LabelledDataBuilder::Finish() {
  UWB_CHECK_MSG(!keep_mode_ || keep_cursor_ == keep_.size(), "KeepOnly rows beyond the rows added");
  const long los = los_seen_;
  const long nlos = rows_seen_ - los;
  std::string files;
  for (const auto& s : data_.sources) files += (files.empty() ? "" : ",") + s;
  if (los == 0 || nlos == 0) {
    core::ThrowInputError(files, "training data has " + std::to_string(rows_seen_) + " rows but no " +
                                     (los == 0 ? "LOS (los = 1)" : "NLOS (los = 0)") +
                                     " rows: expected both classes (the paper records LOS and NLOS separately; "
                                     "pass both files, e.g. los.csv and nlos.csv)");
  }
  return std::move(data_);
}

LabelledData BuildLabelledData(const std::vector<core::MeasurementLog>& logs, const FeatureSpec& spec) {
  UWB_CHECK(!logs.empty());
  // Check every file's columns before computing anything.
  long rows = 0;
  for (const auto& log : logs) {
    CheckLabelledColumns(log.source, log.columns, spec);
    rows += static_cast<long>(log.measurements.size());
  }
  LabelledDataBuilder builder(spec);
  builder.Reserve(rows);
  for (const auto& log : logs) {
    builder.BeginLog(log.source, log.columns);
    for (size_t i = 0; i < log.measurements.size(); ++i) builder.Add(log.measurements[i], log.truth[i]);
    if (!builder.EndLog()) {
      for (const core::Measurement& m : log.measurements) builder.ReplayStd(m);
      builder.EndLog();
    }
  }
  return builder.Finish();
}

RowSplit SplitRows(int n, double val_fraction, uint64_t seed) {
  std::vector<int> rows(n);
  for (int i = 0; i < n; ++i) rows[i] = i;
  std::mt19937_64 rng(seed ^ 0x5eedda7a5eedda7aULL);
  Shuffle(&rows, &rng);
  const int n_val = static_cast<int>(std::lround(n * val_fraction));
  RowSplit split;
  split.val.assign(rows.begin(), rows.begin() + n_val);
  split.train.assign(rows.begin() + n_val, rows.end());
  return split;
}

std::vector<int> SubsampleIndices(int n, long max_rows, uint64_t seed) {
  if (max_rows <= 0 || n <= max_rows) {
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  // As SubsampleRows (model/sweep.cc): a seeded shuffle of every row, its first max_rows kept.
  RowSplit keep = SplitRows(n, 0.0, seed ^ 0x77);
  keep.train.resize(static_cast<size_t>(max_rows));
  keep.train.shrink_to_fit();
  return std::move(keep.train);
}

Mlp TrainMlp(const FeatureMatrix& x, const std::vector<float>& y, const std::vector<int>& train,
             const std::vector<int>& val, const TrainOptions& options, const ProgressFn& progress,
             TrainResult* result) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("training options", why);
  if (train.empty()) core::ThrowInputError("training data", "no training rows after the validation split");
  const int d = x.cols;
  const int workers = options.workers > 0 ? options.workers : options.threads;  // who runs the slices
  Mlp mlp(d, options.hidden);
  mlp.InitHe(options.seed);
  const size_t p = mlp.params().size();

  // The batch is cut into options.threads fixed slices, claimed dynamically by the `workers` threads: a
  // thread that a busy machine has not scheduled yet never holds the step back (the caller takes slices
  // too). Slice k always lands in gradient buffer k and the buffers are summed in order, so the bytes depend
  // only on options.threads. (2 slices per thread balanced better but took ~1.9x the CPU time: smaller
  // GEMMs, twice the buffers.)
  const int chunks = options.threads;
  std::vector<FloatBuffer> grads(chunks, FloatBuffer(p));
  std::vector<const float*> grad_ptrs(chunks);
  for (int k = 0; k < chunks; ++k) grad_ptrs[k] = grads[k].data();
  FloatBuffer m(p, 0.0f), v(p, 0.0f);
  std::vector<kernels::Workspace> ws(workers);
  // A batch beyond the training rows is one batch of all of them: room for no more is allocated.
  const int max_chunk = (std::min(options.batch, static_cast<int>(train.size())) + chunks - 1) / chunks;
  std::vector<FloatBuffer> xb(workers, FloatBuffer(static_cast<size_t>(max_chunk) * d));
  std::vector<FloatBuffer> yb(workers, FloatBuffer(max_chunk));
  // Class weights of the loss (ClassBalance), from the training split's class counts; 1 and 1 unbalanced.
  float weight_los = 1.0f, weight_nlos = 1.0f;
  const bool weighted = options.balance == ClassBalance::kClasses;
  if (weighted) {
    const double n_train = static_cast<double>(train.size());
    const double los = static_cast<double>(LosCount(y, train));
    if (los > 0.0) weight_los = static_cast<float>(n_train / (2.0 * los));
    if (los < n_train) weight_nlos = static_cast<float>(n_train / (2.0 * (n_train - los)));
  }
  std::vector<FloatBuffer> wb(weighted ? workers : 0, FloatBuffer(max_chunk));
  std::vector<double> loss_part(chunks);
  // Adam is element-wise, so its slices may go to any thread.
  constexpr int kAdamSlices = 16;

  // Validation rows gathered once, contiguous.
  std::vector<float> xv(static_cast<size_t>(val.size()) * d);
  for (size_t k = 0; k < val.size(); ++k) {
    std::copy_n(x.data.data() + static_cast<size_t>(val[k]) * d, d, xv.data() + k * d);
  }
  std::vector<float> pv(val.size());

  ThreadPool pool(workers);
  std::vector<int> order = train;
  std::mt19937_64 rng(options.seed ^ 0x0badc0ffee0ddf00ULL);
  const std::vector<int>& sizes = mlp.sizes();
  std::vector<size_t> offsets;
  for (int l = 0; l < mlp.num_layers(); ++l) offsets.push_back(mlp.weight_offset(l));

  TrainResult local;
  TrainResult& r = result != nullptr ? *result : local;
  r = TrainResult();
  FloatBuffer best_params;
  double best_val_loss = INFINITY;
  int since_best = 0;
  long step = 0;
  const int n = static_cast<int>(order.size());

  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    Shuffle(&order, &rng);
    const auto start_time = std::chrono::steady_clock::now();
    const double start_cpu = CpuSeconds();
    double loss_sum = 0.0;
    for (int start = 0; start < n; start += options.batch) {
      const int b = std::min(options.batch, n - start);
      ++step;
      const float scale = 1.0f / static_cast<float>(b);
      float* params = mlp.params().data();
      // Phase 1: slice k of the batch -> gradient buffer k.
      std::atomic<int> next_chunk{0};
      pool.Run([&](int t) {
        for (int k; (k = next_chunk.fetch_add(1)) < chunks;) {
          const int lo = start + static_cast<int>(static_cast<long>(b) * k / chunks);
          const int hi = start + static_cast<int>(static_cast<long>(b) * (k + 1) / chunks);
          for (int i = lo; i < hi; ++i) {
            std::copy_n(x.data.data() + static_cast<size_t>(order[i]) * d, d,
                        xb[t].data() + static_cast<size_t>(i - lo) * d);
            yb[t][i - lo] = y[order[i]];
            if (weighted) wb[t][i - lo] = y[order[i]] > 0.5f ? weight_los : weight_nlos;
          }
          loss_part[k] = kernels::ForwardBackward(sizes, offsets, params, xb[t].data(), yb[t].data(), hi - lo, scale,
                                                  grads[k].data(), &ws[t], weighted ? wb[t].data() : nullptr);
        }
      });
      // Phase 2: sum the buffers in order 0..chunks-1 and apply Adam, by parameter slice (boundaries on
      // 16 floats so slices never share a cache line).
      std::atomic<int> next_slice{0};
      pool.Run([&](int) {
        for (int j; (j = next_slice.fetch_add(1)) < kAdamSlices;) {
          const size_t lo = (p * j / kAdamSlices) & ~size_t{15};
          const size_t hi = j + 1 == kAdamSlices ? p : (p * (j + 1) / kAdamSlices) & ~size_t{15};
          kernels::AdamStep(params, grad_ptrs.data(), chunks, m.data(), v.data(), lo, hi,
                            static_cast<float>(options.lr), static_cast<float>(options.beta1),
                            static_cast<float>(options.beta2), static_cast<float>(options.eps), step);
        }
      });
      for (int k = 0; k < chunks; ++k) loss_sum += loss_part[k];
    }
    EpochStats s;
    s.epoch = epoch;
    s.epochs = options.epochs;
    s.seconds = Seconds(start_time);
    s.cpu_seconds = CpuSeconds() - start_cpu;
    s.samples_per_s = n / std::max(s.seconds, 1e-9);
    s.train_loss = loss_sum / n;
    if (!std::isfinite(s.train_loss)) {
      core::ThrowInputError("training", "loss became " + std::to_string(s.train_loss) + " at epoch " +
                                            std::to_string(epoch) + ": expected a finite loss; try a lower learning rate (lr)");
    }
    if (!val.empty()) {
      mlp.PredictParallel(xv.data(), static_cast<int>(val.size()), pv.data(), workers);
      double vl = 0.0;
      long correct = 0;
      for (size_t k = 0; k < val.size(); ++k) {
        const double q = std::clamp(static_cast<double>(pv[k]), 1e-7, 1.0 - 1e-7);
        const float label = y[val[k]];
        vl -= label > 0.5f ? weight_los * std::log(q) : weight_nlos * std::log(1.0 - q);
        correct += (pv[k] >= 0.5f) == (label > 0.5f);
      }
      s.val_loss = vl / val.size();
      s.val_accuracy = static_cast<double>(correct) / val.size();
    }
    r.history.push_back(s);
    r.train_seconds += s.seconds;
    if (progress) progress(s);
    if (options.early_stop_patience > 0) {
      if (s.val_loss < best_val_loss) {
        best_val_loss = s.val_loss;
        best_params = mlp.params();
        r.kept_epoch = epoch;
        r.val_accuracy = s.val_accuracy;
        since_best = 0;
      } else if (++since_best >= options.early_stop_patience) {
        break;
      }
    } else {
      r.kept_epoch = epoch;
      r.val_accuracy = s.val_accuracy;
    }
  }
  if (options.early_stop_patience > 0 && !best_params.empty()) mlp.params() = best_params;
  return mlp;
}

namespace {

// The 0.5 % and 99.5 % quantiles (nearest rank) of each feature over the fitting rows: the domain a model
// was fitted on, so classify/localize can say when data falls outside it (ModelProvenance).
void TrainingRanges(const FeatureMatrix& x, const std::vector<int>& rows, std::vector<float>* lo, std::vector<float>* hi) {
  lo->assign(x.cols, 0.0f);
  hi->assign(x.cols, 0.0f);
  std::vector<float> column(rows.size());
  const size_t n = rows.size();
  const size_t lo_rank = static_cast<size_t>(0.005 * static_cast<double>(n - 1));
  const size_t hi_rank = static_cast<size_t>(std::ceil(0.995 * static_cast<double>(n - 1)));
  for (int k = 0; k < x.cols; ++k) {
    for (size_t i = 0; i < n; ++i) column[i] = x.data[static_cast<size_t>(rows[i]) * x.cols + k];
    std::nth_element(column.begin(), column.begin() + lo_rank, column.end());
    (*lo)[k] = column[lo_rank];
    std::nth_element(column.begin(), column.begin() + hi_rank, column.end());
    (*hi)[k] = column[hi_rank];
  }
}

}  // namespace

Classifier TrainClassifier(const LabelledData& data, const std::vector<int>& train, const std::vector<int>& val,
                           const FeatureSpec& spec, const TrainOptions& options, const ProgressFn& progress,
                           TrainResult* result) {
  LabelledData copy = data;
  return TrainClassifier(std::move(copy), train, val, spec, options, progress, result);
}

Classifier TrainClassifier(LabelledData&& data, const std::vector<int>& train, const std::vector<int>& val,
                           const FeatureSpec& spec, const TrainOptions& options, const ProgressFn& progress,
                           TrainResult* result) {
  std::string why;
  if (!spec.IsValid(&why)) core::ThrowInputError("features", why);
  UWB_CHECK(data.x.cols == static_cast<int>(spec.names.size()));
  if (train.empty()) core::ThrowInputError("training data", "no training rows after the validation split");
  const long los = LosCount(data.y, train);
  if (los == 0 || los == static_cast<long>(train.size())) {
    core::ThrowInputError("training data", std::string("the training split has no ") + (los == 0 ? "LOS" : "NLOS") +
                                               " rows: expected both classes");
  }
  Standardizer standardizer = Standardizer::Fit(data.x, train);
  std::vector<float> feature_lo, feature_hi;
  TrainingRanges(data.x, train, &feature_lo, &feature_hi);
  standardizer.Apply(&data.x);  // in place: the caller gave the data away, so no second matrix
  TrainResult local;
  TrainResult* r = result != nullptr ? result : &local;
  Mlp mlp = TrainMlp(data.x, data.y, train, val, options, progress, r);
  ModelProvenance provenance;
  provenance.training_data = data.fingerprints;
  provenance.training_rows = static_cast<long>(train.size());
  provenance.train_options = options.Describe();
  provenance.val_accuracy = r->val_accuracy;
  provenance.feature_lo = std::move(feature_lo);
  provenance.feature_hi = std::move(feature_hi);
  return Classifier(spec, std::move(standardizer), std::move(mlp), std::move(provenance));
}

}  // namespace uwb::model

#include "model/classifier.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <utility>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/text.h"
#include "model/trainer.h"

namespace uwb::model {
namespace {

constexpr const char* kMagic = "uwbsim-nlos-model";
constexpr int kVersion = 1;
constexpr size_t kTrailerBytes = 15;  // "crc32 xxxxxxxx\n"

// CRC-32 (IEEE 802.3, reflected 0xEDB88320), identical to zlib.crc32, so Python needs no extra package.
uint32_t Crc32(const char* data, size_t size) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ static_cast<uint8_t>(data[i])) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

std::string FloatText(float v) {
  std::string text;
  core::AppendShortestFloat(&text, v);
  return text;
}

// Shortest exact text of a double.
std::string DoubleText(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

// "ref_dbm,slope", with ",ceiling_dbm,knee_db" when the law bends to a ceiling.
std::string LawText(const PowerLaw& law) {
  std::string text = DoubleText(law.ref_dbm) + "," + DoubleText(law.slope);
  if (law.Saturates()) text += "," + DoubleText(law.ceiling_dbm) + "," + DoubleText(law.knee_db);
  return text;
}

std::string FloatList(const std::vector<float>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) s += (i ? "," : "") + FloatText(values[i]);
  return s;
}

// Header fields of a model file, with the file name for messages.
class Header {
 public:
  Header(std::string where) : where_(std::move(where)) {}
  void Add(const std::string& key, const std::string& value, int line) {
    if (key == "training_data") {
      training_data_.push_back(value);
      return;
    }
    if (!values_.emplace(key, std::make_pair(value, line)).second) {
      core::ThrowInputError(where_ + ":" + std::to_string(line), "field '" + key + "' appears twice");
    }
  }
  bool Has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& Text(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end()) core::ThrowInputError(where_, "missing header field '" + key + "'");
    return it->second.first;
  }
  std::string Where(const std::string& key) const {
    const auto it = values_.find(key);
    return where_ + (it == values_.end() ? std::string() : ":" + std::to_string(it->second.second)) + ": field '" + key + "'";
  }
  double Number(const std::string& key) const {
    const std::string& t = Text(key);
    double v = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) {
      core::ThrowInputError(Where(key), "expected a finite number, got '" + t + "'");
    }
    return v;
  }
  long Integer(const std::string& key) const {
    const std::string& t = Text(key);
    long v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) {
      core::ThrowInputError(Where(key), "expected an integer, got '" + t + "'");
    }
    return v;
  }
  std::vector<float> Floats(const std::string& key) const {
    std::vector<float> out;
    for (const std::string& t : core::SplitList(Text(key))) {
      float v = 0.0f;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) {
        core::ThrowInputError(Where(key), "expected comma-separated finite numbers, got '" + t + "'");
      }
      out.push_back(v);
    }
    return out;
  }
  std::vector<int> Ints(const std::string& key) const {
    std::vector<int> out;
    for (const std::string& t : core::SplitList(Text(key))) {
      int v = 0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v <= 0) {
        core::ThrowInputError(Where(key), "expected comma-separated positive integers, got '" + t + "'");
      }
      out.push_back(v);
    }
    return out;
  }
  const std::vector<std::string>& training_data() const { return training_data_; }

 private:
  std::string where_;
  std::map<std::string, std::pair<std::string, int>> values_;
  std::vector<std::string> training_data_;
};

// One line of header text must not smuggle a newline into the file.
std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace

Classifier::Classifier(FeatureSpec features, Standardizer standardizer, Mlp mlp, ModelProvenance provenance)
    : features_(std::move(features)),
      standardizer_(std::move(standardizer)),
      mlp_(std::move(mlp)),
      provenance_(std::move(provenance)) {
  UWB_CHECK(mlp_.inputs() == static_cast<int>(features_.names.size()));
  UWB_CHECK(standardizer_.mean.size() == features_.names.size());
}

std::vector<std::pair<std::string, std::string>> Classifier::HeaderFields() const {
  std::string layers;
  for (size_t i = 0; i < mlp_.sizes().size(); ++i) layers += (i ? "," : "") + std::to_string(mlp_.sizes()[i]);
  std::vector<std::pair<std::string, std::string>> f = {
      {"version", std::to_string(kVersion)},
      {"architecture", "mlp"},
      {"hidden_activation", "relu"},
      {"output_activation", "sigmoid"},
      {"output", "p_los"},
      {"layers", layers},
      {"features", JoinNames(features_.names)},
      {"std_window_s", FloatText(static_cast<float>(features_.std_window_s))},
      {"recompute_std", features_.recompute_std ? "1" : "0"}};
  // Only models with range-compensated features carry their LOS laws, so paper-feature models keep
  // exactly the bytes they always had.
  if (features_.NeedsPowerLaws()) {
    f.emplace_back("fp_law", LawText(features_.fp_law));
    f.emplace_back("rx_law", LawText(features_.rx_law));
  }
  f.emplace_back("norm_mean", FloatList(standardizer_.mean));
  f.emplace_back("norm_std", FloatList(standardizer_.stddev));
  for (const std::string& s : provenance_.training_data) f.emplace_back("training_data", OneLine(s));
  f.emplace_back("training_rows", std::to_string(provenance_.training_rows));
  f.emplace_back("train_options", OneLine(provenance_.train_options));
  f.emplace_back("val_accuracy", FloatText(static_cast<float>(provenance_.val_accuracy)));
  if (!provenance_.feature_lo.empty()) {
    f.emplace_back("feature_p0.5", FloatList(provenance_.feature_lo));
    f.emplace_back("feature_p99.5", FloatList(provenance_.feature_hi));
  }
  f.emplace_back("weights", std::to_string(mlp_.params().size()));
  f.emplace_back("weights_layout", "float32 little-endian; per layer l: W_l row-major (layers[l+1] x layers[l]), then b_l");
  return f;
}

std::string Classifier::Serialize() const {
  std::ostringstream h;
  h << kMagic << "\n";
  for (const auto& [key, value] : HeaderFields()) h << key << ": " << value << "\n";
  h << "end_header\n";
  std::string bytes = h.str();
  static_assert(sizeof(float) == 4, "float32 payload");
  const size_t header_size = bytes.size();
  bytes.resize(header_size + 4 * mlp_.params().size());
  // x86-64 and aarch64 are little-endian, as the format requires.
  std::memcpy(bytes.data() + header_size, mlp_.params().data(), 4 * mlp_.params().size());
  char trailer[32];
  std::snprintf(trailer, sizeof(trailer), "crc32 %08x\n", Crc32(bytes.data(), bytes.size()));
  bytes += trailer;
  UWB_CHECK(std::strlen(trailer) == kTrailerBytes);
  return bytes;
}

Classifier Classifier::Deserialize(const std::string& bytes, const std::string& where) {
  size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string* line) {
    const size_t nl = bytes.find('\n', pos);
    if (nl == std::string::npos) return false;
    *line = bytes.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!next_line(&line) || line != kMagic) {
    core::ThrowInputError(where + ":1", std::string("expected a uwbsim model file starting with '") + kMagic + "'");
  }
  Header header(where);
  bool ended = false;
  while (next_line(&line)) {
    if (line == "end_header") {
      ended = true;
      break;
    }
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) {
      core::ThrowInputError(where + ":" + std::to_string(line_no), "expected 'key: value', got '" + line.substr(0, 60) + "'");
    }
    header.Add(line.substr(0, colon), line.substr(colon + 2), line_no);
  }
  if (!ended) core::ThrowInputError(where, "truncated: the header has no 'end_header' line");
  const long version = header.Integer("version");
  if (version != kVersion) {
    core::ThrowInputError(header.Where("version"), "unsupported model file version " + std::to_string(version) +
                                                       ", expected " + std::to_string(kVersion));
  }
  const long count = header.Integer("weights");
  if (count <= 0 || count > (1L << 31) / 4) core::ThrowInputError(header.Where("weights"), "expected a positive weight count");
  const size_t expected = pos + 4 * static_cast<size_t>(count) + kTrailerBytes;
  if (bytes.size() < expected) {
    core::ThrowInputError(where, "truncated: expected " + std::to_string(expected) + " bytes for " +
                                     std::to_string(count) + " weights, got " + std::to_string(bytes.size()));
  }
  if (bytes.size() > expected) {
    core::ThrowInputError(where, "expected " + std::to_string(expected) + " bytes, got " +
                                     std::to_string(bytes.size()) + " (trailing data)");
  }
  const size_t body = bytes.size() - kTrailerBytes;
  const std::string trailer = bytes.substr(body);
  unsigned stored = 0;
  char tail = 0;
  if (std::sscanf(trailer.c_str(), "crc32 %8x%c", &stored, &tail) != 2 || tail != '\n') {
    core::ThrowInputError(where, "corrupted: expected a final 'crc32 <8 hex digits>' line");
  }
  const uint32_t actual = Crc32(bytes.data(), body);
  if (actual != stored) {
    char message[160];
    std::snprintf(message, sizeof(message), "corrupted: checksum mismatch (file says crc32 %08x, contents give %08x)",
                  stored, static_cast<unsigned>(actual));
    core::ThrowInputError(where, message);
  }

  if (header.Text("architecture") != "mlp") {
    core::ThrowInputError(header.Where("architecture"), "expected 'mlp', got '" + header.Text("architecture") + "'");
  }
  if (header.Has("hidden_activation") && header.Text("hidden_activation") != "relu") {
    core::ThrowInputError(header.Where("hidden_activation"), "expected 'relu'");
  }
  if (header.Has("output_activation") && header.Text("output_activation") != "sigmoid") {
    core::ThrowInputError(header.Where("output_activation"), "expected 'sigmoid'");
  }
  FeatureSpec spec;
  spec.names = ParseFeatureList(header.Text("features"), header.Where("features"));
  spec.std_window_s = header.Number("std_window_s");
  if (header.Has("recompute_std")) {
    const long recompute = header.Integer("recompute_std");
    if (recompute != 0 && recompute != 1) {
      core::ThrowInputError(header.Where("recompute_std"), "expected 0 or 1, got '" + header.Text("recompute_std") + "'");
    }
    spec.recompute_std = recompute == 1;
  }
  std::string why;
  if (!spec.IsValid(&why)) core::ThrowInputError(header.Where("features"), why);
  // A law a model carries is checked whether its features use it or not.
  for (const char* key : {"fp_law", "rx_law"}) {
    if (!spec.NeedsPowerLaws() && !header.Has(key)) continue;
    const std::vector<std::string> parts = core::SplitList(header.Text(key));
    PowerLaw law;
    // A line (ref_dbm,slope), or a line bent to a ceiling (and its knee, > 0).
    const bool ok = (parts.size() == 2 || parts.size() == 4) && core::ParseFiniteDouble(parts[0], &law.ref_dbm) &&
                    core::ParseFiniteDouble(parts[1], &law.slope) &&
                    (parts.size() == 2 || (core::ParseFiniteDouble(parts[2], &law.ceiling_dbm) &&
                                           core::ParseFiniteDouble(parts[3], &law.knee_db) && law.knee_db > 0.0));
    if (!ok) {
      core::ThrowInputError(header.Where(key), std::string(key) +
                                                   ": expected ref_dbm,slope or ref_dbm,slope,ceiling_dbm,knee_db "
                                                   "(finite numbers, knee > 0), got '" + header.Text(key) + "'");
    }
    law.fitted = true;
    if (spec.NeedsPowerLaws()) (std::string(key) == "fp_law" ? spec.fp_law : spec.rx_law) = law;
  }
  const std::vector<int> layers = header.Ints("layers");
  if (layers.size() < 2 || layers.back() != 1) {
    core::ThrowInputError(header.Where("layers"), "expected input width, hidden widths..., 1");
  }
  // The sizes are checked before the network is allocated: a header's widths could otherwise ask for more
  // memory than exists, or overflow the weight count.
  if (layers.size() > static_cast<size_t>(kMaxHiddenLayers) + 2 ||
      std::any_of(layers.begin() + 1, layers.end() - 1, [](int w) { return w > kMaxHiddenWidth; })) {
    core::ThrowInputError(header.Where("layers"), "expected at most " + std::to_string(kMaxHiddenLayers) +
                                                      " hidden layers of 1.." + std::to_string(kMaxHiddenWidth) +
                                                      " neurons, got '" + header.Text("layers") + "'");
  }
  uint64_t needed = 0;
  for (size_t l = 0; l + 1 < layers.size(); ++l) needed += (static_cast<uint64_t>(layers[l]) + 1) * static_cast<uint64_t>(layers[l + 1]);
  if (needed != static_cast<uint64_t>(count)) {
    core::ThrowInputError(header.Where("weights"), "layers " + header.Text("layers") + " need " + std::to_string(needed) +
                                                       " weights, the file has " + std::to_string(count));
  }
  if (layers.front() != static_cast<int>(spec.names.size())) {
    core::ThrowInputError(header.Where("layers"), "input width " + std::to_string(layers.front()) + " does not match the " +
                                                      std::to_string(spec.names.size()) + " features '" +
                                                      header.Text("features") + "'");
  }
  Standardizer standardizer;
  standardizer.mean = header.Floats("norm_mean");
  standardizer.stddev = header.Floats("norm_std");
  if (standardizer.mean.size() != spec.names.size() || standardizer.stddev.size() != spec.names.size()) {
    core::ThrowInputError(header.Where("norm_mean"), "expected one mean and one std per feature (" +
                                                         std::to_string(spec.names.size()) + ")");
  }
  if (!standardizer.IsValid(&why)) core::ThrowInputError(header.Where("norm_std"), why);
  Mlp mlp(layers.front(), std::vector<int>(layers.begin() + 1, layers.end() - 1));
  UWB_CHECK(mlp.params().size() == static_cast<size_t>(count));
  std::memcpy(mlp.params().data(), bytes.data() + pos, 4 * static_cast<size_t>(count));
  for (size_t i = 0; i < mlp.params().size(); ++i) {
    const float w = mlp.params()[i];
    if (!std::isfinite(w)) {
      core::ThrowInputError(where, "weight " + std::to_string(i) + " is not finite: expected finite float32 weights");
    }
    if (std::abs(w) > kMaxAbsWeight) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", w);
      core::ThrowInputError(where, "weight " + std::to_string(i) + " is " + value +
                                       ": expected |w| <= 1e4 (trained networks stay far below)");
    }
  }
  ModelProvenance provenance;
  provenance.training_data = header.training_data();
  if (header.Has("training_rows")) provenance.training_rows = header.Integer("training_rows");
  if (header.Has("train_options")) provenance.train_options = header.Text("train_options");
  if (header.Has("val_accuracy")) provenance.val_accuracy = header.Number("val_accuracy");
  if (header.Has("feature_p0.5") || header.Has("feature_p99.5")) {
    provenance.feature_lo = header.Floats("feature_p0.5");
    provenance.feature_hi = header.Floats("feature_p99.5");
    if (provenance.feature_lo.size() != spec.names.size() || provenance.feature_hi.size() != spec.names.size()) {
      core::ThrowInputError(header.Where("feature_p0.5"), "expected one value per feature (" +
                                                              std::to_string(spec.names.size()) + ")");
    }
    for (size_t k = 0; k < spec.names.size(); ++k) {
      if (provenance.feature_lo[k] > provenance.feature_hi[k]) {
        core::ThrowInputError(header.Where("feature_p99.5"), "feature '" + spec.names[k] +
                                                                 "': expected p99.5 >= p0.5");
      }
    }
  }
  Classifier classifier(std::move(spec), std::move(standardizer), std::move(mlp), std::move(provenance));
  classifier.source_ = where;
  return classifier;
}

Classifier Classifier::Load(const std::string& path) {
  core::ThrowIfNotRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) core::ThrowInputError(path, std::string("cannot open model file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return Deserialize(ss.str(), path);
}

void Classifier::Save(const std::string& path) const { core::WriteFileAtomically(path, Serialize()); }

void Classifier::CheckCompatible(const core::MeasurementLog& log) const { CheckFeaturesAvailable(log, features_); }

std::vector<float> Classifier::PredictFeatures(const FeatureMatrix& x) const {
  UWB_CHECK(x.cols == mlp_.inputs());
  for (size_t k = 0; k < x.data.size(); ++k) {
    if (!std::isfinite(x.data[k])) {
      core::ThrowInputError("features", "row " + std::to_string(k / x.cols + 1) + ", feature '" +
                                            features_.names[k % x.cols] + "': expected a finite number");
    }
  }
  FeatureMatrix xs = x;
  standardizer_.Apply(&xs);
  std::vector<float> p(x.rows);
  // Large logs use both cores; a 9-anchor tick stays on the calling thread (no fork/join cost).
  mlp_.PredictParallel(xs.data.data(), x.rows, p.data(),
                       std::max(1, std::min(2, static_cast<int>(std::thread::hardware_concurrency()))));
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) {
      core::ThrowInputError(source_, "P(LOS) of data row " + std::to_string(i + 1) +
                                         " is not finite (the network overflows there), expected a probability in [0, 1]");
    }
  }
  return p;
}

std::vector<double> Classifier::PredictLos(const core::MeasurementLog& log, RangeCheck* range_check,
                                           FeatureMatrix* features) const {
  CheckCompatible(log);
  FeatureMatrix x = ComputeFeatures(log, features_);
  const std::vector<float> p = PredictFeatures(x);
  if (range_check != nullptr) *range_check = CheckRanges(x);
  if (features != nullptr) *features = std::move(x);
  return std::vector<double>(p.begin(), p.end());
}

RangeCheck Classifier::CheckRanges(const FeatureMatrix& x) const {
  UWB_CHECK(x.cols == mlp_.inputs());
  RangeCheck check;
  check.rows = x.rows;
  const std::vector<float>& lo = provenance_.feature_lo;
  const std::vector<float>& hi = provenance_.feature_hi;
  if (lo.size() != static_cast<size_t>(x.cols)) return check;
  check.outside_per_feature.assign(x.cols, 0);
  for (int i = 0; i < x.rows; ++i) {
    bool outside = false;
    for (int k = 0; k < x.cols; ++k) {
      const float v = x.data[static_cast<size_t>(i) * x.cols + k];
      if (v < lo[k] || v > hi[k]) {
        ++check.outside_per_feature[k];
        outside = true;
      }
    }
    check.rows_outside += outside;
  }
  return check;
}

std::string RangeCheck::Describe(const std::vector<std::string>& names, const ModelProvenance& provenance) const {
  std::string text;
  for (size_t k = 0; k < outside_per_feature.size() && k < names.size(); ++k) {
    if (outside_per_feature[k] == 0) continue;
    char part[160];
    std::snprintf(part, sizeof part, "%s%s %.1f %% (trained on %.4g..%.4g)", text.empty() ? "" : ", ", names[k].c_str(),
                  100.0 * static_cast<double>(outside_per_feature[k]) / std::max(1L, rows), provenance.feature_lo[k],
                  provenance.feature_hi[k]);
    text += part;
  }
  return text;
}

}  // namespace uwb::model

#include "model/mlp.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/text.h"
#include "model/internal/dense_kernels.h"
#include "model/trainer.h"

namespace uwb::model {
namespace {

// Box-Muller on mt19937_64 bits: unlike std::normal_distribution, the sequence is fixed by the seed alone.
class NormalSource {
 public:
  explicit NormalSource(uint64_t seed) : engine_(seed) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = 0.0;
    do {
      u1 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    } while (u1 <= 0.0);
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Samples per forward call. Fixed, so that GEMM blocking (and so the float rounding) of a sample never
// depends on how many threads share the work. Also bounds activation memory (10 x 300 x 1024 floats).
constexpr int kChunk = 1024;

}  // namespace

std::vector<int> ParseHidden(const std::string& text, const std::string& where) {
  std::vector<int> hidden;
  // "0" and "" once meant no hidden layer; a typo or an empty variable then trained a logistic regression.
  if (text.empty() || text == "0") {
    core::ThrowInputError(where, "expected LxN (e.g. 10x300) or comma-separated widths (e.g. 64,32), at least one "
                                 "layer of 1..4096 neurons, got '" + text + "'");
  }
  auto parse_int = [&](const std::string& s) {
    long value = 0;
    if (!core::ParseInteger(s, &value) || value <= 0 || value > 100000) {
      core::ThrowInputError(where, "expected LxN (e.g. 10x300) or comma-separated widths (e.g. 64,32), got '" +
                                       text + "'");
    }
    return static_cast<int>(value);
  };
  const std::vector<std::string> lxn = core::SplitList(text, 'x');
  if (lxn.size() == 2) {
    const int layers = parse_int(lxn[0]);
    const int width = parse_int(lxn[1]);
    hidden.assign(layers, width);
  } else {
    for (const std::string& item : core::SplitList(text)) hidden.push_back(parse_int(item));
  }
  // The limits TrainOptions::IsValid holds, checked where the text is (a flag, a file's line).
  const std::string why = HiddenLimitsWhy(hidden, text);
  if (!why.empty()) core::ThrowInputError(where, why);
  return hidden;
}

std::string HiddenLimitsWhy(const std::vector<int>& hidden, const std::string& text) {
  const bool widths_ok = std::all_of(hidden.begin(), hidden.end(), [](int w) { return w >= 1 && w <= kMaxHiddenWidth; });
  if (hidden.size() <= static_cast<size_t>(kMaxHiddenLayers) && widths_ok) return "";
  return "expected at most " + std::to_string(kMaxHiddenLayers) + " layers of 1.." + std::to_string(kMaxHiddenWidth) +
         " neurons, got " + (text.empty() ? FormatHidden(hidden) : text);
}

std::string FormatHidden(const std::vector<int>& hidden) {
  if (hidden.empty()) return "0";
  bool uniform = true;
  for (int w : hidden) uniform = uniform && w == hidden.front();
  if (uniform) return std::to_string(hidden.size()) + "x" + std::to_string(hidden.front());
  std::string s;
  for (size_t i = 0; i < hidden.size(); ++i) s += (i ? "," : "") + std::to_string(hidden[i]);
  return s;
}

Mlp::Mlp(int inputs, std::vector<int> hidden) {
  UWB_CHECK(inputs > 0);
  sizes_.push_back(inputs);
  for (int w : hidden) {
    UWB_CHECK(w > 0);
    sizes_.push_back(w);
  }
  sizes_.push_back(1);
  size_t offset = 0;
  for (int l = 0; l + 1 < static_cast<int>(sizes_.size()); ++l) {
    offsets_.push_back(offset);
    offset += static_cast<size_t>(sizes_[l + 1]) * sizes_[l] + sizes_[l + 1];
  }
  params_.assign(offset, 0.0f);
}

std::vector<int> Mlp::hidden() const {
  if (sizes_.size() < 2) return {};
  return std::vector<int>(sizes_.begin() + 1, sizes_.end() - 1);
}

void Mlp::InitHe(uint64_t seed) {
  NormalSource normal(seed);
  for (int l = 0; l < num_layers(); ++l) {
    const double scale = std::sqrt(2.0 / sizes_[l]);
    float* w = params_.data() + weight_offset(l);
    const size_t count = static_cast<size_t>(sizes_[l + 1]) * sizes_[l];
    for (size_t i = 0; i < count; ++i) w[i] = static_cast<float>(scale * normal.Next());
    float* b = params_.data() + bias_offset(l);
    for (int i = 0; i < sizes_[l + 1]; ++i) b[i] = 0.0f;
  }
}

double Mlp::MacsPerSample() const {
  double macs = 0.0;
  for (int l = 0; l < num_layers(); ++l) macs += static_cast<double>(sizes_[l]) * sizes_[l + 1];
  return macs;
}

void Mlp::Predict(const float* x, int n, float* p_los) const {
  UWB_CHECK(!sizes_.empty());
  kernels::Workspace ws;
  FloatBuffer chunk(static_cast<size_t>(std::min(n, kChunk)) * inputs());
  FloatBuffer logits(std::min(n, kChunk));
  for (int start = 0; start < n; start += kChunk) {
    const int count = std::min(kChunk, n - start);
    std::copy_n(x + static_cast<size_t>(start) * inputs(), static_cast<size_t>(count) * inputs(), chunk.data());
    kernels::ForwardLogits(sizes_, offsets_, params_.data(), chunk.data(), count, logits.data(), &ws);
    std::copy_n(logits.data(), count, p_los + start);
  }
  for (int i = 0; i < n; ++i) p_los[i] = 1.0f / (1.0f + std::exp(-p_los[i]));
}

void Mlp::PredictParallel(const float* x, int n, float* p_los, int threads) const {
  // Each sample's output depends only on its own column, and chunk boundaries are fixed, so the thread
  // count cannot change the bytes (Predict uses the same chunks).
  const int chunks = (n + kChunk - 1) / kChunk;
  if (threads <= 1 || chunks <= 1) {
    Predict(x, n, p_los);
    return;
  }
  // Each thread takes a contiguous run of whole chunks (boundaries stay at multiples of kChunk, so the
  // bytes match Predict) and reuses one workspace for it; each writes only its own outputs.
  threads = std::min(threads, chunks);
  auto work = [&](int t) {
    const int first = chunks * t / threads, last = chunks * (t + 1) / threads;
    const int start = first * kChunk, end = std::min(n, last * kChunk);
    Predict(x + static_cast<size_t>(start) * inputs(), end - start, p_los + start);
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads; ++t) helpers.emplace_back(work, t);
  work(0);
  for (auto& h : helpers) h.join();
}

}  // namespace uwb::model

#pragma once
// A fully connected network: ReLU hidden layers and one sigmoid output unit giving P(LOS).
// Parameters live in one flat float32 vector so training can reduce and update them in slices.
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <vector>

namespace uwb::model {

// 64-byte aligned storage. The GEMM kernels peel unaligned heads differently depending on where a buffer
// starts, which changes float rounding; aligning every buffer they read makes results independent of
// where malloc happened to put it (so the same seed gives the same bytes in every run).
template <class T>
struct AlignedAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, size_t) { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const AlignedAllocator<U>&) const { return false; }
};
using FloatBuffer = std::vector<float, AlignedAllocator<float>>;

// Parses "10x300" (10 hidden layers of 300 neurons) or "64,32" (explicit widths). Throws core::InputError
// naming `where` on anything else, "" and "0" included (at least one hidden layer).
std::vector<int> ParseHidden(const std::string& text, const std::string& where);
// "" when `hidden` is within the limits of model/trainer.h (at most kMaxHiddenLayers layers of
// 1..kMaxHiddenWidth), else "expected at most 32 layers of 1..4096 neurons, got <text or hidden>".
std::string HiddenLimitsWhy(const std::vector<int>& hidden, const std::string& text = "");
// "10x300" when all widths are equal, else "64,32".
std::string FormatHidden(const std::vector<int>& hidden);

class Mlp {
 public:
  Mlp() = default;
  // Zero-initialised network with `inputs` inputs, the given hidden widths, and one output.
  Mlp(int inputs, std::vector<int> hidden);

  // He-normal weights (std = sqrt(2 / fan_in)) and zero biases, from a 64-bit seed. Deterministic.
  void InitHe(uint64_t seed);

  // Layer sizes including input and output: {inputs, hidden..., 1}.
  const std::vector<int>& sizes() const { return sizes_; }
  int inputs() const { return sizes_.empty() ? 0 : sizes_.front(); }
  std::vector<int> hidden() const;
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  // Offset of layer l's weights (row-major, sizes[l+1] x sizes[l]) in params(); its biases follow.
  size_t weight_offset(int l) const { return offsets_[l]; }
  size_t bias_offset(int l) const { return offsets_[l] + static_cast<size_t>(sizes_[l + 1]) * sizes_[l]; }

  FloatBuffer& params() { return params_; }
  const FloatBuffer& params() const { return params_; }
  // Multiply-adds per sample in a forward pass.
  double MacsPerSample() const;

  // P(LOS) for n standardized samples, x sample-major (x[i * inputs() + j]). Single-threaded. Inputs are
  // copied into aligned chunks, so results do not depend on x's address.
  void Predict(const float* x, int n, float* p_los) const;
  // Same, splitting samples over `threads` threads when n is large (more than one 1024-sample chunk). Results do not depend on
  // the thread count.
  void PredictParallel(const float* x, int n, float* p_los, int threads) const;

 private:
  std::vector<int> sizes_;
  std::vector<size_t> offsets_;
  FloatBuffer params_;
};

}  // namespace uwb::model

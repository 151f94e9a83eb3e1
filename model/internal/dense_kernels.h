#pragma once
// The MLP's hot loops on raw float buffers. Implemented in dense_kernels.cc, the only file of uwb_model
// built with -O3 (and -march=native with -DUWB_NATIVE=ON); it includes Eigen under a private namespace so that its AVX-512 Eigen
// code (and 64-byte alignment) never meets the rest of the program's Eigen instantiations (ODR).
// Internal to model/: not for other modules.
#include <memory>
#include <vector>

namespace uwb::model::kernels {

// Activations and gradients for one chunk of samples; reused across calls to avoid allocation.
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  struct Impl;
  Impl* impl() { return impl_.get(); }

 private:
  std::unique_ptr<Impl> impl_;
};

// Network layout: sizes = {inputs, hidden..., 1}; layer l has a row-major (sizes[l+1] x sizes[l]) weight
// matrix at params + offsets[l], followed by sizes[l+1] biases.

// Forward pass for n samples (x sample-major, inputs() floats per sample): logits z[i] of the output unit.
void ForwardLogits(const std::vector<int>& sizes, const std::vector<size_t>& offsets, const float* params,
                   const float* x, int n, float* logits, Workspace* ws);

// Forward and backward pass with binary cross-entropy on the output logit for n samples with labels y
// (1 LOS, 0 NLOS). Writes d(loss_scale * sum_i w_i bce_i)/d(params) into grads (size of params; overwritten,
// zero when n == 0) and returns sum_i w_i bce_i (unscaled), computed in a numerically stable form. The
// per-sample weights w_i come from `weights` (n floats), or are all 1 when it is null (the same arithmetic
// as before weights existed, so unweighted models keep their bytes).
double ForwardBackward(const std::vector<int>& sizes, const std::vector<size_t>& offsets, const float* params,
                       const float* x, const float* y, int n, float loss_scale, float* grads, Workspace* ws,
                       const float* weights = nullptr);

// One Adam step on params[begin, end): g = sum of the `num_grads` gradient buffers in order 0..k-1
// (a fixed order, so results depend only on the number of buffers), then the usual moment updates with
// bias correction for step t >= 1.
void AdamStep(float* params, const float* const* grads, int num_grads, float* m, float* v, size_t begin,
              size_t end, float lr, float beta1, float beta2, float eps, long t);

// Multiplies two n x n float matrices `reps` times on the calling thread and returns GFLOP/s
// (2 n^3 per product). For the benchmark's peak figure.
double MeasureGemmGflops(int n, int reps);

}  // namespace uwb::model::kernels

// Built with -O3, and -march=native when UWB_NATIVE is on (model/CMakeLists.txt). Eigen is renamed so its
// instantiations here, possibly compiled for AVX-512 with 64-byte alignment, are distinct symbols from the SSE2 ones elsewhere in the
// program; otherwise the linker could pick either copy of e.g. Eigen::internal::aligned_malloc.
#define Eigen uwb_model_native_eigen
// Threads are ours (trainer.cc splits batches; Mlp::PredictParallel splits samples). Eigen's own OpenMP
// GEMM would nest inside them, or fork a team for a 9-sample tick; both cost more than they save.
#define EIGEN_DONT_PARALLELIZE
#include <Eigen/Core>
namespace NEigen = uwb_model_native_eigen;

#include "model/internal/dense_kernels.h"

#include <chrono>
#include <cmath>

namespace uwb::model::kernels {

using Mat = NEigen::Matrix<float, NEigen::Dynamic, NEigen::Dynamic>;  // column-major
using RowMat = NEigen::Matrix<float, NEigen::Dynamic, NEigen::Dynamic, NEigen::RowMajor>;
using MapMat = NEigen::Map<Mat>;
using CMapMat = NEigen::Map<const Mat>;
using CMapRowMat = NEigen::Map<const RowMat>;
using MapRowMat = NEigen::Map<RowMat>;
using CMapVec = NEigen::Map<const NEigen::VectorXf>;
using MapVec = NEigen::Map<NEigen::VectorXf>;

struct Workspace::Impl {
  // a[l]: post-ReLU activations of hidden layer l (sizes[l+1] x n), column per sample.
  std::vector<Mat> a;
  Mat z_out;  // 1 x n logits
  Mat dz;     // gradient w.r.t. the current layer's pre-activation
  Mat dz_prev;
};

Workspace::Workspace() : impl_(std::make_unique<Impl>()) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

namespace {

// Runs the hidden layers and the output layer; activations stay in ws for the backward pass.
void Forward(const std::vector<int>& sizes, const std::vector<size_t>& offsets, const float* params,
             const float* x, int n, Workspace::Impl* ws) {
  const int layers = static_cast<int>(sizes.size()) - 1;
  ws->a.resize(layers - 1);
  CMapMat input(x, sizes[0], n);
  for (int l = 0; l < layers; ++l) {
    CMapRowMat w(params + offsets[l], sizes[l + 1], sizes[l]);
    CMapVec b(params + offsets[l] + static_cast<size_t>(sizes[l + 1]) * sizes[l], sizes[l + 1]);
    Mat& out = l + 1 < layers ? ws->a[l] : ws->z_out;
    out.resize(sizes[l + 1], n);
    if (l == 0) {
      out.noalias() = w * input;
    } else {
      out.noalias() = w * ws->a[l - 1];
    }
    out.colwise() += b;
    if (l + 1 < layers) out = out.cwiseMax(0.0f);
  }
}

}  // namespace

void ForwardLogits(const std::vector<int>& sizes, const std::vector<size_t>& offsets, const float* params,
                   const float* x, int n, float* logits, Workspace* ws_outer) {
  if (n == 0) return;
  // Inference keeps no activations for a backward pass: two ping-pong buffers instead of one per layer
  // (for 10 x 300 and 1024 samples, 2.4 MB instead of 12 MB of freshly touched memory).
  Workspace::Impl* ws = ws_outer->impl();
  const int layers = static_cast<int>(sizes.size()) - 1;
  if (ws->a.size() < 2) ws->a.resize(2);
  CMapMat input(x, sizes[0], n);
  for (int l = 0; l < layers; ++l) {
    CMapRowMat w(params + offsets[l], sizes[l + 1], sizes[l]);
    CMapVec b(params + offsets[l] + static_cast<size_t>(sizes[l + 1]) * sizes[l], sizes[l + 1]);
    Mat& out = l + 1 < layers ? ws->a[l % 2] : ws->z_out;
    out.resize(sizes[l + 1], n);
    if (l == 0) {
      out.noalias() = w * input;
    } else {
      out.noalias() = w * ws->a[(l - 1) % 2];
    }
    out.colwise() += b;
    if (l + 1 < layers) out = out.cwiseMax(0.0f);
  }
  MapMat(logits, 1, n) = ws->z_out;
}

double ForwardBackward(const std::vector<int>& sizes, const std::vector<size_t>& offsets, const float* params,
                       const float* x, const float* y, int n, float loss_scale, float* grads, Workspace* ws_outer,
                       const float* weights) {
  const int layers = static_cast<int>(sizes.size()) - 1;
  const size_t total = offsets[layers - 1] + static_cast<size_t>(sizes[layers]) * sizes[layers - 1] + sizes[layers];
  if (n == 0) {
    std::fill(grads, grads + total, 0.0f);
    return 0.0;
  }
  Workspace::Impl* ws = ws_outer->impl();
  Forward(sizes, offsets, params, x, n, ws);
  CMapMat input(x, sizes[0], n);

  // BCE with logits: loss = max(z, 0) - z y + log(1 + exp(-|z|)); dloss/dz = sigmoid(z) - y.
  double loss = 0.0;
  ws->dz.resize(1, n);
  for (int i = 0; i < n; ++i) {
    const float z = ws->z_out(0, i);
    const float bce = std::max(z, 0.0f) - z * y[i] + std::log1p(std::exp(-std::fabs(z)));
    const float p = 1.0f / (1.0f + std::exp(-z));
    if (weights == nullptr) {
      loss += bce;
      ws->dz(0, i) = (p - y[i]) * loss_scale;
    } else {
      loss += weights[i] * bce;
      ws->dz(0, i) = (p - y[i]) * (weights[i] * loss_scale);
    }
  }
  for (int l = layers - 1; l >= 0; --l) {
    MapRowMat dw(grads + offsets[l], sizes[l + 1], sizes[l]);
    MapVec db(grads + offsets[l] + static_cast<size_t>(sizes[l + 1]) * sizes[l], sizes[l + 1]);
    if (l == 0) {
      dw.noalias() = ws->dz * input.transpose();
    } else {
      dw.noalias() = ws->dz * ws->a[l - 1].transpose();
    }
    db = ws->dz.rowwise().sum();
    if (l > 0) {
      CMapRowMat w(params + offsets[l], sizes[l + 1], sizes[l]);
      ws->dz_prev.resize(sizes[l], n);
      ws->dz_prev.noalias() = w.transpose() * ws->dz;
      // ReLU derivative: a > 0 exactly where the pre-activation was > 0.
      ws->dz_prev = (ws->a[l - 1].array() > 0.0f).select(ws->dz_prev, 0.0f);
      ws->dz.swap(ws->dz_prev);
    }
  }
  return loss;
}

void AdamStep(float* params, const float* const* grads, int num_grads, float* m, float* v, size_t begin,
              size_t end, float lr, float beta1, float beta2, float eps, long t) {
  const float c1 = 1.0f / (1.0f - static_cast<float>(std::pow(static_cast<double>(beta1), static_cast<double>(t))));
  const float c2 = 1.0f / (1.0f - static_cast<float>(std::pow(static_cast<double>(beta2), static_cast<double>(t))));
  // Specialised for 1, 2 and 4 buffers (1 and 2 training threads) so the loop vectorizes; the sum order
  // is 0..k-1 in every branch.
  auto update = [&](size_t i, float g) {
    m[i] = beta1 * m[i] + (1.0f - beta1) * g;
    v[i] = beta2 * v[i] + (1.0f - beta2) * g * g;
    params[i] -= lr * (m[i] * c1) / (std::sqrt(v[i] * c2) + eps);
  };
  const float* g0 = grads[0];
  if (num_grads == 1) {
    for (size_t i = begin; i < end; ++i) update(i, g0[i]);
  } else if (num_grads == 2) {
    const float* g1 = grads[1];
    for (size_t i = begin; i < end; ++i) update(i, g0[i] + g1[i]);
  } else if (num_grads == 4) {
    const float *g1 = grads[1], *g2 = grads[2], *g3 = grads[3];
    for (size_t i = begin; i < end; ++i) update(i, ((g0[i] + g1[i]) + g2[i]) + g3[i]);
  } else {
    for (size_t i = begin; i < end; ++i) {
      float g = g0[i];
      for (int k = 1; k < num_grads; ++k) g += grads[k][i];
      update(i, g);
    }
  }
}

double MeasureGemmGflops(int n, int reps) {
  Mat a = Mat::Random(n, n), b = Mat::Random(n, n), c(n, n);
  c.noalias() = a * b;  // warm up caches and the packing buffers
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) {
    c.noalias() = a * b;
    a(0, 0) += c(0, 0) * 1e-30f;  // keep the products live
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return 2.0 * n * static_cast<double>(n) * n * reps / s / 1e9;
}

}  // namespace uwb::model::kernels

#include "model/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/error.h"
#include "model/internal/dense_kernels.h"
#include "model/trainer.h"

namespace uwb::model {
namespace {

std::vector<size_t> Offsets(const Mlp& mlp) {
  std::vector<size_t> o;
  for (int l = 0; l < mlp.num_layers(); ++l) o.push_back(mlp.weight_offset(l));
  return o;
}

TEST(Hidden, ParsesLayersByWidthAndLists) {
  EXPECT_EQ(ParseHidden("10x300", "--hidden"), std::vector<int>(10, 300));
  EXPECT_EQ(ParseHidden("64,32", "--hidden"), (std::vector<int>{64, 32}));
  EXPECT_EQ(FormatHidden(std::vector<int>(3, 100)), "3x100");
  EXPECT_EQ(FormatHidden({64, 32}), "64,32");
  for (const char* bad : {"10x", "x300", "ten", "10x-3", "3,,4", "10x300x2", "", "0", "64,", ",64", "0x300"}) {
    EXPECT_THROW(ParseHidden(bad, "--hidden"), core::InputError) << bad;
  }
}

TEST(Mlp, LayoutAndParameterCount) {
  Mlp mlp(4, {300, 300});
  EXPECT_EQ(mlp.sizes(), (std::vector<int>{4, 300, 300, 1}));
  EXPECT_EQ(mlp.params().size(), 4u * 300 + 300 + 300 * 300 + 300 + 300 + 1);
  EXPECT_EQ(mlp.bias_offset(0), 1200u);
  EXPECT_EQ(mlp.weight_offset(1), 1500u);
  EXPECT_DOUBLE_EQ(mlp.MacsPerSample(), 1200.0 + 90000.0 + 300.0);
}

TEST(Mlp, HeInitHasFanInScaleAndZeroBias) {
  Mlp mlp(50, {400});
  mlp.InitHe(3);
  double sq = 0.0;
  for (size_t i = 0; i < 50 * 400; ++i) sq += mlp.params()[i] * mlp.params()[i];
  EXPECT_NEAR(sq / (50 * 400), 2.0 / 50, 0.1 * 2.0 / 50);
  for (int i = 0; i < 400; ++i) EXPECT_EQ(mlp.params()[mlp.bias_offset(0) + i], 0.0f);
  Mlp same(50, {400});
  same.InitHe(3);
  EXPECT_EQ(same.params(), mlp.params());
}

TEST(Mlp, BackpropMatchesFiniteDifferences) {
  Mlp mlp(3, {5, 4});
  mlp.InitHe(11);
  std::mt19937_64 rng(5);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (float& p : mlp.params()) p += 0.1f * normal(rng);  // non-zero biases too
  const int n = 7;
  std::vector<float> x(n * 3), y(n);
  for (float& v : x) v = normal(rng);
  for (int i = 0; i < n; ++i) y[i] = static_cast<float>(i % 2);
  const std::vector<size_t> offsets = Offsets(mlp);
  kernels::Workspace ws;
  std::vector<float> grad(mlp.params().size()), scratch(mlp.params().size());
  kernels::ForwardBackward(mlp.sizes(), offsets, mlp.params().data(), x.data(), y.data(), n, 1.0f, grad.data(), &ws);
  auto loss = [&](const FloatBuffer& params) {
    return kernels::ForwardBackward(mlp.sizes(), offsets, params.data(), x.data(), y.data(), n, 1.0f,
                                    scratch.data(), &ws);
  };
  int checked = 0;
  for (size_t i = 0; i < mlp.params().size(); ++i) {
    FloatBuffer plus = mlp.params(), minus = mlp.params();
    const float h = 1e-2f;
    plus[i] += h;
    minus[i] -= h;
    const double numeric = (loss(plus) - loss(minus)) / (2.0 * h);
    EXPECT_NEAR(grad[i], numeric, 2e-3 + 2e-2 * std::fabs(numeric)) << "parameter " << i;
    checked += std::fabs(numeric) > 1e-3;
  }
  EXPECT_GT(checked, 20);  // the check exercised real gradients, not only zeros
}

TEST(Mlp, LossScaleScalesGradientsAndEmptyChunkGivesZero) {
  Mlp mlp(2, {3});
  mlp.InitHe(1);
  const std::vector<float> x = {0.5f, -1.0f, 2.0f, 0.1f}, y = {1, 0};
  kernels::Workspace ws;
  std::vector<float> g1(mlp.params().size()), g2(mlp.params().size(), 7.0f);
  kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(), 2, 1.0f, g1.data(), &ws);
  kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(), 2, 0.5f, g2.data(), &ws);
  for (size_t i = 0; i < g1.size(); ++i) EXPECT_FLOAT_EQ(g2[i], 0.5f * g1[i]);
  EXPECT_EQ(kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(), 0, 1.0f,
                                     g2.data(), &ws),
            0.0);
  for (float g : g2) EXPECT_EQ(g, 0.0f);
}

// Per-sample weights: weight w on a sample scales its loss and its gradient by w; all-ones weights give
// exactly the unweighted bytes (the path unbalanced training keeps).
TEST(Mlp, SampleWeightsScaleEachSamplesLossAndGradient) {
  Mlp mlp(2, {3});
  mlp.InitHe(4);
  const std::vector<float> x = {0.5f, -1.0f, 2.0f, 0.1f}, y = {1, 0};
  kernels::Workspace ws;
  const size_t p = mlp.params().size();
  std::vector<float> plain(p), ones(p), first(p), second(p), weighted(p);
  const double loss = kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(),
                                               2, 1.0f, plain.data(), &ws);
  const std::vector<float> w1 = {1.0f, 1.0f}, w = {3.0f, 0.25f};
  EXPECT_EQ(kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(), 2, 1.0f,
                                     ones.data(), &ws, w1.data()),
            loss);
  EXPECT_EQ(ones, plain);
  // Each sample alone, then the weighted pair: the gradient is 3 * g(first) + 0.25 * g(second).
  const double l1 = kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(), 1,
                                             1.0f, first.data(), &ws);
  const double l2 = kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data() + 2,
                                             y.data() + 1, 1, 1.0f, second.data(), &ws);
  const double lw = kernels::ForwardBackward(mlp.sizes(), Offsets(mlp), mlp.params().data(), x.data(), y.data(), 2,
                                             1.0f, weighted.data(), &ws, w.data());
  EXPECT_NEAR(lw, 3.0 * l1 + 0.25 * l2, 1e-5);
  for (size_t i = 0; i < p; ++i) EXPECT_NEAR(weighted[i], 3.0f * first[i] + 0.25f * second[i], 1e-5f) << i;
}

// Two Gaussian blobs either side of x0 + x1 = 0.
void Blobs(int n, uint64_t seed, FeatureMatrix* x, std::vector<float>* y) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 0.5f);
  x->rows = n;
  x->cols = 2;
  x->data.resize(2 * n);
  y->resize(n);
  for (int i = 0; i < n; ++i) {
    const float label = static_cast<float>(i % 2);
    (*y)[i] = label;
    x->data[2 * i] = (label > 0 ? 1.5f : -1.5f) + normal(rng);
    x->data[2 * i + 1] = (label > 0 ? 1.0f : -1.0f) + normal(rng);
  }
}

TEST(Trainer, TinyMlpLearnsASeparableProblem) {
  FeatureMatrix x;
  std::vector<float> y;
  Blobs(2000, 1, &x, &y);
  const RowSplit split = SplitRows(x.rows, 0.25, 9);
  TrainOptions options;
  options.hidden = {16, 16};
  options.epochs = 8;
  options.batch = 32;
  options.lr = 3e-3;
  TrainResult result;
  int epochs_seen = 0;
  const Mlp mlp = TrainMlp(x, y, split.train, split.val, options, [&](const EpochStats&) { ++epochs_seen; }, &result);
  EXPECT_EQ(epochs_seen, 8);
  ASSERT_EQ(result.history.size(), 8u);
  EXPECT_LT(result.history.back().train_loss, 0.5 * result.history.front().train_loss + 0.05);
  EXPECT_GT(result.val_accuracy, 0.97);
  std::vector<float> p(x.rows);
  mlp.Predict(x.data.data(), x.rows, p.data());
  int correct = 0;
  for (int i = 0; i < x.rows; ++i) correct += (p[i] >= 0.5f) == (y[i] > 0.5f);
  EXPECT_GT(correct, 0.97 * x.rows);
}

// ClassBalance::kClasses: on a 9:1 training set of overlapping classes an unweighted model learns the 9:1
// prior and calls most minority rows the majority class; weighted, it recalls the minority class far
// better on a balanced test set (its prior is 1/2). Describe records the choice, only when it is made.
TEST(Trainer, BalancedClassesLearnAnEvenPriorFromAnImbalancedSet) {
  std::mt19937_64 rng(5);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  auto make = [&](int n, int minority_every, FeatureMatrix* x, std::vector<float>* y) {
    x->rows = n;
    x->cols = 1;
    x->data.resize(n);
    y->resize(n);
    for (int i = 0; i < n; ++i) {
      const bool minority = i % minority_every == 0;  // label 0 (NLOS) is the minority
      (*y)[i] = minority ? 0.0f : 1.0f;
      x->data[i] = (minority ? -1.0f : 1.0f) + normal(rng);  // classes overlap: the prior matters
    }
  };
  FeatureMatrix x, test;
  std::vector<float> y, test_y;
  make(4000, 10, &x, &y);
  make(4000, 2, &test, &test_y);
  const RowSplit split = SplitRows(x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {8};
  options.epochs = 6;
  options.batch = 32;
  options.lr = 3e-3;
  auto minority_recall = [&](const Mlp& mlp) {
    std::vector<float> p(test.rows);
    mlp.Predict(test.data.data(), test.rows, p.data());
    int hit = 0, n = 0;
    for (int i = 0; i < test.rows; ++i) {
      if (test_y[i] > 0.5f) continue;
      ++n;
      hit += p[i] < 0.5f;
    }
    return static_cast<double>(hit) / n;
  };
  const double plain = minority_recall(TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr));
  EXPECT_EQ(options.Describe().find("balance"), std::string::npos) << options.Describe();
  options.balance = ClassBalance::kClasses;
  const double balanced = minority_recall(TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr));
  // Bayes: with a 9:1 prior the boundary sits at x = -1.10 (minority recall 0.46); with 1:1 at x = 0 (0.84).
  EXPECT_LT(plain, 0.65);
  EXPECT_GT(balanced, 0.75);
  EXPECT_NE(options.Describe().find(" balance=classes"), std::string::npos) << options.Describe();
}

TEST(Trainer, SameSeedAndThreadsGiveIdenticalBytesOtherSeedDiffers) {
  FeatureMatrix x;
  std::vector<float> y;
  Blobs(700, 2, &x, &y);
  const RowSplit split = SplitRows(x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {24, 24};
  options.epochs = 3;
  options.batch = 50;  // 560 / 50: a short last batch, split unevenly over threads
  options.threads = 2;
  const Mlp a = TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
  const Mlp b = TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
  ASSERT_EQ(a.params().size(), b.params().size());
  EXPECT_EQ(std::memcmp(a.params().data(), b.params().data(), 4 * a.params().size()), 0);
  options.seed = 2;
  const Mlp c = TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
  EXPECT_NE(std::memcmp(a.params().data(), c.params().data(), 4 * a.params().size()), 0);
  options.seed = 1;
  options.threads = 1;
  const Mlp d1 = TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
  const Mlp d2 = TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
  EXPECT_EQ(d1.params(), d2.params());
}

// The slices, not the threads that run them, decide the bytes: 3 slices run by 1, 2 or 5 workers give one
// model (experiment --jobs trains two models at once with one worker each), and 3 slices differ from 1.
TEST(Trainer, WorkerCountDoesNotChangeTheModel) {
  FeatureMatrix x;
  std::vector<float> y;
  Blobs(560, 3, &x, &y);
  const RowSplit split = SplitRows(x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {24, 24};
  options.epochs = 3;
  options.batch = 50;
  options.threads = 3;
  const Mlp base = TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
  for (int workers : {1, 2, 5}) {
    options.workers = workers;
    TrainResult r;
    const Mlp m = TrainMlp(x, y, split.train, split.val, options, nullptr, &r);
    EXPECT_EQ(m.params(), base.params()) << "workers=" << workers;
  }
  options.workers = 1;
  options.threads = 1;
  EXPECT_NE(TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr).params(), base.params());
  options.workers = -1;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("workers"), std::string::npos) << why;
}

TEST(Trainer, EarlyStoppingKeepsTheBestEpoch) {
  FeatureMatrix x;
  std::vector<float> y;
  Blobs(400, 3, &x, &y);
  const RowSplit split = SplitRows(x.rows, 0.3, 1);
  TrainOptions options;
  options.hidden = {32, 32};
  options.epochs = 60;
  options.batch = 16;
  options.lr = 1e-2;
  options.early_stop_patience = 3;
  TrainResult result;
  TrainMlp(x, y, split.train, split.val, options, nullptr, &result);
  ASSERT_FALSE(result.history.empty());
  double best = INFINITY;
  int best_epoch = 0;
  for (const auto& s : result.history) {
    if (s.val_loss < best) {
      best = s.val_loss;
      best_epoch = s.epoch;
    }
  }
  EXPECT_EQ(result.kept_epoch, best_epoch);
  EXPECT_LE(static_cast<int>(result.history.size()), best_epoch + 3);
}

TEST(Trainer, InvalidOptionsAndDivergenceAreInputErrors) {
  TrainOptions options;
  std::string why;
  options.batch = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("batch"), std::string::npos);
  options = TrainOptions();
  options.early_stop_patience = 2;
  options.val_fraction = 0.0;
  EXPECT_FALSE(options.IsValid(&why));
  FeatureMatrix x;
  std::vector<float> y;
  Blobs(100, 4, &x, &y);
  options = TrainOptions();
  options.hidden = {8};
  options.lr = 1e30;
  options.epochs = 3;
  const RowSplit split = SplitRows(x.rows, 0.2, 1);
  try {
    TrainMlp(x, y, split.train, split.val, options, nullptr, nullptr);
    ADD_FAILURE() << "a 1e30 learning rate did not diverge";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("try a lower learning rate (lr)"), std::string::npos) << e.what();
  }
}

TEST(Mlp, ParallelPredictionIsIdenticalToSerial) {
  Mlp mlp(3, {40, 40});
  mlp.InitHe(8);
  std::mt19937_64 rng(1);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const int n = 5000;
  std::vector<float> x(3 * n);
  for (float& v : x) v = normal(rng);
  std::vector<float> p1(n), p2(n);
  mlp.Predict(x.data(), n, p1.data());
  mlp.PredictParallel(x.data(), n, p2.data(), 2);
  EXPECT_EQ(p1, p2);
  for (float p : p1) ASSERT_TRUE(p >= 0.0f && p <= 1.0f);
}

}  // namespace
}  // namespace uwb::model

// Classifier benchmark: GEMM peak, training seconds/epoch, accuracy, inference throughput and the
// latency of one 9-anchor tick. Prints "key value" lines that bench/model/run.sh collects; also writes
// the standardized split it trained on so bench/model/torch_bench.py trains on the very same rows.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "model/classifier.h"
#include "model/internal/dense_kernels.h"
#include "model/metrics.h"
#include "model/trainer.h"

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Args {
  std::string data;
  std::string hidden = "10x300";
  int epochs = 3;
  int batch = 64;
  int threads = 2;
  double lr = 1e-3;
  std::string dump;  // where to write the standardized split for the PyTorch side
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--data") a.data = v;
    else if (k == "--hidden") a.hidden = v;
    else if (k == "--epochs") a.epochs = std::atoi(v.c_str());
    else if (k == "--batch") a.batch = std::atoi(v.c_str());
    else if (k == "--threads") a.threads = std::atoi(v.c_str());
    else if (k == "--lr") a.lr = std::atof(v.c_str());
    else if (k == "--dump") a.dump = v;
    else {
      std::fprintf(stderr, "model_bench: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  if (a.data.empty()) {
    std::fprintf(stderr, "usage: model_bench --data ewine_features.csv [--hidden 10x300 --epochs 3 --batch 64 "
                         "--threads 2 --lr 0.001 --dump split.csv]\n");
    std::exit(2);
  }
  return a;
}

// Aggregate GEMM throughput of `threads` threads each multiplying its own n x n matrices.
double GemmPeak(int threads, int n, int reps) {
  std::vector<double> gflops(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] { gflops[t] = uwb::model::kernels::MeasureGemmGflops(n, reps); });
  }
  for (auto& th : pool) th.join();
  double sum = 0.0;
  for (double g : gflops) sum += g;
  return sum;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace uwb;
  const Args args = Parse(argc, argv);
  try {
    // GEMM peak: best of 3, 1 and `threads` threads, 512^3 float products (the size range where Eigen's
    // kernel is at its best and the matrices stay in cache).
    double peak1 = 0.0, peak_n = 0.0;
    for (int r = 0; r < 3; ++r) {
      peak1 = std::max(peak1, GemmPeak(1, 512, 40));
      peak_n = std::max(peak_n, GemmPeak(args.threads, 512, 40));
    }
    std::printf("gemm_peak_gflops_1thread %.1f\n", peak1);
    std::printf("gemm_peak_gflops_%dthreads %.1f\n", args.threads, peak_n);

    const core::MeasurementLog log = core::ReadMeasurementCsv(args.data);
    model::FeatureSpec spec;
    spec.names = {"rx", "fp", "rssd"};
    const model::LabelledData data = model::BuildLabelledData({log}, spec);
    model::TrainOptions options;
    options.hidden = model::ParseHidden(args.hidden, "--hidden");
    options.epochs = args.epochs;
    options.batch = args.batch;
    options.threads = args.threads;
    options.lr = args.lr;
    const model::RowSplit split = model::SplitRows(data.x.rows, options.val_fraction, options.seed);

    if (!args.dump.empty()) {
      // Standardized exactly as TrainClassifier does (statistics of the training rows).
      const model::Standardizer s = model::Standardizer::Fit(data.x, split.train);
      model::FeatureMatrix xs = data.x;
      s.Apply(&xs);
      std::string csv = "split,y,rx,fp,rssd\n";
      auto put = [&](const std::vector<int>& rows, const char* tag) {
        for (int i : rows) {
          csv += tag;
          csv += ',';
          core::AppendInt(&csv, static_cast<long>(data.y[i]));
          for (int j = 0; j < xs.cols; ++j) {
            csv += ',';
            core::AppendFixed(&csv, xs.at(i, j), 7);
          }
          csv += '\n';
        }
      };
      put(split.train, "0");
      put(split.val, "1");
      core::WriteFileAtomically(args.dump, csv);
    }

    model::TrainResult result;
    const model::Classifier clf = model::TrainClassifier(
        data, split.train, split.val, spec, options,
        [](const model::EpochStats& s) {
          std::fprintf(stderr, "cpp epoch %d/%d loss %.4f val_acc %.4f %.0f samples/s %.2f s (cpu %.2f s)\n", s.epoch,
                       s.epochs, s.train_loss, s.val_accuracy, s.samples_per_s, s.seconds, s.cpu_seconds);
        },
        &result);
    std::vector<double> epoch_s, epoch_cpu;
    for (const auto& e : result.history) {
      epoch_s.push_back(e.seconds);
      epoch_cpu.push_back(e.cpu_seconds);
    }
    const double sec_epoch = Median(epoch_s);
    const double macs = clf.mlp().MacsPerSample();
    // Forward 2 MACs... per weight: forward 2 flops, weight gradient 2, input gradient 2.
    const double train_gflops = 6.0 * macs * split.train.size() / sec_epoch / 1e9;
    std::printf("rows_train %zu\nrows_val %zu\nparams %zu\n", split.train.size(), split.val.size(),
                clf.mlp().params().size());
    std::printf("cpp_sec_per_epoch %.3f\n", sec_epoch);
    std::printf("cpp_best_sec_per_epoch %.3f\n", *std::min_element(epoch_s.begin(), epoch_s.end()));
    // CPU seconds (all threads) per epoch: the figure that survives a shared, loaded machine.
    std::printf("cpp_cpu_sec_per_epoch %.3f\n", Median(epoch_cpu));
    std::printf("cpp_train_gflops_per_cpu_s %.1f\n", 6.0 * macs * split.train.size() / Median(epoch_cpu) / 1e9);
    std::printf("cpp_train_gflops %.1f\n", train_gflops);
    std::printf("cpp_val_accuracy %.4f\n", result.val_accuracy);

    // Inference throughput on the validation rows (standardized inside PredictFeatures).
    model::FeatureMatrix xv;
    xv.cols = data.x.cols;
    xv.rows = static_cast<int>(split.val.size());
    for (int i : split.val) {
      xv.data.insert(xv.data.end(), data.x.data.begin() + static_cast<size_t>(i) * xv.cols,
                     data.x.data.begin() + static_cast<size_t>(i + 1) * xv.cols);
    }
    clf.PredictFeatures(xv);
    const auto t0 = Clock::now();
    int reps = 0;
    while (Since(t0) < 2.0 || reps < 2) {
      clf.PredictFeatures(xv);
      ++reps;
    }
    const double infer_sps = reps * static_cast<double>(xv.rows) / Since(t0);
    std::printf("cpp_infer_samples_per_s %.0f\n", infer_sps);
    std::printf("cpp_infer_gflops %.1f\n", infer_sps * 2.0 * macs / 1e9);

    // One 9-anchor tick through the public API the localizer uses: a 10x300 model on rx,fp,rssd,std,
    // including feature computation and the std recompute from t_s/anchor_id.
    model::FeatureSpec tick_spec;
    tick_spec.names = {"rx", "fp", "rssd", "std"};
    model::Mlp tick_mlp(4, std::vector<int>(10, 300));
    tick_mlp.InitHe(1);
    model::Standardizer tick_norm;
    tick_norm.mean = {-85, -90, 5, 0.05f};
    tick_norm.stddev = {5, 8, 4, 0.05f};
    const model::Classifier tick_model(tick_spec, tick_norm, tick_mlp, {});
    core::MeasurementLog tick;
    tick.columns.t_s = tick.columns.anchor_id = tick.columns.range_m = true;
    tick.columns.rx_rssi_dbm = tick.columns.fp_rssi_dbm = true;
    for (int a = 0; a < 9; ++a) {
      core::Measurement m;
      m.t_s = 12.5;
      m.anchor_id = a;
      m.range_m = 2.0 + a;
      m.rx_rssi_dbm = -80.0 - a;
      m.fp_rssi_dbm = -84.0 - 1.5 * a;
      tick.measurements.push_back(m);
      tick.truth.emplace_back();
    }
    std::vector<double> lat;
    for (int r = 0; r < 3000; ++r) {
      const auto t1 = Clock::now();
      const std::vector<double> p = tick_model.PredictLos(tick);
      lat.push_back(Since(t1));
      if (p.size() != 9) return 3;
    }
    std::sort(lat.begin(), lat.end());
    std::printf("cpp_tick9_10x300_median_ms %.4f\n", 1e3 * lat[lat.size() / 2]);
    std::printf("cpp_tick9_10x300_p99_ms %.4f\n", 1e3 * lat[lat.size() * 99 / 100]);
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "model_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}

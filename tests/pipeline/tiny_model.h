#pragma once
// A tiny classifier for the pipeline tests: 6 s each of the office's train_los and train_nlos (seed 3),
// one hidden layer of 8, 2 epochs. Fast, and real enough for the weighted methods to run on.
#include <cstdint>
#include <string>

#include "pipeline/generate.h"
#include "pipeline/models.h"

namespace uwb::pipeline::testing_util {

// Writes dir/los.csv and dir/nlos.csv (with sidecars): `duration_s` each of the office's train_los and
// train_nlos.
inline void GenerateOfficeTrainingRuns(const std::string& dir, double duration_s, uint64_t seed) {
  GenerateOptions g;
  g.scene = "office";
  g.duration_s = duration_s;
  g.seed = seed;
  g.trajectory = "train_los";
  g.out = dir + "/los.csv";
  Generate(g);
  g.trajectory = "train_nlos";
  g.out = dir + "/nlos.csv";
  Generate(g);
}

// Writes dir/los.csv, dir/nlos.csv (with sidecars) and the model dir/m.uwbmodel; returns the model's path.
inline std::string MakeTinyOfficeModel(const std::string& dir) {
  GenerateOfficeTrainingRuns(dir, 6.0, 3);
  TrainJobOptions t;
  t.data = {dir + "/los.csv", dir + "/nlos.csv"};
  t.train.hidden = {8};
  t.train.epochs = 2;
  t.out = dir + "/m.uwbmodel";
  Train(t, nullptr);
  return t.out;
}

}  // namespace uwb::pipeline::testing_util

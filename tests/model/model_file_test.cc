// Model file round trip and the table of bad model files.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <functional>

#include "core/error.h"
#include "model/classifier.h"
#include "model/trainer.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb::model {
namespace {

Classifier SmallModel(const std::vector<std::string>& features = {"rx", "fp", "rssd", "std"},
                      const std::string& source = "separable.csv") {
  const core::MeasurementLog log = testing::SeparableLog(600, 1, source);
  FeatureSpec spec;
  spec.names = features;
  const LabelledData data = BuildLabelledData({log}, spec);
  const RowSplit split = SplitRows(data.x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {12, 8};
  options.epochs = 2;
  return TrainClassifier(data, split.train, split.val, spec, options, nullptr, nullptr);
}

// One epoch of an 8-unit MLP on `log` with `spec` as it is (its laws already fitted or set).
Classifier OneEpochModel(const core::MeasurementLog& log, const FeatureSpec& spec) {
  const LabelledData data = BuildLabelledData({log}, spec);
  const RowSplit split = SplitRows(data.x.rows, 0.2, 1);
  TrainOptions options;
  options.hidden = {8};
  options.epochs = 1;
  return TrainClassifier(data, split.train, split.val, spec, options, nullptr, nullptr);
}

using testing::Reseal;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(ModelFile, RoundTripGivesIdenticalBytesAndPredictions) {
  const Classifier model = SmallModel();
  const std::string dir = uwb::testing::MakeTempDir();
  const std::string path = dir + "/m.uwbmodel";
  model.Save(path);
  const Classifier loaded = Classifier::Load(path);
  EXPECT_EQ(loaded.Serialize(), model.Serialize());
  EXPECT_EQ(loaded.feature_names(), model.feature_names());
  EXPECT_EQ(loaded.standardizer().mean, model.standardizer().mean);
  EXPECT_EQ(loaded.mlp().params(), model.mlp().params());
  ASSERT_EQ(loaded.provenance().training_data.size(), 1u);
  const std::string prefix = "rows=600 columns=t_s,anchor_id,range_m,rx_rssi_dbm,fp_rssi_dbm,los sha256=";
  EXPECT_EQ(loaded.provenance().training_data[0].rfind(prefix, 0), 0u) << loaded.provenance().training_data[0];
  EXPECT_EQ(loaded.provenance().training_data[0].size(), prefix.size() + 64) << loaded.provenance().training_data[0];
  EXPECT_EQ(loaded.provenance().training_rows, 480);
  const core::MeasurementLog test = testing::SeparableLog(300, 99);
  EXPECT_EQ(loaded.PredictLos(test), model.PredictLos(test));
}

// The model records the central 99 % of each training feature; data like the training data lies inside
// it, data from another site (fp 25 dB weaker) does not, and the check names the feature.
TEST(ModelFile, RecordsTrainingRangesAndCountsRowsOutside) {
  const Classifier model = SmallModel({"rx", "fp", "rssd"});
  const ModelProvenance& p = model.provenance();
  ASSERT_EQ(p.feature_lo.size(), 3u);
  ASSERT_EQ(p.feature_hi.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_LT(p.feature_lo[k], p.feature_hi[k]);
  EXPECT_NEAR(p.feature_lo[0], -82.0 - 6.0 - 2.6 * 2.0, 2.5);  // rx: NLOS mean -88 dB, SD 2 dB, p0.5 at -2.6 SD
  const Classifier loaded = Classifier::Deserialize(model.Serialize(), "m.uwbmodel");
  EXPECT_EQ(loaded.provenance().feature_lo, p.feature_lo);
  EXPECT_EQ(loaded.provenance().feature_hi, p.feature_hi);
  EXPECT_NE(model.Serialize().find("\nfeature_p0.5: "), std::string::npos);

  RangeCheck same;
  model.PredictLos(testing::SeparableLog(2000, 7), &same);
  EXPECT_EQ(same.rows, 2000);
  EXPECT_LT(same.OutsideShare(), 0.05);
  core::MeasurementLog other = testing::SeparableLog(2000, 7);
  for (core::Measurement& m : other.measurements) {
    m.fp_rssi_dbm -= 25.0;  // rssd grows by 25 dB too
  }
  RangeCheck shifted;
  model.PredictLos(other, &shifted);
  EXPECT_GT(shifted.OutsideShare(), 0.95);
  EXPECT_EQ(shifted.outside_per_feature[0], same.outside_per_feature[0]);  // rx unchanged
  const std::string text = shifted.Describe(model.feature_names(), p);
  EXPECT_GT(shifted.outside_per_feature[1], 1900);  // fp, 25 dB below the training data's
  EXPECT_NE(text.find(", fp 99."), std::string::npos) << text;
  EXPECT_NE(text.find("rssd 100.0 % (trained on "), std::string::npos) << text;
}

TEST(ModelFile, RangeCompensatedModelCarriesItsLosLawsAndPaperModelsDoNot) {
  const core::MeasurementLog log = testing::SeparableLog(600, 1);
  FeatureSpec spec;
  spec.names = {"fp_rel", "rx_rel", "std_dt"};
  FitPowerLaws({log}, &spec);
  const Classifier model = OneEpochModel(log, spec);
  const std::string bytes = model.Serialize();
  EXPECT_NE(bytes.find("\nfp_law: "), std::string::npos);
  EXPECT_NE(bytes.find("\nrx_law: "), std::string::npos);
  const Classifier back = Classifier::Deserialize(bytes, "m.uwbmodel");
  EXPECT_EQ(back.features().fp_law.ref_dbm, spec.fp_law.ref_dbm);
  EXPECT_EQ(back.features().rx_law.slope, spec.rx_law.slope);
  EXPECT_EQ(back.Serialize(), bytes);
  const core::MeasurementLog test = testing::SeparableLog(200, 5);
  EXPECT_EQ(back.PredictLos(test), model.PredictLos(test));
  // Without its law the file is refused, naming the field.
  try {
    Classifier::Deserialize(Reseal(Replace(bytes, "\nfp_law: ", "\nfp_lax: ")), "m.uwbmodel");
    ADD_FAILURE() << "a model without fp_law loaded";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fp_law"), std::string::npos) << e.what();
  }
  EXPECT_EQ(SmallModel().Serialize().find("_law:"), std::string::npos) << "paper-feature models keep their bytes";
}

// A law bent to a ceiling is written as four numbers and read back exactly; a line (two numbers, what
// model files written before the ceiling hold) still loads; a knee that is not positive is refused.
TEST(ModelFile, BentLosLawRoundTripsAndALineStillLoads) {
  const core::MeasurementLog log = testing::SeparableLog(600, 1);
  FeatureSpec spec;
  spec.names = {"fp_rel", "rssd"};
  FitPowerLaws({log}, &spec);
  spec.fp_law.ceiling_dbm = -81.25;
  spec.fp_law.knee_db = 2.5;
  const Classifier model = OneEpochModel(log, spec);
  const std::string bytes = model.Serialize();
  // The field's line up to the ceiling: "\nfp_law: <ref>,<slope>".
  const size_t at = bytes.find(",-81.25,2.5\n");
  ASSERT_NE(at, std::string::npos) << bytes.substr(0, 400);
  const std::string line = bytes.substr(bytes.rfind("\nfp_law: ", at), at - bytes.rfind("\nfp_law: ", at));
  const Classifier back = Classifier::Deserialize(bytes, "m.uwbmodel");
  EXPECT_EQ(back.features().fp_law.ceiling_dbm, -81.25);
  EXPECT_EQ(back.features().fp_law.knee_db, 2.5);
  EXPECT_EQ(back.Serialize(), bytes);
  const Classifier as_line = Classifier::Deserialize(Reseal(Replace(bytes, line + ",-81.25,2.5\n", line + "\n")),
                                                     "m.uwbmodel");
  EXPECT_FALSE(as_line.features().fp_law.Saturates());
  EXPECT_EQ(as_line.features().fp_law.slope, spec.fp_law.slope);
  try {
    Classifier::Deserialize(Reseal(Replace(bytes, ",-81.25,2.5\n", ",-81.25,0\n")), "m.uwbmodel");
    ADD_FAILURE() << "a law with a zero knee loaded";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fp_law: expected ref_dbm,slope or ref_dbm,slope,ceiling_dbm,knee_db"),
              std::string::npos)
        << e.what();
  }
}

// Models written before the SHA-256 header (issue 13, item 15) name their data by FNV-1a 64; they still
// load, and keep the text as it was.
TEST(ModelFile, OlderFnvTrainingDataHeaderStillLoads) {
  const std::string bytes = SmallModel().Serialize();
  const size_t at = bytes.find(" sha256=");
  ASSERT_NE(at, std::string::npos);
  const std::string old_text = " fnv1a64=0123456789abcdef";
  const std::string old = Reseal(bytes.substr(0, at) + old_text + bytes.substr(at + 8 + 64));
  const Classifier loaded = Classifier::Deserialize(old, "old.uwbmodel");
  ASSERT_EQ(loaded.provenance().training_data.size(), 1u);
  EXPECT_NE(loaded.provenance().training_data[0].find(old_text), std::string::npos);
  EXPECT_EQ(loaded.Serialize(), old);
}

TEST(ModelFile, HeaderIsSelfDescribing) {
  const std::string bytes = SmallModel({"rssd", "rx"}).Serialize();
  for (const char* field : {"uwbsim-nlos-model\nversion: 1\n", "architecture: mlp\n", "layers: 2,12,8,1\n",
                            "features: rssd,rx\n", "norm_mean: ", "norm_std: ", "training_data: rows=600 columns=",
                            "weights: 149\n", "end_header\n"}) {
    EXPECT_NE(bytes.find(field), std::string::npos) << field;
  }
  EXPECT_EQ(bytes.compare(bytes.size() - 15, 6, "crc32 "), 0);
}

// The model file names its training data by content: the same rows under another name give the same
// bytes, and one changed value gives other bytes.
TEST(ModelFile, TrainingDataIsRecordedByContentNotByName) {
  const std::string bytes = SmallModel().Serialize();
  EXPECT_EQ(SmallModel({"rx", "fp", "rssd", "std"}, "/elsewhere/../other name.csv").Serialize(), bytes);
  EXPECT_EQ(bytes.find("separable.csv"), std::string::npos);
  core::MeasurementLog changed = testing::SeparableLog(600, 1);
  changed.measurements[599].range_m += 0.001;
  FeatureSpec spec;
  spec.names = {"rx", "fp", "rssd", "std"};
  const LabelledData data = BuildLabelledData({changed}, spec);
  ASSERT_EQ(data.fingerprints.size(), 1u);
  const LabelledData same = BuildLabelledData({testing::SeparableLog(600, 1)}, spec);
  EXPECT_NE(data.fingerprints[0], same.fingerprints[0]);
  EXPECT_EQ(data.fingerprints[0].substr(0, 30), same.fingerprints[0].substr(0, 30));
}

struct BadFile {
  const char* name;
  std::function<std::string(const std::string&)> mutate;
  const char* error;  // substring the InputError must contain
};

TEST(ModelFile, BadFilesAreRejectedWithClearMessages) {
  const std::string good = SmallModel().Serialize();
  const size_t header_end = good.find("end_header\n") + 11;
  // The file with its first normalization std replaced by `value`.
  const auto first_norm_std = [](const std::string& s, const std::string& value) {
    const size_t a = s.find("norm_std: ") + 10;
    std::string t = s;
    t.replace(a, s.find(',', a) - a, value);
    return Reseal(t);
  };
  const std::vector<BadFile> table = {
      {"empty", [](const std::string&) { return std::string(); }, "expected a uwbsim model file"},
      {"not a model", [](const std::string&) { return std::string("t_s,range_m\n1,2\n"); }, "expected a uwbsim model file"},
      {"truncated header", [&](const std::string& s) { return s.substr(0, header_end / 2); }, "no 'end_header'"},
      {"truncated weights", [&](const std::string& s) { return s.substr(0, header_end + 40); }, "truncated: expected"},
      {"trailing bytes", [](const std::string& s) { return s + "x"; }, "trailing data"},
      {"flipped weight byte",
       [&](const std::string& s) {
         std::string t = s;
         t[header_end + 5] ^= 0x10;
         return t;
       },
       "checksum mismatch"},
      {"corrupted checksum", [](const std::string& s) { return s.substr(0, s.size() - 3) + "zz\n"; }, "corrupted"},
      {"edited header, old checksum", [](const std::string& s) { return Replace(s, "training_rows: 480", "training_rows: 481"); },
       "checksum mismatch"},
      {"training ranges of the wrong length",
       [](const std::string& s) {
         const size_t at = s.find("feature_p0.5: ");
         return Reseal(s.substr(0, at) + "feature_p0.5: 1,2\n" + s.substr(s.find('\n', at) + 1));
       },
       "field 'feature_p0.5': expected one value per feature (4)"},
      {"training ranges upside down",
       [](const std::string& s) {
         const size_t at = s.find("feature_p99.5: ");
         return Reseal(s.substr(0, at) + "feature_p99.5: -1000,-1000,-1000,-1000\n" + s.substr(s.find('\n', at) + 1));
       },
       "expected p99.5 >= p0.5"},
      {"wrong version", [](const std::string& s) { return Replace(s, "version: 1\n", "version: 2\n"); },
       "unsupported model file version 2, expected 1"},
      {"features do not match the input width",
       [](const std::string& s) { return Reseal(Replace(s, "features: rx,fp,rssd,std", "features: rx,fp")); },
       "does not match the 2 features"},
      {"unknown feature",
       [](const std::string& s) { return Reseal(Replace(s, "features: rx,fp,rssd,std", "features: rx,fp,rssd,snr")); },
       "unknown feature 'snr'"},
      {"layer sizes disagree with the weight count",
       [](const std::string& s) { return Reseal(Replace(s, "layers: 4,12,8,1", "layers: 4,12,9,1")); }, "need"},
      {"zero normalization std", [&](const std::string& s) { return first_norm_std(s, "0"); }, "std[0]"},
      // Header values refused before anything is allocated or used (export copied some of them on).
      {"recompute_std not a flag", [](const std::string& s) { return Reseal(Replace(s, "recompute_std: 0", "recompute_std: 7")); },
       "field 'recompute_std': expected 0 or 1, got '7'"},
      {"a law that is not finite, on a paper-feature model",
       [](const std::string& s) { return Reseal(Replace(s, "norm_mean: ", "fp_law: nan,nan\nnorm_mean: ")); },
       "field 'fp_law': fp_law: expected ref_dbm,slope"},
      {"denormal normalization std", [&](const std::string& s) { return first_norm_std(s, "1e-45"); },
       "std[0] must be finite and >= 1e-12"},
      {"layer sizes whose weight count overflows",
       [](const std::string& s) { return Reseal(Replace(s, "layers: 4,12,8,1", "layers: 4,2147483647,2147483647,1")); },
       "field 'layers': expected at most 32 hidden layers of 1..4096 neurons"},
      {"layer sizes that would allocate gigabytes",
       [](const std::string& s) { return Reseal(Replace(s, "layers: 4,12,8,1", "layers: 4,4096,4096,4096,1")); },
       "need 33587201 weights, the file has"},
      {"missing field", [](const std::string& s) { return Reseal(Replace(s, "std_window_s: ", "std_window: ")); },
       "missing header field 'std_window_s'"},
      {"absurd weight",
       [&](const std::string& s) {
         std::string t = s;
         const float huge = 3e38f;
         std::memcpy(t.data() + header_end + 4 * 7, &huge, 4);
         return Reseal(t);
       },
       "bad.uwbmodel: weight 7 is 3e+38: expected |w| <= 1e4 (trained networks stay far below)"},
  };
  for (const BadFile& row : table) {
    const std::string bytes = row.mutate(good);
    try {
      Classifier::Deserialize(bytes, "bad.uwbmodel");
      ADD_FAILURE() << row.name << ": accepted";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(row.error), std::string::npos) << row.name << ": " << what;
      EXPECT_EQ(what.rfind("bad.uwbmodel", 0), 0u) << row.name << ": " << what;
    }
  }
}

// Weights within the file's bound can still overflow on extreme inputs: the output is checked too.
TEST(ModelFile, OverflowingNetworkIsRefusedNamingTheModelAndTheFirstRow) {
  const Classifier small = SmallModel();
  Mlp mlp = small.mlp();
  for (size_t i = 0; i < mlp.params().size(); ++i) mlp.params()[i] = i % 2 ? 3e38f : -3e38f;
  const Classifier huge(small.features(), small.standardizer(), mlp, small.provenance());
  const core::MeasurementLog log = testing::SeparableLog(30, 5);
  const std::string prefix = "model: P(LOS) of data row ";
  const std::string suffix = " is not finite (the network overflows there), expected a probability in [0, 1]";
  std::string what;
  try {
    huge.PredictLos(log);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    what = e.what();
  }
  ASSERT_EQ(what.rfind(prefix, 0), 0u) << what;
  ASSERT_GT(what.size(), prefix.size() + suffix.size()) << what;
  EXPECT_EQ(what.substr(what.size() - suffix.size()), suffix) << what;
  const int row = std::stoi(what.substr(prefix.size()));
  ASSERT_GE(row, 1);
  // The row named is the first: the rows before it (features are causal) predict without an error.
  core::MeasurementLog before = log;
  before.measurements.resize(row - 1);
  before.truth.resize(row - 1);
  if (row > 1) {
    const std::vector<double> p = huge.PredictLos(before);
    EXPECT_EQ(p.size(), static_cast<size_t>(row - 1));
  }
}

TEST(ModelFile, MissingFileNamesThePath) {
  try {
    Classifier::Load("/nonexistent/dir/m.uwbmodel");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/m.uwbmodel: cannot open model file"), std::string::npos);
  }
}

TEST(ModelFile, ModelNeedingFpRejectsDataWithoutFpBeforeAnyWork) {
  const Classifier model = SmallModel({"rx", "fp"});
  core::MeasurementLog log = testing::SeparableLog(30, 5, "no_fp.csv");
  log.columns.fp_rssi_dbm = false;
  for (auto& m : log.measurements) m.fp_rssi_dbm = core::kNaN;
  for (const auto& call : std::vector<std::function<void()>>{[&] { model.CheckCompatible(log); },
                                                             [&] { model.PredictLos(log); }}) {
    try {
      call();
      ADD_FAILURE() << "accepted a log without fp";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("no_fp.csv: feature 'fp' needs column 'fp_rssi_dbm'"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace uwb::model

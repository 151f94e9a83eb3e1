// `uwbsim features / train / classify / export` end to end (skipped when the uwbsim binary is not built).
#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <sys/stat.h>

#include <algorithm>

#include "core/csv.h"
#include "core/measurement_csv.h"
#include "examples/onnx_node/nlos_features.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb::model {
namespace {

// UwbsimCliTest plus a labelled training log train.csv in dir_.
class ModelCli : public uwb::testing::UwbsimCliTest {
 protected:
  void SetUp() override {
    UwbsimCliTest::SetUp();
    if (IsSkipped()) return;
    // A labelled log in uwbsim's own schema, with true ranges.
    core::MeasurementLog log = testing::SeparableLog(900, 7);
    core::MeasurementCsvWriter writer(dir_ + "/train.csv");
    for (size_t i = 0; i < log.measurements.size(); ++i) {
      core::GroundTruth g = log.truth[i];
      g.true_range_m = log.measurements[i].range_m - (g.los ? 0.02 : 0.5);
      writer.Write(log.measurements[i], g);
    }
    writer.Commit();
  }
};

TEST_F(ModelCli, TrainTwiceGivesTheSameBytesAndClassifyAddsPLos) {
  std::string out;
  const std::string train = "train --data " + dir_ + "/train.csv --features rx,fp,rssd,std --hidden 2x16 --epochs 3 --out ";
  ASSERT_EQ(Run(train + dir_ + "/a.uwbmodel", &out), 0) << out;
  EXPECT_NE(out.find("epoch  3/3  loss"), std::string::npos) << out;
  EXPECT_NE(out.find("samples/s"), std::string::npos) << out;
  ASSERT_EQ(Run(train + dir_ + "/b.uwbmodel", &out), 0) << out;
  EXPECT_EQ(uwb::testing::ReadFile(dir_ + "/a.uwbmodel"), uwb::testing::ReadFile(dir_ + "/b.uwbmodel"));
  ASSERT_EQ(Run("classify --model " + dir_ + "/a.uwbmodel --data " + dir_ + "/train.csv --out " + dir_ + "/p.csv", &out), 0)
      << out;
  EXPECT_NE(out.find("accuracy"), std::string::npos) << out;
  EXPECT_NE(out.find("ROC AUC"), std::string::npos) << out;
  const std::string p = uwb::testing::ReadFile(dir_ + "/p.csv");
  EXPECT_EQ(p.rfind(std::string(core::kMeasurementCsvHeader) + ",p_los\n", 0), 0u);
  EXPECT_EQ(std::count(p.begin(), p.end(), '\n'), 901);
}

// --balance classes is recorded in the model's train_options and changes the model; --balance none is the
// default's bytes.
TEST_F(ModelCli, BalanceClassesIsRecordedAndNoneIsTheDefault) {
  std::string out;
  const std::string train = "train --data " + dir_ + "/train.csv --features rx,fp,rssd --hidden 1x8 --epochs 2 --out ";
  ASSERT_EQ(Run(train + dir_ + "/plain.uwbmodel", &out), 0) << out;
  ASSERT_EQ(Run(train + dir_ + "/none.uwbmodel --balance none", &out), 0) << out;
  ASSERT_EQ(Run(train + dir_ + "/classes.uwbmodel --balance classes", &out), 0) << out;
  const std::string plain = uwb::testing::ReadFile(dir_ + "/plain.uwbmodel");
  const std::string classes = uwb::testing::ReadFile(dir_ + "/classes.uwbmodel");
  EXPECT_EQ(uwb::testing::ReadFile(dir_ + "/none.uwbmodel"), plain);
  EXPECT_EQ(plain.find("balance="), std::string::npos);
  EXPECT_NE(classes.find(" threads=2 balance=classes\n"), std::string::npos) << classes.substr(0, 600);
  EXPECT_NE(classes, plain);
}

TEST_F(ModelCli, FeaturesPrintsSpearmanTableAndWritesCsv) {
  std::string out;
  ASSERT_EQ(Run("features --data " + dir_ + "/train.csv --out " + dir_ + "/s.csv", &out), 0) << out;
  EXPECT_NE(out.find("rssd"), std::string::npos) << out;
  const std::string csv = uwb::testing::ReadFile(dir_ + "/s.csv");
  EXPECT_EQ(csv.rfind("feature,spearman_rho,n\nrx,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nstd,"), std::string::npos) << csv;
}

TEST_F(ModelCli, BadInputExitsTwoWithOneLineNamingTheProblem) {
  uwb::testing::WriteFile(dir_ + "/ewine_like.csv", "nlos,range_m,rx_rssi_dbm,fp_rssi_dbm\n0,2,-80,-85\n1,3,-90,-99\n");
  struct Row {
    std::string args, error;
  };
  const std::vector<Row> rows = {
      {"train --data " + dir_ + "/ewine_like.csv --features rx,std --out " + dir_ + "/x.uwbmodel",
       "feature 'std' needs column 'range_std_m'"},
      {"train --data " + dir_ + "/train.csv --features rx,snr --out " + dir_ + "/x.uwbmodel", "unknown feature 'snr'"},
      {"train --data " + dir_ + "/train.csv --hidden 10x --out " + dir_ + "/x.uwbmodel", "--hidden"},
      {"train --data " + dir_ + "/train.csv --balance even --out " + dir_ + "/x.uwbmodel",
       "--balance: expected none or classes, got 'even'"},
      {"features --data " + dir_ + "/ewine_like.csv", "needs column 'true_range_m'"},
      {"classify --model " + dir_ + "/missing.uwbmodel --data " + dir_ + "/train.csv --out " + dir_ + "/p.csv",
       "cannot open model file"},
  };
  for (const Row& r : rows) {
    std::string out;
    EXPECT_EQ(Run(r.args, &out), 2) << r.args << "\n" << out;
    EXPECT_NE(out.find(r.error), std::string::npos) << r.args << "\n" << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
  struct stat st {};
  EXPECT_NE(::stat((dir_ + "/x.uwbmodel").c_str(), &st), 0);  // no half-written model left behind
}

// classify --with-features: the model's input beside p_los, in the model's order, exact float32 text.
TEST_F(ModelCli, ClassifyWithFeaturesWritesTheModelInputAfterPLos) {
  std::string out;
  ASSERT_EQ(Run("train --data " + dir_ + "/train.csv --features rx,fp_rel,rssd --hidden 1x8 --epochs 1 --out " + dir_ +
                    "/m.uwbmodel",
                &out),
            0)
      << out;
  // train names the LOS law it fitted (a line, or bent to a ceiling when the rows show one).
  EXPECT_NE(out.find("LOS laws (fitted on the training LOS rows): fp "), std::string::npos) << out;
  EXPECT_NE(out.find("*10log10(d) dBm"), std::string::npos) << out;
  const std::string classify = "classify --model " + dir_ + "/m.uwbmodel --data " + dir_ + "/train.csv --out ";
  ASSERT_EQ(Run(classify + dir_ + "/plain.csv", &out), 0) << out;
  ASSERT_EQ(Run(classify + dir_ + "/with.csv --with-features", &out), 0) << out;
  core::CsvReader with(dir_ + "/with.csv");
  const std::vector<std::string>& h = with.header();
  ASSERT_GE(h.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(h.end() - 4, h.end()),
            (std::vector<std::string>{"p_los", "feature_rx", "feature_fp_rel", "feature_rssd"}));
  core::CsvReader plain(dir_ + "/plain.csv");
  int rows = 0;
  while (with.Next()) {
    ASSERT_TRUE(plain.Next());
    const double rx = with.Number(with.ColumnIndex("rx_rssi_dbm"));
    const double fp = with.Number(with.ColumnIndex("fp_rssi_dbm"));
    EXPECT_EQ(with.Number(with.ColumnIndex("p_los")), plain.Number(plain.ColumnIndex("p_los")));
    // The shortest text of a float32 reads back as that float32.
    auto feature = [&](const char* name) { return static_cast<float>(with.Number(with.ColumnIndex(name))); };
    EXPECT_EQ(feature("feature_rx"), static_cast<float>(rx));
    EXPECT_EQ(feature("feature_rssd"), static_cast<float>(rx - fp));
    // fp_rel = fp - law(range): a derived value, not any input column.
    EXPECT_NE(feature("feature_fp_rel"), static_cast<float>(fp));
    ++rows;
  }
  EXPECT_EQ(rows, 900);
}

// export --format onnx: a graph ONNX's own messages parse, named by the model's features; twice the same bytes.
TEST_F(ModelCli, ExportWritesOnnxAndTheSameModelGivesTheSameBytes) {
  std::string out;
  ASSERT_EQ(Run("train --data " + dir_ + "/train.csv --features rx,fp_rel,rssd,std --hidden 2x8 --epochs 1 --out " +
                    dir_ + "/m.uwbmodel",
                &out),
            0)
      << out;
  const std::string export_to = "export --model " + dir_ + "/m.uwbmodel --format onnx --out ";
  ASSERT_EQ(Run(export_to + dir_ + "/a.onnx", &out), 0) << out;
  EXPECT_NE(out.find("wrote " + dir_ + "/a.onnx (2x8 MLP on rx,fp_rel,rssd,std, "), std::string::npos) << out;
  ASSERT_EQ(Run("export --model " + dir_ + "/m.uwbmodel --out " + dir_ + "/b.onnx", &out), 0) << out;  // onnx: the default
  const std::string bytes = uwb::testing::ReadFile(dir_ + "/a.onnx");
  EXPECT_EQ(uwb::testing::ReadFile(dir_ + "/b.onnx"), bytes);
  onnx::ModelProto model;
  ASSERT_TRUE(model.ParseFromString(bytes));
  EXPECT_EQ(model.graph().node_size(), 2 + 2 * 3);
  std::string names, version;
  for (const auto& entry : model.metadata_props()) {
    if (entry.key() == "feature_names") names = entry.value();
    if (entry.key() == "uwbsim_version") version = entry.value();
  }
  EXPECT_EQ(names, "rx,fp_rel,rssd,std");
  EXPECT_FALSE(version.empty());
  std::vector<std::string> files = uwb::testing::ListDir(dir_);
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"a.onnx", "b.onnx", "m.uwbmodel", "train.csv"}));  // no temporaries
}

// The ROS 2 node of README.md computes its features with examples/onnx_node/nlos_features.h from the ONNX
// metadata alone: for a model whose laws are lines and one whose laws are bent under a ceiling (the form the
// recommended models store), its rows are classify --with-features's, bit for bit, from the float32 fields
// the LinkTrack driver publishes. The README shows that header as it is.
TEST_F(ModelCli, OnnxNodeFeaturesHeaderGivesClassifyWithFeaturesRowsForBothLawForms) {
  std::string out;
  ASSERT_EQ(Run("generate --scene office --duration 8 --seed 1 --quiet --out " + dir_ + "/run.csv", &out), 0) << out;
  ASSERT_EQ(Run("train --data " + dir_ + "/run.csv --features rx,fp_rel,rssd,rx_rel,range --hidden 1x8 --epochs 1 "
                "--out " + dir_ + "/fitted.uwbmodel", &out), 0) << out;
  const std::string fitted = uwb::testing::ReadFile(dir_ + "/fitted.uwbmodel");
  // The header's law lines replaced by chosen ones (the ceilings inside the run's powers, so the bend shows).
  auto with_laws = [&](const std::string& fp_law, const std::string& rx_law) {
    std::string bytes = fitted;
    for (const auto& [key, law] : {std::pair<std::string, std::string>{"\nfp_law: ", fp_law}, {"\nrx_law: ", rx_law}}) {
      const size_t at = bytes.find(key);
      EXPECT_NE(at, std::string::npos) << key;
      if (at == std::string::npos) return bytes;
      bytes.replace(at + key.size(), bytes.find('\n', at + 1) - at - key.size(), law);
    }
    return testing::Reseal(bytes);
  };
  struct Case {
    const char* name;
    std::string fp_law, rx_law;
  };
  for (const Case& c : {Case{"line", "-70.5,1.25", "-66,1.5"}, Case{"bent", "-70.5,1.25,-84,3.25", "-66,1.5,-81,2"}}) {
    SCOPED_TRACE(c.name);
    const std::string model = dir_ + "/" + c.name + ".uwbmodel";
    uwb::testing::WriteFile(model, with_laws(c.fp_law, c.rx_law));
    ASSERT_EQ(Run("classify --model " + model + " --data " + dir_ + "/run.csv --with-features --out " + dir_ + "/" +
                      c.name + ".csv", &out), 0) << out;
    ASSERT_EQ(Run("export --model " + model + " --out " + dir_ + "/" + c.name + ".onnx", &out), 0) << out;
    onnx::ModelProto onnx_model;
    ASSERT_TRUE(onnx_model.ParseFromString(uwb::testing::ReadFile(dir_ + "/" + c.name + ".onnx")));
    auto metadata = [&](const std::string& key) {
      for (const auto& entry : onnx_model.metadata_props()) {
        if (entry.key() == key) return entry.value();
      }
      return std::string();
    };
    EXPECT_EQ(metadata("uwbsim_model.fp_law"), c.fp_law);
    const uwb_nlos::Features node(metadata("feature_names"), metadata);
    ASSERT_EQ(node.size(), 5u);
    // The line alone, as the README's node computed fp_rel and rx_rel before: wrong for the bent laws.
    const uwb_nlos::Features line_only(metadata("feature_names"), [&](const std::string& key) {
      const std::vector<std::string> parts = uwb_nlos::SplitCommas(metadata(key));
      return parts.size() < 2 ? std::string() : parts[0] + "," + parts[1];
    });
    core::CsvReader rows(dir_ + "/" + c.name + ".csv");
    const char* columns[] = {"feature_rx", "feature_fp_rel", "feature_rssd", "feature_rx_rel", "feature_range"};
    int n = 0, differ_from_line = 0;
    while (rows.Next()) {
      // What the driver publishes: float32 fields.
      const uwb_nlos::Node node_fields = uwb_nlos::Node::FromDriver(
          static_cast<float>(rows.Number(rows.ColumnIndex("range_m"))),
          static_cast<float>(rows.Number(rows.ColumnIndex("fp_rssi_dbm"))),
          static_cast<float>(rows.Number(rows.ColumnIndex("rx_rssi_dbm"))));
      std::vector<float> x, line_x;
      node.Row(node_fields, &x);
      line_only.Row(node_fields, &line_x);
      ASSERT_EQ(x.size(), 5u);
      for (int j = 0; j < 5; ++j) {
        ASSERT_EQ(x[j], static_cast<float>(rows.Number(rows.ColumnIndex(columns[j])))) << "row " << n << " " << columns[j];
      }
      differ_from_line += std::fabs(x[1] - line_x[1]) > 0.5f || std::fabs(x[3] - line_x[3]) > 0.5f;
      ++n;
    }
    EXPECT_GT(n, 1000);
    if (std::string(c.name) == "line") EXPECT_EQ(differ_from_line, 0);
    else EXPECT_GT(differ_from_line, n / 10) << "the ceilings must matter on this run for the test to mean anything";
  }
  // Bad metadata is one clear error, naming the key.
  try {
    uwb_nlos::Features("rx,fp_rel", [](const std::string&) { return std::string("-70.5,1.25,-84"); });
    ADD_FAILURE() << "a three-number law was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "uwbsim_model.fp_law: expected ref,slope or ref,slope,ceiling,knee (knee > 0), "
                                     "got '-70.5,1.25,-84'");
  }
  // README.md shows the header whole, so what it shows is what this test compiled.
  const std::string header = uwb::testing::ReadFile(uwb::testing::RepoPath("examples/onnx_node/nlos_features.h"));
  EXPECT_NE(uwb::testing::ReadFile(uwb::testing::RepoPath("README.md")).find("```cpp\n" + header + "```\n"),
            std::string::npos) << "README.md must show examples/onnx_node/nlos_features.h verbatim";
}

TEST_F(ModelCli, ExportOfBadInputExitsTwoWithOneLineAndWritesNothing) {
  std::string out;
  ASSERT_EQ(Run("train --data " + dir_ + "/train.csv --features rx,fp,rssd --hidden 1x4 --epochs 1 --out " + dir_ +
                    "/m.uwbmodel",
                &out),
            0)
      << out;
  const std::string model = uwb::testing::ReadFile(dir_ + "/m.uwbmodel");
  uwb::testing::WriteFile(dir_ + "/truncated.uwbmodel", model.substr(0, model.size() - 20));  // in the payload
  uwb::testing::WriteFile(dir_ + "/header_only.uwbmodel", model.substr(0, model.size() / 2));
  std::string flipped = model;
  flipped[flipped.size() - 40] ^= 0x01;  // a payload byte: the CRC trailer no longer matches
  uwb::testing::WriteFile(dir_ + "/bad_crc.uwbmodel", flipped);
  const std::string onnx = dir_ + "/x.onnx";
  struct Row {
    std::string args, error;
  };
  const std::vector<Row> rows = {
      {"export --model " + dir_ + "/truncated.uwbmodel --format onnx --out " + onnx, "truncated: expected "},
      {"export --model " + dir_ + "/header_only.uwbmodel --format onnx --out " + onnx,
       "truncated: the header has no 'end_header' line"},
      {"export --model " + dir_ + "/bad_crc.uwbmodel --format onnx --out " + onnx, "corrupted: checksum mismatch"},
      {"export --model " + dir_ + "/m.uwbmodel --format tflite --out " + onnx, "--format: expected onnx, got 'tflite'"},
      {"export --format onnx --out " + onnx, "--model is required"},
      {"export --model " + dir_ + "/missing.uwbmodel --out " + onnx, "cannot open model file"},
      {"export --model " + dir_ + "/m.uwbmodel --out " + dir_ + "/no/such/dir/x.onnx", "--out: cannot write"},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(Run(r.args, &out), 2) << r.args << "\n" << out;
    EXPECT_NE(out.find(r.error), std::string::npos) << r.args << "\n" << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    std::vector<std::string> files = uwb::testing::ListDir(dir_);
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files, (std::vector<std::string>{"bad_crc.uwbmodel", "header_only.uwbmodel", "m.uwbmodel", "train.csv",
                                                  "truncated.uwbmodel"}))
        << r.args;  // no x.onnx, no temporary
  }
}

}  // namespace
}  // namespace uwb::model

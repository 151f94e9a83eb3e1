#include "pipeline/localize.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/error.h"
#include "core/estimate_csv.h"
#include "io/run_metadata.h"
#include "pipeline/generate.h"
#include "pipeline/models.h"
#include "tests/pipeline/tiny_model.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

class LocalizeJob : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    testing_util::MakeTinyOfficeModel(*dir_);
    GenerateOptions g;
    g.scene = "office";
    g.duration_s = 6.0;
    g.seed = 3;
    g.trajectory = "test";
    g.out = *dir_ + "/test.csv";
    Generate(g);
  }
  static void TearDownTestSuite() { delete dir_; }

  LocalizeJobOptions Job(const std::string& data, const std::string& out) const {
    LocalizeJobOptions o;
    o.data = data;
    o.out = *dir_ + "/" + out;
    return o;
  }

  static std::string* dir_;
};
std::string* LocalizeJob::dir_ = nullptr;

TEST_F(LocalizeJob, TakesTheTagHeightFromTheRunMetadata) {
  const LocalizeReport r = LocalizeAndEvaluate(Job(*dir_ + "/test.csv", "r.csv"));
  EXPECT_EQ(r.tag_z_source, TagZSource::kRunMetadata);
  EXPECT_DOUBLE_EQ(r.tag_z_m, io::ReadRunMetadata(*dir_ + "/test.csv.meta.json").tag_z_m);
  EXPECT_TRUE(r.evaluated);
  for (const core::EpochEstimate& e : core::ReadEstimatesCsv(*dir_ + "/r.csv")) {
    if (e.status == core::SolveStatus::kOk) {
      EXPECT_DOUBLE_EQ(e.p_WT.z(), r.tag_z_m);
    }
  }
}

TEST_F(LocalizeJob, RefusesTwoDimensionsWithoutAKnownTagHeight) {
  // The same data without its sidecar, as a real log: the estimator may not fall back to truth.
  const std::string bare = *dir_ + "/bare.csv";
  testing::WriteFile(bare, testing::ReadFile(*dir_ + "/test.csv"));
  try {
    LocalizeAndEvaluate(Job(bare, "r_bare.csv"));
    FAIL() << "2-D ran without a tag height";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("tag_z_m: 2-D localization needs the known tag height", 0), 0u) << e.what();
  }
  EXPECT_FALSE(testing::FileExists(*dir_ + "/r_bare.csv"));
  LocalizeJobOptions with_z = Job(bare, "r_bare.csv");
  with_z.localize.tag_z_m = 0.8;
  EXPECT_EQ(LocalizeAndEvaluate(with_z).tag_z_source, TagZSource::kOption);
}

TEST_F(LocalizeJob, UsesClassifysPLosColumnAndTheModelWinsOverIt) {
  ClassifyOptions c;
  c.model = *dir_ + "/m.uwbmodel";
  c.data = *dir_ + "/test.csv";
  c.out = *dir_ + "/test_p.csv";
  Classify(c);
  testing::WriteFile(*dir_ + "/test_p.csv.meta.json", testing::ReadFile(*dir_ + "/test.csv.meta.json"));

  LocalizeJobOptions from_column = Job(*dir_ + "/test_p.csv", "r_col.csv");
  from_column.methods = {core::Method::kNwls, core::Method::kWls};
  const LocalizeReport col = LocalizeAndEvaluate(from_column);
  EXPECT_TRUE(col.p_los_from_column);

  LocalizeJobOptions from_model = Job(*dir_ + "/test.csv", "r_model.csv");
  from_model.model = *dir_ + "/m.uwbmodel";
  from_model.methods = from_column.methods;
  LocalizeAndEvaluate(from_model);
  // classify writes P(LOS) at 6 decimals; the same model's weights give the same fixes to well under 1 mm.
  const auto a = core::ReadEstimatesCsv(*dir_ + "/r_col.csv");
  const auto b = core::ReadEstimatesCsv(*dir_ + "/r_model.csv");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].status, b[i].status) << i;
    if (a[i].status == core::SolveStatus::kOk) {
      EXPECT_LT((a[i].p_WT - b[i].p_WT).norm(), 1e-3) << i;
    }
  }

  // Both: the model wins and one warning says the column was ignored.
  LocalizeJobOptions both = Job(*dir_ + "/test_p.csv", "r_both.csv");
  both.model = *dir_ + "/m.uwbmodel";
  both.methods = from_column.methods;
  std::vector<std::string> warnings;
  Messages messages;
  messages.warning = [&](const std::string& w) { warnings.push_back(w); };
  EXPECT_FALSE(LocalizeAndEvaluate(both, messages).p_los_from_column);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("p_los column is ignored"), std::string::npos) << warnings[0];
  EXPECT_EQ(testing::ReadFile(*dir_ + "/r_both.csv"), testing::ReadFile(*dir_ + "/r_model.csv"));
}

TEST_F(LocalizeJob, WeightedMethodWithoutAnyPLosIsRefusedNamingTheMethod) {
  LocalizeJobOptions o = Job(*dir_ + "/test.csv", "r_wls.csv");
  o.methods = {core::Method::kWls};
  try {
    LocalizeAndEvaluate(o);
    FAIL() << "wls ran without P(LOS)";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("methods: wls: needs P(LOS)", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace uwb::pipeline

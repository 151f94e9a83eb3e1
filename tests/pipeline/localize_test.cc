#include "pipeline/localize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/estimate_csv.h"
#include "core/measurement_csv.h"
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

// A corridor run where most packets are lost, so that some ticks hear no anchor at all.
std::string LossyRun(const std::string& dir) {
  GenerateOptions g;
  g.scene = "corridor";
  g.layout = "5";
  g.trajectory = "test";
  g.duration_s = 4.0;
  g.seed = 5;
  g.sets = {{"packet_loss_probability", "0.7"}};
  g.out = dir + "/lossy.csv";
  Generate(g);
  return g.out;
}

// The distinct t_s of a measurement CSV: the ticks that left at least one row.
size_t TicksWithRows(const std::string& path) {
  std::set<double> t;
  for (const core::Measurement& m : core::ReadMeasurementCsv(path).measurements) t.insert(m.t_s);
  return t.size();
}

TEST_F(LocalizeJob, EveryTickIsAnEpochIncludingTicksWhereNoAnchorWasHeard) {
  const std::string data = LossyRun(*dir_);
  const long ticks = *io::ReadRunMetadata(data + ".meta.json").tick_count;
  ASSERT_EQ(ticks, 200);
  ASSERT_LT(TicksWithRows(data), static_cast<size_t>(ticks)) << "the run should have silent ticks";
  LocalizeJobOptions o = Job(data, "r_lossy.csv");
  o.methods = {core::Method::kNwls, core::Method::kOracle};
  o.summary_json = *dir_ + "/s_lossy.json";
  std::vector<std::string> notes;
  Messages messages;
  messages.note = [&](const std::string& n) { notes.push_back(n); };
  const LocalizeReport r = LocalizeAndEvaluate(o, messages);
  EXPECT_EQ(r.epochs, ticks);
  ASSERT_TRUE(r.ticks.has_value());
  EXPECT_EQ(r.ticks->count, ticks);
  for (const std::string& n : notes) EXPECT_EQ(n.find("no tick schedule"), std::string::npos) << n;
  const std::vector<core::EpochEstimate> rows = core::ReadEstimatesCsv(*dir_ + "/r_lossy.csv");
  ASSERT_EQ(rows.size(), 2u * static_cast<size_t>(ticks));
  long silent = 0;
  for (const core::EpochEstimate& e : rows) {
    if (e.n_anchors == 0) {
      EXPECT_EQ(e.status, core::SolveStatus::kTooFewAnchors);
      ++silent;
    }
  }
  EXPECT_EQ(silent, 2 * (ticks - static_cast<long>(TicksWithRows(data))));  // every method, every silent tick
  ASSERT_EQ(r.summaries.size(), 2u);
  for (const localization::MethodSummary& s : r.summaries) {
    EXPECT_EQ(s.n_epochs, ticks);
    EXPECT_LT(s.availability, 1.0);
    EXPECT_GT(s.availability, 0.0);
    EXPECT_DOUBLE_EQ(s.availability, static_cast<double>(s.status_counts[0]) / static_cast<double>(ticks));
  }
  const nlohmann::json j = nlohmann::json::parse(testing::ReadFile(*dir_ + "/s_lossy.json"));
  EXPECT_EQ(j["epochs"], ticks);
  EXPECT_EQ(j["tick_schedule"]["count"], ticks);
  EXPECT_DOUBLE_EQ(j["methods"][0]["availability"].get<double>(), r.summaries[0].availability);

  // evaluate recomputes the same availability from the results CSV alone.
  EvaluateJobOptions e;
  e.results = *dir_ + "/r_lossy.csv";
  const EvaluateReport again = EvaluateResults(e);
  ASSERT_EQ(again.summaries.size(), 2u);
  EXPECT_DOUBLE_EQ(again.summaries[0].availability, r.summaries[0].availability);
  EXPECT_DOUBLE_EQ(again.summaries[1].availability, r.summaries[1].availability);
}

TEST_F(LocalizeJob, WithoutATickScheduleTheEpochsPresentCountAndANoteSaysSo) {
  const std::string data = LossyRun(*dir_);
  // The same rows as a real log: no sidecar.
  const std::string bare = *dir_ + "/lossy_bare.csv";
  testing::WriteFile(bare, testing::ReadFile(data));
  LocalizeJobOptions o = Job(bare, "r_lossy_bare.csv");
  o.methods = {core::Method::kNwls};
  o.localize.tag_z_m = io::ReadRunMetadata(data + ".meta.json").tag_z_m;
  std::vector<std::string> notes;
  Messages messages;
  messages.note = [&](const std::string& n) { notes.push_back(n); };
  const LocalizeReport r = LocalizeAndEvaluate(o, messages);
  EXPECT_FALSE(r.ticks.has_value());
  EXPECT_EQ(r.epochs, static_cast<int>(TicksWithRows(data)));
  const std::string expected = "localize: no tick schedule in " + bare + ": availability counts the " +
                               std::to_string(r.epochs) + " epochs present, not ticks with no anchor heard";
  EXPECT_EQ(std::count(notes.begin(), notes.end(), expected), 1) << (notes.empty() ? "no note" : notes[0]);

  // An old sidecar (without tick_count and t0_s) is still read, for the tag height, and has no schedule.
  std::string meta = testing::ReadFile(data + ".meta.json");
  for (const std::string key : {"\"t0_s\"", "\"tick_count\""}) {
    const size_t at = meta.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    meta.erase(at, meta.find('\n', at) + 1 - at);
  }
  testing::WriteFile(bare + ".meta.json", meta);
  LocalizeJobOptions old = Job(bare, "r_lossy_old.csv");
  old.methods = {core::Method::kNwls};
  const LocalizeReport r_old = LocalizeAndEvaluate(old);
  EXPECT_EQ(r_old.tag_z_source, TagZSource::kRunMetadata);
  EXPECT_FALSE(r_old.ticks.has_value());
  EXPECT_EQ(r_old.epochs, r.epochs);

  // A window regroups the rows, so the schedule of a current sidecar is not used either, and the note says why.
  notes.clear();
  LocalizeJobOptions windowed = Job(data, "r_lossy_window.csv");
  windowed.methods = {core::Method::kNwls};
  windowed.localize.epoch_window_s = 0.005;
  EXPECT_FALSE(LocalizeAndEvaluate(windowed, messages).ticks.has_value());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("the tick schedule in " + data + ".meta.json is not used"), std::string::npos) << notes[0];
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

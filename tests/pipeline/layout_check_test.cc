#include "pipeline/layout_check.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "pipeline/merge.h"
#include "sim/scene.h"
#include "tests/pipeline/tiny_model.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

using Json = nlohmann::json;

// A tiny model trained once (6 s of office LOS and NLOS, 8 neurons, 2 epochs), and short runs (20 s of the
// office test trajectory): enough for the statistics to be real, small enough for a unit test.
class LayoutCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    testing_util::MakeTinyOfficeModel(*dir_);
  }
  static void TearDownTestSuite() { delete dir_; }

  static LayoutCheckOptions Options(const std::string& out) {
    LayoutCheckOptions o;
    o.scene = "office";
    o.layout = "default";
    o.model = *dir_ + "/m.uwbmodel";
    o.seeds = 2;
    o.duration_s = 20.0;
    o.out = *dir_ + "/" + out;
    return o;
  }

  static Json Summary(const LayoutCheckReport& r) { return Json::parse(testing::ReadFile(r.summary_json)); }

  static std::string* dir_;
};
std::string* LayoutCheck::dir_ = nullptr;

TEST_F(LayoutCheck, GenerousLimitsPassAndImpossibleOnesFail) {
  LayoutCheckOptions o = Options("generous");
  o.limits.max_mean_m = 100.0;
  o.limits.max_p95_m = 100.0;
  o.limits.min_coverage = 0.0;
  o.limits.min_availability = 0.0;
  const LayoutCheckReport pass = RunLayoutCheck(o);
  EXPECT_TRUE(pass.pass) << pass.table;
  ASSERT_EQ(pass.limits.size(), 4u);
  EXPECT_EQ(pass.limits[0].name, "coverage");
  EXPECT_EQ(pass.limits[1].name, "wls.mean_m");
  for (const LayoutLimitResult& l : pass.limits) EXPECT_TRUE(l.pass) << l.name;
  const Json j = Summary(pass);
  EXPECT_EQ(j["format"], "uwbsim-layout-check");
  EXPECT_EQ(j["pass"], true);
  EXPECT_EQ(j["ticks"], 2000);  // 2 seeds x 20 s x 50 Hz
  EXPECT_GT(j["methods"][0]["errors"].get<int>(), 1000);
  EXPECT_GT(j["methods"][0]["mean_m"].get<double>(), 0.0);
  EXPECT_EQ(j["per_seed"].size(), 2u);

  o = Options("impossible");
  o.limits.max_mean_m = 1e-6;
  o.limits.min_coverage = 1.0;
  o.limits.min_availability = 1.0;
  const LayoutCheckReport fail = RunLayoutCheck(o);
  EXPECT_FALSE(fail.pass);
  ASSERT_EQ(fail.limits.size(), 3u);
  EXPECT_EQ(fail.limits[1].name, "wls.mean_m");
  EXPECT_FALSE(fail.limits[1].pass);
  EXPECT_LT(fail.limits[1].margin, 0.0);
  EXPECT_NEAR(fail.limits[1].margin, 1e-6 - fail.limits[1].value, 1e-12);
  EXPECT_NE(fail.table.find("FAIL"), std::string::npos) << fail.table;
  EXPECT_EQ(Summary(fail)["pass"], false);
}

// Zone limits count the ticks the robot spends in the zone: the office test lap passes through a zone drawn
// round its west room, never through one drawn in the north-east corner (no tick: no value, so it fails).
TEST_F(LayoutCheck, ZoneLimitsCheckTheTicksSpentInTheZone) {
  std::string scene = testing::ReadFile(sim::DataDir() + "/scenes/office.yaml");
  scene += "\nzones:\n  - {name: west_room, rect: [[0.2, 0.2], [3.9, 7.8]]}\n"
           "  - {name: ne_corner, rect: [[11.0, 7.0], [11.8, 7.8]]}\n";
  testing::WriteFile(*dir_ + "/office_zones.yaml", scene);
  LayoutCheckOptions o = Options("zones");
  o.scene = *dir_ + "/office_zones.yaml";
  o.seeds = 1;
  o.zone_limits = {ParseZoneLimits("west_room:min_availability=0.5,max_p95_m=50", "--zone-limit"),
                   ParseZoneLimits("ne_corner:min_availability=0.1", "--zone-limit")};
  const LayoutCheckReport r = RunLayoutCheck(o);
  ASSERT_EQ(r.limits.size(), 3u);
  EXPECT_EQ(r.limits[0].name, "zone.west_room.wls.p95_m");
  EXPECT_TRUE(r.limits[0].pass) << r.table;
  EXPECT_EQ(r.limits[1].name, "zone.west_room.wls.availability");
  EXPECT_TRUE(r.limits[1].pass) << r.table;
  EXPECT_EQ(r.limits[2].name, "zone.ne_corner.wls.availability");
  EXPECT_FALSE(r.limits[2].pass);
  EXPECT_FALSE(r.pass);
  const Json j = Summary(r);
  // The lap (11 waypoints, 0.5 m/s) spends a good share of its 20 s west of x = 3.9 m.
  const long west_ticks = j["zones"][0]["ticks"].get<long>();
  EXPECT_GT(west_ticks, 200);
  EXPECT_LT(west_ticks, 1000);
  EXPECT_EQ(j["zones"][1]["ticks"], 0);
  EXPECT_LE(j["zones"][0]["methods"][0]["ok"].get<long>(), west_ticks);

  // An unknown zone names the scene's zones; a malformed limit names the flag.
  o.zone_limits = {ParseZoneLimits("aisle:min_availability=0.5", "--zone-limit")};
  try {
    RunLayoutCheck(o);
    ADD_FAILURE() << "accepted an unknown zone";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("west_room"), std::string::npos) << e.what();
  }
  for (const char* bad : {"west_room", "west_room:min_availability", "west_room:max_p99_m=1", ":max_p95_m=1"}) {
    EXPECT_THROW(ParseZoneLimits(bad, "--zone-limit"), core::InputError) << bad;
  }
  // The same limit twice in one zone would silently keep the last.
  try {
    ParseZoneLimits("west_room:max_p95_m=1,max_p95_m=2", "--zone-limit");
    ADD_FAILURE() << "accepted a limit given twice";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--zone-limit: zone west_room: 'max_p95_m' is given twice, expected each limit once");
  }
  o.zone_limits = {ParseZoneLimits("west_room:min_availability=1.5", "--zone-limit")};
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("min_availability: expected a number in [0, 1]"), std::string::npos) << why;
}

TEST_F(LayoutCheck, TheSameSeedsGiveTheSameSummaryBytes) {
  LayoutCheckOptions o = Options("same_a");
  o.limits.max_mean_m = 1.0;
  const std::string a = testing::ReadFile(RunLayoutCheck(o).summary_json);
  o.out = *dir_ + "/same_b";
  EXPECT_EQ(testing::ReadFile(RunLayoutCheck(o).summary_json), a);
  o.out = *dir_ + "/same_c";
  o.first_seed = 5;
  EXPECT_NE(testing::ReadFile(RunLayoutCheck(o).summary_json), a);
}

TEST_F(LayoutCheck, ShardsMergeToTheUnshardedSummaryBytes) {
  LayoutCheckOptions o = Options("whole");
  o.seeds = 3;
  o.limits.max_mean_m = 2.0;
  o.limits.min_coverage = 0.9;
  const LayoutCheckReport whole = RunLayoutCheck(o);
  MergeOptions m;
  for (int k = 1; k <= 2; ++k) {
    o.out = *dir_ + "/part" + std::to_string(k);
    o.shard = ParseShard(std::to_string(k) + "/2");
    const LayoutCheckReport part = RunLayoutCheck(o);
    EXPECT_FALSE(part.partial.empty());
    EXPECT_TRUE(part.summary_json.empty());
    m.inputs.push_back(o.out);
  }
  m.out = *dir_ + "/merged";
  const std::string line = Merge(m);
  EXPECT_NE(line.find("every limit holds"), std::string::npos) << line;
  EXPECT_EQ(testing::ReadFile(*dir_ + "/merged/summary.json"), testing::ReadFile(whole.summary_json));
  EXPECT_TRUE(testing::FileExists(*dir_ + "/merged/junit.xml"));
  EXPECT_TRUE(testing::FileExists(*dir_ + "/merged/results/seed-3.csv"));
}

TEST_F(LayoutCheck, ResumeKeepsTheSeedsThatAreDone) {
  LayoutCheckOptions o = Options("resume");
  const std::string first = testing::ReadFile(RunLayoutCheck(o).summary_json);
  o.resume = true;
  const LayoutCheckReport again = RunLayoutCheck(o);
  EXPECT_EQ(again.jobs_kept, 2);
  EXPECT_EQ(again.jobs_run, 0);
  EXPECT_EQ(testing::ReadFile(again.summary_json), first);
}

TEST_F(LayoutCheck, BaselineRegressionIsTheIncreaseInPercent) {
  LayoutCheckOptions o = Options("base");
  o.json = *dir_ + "/baseline.json";
  const LayoutCheckReport base = RunLayoutCheck(o);
  EXPECT_EQ(testing::ReadFile(o.json), testing::ReadFile(base.summary_json));
  // Against itself: 0 % regression, which a 0 % limit allows.
  o = Options("vs_self");
  o.baseline = *dir_ + "/baseline.json";
  o.limits.max_regression_pct = 0.0;
  const LayoutCheckReport self = RunLayoutCheck(o);
  EXPECT_TRUE(self.pass) << self.table;
  ASSERT_EQ(self.limits.size(), 2u);
  EXPECT_EQ(self.limits[0].name, "wls.mean_regression_pct");
  EXPECT_DOUBLE_EQ(self.limits[0].value, 0.0);
  // Against a baseline whose mean and p95 were half as large: +100 %.
  Json halved = Json::parse(testing::ReadFile(*dir_ + "/baseline.json"));
  halved["methods"][0]["mean_m"] = halved["methods"][0]["mean_m"].get<double>() / 2;
  halved["methods"][0]["p95_m"] = halved["methods"][0]["p95_m"].get<double>() / 2;
  testing::WriteFile(*dir_ + "/halved.json", halved.dump());
  o = Options("vs_halved");
  o.baseline = *dir_ + "/halved.json";
  o.limits.max_regression_pct = 10.0;
  const LayoutCheckReport worse = RunLayoutCheck(o);
  EXPECT_FALSE(worse.pass);
  EXPECT_NEAR(worse.limits[0].value, 100.0, 1e-9);
  EXPECT_NEAR(worse.limits[0].margin, -90.0, 1e-9);
  EXPECT_NEAR(worse.limits[1].value, 100.0, 1e-9);
  const Json j = Summary(worse);
  EXPECT_NEAR(j["methods"][0]["regression"]["mean_pct"].get<double>(), 100.0, 1e-9);
}

TEST_F(LayoutCheck, RefusesABaselineThatIsNotALayoutCheck) {
  struct Row {
    const char* text;
    const char* expected;
  };
  const Row rows[] = {
      {"not json", "baseline: expected the JSON of an earlier layout-check"},
      {R"({"format": "uwbsim-experiment-summary", "methods": []})", "format uwbsim-layout-check"},
      {R"({"format": "uwbsim-layout-check", "methods": [{"method": "nwls", "mean_m": 1, "p95_m": 2}]})",
       "baseline: has no method wls"},
      {R"({"format": "uwbsim-layout-check", "methods": [{"method": "wls", "mean_m": "x", "p95_m": 2}]})",
       "methods.wls.mean_m: expected a number or null"},
  };
  for (const Row& row : rows) {
    testing::WriteFile(*dir_ + "/bad_baseline.json", row.text);
    LayoutCheckOptions o = Options("bad_baseline");
    o.baseline = *dir_ + "/bad_baseline.json";
    try {
      RunLayoutCheck(o);
      ADD_FAILURE() << "accepted " << row.text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(row.expected), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(*dir_ + "/bad_baseline.json", 0), 0u) << e.what();
    }
  }
}

TEST_F(LayoutCheck, APlannedLayoutFileRunsAsAnExtraLayout) {
  LayoutCheckOptions o = Options("planned");
  o.layout.clear();
  o.anchors_file = testing::RepoPath("scenes/layouts/office_ceiling_6.yaml");
  o.seeds = 1;
  o.limits.min_coverage = 0.5;
  const LayoutCheckReport r = RunLayoutCheck(o);
  const Json j = Summary(r);
  EXPECT_EQ(j["layout"], "ceiling_6");
  EXPECT_EQ(j["anchors"].size(), 6u);
  EXPECT_TRUE(r.pass) << r.table;
  // The run used the planned anchors: 6 anchor ids in the data.
  const std::string csv = testing::ReadFile(o.out + "/runs/seed-1.csv");
  EXPECT_NE(csv.find(",5,"), std::string::npos);
}

TEST(LayoutCheckOptions, IsValidNamesTheField) {
  struct Row {
    void (*edit)(LayoutCheckOptions*);
    const char* expected;
  };
  const Row rows[] = {
      {[](LayoutCheckOptions* o) { o->seeds = 0; }, "seeds: expected at least 1 seed, got 0"},
      {[](LayoutCheckOptions* o) { o->layout.clear(); }, "anchors: expected one layout"},
      {[](LayoutCheckOptions* o) { o->anchors_file = "f.yaml"; }, "not both"},
      {[](LayoutCheckOptions* o) { o->model.clear(); }, "model: expected a classifier model file"},
      {[](LayoutCheckOptions* o) { o->limits.min_coverage = 1.5; }, "min_coverage: expected a number in [0, 1]"},
      {[](LayoutCheckOptions* o) { o->limits.max_mean_m = -1; }, "max_mean_m: expected a number >= 0"},
      {[](LayoutCheckOptions* o) { o->limits.max_p95_m = HUGE_VAL; }, "max_p95_m: expected a number"},
      {[](LayoutCheckOptions* o) { o->limits.max_regression_pct = 5; }, "max_regression_pct: needs a baseline"},
      {[](LayoutCheckOptions* o) { o->methods.clear(); }, "methods: expected at least one method"},
      {[](LayoutCheckOptions* o) { o->duration_s = -1; }, "duration_s: expected a number >= 0"},
  };
  for (const Row& row : rows) {
    LayoutCheckOptions o;
    o.scene = "office";
    o.layout = "default";
    o.model = "m.uwbmodel";
    std::string why;
    EXPECT_TRUE(o.IsValid(&why)) << why;
    row.edit(&o);
    EXPECT_FALSE(o.IsValid(&why)) << row.expected;
    EXPECT_NE(why.find(row.expected), std::string::npos) << why;
  }
}

TEST(LayoutJunit, EscapesAttributesAndCountsFailures) {
  LayoutLimitResult ok;
  ok.name = "coverage";
  ok.comparison = ">=";
  ok.value = 0.99;
  ok.threshold = 0.98;
  ok.margin = 0.01;
  ok.unit = "share";
  ok.pass = true;
  LayoutLimitResult bad = ok;
  bad.name = "wls.mean_m";
  bad.comparison = "<=";
  bad.value = 0.7;
  bad.threshold = 0.5;
  bad.margin = -0.2;
  bad.unit = "m";
  bad.pass = false;
  const std::string x = FormatLayoutJunit("a&b <\"c\">", "x'y", {ok, bad}, 1.5);
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites ", 0), 0u) << x;
  EXPECT_NE(x.find("<testsuite name=\"a&amp;b &lt;&quot;c&quot;&gt;\" tests=\"2\" failures=\"1\" errors=\"0\""),
            std::string::npos) << x;
  EXPECT_NE(x.find("classname=\"x&apos;y\" name=\"coverage\" time=\"0.000\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("<failure message=\"wls.mean_m = 0.700 m, expected &lt;= 0.500 m (margin -0.200 m)\" "
                   "type=\"LimitFailed\">"),
            std::string::npos) << x;
  EXPECT_NE(x.find("time=\"1.500\""), std::string::npos) << x;
}

}  // namespace
}  // namespace uwb::pipeline

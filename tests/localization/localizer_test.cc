#include "localization/localizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "core/error.h"
#include "localization/epochs.h"
#include "localization/evaluation.h"
#include "localization/error_statistics.h"
#include "log_builder.h"

namespace uwb::localization {
namespace {

using testing::AddEpoch;
using testing::EmptyLog;
using testing::RoomAnchors;

// The results as the pipeline produces them: Localize (measurements and weights only), then Evaluate
// against the log's truth. Oracle's weights come from the truth explicitly, as the pipeline passes them.
struct Evaluated {
  std::vector<core::EpochEstimate> results;
  int n_epochs = 0;
};

Evaluated LocalizeAndEvaluate(const core::MeasurementLog& log, const std::vector<Method>& methods,
                        const std::vector<double>& p_los, LocalizeOptions options) {
  options.methods = methods;
  RangeWeights weights;
  weights.p_los = p_los;
  if (std::any_of(methods.begin(), methods.end(), MethodNeedsTruthLabels)) {
    weights.oracle = OracleWeights(log.source, log.truth);
  }
  const LocalizeRun run = Localize(log.source, log.measurements, weights, options);
  return {Evaluate(run, log.truth), static_cast<int>(run.epochs.size())};
}

// 2-D options with the tag height known.
LocalizeOptions Options2d(double tag_z_m) {
  LocalizeOptions options;
  options.tag_z_m = tag_z_m;
  return options;
}

TEST(Localize, SolvesEveryEpochAndMeasuresErrorAgainstTruth) {
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p0(2.0, 3.0, 0.2), p1(2.5, 3.2, 0.2);
  AddEpoch(&log, 0.0, p0, RoomAnchors(), {0, 1, 2, 3, 4});
  AddEpoch(&log, 0.1, p1, RoomAnchors(), {0, 1, 2, 3});
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls, Method::kRobust}, {}, Options2d(0.2));
  EXPECT_EQ(run.n_epochs, 2);
  ASSERT_EQ(run.results.size(), 4u);
  EXPECT_EQ(run.results[0].method, Method::kNwls);
  EXPECT_EQ(run.results[1].method, Method::kRobust);
  EXPECT_EQ(run.results[2].n_anchors, 4);
  for (const core::EpochEstimate& r : run.results) {
    ASSERT_EQ(r.status, SolveStatus::kOk);
    EXPECT_LT(r.error_m, 1e-6);
  }
  EXPECT_NEAR((run.results[3].p_WT - p1).norm(), 0.0, 1e-6);
}

TEST(Localize, ExplicitTagHeightIsUsedIn2d) {
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(2.0, 3.0, 1.0), RoomAnchors(), {0, 1, 2, 3, 4});
  log.columns.tag_position = false;
  for (auto& t : log.truth) t.p_WT = Eigen::Vector3d::Constant(core::kNaN);
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls}, {}, Options2d(1.0));
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_NEAR((run.results[0].p_WT - Eigen::Vector3d(2.0, 3.0, 1.0)).norm(), 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(run.results[0].error_m));  // no ground truth, no error
}

TEST(Localize, BadEpochsNeitherCrashNorCorruptTheNextInitialGuess) {
  // With only 2 iterations per epoch, an epoch converges only from a good seed. Epoch 2 jumps 40 m away
  // (not_converged); epochs 3-4 are unsolvable; epoch 5 returns to the first position and must converge
  // from epoch 1's estimate. Had a failed epoch's iterate become the seed, epoch 5 would fail too.
  const Eigen::Vector3d home(3.0, 4.0, 0.0);
  core::MeasurementLog log = EmptyLog();
  std::vector<Eigen::Vector3d> anchors = RoomAnchors();
  anchors.push_back({0, 0, 0});
  anchors.push_back({5, 0, 0});
  anchors.push_back({10, 0, 0});
  AddEpoch(&log, 1.0, home, anchors, {0, 1, 2, 3});
  AddEpoch(&log, 2.0, Eigen::Vector3d(45.0, -30.0, 0.0), anchors, {0, 1, 2, 3});
  AddEpoch(&log, 3.0, home, anchors, {0, 1});        // too few
  AddEpoch(&log, 4.0, home, anchors, {5, 6, 7});     // collinear
  AddEpoch(&log, 5.0, home, anchors, {0, 1, 2, 3});
  LocalizeOptions options = Options2d(0.0);
  options.solver.max_iterations = 2;
  options.p_WT_start = home;
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results.size(), 5u);
  EXPECT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_EQ(run.results[1].status, SolveStatus::kNotConverged);
  EXPECT_EQ(run.results[2].status, SolveStatus::kTooFewAnchors);
  EXPECT_EQ(run.results[3].status, SolveStatus::kDegenerate);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_FALSE(run.results[k].p_WT.allFinite()) << k;
    EXPECT_TRUE(std::isnan(run.results[k].error_m)) << k;
  }
  ASSERT_EQ(run.results[4].status, SolveStatus::kOk);
  EXPECT_LT(run.results[4].error_m, 1e-6);
}

TEST(Localize, SeedsFromLinearizedMultilaterationWithoutStart) {
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(8.0, 7.0, 0.0), RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options = Options2d(0.0);
  options.solver.max_iterations = 2;  // only a close seed converges this fast
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_LT(run.results[0].error_m, 1e-6);
}

TEST(Localize, OracleDownweightsTrueNlosRanges) {
  core::MeasurementLog log = EmptyLog();
  std::vector<Eigen::Vector3d> anchors = RoomAnchors();
  anchors.push_back({5.0, 9.0, 1.0});
  const Eigen::Vector3d p(4.0, 3.0, 0.0);
  AddEpoch(&log, 0.0, p, anchors, {0, 1, 2, 3, 4, 5});
  log.measurements[2].range_m += 2.5;  // NLOS excess delay
  log.truth[2].los = 0;
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls, Method::kOracle}, {}, Options2d(0.0));
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  ASSERT_EQ(run.results[1].status, SolveStatus::kOk);
  EXPECT_LT(run.results[1].error_m, 0.5 * run.results[0].error_m);
}

TEST(Localize, WithATickScheduleEveryTickIsAnEpochAndSilentTicksFailForEveryMethod) {
  // 6 ticks at 10 Hz; ticks 1 and 4 heard no anchor, tick 3 only two.
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p(4.0, 3.0, 0.0);
  for (int k : {0, 2, 5}) AddEpoch(&log, 0.1 * k, p, RoomAnchors(), {0, 1, 2, 3, 4});
  AddEpoch(&log, 0.3, p, RoomAnchors(), {0, 1});
  LocalizeOptions options = Options2d(0.0);
  options.ticks = TickSchedule{0.0, 10.0, 6};
  const std::vector<Method> methods = {Method::kNwls, Method::kRobust, Method::kOracle};
  const Evaluated run = LocalizeAndEvaluate(log, methods, {}, options);
  EXPECT_EQ(run.n_epochs, 6);
  ASSERT_EQ(run.results.size(), 6u * methods.size());
  for (size_t i = 0; i < run.results.size(); ++i) {
    const core::EpochEstimate& r = run.results[i];
    const size_t tick = i / methods.size();
    EXPECT_EQ(r.method, methods[i % methods.size()]);
    EXPECT_NEAR(r.t_s, 0.1 * static_cast<double>(tick), 1e-12) << i;
    if (tick == 1 || tick == 4) {
      EXPECT_EQ(r.status, SolveStatus::kTooFewAnchors) << i;
      EXPECT_EQ(r.n_anchors, 0) << i;
      EXPECT_FALSE(r.p_WT.allFinite()) << i;
      EXPECT_TRUE(std::isnan(r.error_m)) << i;
    } else if (tick == 3) {
      EXPECT_EQ(r.status, SolveStatus::kTooFewAnchors) << i;
      EXPECT_EQ(r.n_anchors, 2) << i;
    } else {
      ASSERT_EQ(r.status, SolveStatus::kOk) << i;
      EXPECT_LT(r.error_m, 1e-6) << i;
    }
  }
  for (const MethodSummary& s : Summarize(run.results)) {
    EXPECT_EQ(s.n_epochs, 6) << MethodName(s.method);
    EXPECT_DOUBLE_EQ(s.availability, 0.5) << MethodName(s.method);
  }
  // Without the schedule, only the epochs present count: the two silent ticks vanish.
  options.ticks.reset();
  const Evaluated present = LocalizeAndEvaluate(log, methods, {}, options);
  EXPECT_EQ(present.n_epochs, 4);
  EXPECT_DOUBLE_EQ(Summarize(present.results)[0].availability, 0.75);
}

TEST(Localize, ModelWeightsReachWlsAndWlsPaper) {
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p(4.0, 3.0, 0.0);
  AddEpoch(&log, 0.0, p, RoomAnchors(), {0, 1, 2, 3, 4});
  std::vector<double> p_los(log.measurements.size(), 1.0);
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kWls, Method::kWlsPaper}, p_los, Options2d(0.0));
  EXPECT_LT(run.results[0].error_m, 1e-6);
  EXPECT_LT(run.results[1].error_m, 1e-6);
  p_los.assign(p_los.size(), 0.5);  // the paper's form halves every range: its fix moves
  const Evaluated halved = LocalizeAndEvaluate(log, {Method::kWls, Method::kWlsPaper}, p_los, Options2d(0.0));
  EXPECT_LT(halved.results[0].error_m, 1e-6);
  EXPECT_TRUE(halved.results[1].status != SolveStatus::kOk || halved.results[1].error_m > 0.1);
}

TEST(Localize, ThreeDimensionalRunUsesFullError) {
  core::MeasurementLog log = EmptyLog();
  const Eigen::Vector3d p(4.0, 3.0, 1.2);
  AddEpoch(&log, 0.0, p, RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options;
  options.solver.dims = 3;  // no tag height needed
  options.p_WT_start = Eigen::Vector3d(5.0, 4.0, 1.0);
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls}, {}, options);
  ASSERT_EQ(run.results[0].status, SolveStatus::kOk);
  EXPECT_NEAR((run.results[0].p_WT - p).norm(), 0.0, 1e-6);
}

// Issue "Reliability and ecosystem fixes", item 13: Ceres logs through glog, which writes to stderr; a start
// 1e308 m away made it warn on every residual evaluation (12,949 lines under `localize --quiet`).
TEST(Localize, CeresNeverWritesToStderrEvenFromAStartAtInfinity) {
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(4.0, 3.0, 1.0), RoomAnchors(), {0, 1, 2, 3, 4});
  AddEpoch(&log, 1.0, Eigen::Vector3d(5.0, 3.0, 1.0), RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options = Options2d(1.0);
  options.p_WT_start = Eigen::Vector3d(1e308, 1e308, 1.0);
  ::testing::internal::CaptureStderr();
  const Evaluated run = LocalizeAndEvaluate(log, {Method::kNwls, Method::kRobust}, {}, options);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(run.results.size(), 4u);
  EXPECT_EQ(err, "");
}

// Table of bad inputs: each row breaks a good log, or the call, and names the message it must produce.
struct BadInput {
  const char* name;
  std::function<void(core::MeasurementLog*, std::vector<Method>*, std::vector<double>*, LocalizeOptions*)> breaks;
  const char* message;
};

TEST(Localize, RefusesBadInputWithAClearMessage) {
  const std::vector<BadInput> table = {
      {"negative range", [](auto* log, auto*, auto*, auto*) { log->measurements[1].range_m = -0.5; },
       "test.csv: data row 2: range_m: expected a finite range >= 0 m"},
      {"NaN range", [](auto* log, auto*, auto*, auto*) { log->measurements[0].range_m = core::kNaN; },
       "range_m: expected a finite range >= 0 m"},
      {"duplicate anchor", [](auto* log, auto*, auto*, auto*) { log->measurements[1].anchor_id = 0; },
       "anchor 0 appears twice in one epoch"},
      {"wls without model", [](auto*, auto* methods, auto*, auto*) { *methods = {Method::kNwls, Method::kWls}; },
       "methods: wls: needs P(LOS): a classifier model's"},
      {"wls-paper without model", [](auto*, auto* methods, auto*, auto*) { *methods = {Method::kWlsPaper}; },
       "methods: wls-paper: needs P(LOS)"},
      {"p_los size", [](auto*, auto*, auto* p_los, auto*) { p_los->assign(2, 0.5); },
       "P(LOS): expected one value per measurement (5), got 2"},
      {"p_los range", [](auto*, auto*, auto* p_los, auto*) { p_los->assign(5, 0.5); (*p_los)[3] = 1.5; },
       "data row 4: P(LOS): expected a value in [0, 1]"},
      {"oracle without labels",
       [](auto* log, auto* methods, auto*, auto*) { *methods = {Method::kOracle}; log->truth[2].los = -1; },
       "oracle: expected a true LOS label"},
      {"no anchor position", [](auto* log, auto*, auto*, auto*) { log->measurements[2].p_WA.x() = core::kNaN; },
       "data row 3: anchor_x/y/z: expected a finite anchor position"},
      {"no time stamp", [](auto* log, auto*, auto*, auto*) { log->measurements[4].t_s = core::kNaN; },
       "data row 5: t_s: expected a finite time stamp"},
      {"2-D without tag height", [](auto*, auto*, auto*, auto* options) { options->tag_z_m = core::kNaN; },
       "tag_z_m: 2-D localization needs the known tag height"},
      {"repeated method", [](auto*, auto* methods, auto*, auto*) { *methods = {Method::kNwls, Method::kNwls}; },
       "methods: 'nwls' given twice"},
      {"no methods", [](auto*, auto* methods, auto*, auto*) { methods->clear(); }, "expected at least one method"},
      {"bad dims", [](auto*, auto*, auto*, auto* options) { options->solver.dims = 1; }, "dims: expected 2 or 3"},
      {"negative window", [](auto*, auto*, auto*, auto* options) { options->epoch_window_s = -1.0; },
       "epoch_window_s: expected a window in [0, 3600] s"},
      {"window over an hour", [](auto*, auto*, auto*, auto* options) { options->epoch_window_s = 3601.0; },
       "epoch_window_s: expected a window in [0, 3600] s"},
      {"tag height beyond 1 km", [](auto*, auto*, auto*, auto* options) { options->tag_z_m = 1500.0; },
       "tag_z_m: expected a height in [-1000, 1000] m"},
      {"tick schedule with a window",
       [](auto*, auto*, auto*, auto* options) {
         options->ticks = TickSchedule{0.0, 10.0, 1};
         options->epoch_window_s = 0.05;
       },
       "ticks: a tick schedule defines the epochs; expected epoch_window_s 0"},
      {"bad tick schedule", [](auto*, auto*, auto*, auto* options) { options->ticks = TickSchedule{0.0, -5.0, 1}; },
       "ticks: rate_hz: expected a finite rate > 0 Hz"},
      {"row outside the tick schedule",
       [](auto*, auto*, auto*, auto* options) { options->ticks = TickSchedule{1.0, 10.0, 3}; },
       "data row 1: t_s=0.000000 is outside the run's tick schedule"},
  };
  for (const BadInput& row : table) {
    core::MeasurementLog log = EmptyLog();
    AddEpoch(&log, 0.0, Eigen::Vector3d(2, 3, 0), RoomAnchors(), {0, 1, 2, 3, 4});
    std::vector<Method> methods = {Method::kNwls};
    std::vector<double> p_los;
    LocalizeOptions options = Options2d(0.0);
    row.breaks(&log, &methods, &p_los, &options);
    try {
      LocalizeAndEvaluate(log, methods, p_los, options);
      ADD_FAILURE() << row.name << ": expected InputError";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(row.message), std::string::npos)
          << row.name << ": got '" << e.what() << "'";
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << row.name << ": one line";
    }
  }
}

TEST(Localize, OracleWithoutItsWeightsIsRefusedEvenWhenTheLogHasLabels) {
  // Localize takes no truth: the labels reach oracle only as weights the caller passes.
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(2, 3, 0), RoomAnchors(), {0, 1, 2, 3, 4});
  LocalizeOptions options = Options2d(0.0);
  options.methods = {Method::kOracle};
  try {
    Localize(log.source, log.measurements, RangeWeights{}, options);
    FAIL() << "oracle ran without weights";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("methods: oracle: needs the true LOS labels"), std::string::npos) << e.what();
  }
}

TEST(Evaluate, ErrorsFollowTheTruthAndTheEstimatesStay) {
  core::MeasurementLog log = EmptyLog();
  AddEpoch(&log, 0.0, Eigen::Vector3d(2, 3, 0), RoomAnchors(), {0, 1, 2, 3, 4});
  const LocalizeRun run = Localize(log.source, log.measurements, {}, Options2d(0.0));
  EXPECT_TRUE(std::isnan(run.estimates[0].error_m)) << "estimation leaves error_m to Evaluate";
  EXPECT_LT(Evaluate(run, log.truth)[0].error_m, 1e-6);
  for (auto& t : log.truth) t.p_WT += Eigen::Vector3d(30.0, -5.0, 2.0);
  const std::vector<core::EpochEstimate> moved = Evaluate(run, log.truth);
  EXPECT_NEAR(moved[0].error_m, std::hypot(30.0, 5.0), 1e-6);
  EXPECT_EQ(moved[0].p_WT, run.estimates[0].p_WT);
}

}  // namespace
}  // namespace uwb::localization

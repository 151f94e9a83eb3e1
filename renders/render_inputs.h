#pragma once
// Inputs of `uwbsim render` and `uwbsim plot`, read and checked without the simulator: the measurement
// log (rays, tag pose, P(LOS)), the localization estimates per method, and the per-tick ray state.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "core/measurement.h"
#include "core/scene_snapshot.h"

namespace uwb::renders {

// One measurement row as the renderer needs it. Positions in W, metres.
struct RayRow {
  double t_s = core::kNaN;
  int anchor_id = -1;
  core::Condition condition = core::Condition::kUnknown;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Constant(core::kNaN);
  Eigen::Vector3d p_WT = Eigen::Vector3d::Constant(core::kNaN);
  double tag_yaw_rad = core::kNaN;
  Eigen::Vector3d p_WReflection = Eigen::Vector3d::Constant(core::kNaN);  // nlos_hard only
  double p_los = core::kNaN;                                              // classifier output if present
  double range_m = core::kNaN;
  double true_range_m = core::kNaN;
};

struct RenderData {
  std::string source;
  // The run's scene and anchor layout by name, from its run metadata (<data>.meta.json) when it has one;
  // empty for logs without (real logs). Filled by the caller: renders/ reads no sidecar.
  std::string scene_name;
  std::string layout_name;
  bool has_p_los = false;
  std::vector<RayRow> rows;  // sorted by t_s (stable)
};

// The rows of a measurement log as the renderer needs them. t_s, anchor_id, anchor_x/y/z and tag_x/y/z
// are required (refl_* and p_los are used when present). Throws core::InputError naming the source and
// the missing columns.
RenderData MakeRenderData(const core::MeasurementLog& log);

// Reads a measurement CSV written by `uwbsim generate` (optionally with p_los from classify) once, with
// core::ReadMeasurementCsv, and MakeRenderData. Throws core::InputError naming file:line and column.
RenderData ReadRenderData(const std::string& path);

// One method's estimates over time, sorted by t_s.
struct MethodTrack {
  std::string method;
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_W;  // NaN where the epoch has no fix
  std::vector<double> error_m;
};

// The longest step between two consecutive epochs of a track that is still drawn as a line, seconds: five
// times the median step between its times (t_s ascending), at least 0.5 s; 0.5 s with fewer than two times.
// A longer step is a gap (a logging pause, epochs missing from the results).
double MaxJoinStepS(const std::vector<double>& t_s);

// A maximal run [begin, end) of consecutive entries that a plot joins with one line.
struct IndexRun {
  std::size_t begin = 0, end = 0;
};
// Splits a track into the runs a line may join: entries with valid[k] false (a failed epoch, an epoch
// without error) end a run and belong to none, and so does a step t_s[k] - t_s[k-1] > max_step_s. t_s
// ascending, valid.size() == t_s.size(). Runs in order; a run may have a single entry.
std::vector<IndexRun> ContinuousRuns(const std::vector<double>& t_s, const std::vector<bool>& valid, double max_step_s);

// Splits runs further where consecutive fixes (x, y of p_W, indexed as t_s) jump farther than 1 m and
// faster than 3 m/s: the estimator jumping, not the tag moving, which a line would show as a path. The
// fixes on either side stay in their runs (a run may shrink to a single fix).
std::vector<IndexRun> SplitAtJumps(const std::vector<IndexRun>& runs, const std::vector<double>& t_s,
                              const std::vector<Eigen::Vector3d>& p_W);

// Groups estimates (core/estimate_csv.h) by method (first-appearance order), each sorted by time.
std::vector<MethodTrack> GroupByMethod(const std::vector<core::EpochEstimate>& estimates);

// The anchors a log reports: each id once, at the position of its first row, sorted by id.
std::vector<core::Anchor> AnchorsInData(const RenderData& data);

// Throws core::InputError when the data or results cannot belong to `scene`:
// - data with a scene and layout by name (from its run metadata) naming another scene or layout;
// - data without (a real log): an anchor id the layout lacks, or an anchor more than 1 cm from the
//   layout's position of that id;
// - results whose time span does not overlap the data's, or most of whose positions lie farther
//   (horizontally) from the data's ground truth at the nearest row (within 0.1 s) than their own
//   error_m + 0.5 m (results of another run).
void CheckInputsMatchScene(const core::StaticSceneSnapshot& scene, const RenderData& data,
                           const std::vector<MethodTrack>& results, const std::string& data_path,
                           const std::string& results_path);

// Per-anchor ray state over time, from the measurement rows.
class RayTimeline {
 public:
  // `data` must outlive the timeline. `anchors`: the layout's anchors, in the order rays are reported. A ray is "lost" when its anchor
  // has no row within `stale_s` before t (default: 2.5 times the median interval between an anchor's rows).
  RayTimeline(const RenderData& data, const std::vector<core::Anchor>& anchors, double stale_s = core::kNaN);

  double t_begin_s() const { return t_begin_s_; }
  double t_end_s() const { return t_end_s_; }
  double stale_s() const { return stale_s_; }

  // Rays at time t (one per anchor, anchors' order) and the tag pose of the latest row at or before t
  // (the first row before the data starts). `rays` is resized, not reallocated once large enough.
  void At(double t_s, std::vector<core::RaySnapshot>* rays, Eigen::Vector3d* p_WT, double* tag_yaw_rad) const;

  // Ground-truth tag track, one point per distinct time.
  void TruthTrack(std::vector<double>* t_s, std::vector<Eigen::Vector3d>* p_WT) const;

 private:
  const RenderData& data_;
  std::vector<core::Anchor> anchors_;
  std::vector<std::vector<int>> rows_by_anchor_;  // indices into data_.rows, per anchors_ entry
  std::vector<double> row_t_;                     // data_.rows[i].t_s
  double t_begin_s_ = 0, t_end_s_ = 0, stale_s_ = 0;
};

}  // namespace uwb::renders

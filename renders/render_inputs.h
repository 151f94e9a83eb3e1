#pragma once
// Inputs of `uwbsim render` and `uwbsim plot`, read and checked without the simulator: the measurement
// CSV (rays, tag pose, P(LOS)), the localize results CSV, and the per-tick ray state built from them.
#include <Eigen/Core>
#include <string>
#include <vector>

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
  std::string scene_name;  // from a 'scene' column when the CSV has one, else ""
  bool has_p_los = false;
  std::vector<RayRow> rows;  // sorted by t_s (stable)
};

// Reads a measurement CSV written by `uwbsim generate` (optionally with `p_los` from classify and a
// `scene` column). Rows are validated by core::ReadMeasurementCsv; t_s, anchor_id, anchor_x/y/z and
// tag_x/y/z are required. Throws core::InputError naming file:line and column.
RenderData ReadRenderData(const std::string& path);

// One row of the localize results CSV: t_s, method, x, y, z, status, n_anchors, error_m.
struct ResultRow {
  double t_s = core::kNaN;
  std::string method;
  Eigen::Vector3d p_W = Eigen::Vector3d::Constant(core::kNaN);  // NaN when the solve produced no estimate
  std::string status;
  int n_anchors = 0;
  double error_m = core::kNaN;  // NaN when no ground truth or no estimate
};

// One method's estimates over time, in file order (sorted by t_s).
struct MethodTrack {
  std::string method;
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_W;
  std::vector<double> error_m;
};

// Reads the localize results CSV. Required columns: t_s, method, x, y; optional z (0 when absent),
// status, n_anchors, error_m. Empty x/y/z/error_m fields are NaN. Throws core::InputError naming
// file:line and column, or for a file without data rows or with a method name that is empty or has
// characters other than [A-Za-z0-9_.+-].
std::vector<ResultRow> ReadLocalizationResults(const std::string& path);

// Groups rows by method (first-appearance order), each sorted by time.
std::vector<MethodTrack> GroupByMethod(const std::vector<ResultRow>& rows);

// Throws core::InputError when the data or results cannot belong to `scene`: a different scene name
// recorded in the data; an anchor id the layout lacks or at another position (> 5 cm); tag positions
// outside the scene bounds (+1 m); most result positions outside the bounds (+2 m); results whose
// time span does not overlap the data's; results most of whose positions lie farther (horizontally)
// from the data's ground truth at the nearest row (within 0.1 s) than their own error_m + 0.5 m.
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

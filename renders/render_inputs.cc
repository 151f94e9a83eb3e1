#include "renders/render_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>

#include "core/error.h"
#include "core/measurement_csv.h"

namespace uwb::renders {
namespace {

std::string Xyz(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace

RenderData MakeRenderData(const core::MeasurementLog& log) {
  const std::string& path = log.source;
  if (!log.columns.t_s) core::ThrowInputError(path + ":1", "missing column 't_s' (needed to render over time)");
  if (!log.columns.anchor_id) core::ThrowInputError(path + ":1", "missing column 'anchor_id' (one ray per anchor)");
  if (!log.columns.anchor_position) {
    core::ThrowInputError(path + ":1", "missing columns 'anchor_x/y/z' (ray end points)");
  }
  if (!log.columns.tag_position) {
    core::ThrowInputError(path + ":1", "missing columns 'tag_x/y/z' (ground truth: robot pose and ray start)");
  }
  RenderData data;
  data.source = path;
  data.has_p_los = log.columns.p_los;
  data.rows.resize(log.measurements.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const core::Measurement& m = log.measurements[i];
    const core::GroundTruth& g = log.truth[i];
    RayRow& r = data.rows[i];
    r.t_s = m.t_s;
    r.anchor_id = m.anchor_id;
    r.condition = g.condition;
    r.p_WA = m.p_WA;
    r.p_WT = g.p_WT;
    r.tag_yaw_rad = std::isfinite(g.tag_yaw_rad) ? g.tag_yaw_rad : 0.0;
    r.range_m = m.range_m;
    r.true_range_m = g.true_range_m;
    r.p_WReflection = g.p_WReflection;
    if (log.columns.p_los) r.p_los = log.p_los[i];
    const std::string where = path + ": data row " + std::to_string(i + 1);
    if (!r.p_WA.allFinite()) core::ThrowInputError(where, "columns 'anchor_x/y/z': expected a position");
    if (!r.p_WT.allFinite()) core::ThrowInputError(where, "columns 'tag_x/y/z': expected a position");
  }
  std::stable_sort(data.rows.begin(), data.rows.end(), [](const RayRow& a, const RayRow& b) { return a.t_s < b.t_s; });
  return data;
}

RenderData ReadRenderData(const std::string& path) { return MakeRenderData(core::ReadMeasurementCsv(path)); }

double MaxJoinStepS(const std::vector<double>& t_s) {
  // Five median steps: a few dropped epochs in a row still read as one path, a pause of seconds does not.
  constexpr double kMinS = 0.5;
  if (t_s.size() < 2) return kMinS;
  std::vector<double> steps;
  steps.reserve(t_s.size() - 1);
  for (size_t i = 1; i < t_s.size(); ++i) steps.push_back(t_s[i] - t_s[i - 1]);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return std::max(kMinS, 5.0 * steps[steps.size() / 2]);
}

// No robot or walker moves faster than 3 m/s: such a step is the estimator jumping, not the tag moving.
std::vector<IndexRun> SplitAtJumps(const std::vector<IndexRun>& runs, const std::vector<double>& t_s,
                              const std::vector<Eigen::Vector3d>& p_W) {
  constexpr double kMinJumpM = 1.0, kMaxSpeedMps = 3.0;
  std::vector<IndexRun> out;
  for (const IndexRun& run : runs) {
    out.push_back({run.begin, run.begin + 1});
    for (size_t k = run.begin + 1; k < run.end; ++k) {
      const double step_m = (p_W[k].head<2>() - p_W[k - 1].head<2>()).norm();
      if (step_m > kMinJumpM && step_m > kMaxSpeedMps * (t_s[k] - t_s[k - 1])) {
        out.push_back({k, k + 1});
      } else {
        out.back().end = k + 1;
      }
    }
  }
  return out;
}

std::vector<IndexRun> ContinuousRuns(const std::vector<double>& t_s, const std::vector<bool>& valid, double max_step_s) {
  UWB_CHECK(valid.size() == t_s.size());
  std::vector<IndexRun> runs;
  bool open = false;
  for (size_t k = 0; k < t_s.size(); ++k) {
    if (!valid[k]) {
      open = false;
      continue;
    }
    if (open && t_s[k] - t_s[k - 1] <= max_step_s) {
      runs.back().end = k + 1;
      continue;
    }
    runs.push_back({k, k + 1});
    open = true;
  }
  return runs;
}

std::vector<MethodTrack> GroupByMethod(const std::vector<core::EpochEstimate>& estimates) {
  std::vector<MethodTrack> tracks;
  std::map<core::Method, size_t> index;
  for (const auto& e : estimates) {
    auto [it, added] = index.emplace(e.method, tracks.size());
    if (added) {
      tracks.emplace_back();
      tracks.back().method = core::MethodName(e.method);
    }
    MethodTrack& t = tracks[it->second];
    t.t_s.push_back(e.t_s);
    t.p_W.push_back(e.p_WT);
    t.error_m.push_back(e.error_m);
  }
  for (auto& t : tracks) {
    std::vector<size_t> order(t.t_s.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return t.t_s[a] < t.t_s[b]; });
    MethodTrack s;
    s.method = t.method;
    for (size_t i : order) {
      s.t_s.push_back(t.t_s[i]);
      s.p_W.push_back(t.p_W[i]);
      s.error_m.push_back(t.error_m[i]);
    }
    t = std::move(s);
  }
  return tracks;
}

std::vector<core::Anchor> AnchorsInData(const RenderData& data) {
  std::map<int, Eigen::Vector3d> first;
  for (const auto& r : data.rows) first.emplace(r.anchor_id, r.p_WA);
  std::vector<core::Anchor> anchors;
  for (const auto& [id, p_WA] : first) anchors.push_back({id, p_WA});
  return anchors;
}

namespace {

// Real logs carry no scene name: each anchor they report must be one of the layout's, where the layout
// has it. 1 cm: the CSV stores anchors at 1 mm, so a real surveyed layout matches to well within it.
void CheckAnchorsMatchLayout(const core::StaticSceneSnapshot& scene, const RenderData& data, const std::string& data_path) {
  std::map<int, Eigen::Vector3d> layout;
  for (const auto& a : scene.anchors) layout[a.id] = a.p_WA;
  std::map<int, bool> reported;
  for (const auto& r : data.rows) {
    if (reported[r.anchor_id]) continue;
    reported[r.anchor_id] = true;
    const auto it = layout.find(r.anchor_id);
    if (it == layout.end()) {
      core::ThrowInputError(data_path, "anchor " + std::to_string(r.anchor_id) + " is not in layout '" +
                                           scene.layout_name + "' of scene '" + scene.scene_name +
                                           "': data recorded with another scene or anchor layout?");
    }
    if ((it->second - r.p_WA).norm() > 0.01) {
      core::ThrowInputError(data_path, "anchor " + std::to_string(r.anchor_id) + " at " + Xyz(r.p_WA) +
                                           ", but layout '" + scene.layout_name + "' of scene '" + scene.scene_name +
                                           "' has it at " + Xyz(it->second) +
                                           " (more than 1 cm away): data recorded with another scene or anchor layout?");
    }
  }
}

}  // namespace

void CheckInputsMatchScene(const core::StaticSceneSnapshot& scene, const RenderData& data,
                           const std::vector<MethodTrack>& results, const std::string& data_path,
                           const std::string& results_path) {
  if (!data.scene_name.empty()) {
    if (data.scene_name != scene.scene_name || data.layout_name != scene.layout_name) {
      core::ThrowInputError(data_path, "its run metadata names scene '" + data.scene_name + "', layout '" +
                                           data.layout_name + "', expected scene '" + scene.scene_name +
                                           "', layout '" + scene.layout_name + "': data recorded in another scene or layout?");
    }
  } else {
    CheckAnchorsMatchLayout(scene, data, data_path);
  }
  if (!data.rows.empty()) {
    const double t0 = data.rows.front().t_s, t1 = data.rows.back().t_s;
    for (const auto& t : results) {
      if (t.t_s.empty()) continue;
      if (t.t_s.back() < t0 - 1.0 || t.t_s.front() > t1 + 1.0) {
        core::ThrowInputError(results_path, "method '" + t.method + "': times " + std::to_string(t.t_s.front()) +
                                                " .. " + std::to_string(t.t_s.back()) +
                                                " s do not overlap the data's " + std::to_string(t0) + " .. " +
                                                std::to_string(t1) + " s: results for another run?");
      }
    }
    // Each result's own error_m was measured against the truth of the run it came from. Results of another
    // run (in this scene or another one that fits inside it) sit far from this data's truth while
    // claiming small errors. error_m is horizontal in 2-D and full in 3-D, so it bounds the horizontal
    // distance either way; the slack covers the tag's motion between a result's time and the nearest row.
    for (const auto& t : results) {
      size_t checked = 0, inconsistent = 0;
      for (size_t i = 0; i < t.t_s.size() && i < t.p_W.size() && i < t.error_m.size(); ++i) {
        if (!t.p_W[i].head<2>().allFinite() || !std::isfinite(t.error_m[i])) continue;
        const auto it = std::lower_bound(data.rows.begin(), data.rows.end(), t.t_s[i],
                                         [](const RayRow& r, double v) { return r.t_s < v; });
        const RayRow* nearest = nullptr;
        if (it != data.rows.end()) nearest = &*it;
        if (it != data.rows.begin() &&
            (nearest == nullptr || t.t_s[i] - std::prev(it)->t_s < nearest->t_s - t.t_s[i])) {
          nearest = &*std::prev(it);
        }
        if (nearest == nullptr || std::abs(nearest->t_s - t.t_s[i]) > 0.1 || !nearest->p_WT.head<2>().allFinite()) {
          continue;
        }
        ++checked;
        if ((t.p_W[i].head<2>() - nearest->p_WT.head<2>()).norm() > t.error_m[i] + 0.5) ++inconsistent;
      }
      if (checked > 0 && 2 * inconsistent > checked) {
        core::ThrowInputError(results_path, "method '" + t.method + "': " + std::to_string(inconsistent) + " of " +
                                                std::to_string(checked) +
                                                " positions are farther from this data's ground truth than "
                                                "their own error_m (+0.5 m): results for another scene or run?");
      }
    }
  }
}

RayTimeline::RayTimeline(const RenderData& data, const std::vector<core::Anchor>& anchors, double stale_s)
    : data_(data), anchors_(anchors) {
  UWB_CHECK(!data.rows.empty());
  rows_by_anchor_.resize(anchors_.size());
  row_t_.reserve(data.rows.size());
  for (size_t i = 0; i < data.rows.size(); ++i) {
    row_t_.push_back(data.rows[i].t_s);
    for (size_t k = 0; k < anchors_.size(); ++k) {
      if (anchors_[k].id == data.rows[i].anchor_id) rows_by_anchor_[k].push_back(static_cast<int>(i));
    }
  }
  t_begin_s_ = row_t_.front();
  t_end_s_ = row_t_.back();
  if (std::isfinite(stale_s)) {
    stale_s_ = stale_s;
  } else {
    std::vector<double> gaps;
    for (const auto& rows : rows_by_anchor_) {
      for (size_t j = 1; j < rows.size(); ++j) gaps.push_back(row_t_[rows[j]] - row_t_[rows[j - 1]]);
    }
    double median = 0.1;
    if (!gaps.empty()) {
      std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
      median = gaps[gaps.size() / 2];
    }
    stale_s_ = std::max(2.5 * median, 1e-3);
  }
}

void RayTimeline::At(double t_s, std::vector<core::RaySnapshot>* rays, Eigen::Vector3d* p_WT,
                     double* tag_yaw_rad) const {
  const auto last = std::upper_bound(row_t_.begin(), row_t_.end(), t_s);
  const size_t latest = last == row_t_.begin() ? 0 : static_cast<size_t>(last - row_t_.begin()) - 1;
  *p_WT = data_.rows[latest].p_WT;
  *tag_yaw_rad = data_.rows[latest].tag_yaw_rad;
  rays->resize(anchors_.size());
  for (size_t k = 0; k < anchors_.size(); ++k) {
    core::RaySnapshot& ray = (*rays)[k];
    ray = core::RaySnapshot();
    ray.anchor_id = anchors_[k].id;
    ray.p_WA = anchors_[k].p_WA;
    ray.p_WT = *p_WT;
    const auto& rows = rows_by_anchor_[k];
    const auto it = std::upper_bound(rows.begin(), rows.end(), t_s, [&](double t, int i) { return t < row_t_[i]; });
    if (it == rows.begin() || t_s - row_t_[*(it - 1)] > stale_s_) {
      ray.lost = true;
      continue;
    }
    const RayRow& r = data_.rows[*(it - 1)];
    ray.condition = r.condition;
    ray.p_WReflection = r.p_WReflection;
    ray.p_los = r.p_los;
  }
}

void RayTimeline::TruthTrack(std::vector<double>* t_s, std::vector<Eigen::Vector3d>* p_WT) const {
  t_s->clear();
  p_WT->clear();
  for (const auto& r : data_.rows) {
    if (!t_s->empty() && r.t_s == t_s->back()) continue;
    t_s->push_back(r.t_s);
    p_WT->push_back(r.p_WT);
  }
}

}  // namespace uwb::renders

#include "renders/render_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>

#include "core/csv.h"
#include "core/error.h"
#include "core/measurement_csv.h"
#include "renders/frame_renderer.h"

namespace uwb::renders {
namespace {

std::string Xyz(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

int RequireColumn(const core::CsvReader& csv, const char* name, const char* what) {
  const int c = csv.ColumnIndex(name);
  if (c < 0) core::ThrowInputError(csv.path() + ":1", std::string("missing column '") + name + "' (" + what + ")");
  return c;
}

bool ValidMethodName(const std::string& m) {
  if (m.empty()) return false;
  for (char c : m) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.' || c == '+';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

RenderData ReadRenderData(const std::string& path) {
  // core's reader validates every standard field; the columns it does not keep are read alongside.
  const core::MeasurementLog log = core::ReadMeasurementCsv(path);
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
  core::CsvReader csv(path);
  const int c_rx = csv.ColumnIndex("refl_x"), c_ry = csv.ColumnIndex("refl_y"), c_rz = csv.ColumnIndex("refl_z");
  const bool has_refl = c_rx >= 0 && c_ry >= 0 && c_rz >= 0;
  const int c_p = csv.ColumnIndex("p_los");
  const int c_scene = csv.ColumnIndex("scene");
  data.has_p_los = c_p >= 0;
  data.rows.resize(log.measurements.size());
  size_t i = 0;
  while (csv.Next()) {
    UWB_CHECK(i < data.rows.size());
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
    if (has_refl) {
      r.p_WReflection = Eigen::Vector3d(csv.NumberOrEmpty(c_rx), csv.NumberOrEmpty(c_ry), csv.NumberOrEmpty(c_rz));
    }
    if (c_p >= 0) {
      r.p_los = csv.NumberOrEmpty(c_p);
      if (std::isfinite(r.p_los) && (r.p_los < 0 || r.p_los > 1)) {
        core::ThrowInputError(csv.Where(), "column 'p_los': expected a probability 0..1, got '" +
                                               std::string(csv.Field(c_p)) + "'");
      }
    }
    if (!r.p_WA.allFinite()) core::ThrowInputError(csv.Where(), "columns 'anchor_x/y/z': expected a position");
    if (!r.p_WT.allFinite()) core::ThrowInputError(csv.Where(), "columns 'tag_x/y/z': expected a position");
    if (c_scene >= 0) {
      const std::string s(csv.Field(c_scene));
      if (data.scene_name.empty()) data.scene_name = s;
      else if (s != data.scene_name) {
        core::ThrowInputError(csv.Where(), "column 'scene': expected one scene per file ('" + data.scene_name +
                                               "'), got '" + s + "'");
      }
    }
    ++i;
  }
  UWB_CHECK(i == data.rows.size());
  std::stable_sort(data.rows.begin(), data.rows.end(), [](const RayRow& a, const RayRow& b) { return a.t_s < b.t_s; });
  return data;
}

std::vector<ResultRow> ReadLocalizationResults(const std::string& path) {
  core::CsvReader csv(path);
  const int c_t = RequireColumn(csv, "t_s", "time of each estimate");
  const int c_m = RequireColumn(csv, "method", "localization method name");
  const int c_x = RequireColumn(csv, "x", "estimated position");
  const int c_y = RequireColumn(csv, "y", "estimated position");
  const int c_z = csv.ColumnIndex("z");
  const int c_s = csv.ColumnIndex("status");
  const int c_n = csv.ColumnIndex("n_anchors");
  const int c_e = csv.ColumnIndex("error_m");
  std::vector<ResultRow> rows;
  while (csv.Next()) {
    ResultRow r;
    r.t_s = csv.Number(c_t);
    r.method = std::string(csv.Field(c_m));
    if (!ValidMethodName(r.method)) {
      core::ThrowInputError(csv.Where(), "column 'method': expected a name of [A-Za-z0-9_.+-], got '" + r.method + "'");
    }
    r.p_W = Eigen::Vector3d(csv.NumberOrEmpty(c_x), csv.NumberOrEmpty(c_y), c_z >= 0 ? csv.NumberOrEmpty(c_z) : 0.0);
    if (c_s >= 0) r.status = std::string(csv.Field(c_s));
    if (c_n >= 0 && !csv.Field(c_n).empty()) r.n_anchors = static_cast<int>(csv.Integer(c_n));
    if (c_e >= 0) {
      r.error_m = csv.NumberOrEmpty(c_e);
      if (r.error_m < 0) core::ThrowInputError(csv.Where(), "column 'error_m': expected >= 0 metres");
    }
    rows.push_back(r);
  }
  if (rows.empty()) core::ThrowInputError(path, "no data rows after the header");
  return rows;
}

std::vector<MethodTrack> GroupByMethod(const std::vector<ResultRow>& rows) {
  std::vector<MethodTrack> tracks;
  std::map<std::string, size_t> index;
  for (const auto& r : rows) {
    auto [it, added] = index.emplace(r.method, tracks.size());
    if (added) {
      tracks.emplace_back();
      tracks.back().method = r.method;
    }
    MethodTrack& t = tracks[it->second];
    t.t_s.push_back(r.t_s);
    t.p_W.push_back(r.p_W);
    t.error_m.push_back(r.error_m);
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

void CheckInputsMatchScene(const core::StaticSceneSnapshot& scene, const RenderData& data,
                           const std::vector<MethodTrack>& results, const std::string& data_path,
                           const std::string& results_path) {
  const std::string& name = scene.scene_name;
  if (!data.scene_name.empty() && !name.empty() && data.scene_name != name) {
    core::ThrowInputError(data_path, "column 'scene': expected '" + name + "' (the --scene given), got '" +
                                         data.scene_name + "'");
  }
  std::map<int, Eigen::Vector3d> layout;
  for (const auto& a : scene.anchors) layout[a.id] = a.p_WA;
  std::map<int, bool> reported;
  for (const auto& r : data.rows) {
    if (reported[r.anchor_id]) continue;
    reported[r.anchor_id] = true;
    const auto it = layout.find(r.anchor_id);
    if (it == layout.end()) {
      core::ThrowInputError(data_path, "anchor " + std::to_string(r.anchor_id) + " is not in layout '" +
                                           scene.layout_name + "' of scene '" + name +
                                           "': data recorded with another scene or --anchors layout?");
    }
    if ((it->second - r.p_WA).norm() > 0.05) {
      core::ThrowInputError(data_path, "anchor " + std::to_string(r.anchor_id) + " at " + Xyz(r.p_WA) +
                                           ", but layout '" + scene.layout_name + "' of scene '" + name +
                                           "' has it at " + Xyz(it->second) +
                                           ": data recorded with another scene or --anchors layout?");
    }
  }
  const Eigen::AlignedBox3d extent = SceneExtent(scene).isEmpty() ? scene.bounds_W : SceneExtent(scene);
  if (!extent.isEmpty()) {
    Eigen::AlignedBox3d tag_box = extent;
    tag_box.min() -= Eigen::Vector3d::Constant(1.0);
    tag_box.max() += Eigen::Vector3d::Constant(1.0);
    for (const auto& r : data.rows) {
      if (!tag_box.contains(r.p_WT)) {
        core::ThrowInputError(data_path, "tag position " + Xyz(r.p_WT) + " at t = " + std::to_string(r.t_s) +
                                             " s is outside scene '" + name + "' (bounds " +
                                             Xyz(extent.min()) + " .. " + Xyz(extent.max()) +
                                             "): data recorded in another scene?");
      }
    }
    // Outliers of a bad solve may leave the room; most of a run's estimates may not.
    Eigen::AlignedBox3d box = extent;
    box.min() -= Eigen::Vector3d(2.0, 2.0, 1e9);
    box.max() += Eigen::Vector3d(2.0, 2.0, 1e9);
    for (const auto& t : results) {
      size_t n = 0, outside = 0;
      for (const auto& p : t.p_W) {
        if (!p.head<2>().allFinite()) continue;
        ++n;
        if (!box.contains(p)) ++outside;
      }
      if (n > 0 && 2 * outside > n) {
        core::ThrowInputError(results_path, "method '" + t.method + "': " + std::to_string(outside) + " of " +
                                                std::to_string(n) + " positions are outside scene '" + name +
                                                "' (bounds " + Xyz(extent.min()) + " .. " +
                                                Xyz(extent.max()) + " + 2 m): results for another scene?");
      }
    }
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

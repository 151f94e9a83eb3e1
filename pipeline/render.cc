#include "pipeline/render.h"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "core/error.h"
#include "core/estimate_csv.h"
#include "core/measurement_csv.h"
#include "io/measurement_log.h"
#include "io/run_metadata.h"
#include "model/features.h"
#include "renders/render_inputs.h"
#include "sim/robot.h"
#include "sim/scene.h"
#include "sim/scene_snapshot.h"

namespace uwb::pipeline {
namespace {

// The data of a run with its scene and layout names from the run metadata, when it has any.
renders::RenderData RenderDataOf(const core::MeasurementLog& log, const std::string& path) {
  renders::RenderData data = renders::MakeRenderData(log);
  if (const std::optional<io::RunMetadata> meta = io::ReadRunMetadataFor(path)) {
    data.scene_name = meta->scene;
    data.layout_name = meta->layout;
  }
  return data;
}

// The column names Fig. 3 is drawn with, for the model's feature names.
std::string ColumnName(const std::string& feature) {
  if (feature == "rx") return "rx_rssi_dbm";
  if (feature == "fp") return "fp_rssi_dbm";
  if (feature == "rssd") return "rssd_db";
  if (feature == "std") return "range_std_m";
  if (feature == "range") return "range_m";
  if (feature == model::kRangingErrorName) return "range_error_m";
  return feature;
}

// Fig. 3's matrix as the model computes it (the same numbers `uwbsim features` prints), in the paper's
// order: range, RxRssi, FpRssi, RSSD, STD, then the ranging error.
renders::SpearmanMatrix SpearmanFor(const core::MeasurementLog& log) {
  model::FeatureSpec spec;
  spec.names = model::AvailableFeatures(log, {"range", "rx", "fp", "rssd", "std"});
  if (spec.names.empty()) core::ThrowInputError(log.source, "no classifier feature can be computed from this file");
  const model::SpearmanMatrix m = model::FeatureErrorSpearman(log, spec);
  renders::SpearmanMatrix out;
  out.n_rows = static_cast<size_t>(m.n_rows);
  out.rho.resize(static_cast<Eigen::Index>(m.size()), static_cast<Eigen::Index>(m.size()));
  for (size_t i = 0; i < m.size(); ++i) {
    out.names.push_back(ColumnName(m.names[i]));
    for (size_t j = 0; j < m.size(); ++j) out.rho(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m.at(i, j);
  }
  return out;
}

}  // namespace

renders::PlaybackSummary Render(const RenderJobOptions& options, const Messages& messages) {
  renders::PlaybackOptions playback = options.playback;
  playback.video.width_px = playback.frame.width_px;
  playback.video.height_px = playback.frame.height_px;
  if (options.scale_font) playback.frame.font_px = std::clamp(16.0 * playback.frame.height_px / 720.0, 10.0, 40.0);
  std::string why;
  if (!playback.IsValid(&why)) core::ThrowInputError("render options", why);
  // Everything is read and checked before anything is written.
  const sim::Scene scene = sim::LoadScene(options.scene);
  renders::SceneContent content;
  content.scene = sim::MakeStaticSceneSnapshot(scene, options.layout);
  const sim::RobotModel robot =
      sim::LoadRobot(options.robot_urdf.empty() ? sim::DefaultRobotPath() : options.robot_urdf, options.tag_link);
  content.robot_shapes_R = sim::RobotVisualSnapshot(robot);
  const renders::RenderData data = RenderDataOf(io::LoadMeasurementLog(options.data), options.data);
  std::vector<renders::MethodTrack> tracks;
  if (!options.results.empty()) tracks = renders::GroupByMethod(core::ReadEstimatesCsv(options.results));
  renders::CheckInputsMatchScene(content.scene, data, tracks, options.data, options.results);
  const renders::RayTimeline timeline(data, content.scene.anchors);
  const auto fill_bodies = [&](double t_s, const Eigen::Vector3d& p_WT, double yaw, core::FrameSnapshot* frame) {
    frame->X_WR = sim::RobotBasePoseFromTag(robot, p_WT, yaw);
    frame->people = sim::PeopleSnapshotAt(scene, t_s);
  };
  return renders::RenderPlayback(playback, std::move(content), timeline, tracks, fill_bodies,
                                 [&](const std::string& note) { messages.Note("render: " + note); });
}

bool PlotJobOptions::IsValid(std::string* why) const {
  if (results.empty() && spearman.empty() && data.empty()) {
    *why = "results: expected a results CSV and/or a measurement log with true ranges (data, spearman)";
    return false;
  }
  return true;
}

std::vector<std::string> Plot(const PlotJobOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("plot options", why);
  renders::PlotOptions plot = options.plot;
  // The options are checked before the inputs are read; out_dir is created last, so it need not exist.
  if (!plot.IsValid(&why)) core::ThrowInputError("plot options", why);
  renders::RequireGnuplot(plot);

  // Read and check every input before writing anything.
  std::vector<renders::MethodTrack> tracks;
  if (!options.results.empty()) tracks = renders::GroupByMethod(core::ReadEstimatesCsv(options.results));
  std::optional<core::MeasurementLog> log;
  renders::RenderData data;
  if (!options.data.empty()) {
    log = io::LoadMeasurementLog(options.data);
    data = RenderDataOf(*log, options.data);
  }
  std::vector<core::Anchor> anchors;
  for (const auto& r : data.rows) {
    if (std::none_of(anchors.begin(), anchors.end(), [&](const core::Anchor& a) { return a.id == r.anchor_id; })) {
      anchors.push_back({r.anchor_id, r.p_WA});
    }
  }
  std::sort(anchors.begin(), anchors.end(), [](const core::Anchor& a, const core::Anchor& b) { return a.id < b.id; });
  plot.scene_name = data.scene_name;
  plot.layout_name = data.layout_name;
  if (!options.scene.empty()) {
    const sim::Scene scene = sim::LoadScene(options.scene);
    const core::StaticSceneSnapshot snap = sim::MakeStaticSceneSnapshot(scene, options.layout);
    renders::CheckInputsMatchScene(snap, data, tracks, options.data, options.results);
    plot.scene_name = snap.scene_name;
    plot.layout_name = snap.layout_name;
    plot.footprints_W = snap.walls;
    plot.footprints_W.insert(plot.footprints_W.end(), snap.obstacles.begin(), snap.obstacles.end());
  }
  if (!options.title_scene.empty()) plot.scene_name = options.title_scene;
  if (!options.title_layout.empty()) plot.layout_name = options.title_layout;

  std::vector<double> truth_t;
  std::vector<Eigen::Vector3d> truth_p;
  if (!data.rows.empty()) renders::RayTimeline(data, anchors).TruthTrack(&truth_t, &truth_p);

  // Fig. 3 from --spearman, else from the data when it has true ranges (a bonus there, not required).
  std::optional<renders::SpearmanMatrix> matrix;
  if (!options.spearman.empty()) {
    matrix = SpearmanFor(io::LoadMeasurementLog(options.spearman));
  } else if (options.spearman_from_data && log && log->columns.true_range_m) {
    matrix = SpearmanFor(*log);
  }
  // Only now that every input is checked is anything created.
  std::error_code ec;
  std::filesystem::create_directories(plot.out_dir, ec);
  if (ec) core::ThrowInputError("out_dir " + plot.out_dir, "cannot create the directory: " + ec.message());

  std::vector<std::string> written;
  if (!tracks.empty()) written = renders::PlotLocalization(tracks, truth_t, truth_p, anchors, plot);
  if (matrix) written.push_back(renders::PlotSpearmanHeatmap(*matrix, plot));
  if (written.empty()) core::ThrowInputError("plot", "nothing to plot: give results or a log with true ranges");
  return written;
}

}  // namespace uwb::pipeline

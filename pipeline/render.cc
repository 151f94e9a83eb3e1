#include "pipeline/render.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/estimate_csv.h"
#include "core/find_executable.h"
#include "core/measurement_csv.h"
#include "io/measurement_log.h"
#include "io/run_metadata.h"
#include "localization/error_statistics.h"
#include "model/features.h"
#include "pipeline/models.h"
#include "pipeline/preflight.h"
#include "renders/playback.h"
#include "renders/render_inputs.h"
#include "renders/video_output.h"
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

// The scene as drawn for the data when no layout is given (`--anchors` absent), so that the anchor positions
// need not be repeated on the command line:
// - data whose run metadata names this scene and one of its layouts: that layout;
// - metadata naming this scene and a layout it lacks (a planned layout file given to generate): the
//   scene with the data's anchors, under the metadata's layout name;
// - metadata naming another scene: the default layout (CheckInputsMatchScene then says what is wrong);
// - no metadata (a real log): the layout with the fewest anchors among those holding every anchor of the
//   data within 1 cm, else the scene with the data's own anchors, named after the file.
core::StaticSceneSnapshot SnapshotForData(const sim::Scene& scene, const std::string& layout,
                                          const renders::RenderData& data, const std::string& data_path) {
  if (!layout.empty() || data.rows.empty()) return sim::MakeStaticSceneSnapshot(scene, layout);
  const auto has_layout = [&](const std::string& name) {
    return std::any_of(scene.layouts.begin(), scene.layouts.end(),
                       [&](const sim::AnchorLayout& l) { return l.name == name; });
  };
  const std::vector<core::Anchor> in_data = renders::AnchorsInData(data);
  if (!data.scene_name.empty()) {
    if (data.scene_name != scene.name || has_layout(data.layout_name)) {
      return sim::MakeStaticSceneSnapshot(scene, data.scene_name == scene.name ? data.layout_name : "");
    }
    core::StaticSceneSnapshot snap = sim::MakeStaticSceneSnapshot(scene, "");
    snap.anchors = in_data;
    snap.layout_name = data.layout_name;
    return snap;
  }
  // The tightest layout that has every anchor of the data: a 5-anchor run is drawn with the 5-anchor
  // layout even when a 9-anchor one contains the same five.
  const sim::AnchorLayout* best = nullptr;
  for (const sim::AnchorLayout& l : scene.layouts) {
    const bool all_match = std::all_of(in_data.begin(), in_data.end(), [&](const core::Anchor& a) {
      return std::any_of(l.anchors.begin(), l.anchors.end(),
                         [&](const core::Anchor& b) { return b.id == a.id && (b.p_WA - a.p_WA).norm() <= 0.01; });
    });
    if (all_match && (best == nullptr || l.anchors.size() < best->anchors.size())) best = &l;
  }
  if (best != nullptr) return sim::MakeStaticSceneSnapshot(scene, best->name);
  core::StaticSceneSnapshot snap = sim::MakeStaticSceneSnapshot(scene, "");
  snap.anchors = in_data;
  snap.layout_name = "from " + std::filesystem::path(data_path).filename().string();
  return snap;
}

// Upper bound of the bytes of one frame of a w x h video, by the sink that writes it (renders/video_output.h).
// H.264 MP4 (ffmpeg, libx264 at CRF 23): 1.5 bytes per pixel, the size of the raw yuv420p frame x264 is given,
// plus 256 bytes of slice headers and MP4 index entries. Our own renders stay far below it: the most we
// measured was 0.26 bytes per pixel (64x64 top view of the lobby with three methods' markers, fps 1 so that
// every frame is nearly a key frame, preset ultrafast); 720p and 1440p key frames took 0.12 and 0.03, moving
// 360p video 0.025. 1.5 is over 5x the worst of those. PNG frames (stb_image_write, RGBA): the filtered rows
// (1 + 4w bytes each) stored uncompressed in 5-byte-headed blocks of 32767 bytes, which stb falls back to when
// compression would be larger, plus the zlib and PNG framing: an exact worst case.
double FrameBytesBound(bool h264, int width_px, int height_px) {
  const double pixels = static_cast<double>(width_px) * height_px;
  if (h264) return 1.5 * pixels + 256.0;
  const double rows = static_cast<double>(height_px) * (1.0 + 4.0 * width_px);
  return rows + 5.0 * std::ceil(rows / 32767.0) + 128.0;
}

// Refuses a render whose output cannot fit the file system it goes to, before the first frame is drawn.
// A device or pipe (/dev/null) takes any size.
void CheckRoomForVideo(const renders::PlaybackOptions& playback, const renders::RayTimeline& timeline) {
  const std::string& out = playback.out_path;
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(out, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) && !std::filesystem::is_directory(st)) return;
  const bool snapshot = std::isfinite(playback.snapshot_s);
  std::string ffmpeg;
  const bool h264 = !snapshot && renders::EndsWithIgnoreCase(out, ".mp4") && core::FindExecutable(playback.video.ffmpeg, &ffmpeg);
  const long frames = snapshot ? 1
                               : renders::PlaybackFrameCount(timeline.t_begin_s(), timeline.t_end_s(), playback.video.fps,
                                                             playback.speed);
  const int w = playback.frame.width_px, h = playback.frame.height_px;
  const double bytes = static_cast<double>(frames) * FrameBytesBound(h264, w, h) + 65536.0;  // + MP4 header
  CheckDiskSpace(bytes, out, "out",
                 std::to_string(frames) + (frames == 1 ? " frame" : " frames") + " of " + std::to_string(w) + "x" +
                     std::to_string(h) + (h264 ? " (H.264)" : " (PNG)"));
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
  const renders::RenderData data = RenderDataOf(LoadLog(options.data, messages, options.invalid_rows, nullptr, options.source), options.data);
  renders::SceneContent content;
  content.scene = SnapshotForData(scene, options.layout, data, options.data);
  const sim::RobotModel robot =
      sim::LoadRobot(options.robot_urdf.empty() ? sim::DefaultRobotPath() : options.robot_urdf, options.tag_link);
  content.robot_shapes_R = sim::RobotVisualSnapshot(robot);
  std::vector<renders::MethodTrack> tracks;
  if (!options.results.empty()) tracks = renders::GroupByMethod(core::ReadEstimatesCsv(options.results));
  renders::CheckInputsMatchScene(content.scene, data, tracks, options.data, options.results);
  const renders::RayTimeline timeline(data, content.scene.anchors);
  CheckRoomForVideo(playback, timeline);
  const auto fill_bodies = [&](double t_s, const Eigen::Vector3d& p_WT, double yaw, core::FrameSnapshot* frame) {
    frame->X_WR = sim::RobotBasePoseFromTag(robot, p_WT, yaw);
    frame->people = sim::PeopleSnapshotAt(scene, t_s);
  };
  return renders::RenderPlayback(playback, std::move(content), timeline, tracks, fill_bodies,
                                 [&](const std::string& note) { messages.Note("render: " + note); });
}

bool PlotJobOptions::IsValid(std::string* why) const {
  if (!compare_results.empty() || !compare_labels.empty()) {
    if (compare_labels.size() != compare_results.size()) {
      *why = "labels: expected one label per results file (" + std::to_string(compare_results.size()) + "), got " +
             std::to_string(compare_labels.size());
      return false;
    }
    for (const std::string& path : compare_results) {
      if (path.empty()) {
        *why = "results: expected a results CSV between the commas, got an empty name";
        return false;
      }
    }
    for (const std::string& label : compare_labels) {
      if (label.empty() || label.find_first_of(",\n\r") != std::string::npos) {
        *why = "labels: expected non-empty labels without comma or newline, got '" + label + "'";
        return false;
      }
    }
    if (!results.empty() || !data.empty() || !spearman.empty() || !scene.empty()) {
      *why = "results: a comparison of several results files takes no data, spearman or scene (each run has its own)";
      return false;
    }
    return true;
  }
  if (results.empty() && spearman.empty() && data.empty()) {
    *why = "results: expected a results CSV and/or a measurement log with true ranges (data, spearman)";
    return false;
  }
  return true;
}

namespace {

void AppendCell(std::string* md, std::string* csv, double value, int decimals) {
  *md += " | ";
  *csv += ",";
  if (!std::isfinite(value)) {
    *md += "-";
    return;
  }
  core::AppendFixed(md, value, decimals);
  core::AppendFixed(csv, value, decimals);
}

std::vector<std::string> PlotComparison(const PlotJobOptions& options, const renders::PlotOptions& plot) {
  // Every file is read (and a malformed one reported) before anything is written.
  std::vector<std::vector<core::EpochEstimate>> estimates;
  std::vector<renders::LabeledRun> runs;
  for (size_t i = 0; i < options.compare_results.size(); ++i) {
    estimates.push_back(core::ReadEstimatesCsv(options.compare_results[i]));
    if (estimates.back().empty()) {
      core::ThrowInputError(options.compare_results[i], "expected at least one estimate row, got none");
    }
    runs.push_back({options.compare_labels[i], renders::GroupByMethod(estimates.back())});
  }
  renders::PlotOptions o = plot;
  if (!options.title_scene.empty()) o.scene_name = options.title_scene;
  if (!options.title_layout.empty()) o.layout_name = options.title_layout;
  OutputDir out_dir(o.out_dir, "out_dir");  // removed again if a figure or table fails
  out_dir.Create();
  const std::string png = renders::PlotErrorCdfComparison(runs, o);
  const ComparisonTables tables = FormatComparison(options.compare_labels, estimates);
  core::WriteFileAtomically(o.out_dir + "/summary.md", tables.markdown);
  core::WriteFileAtomically(o.out_dir + "/summary.csv", tables.csv);
  out_dir.Keep();
  return {png};
}

}  // namespace

ComparisonTables FormatComparison(const std::vector<std::string>& labels,
                                  const std::vector<std::vector<core::EpochEstimate>>& runs) {
  UWB_CHECK(labels.size() == runs.size());
  ComparisonTables t;
  t.markdown = "| run | method | epochs | ok | availability | mean [m] | median [m] | p95 [m] |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|\n";
  t.csv = "run,method,epochs,ok,availability,mean_m,median_m,p95_m\n";
  for (size_t r = 0; r < runs.size(); ++r) {
    for (const localization::MethodSummary& m : localization::Summarize(runs[r])) {
      const std::string head = labels[r] + "," + core::MethodName(m.method) + "," + std::to_string(m.n_epochs) + "," +
                               std::to_string(m.status_counts[static_cast<int>(core::SolveStatus::kOk)]);
      t.markdown += "| " + labels[r] + " | " + core::MethodName(m.method) + " | " + std::to_string(m.n_epochs) +
                    " | " + std::to_string(m.status_counts[static_cast<int>(core::SolveStatus::kOk)]);
      t.csv += head;
      AppendCell(&t.markdown, &t.csv, m.availability, 3);
      AppendCell(&t.markdown, &t.csv, m.error.mean_m, 3);
      AppendCell(&t.markdown, &t.csv, m.error.median_m, 3);
      AppendCell(&t.markdown, &t.csv, m.error.p95_m, 3);
      t.markdown += " |\n";
      t.csv += "\n";
    }
  }
  return t;
}

std::vector<std::string> Plot(const PlotJobOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("plot options", why);
  renders::PlotOptions plot = options.plot;
  // The options are checked before the inputs are read; out_dir is created last, so it need not exist.
  if (!plot.IsValid(&why)) core::ThrowInputError("plot options", why);
  renders::RequireGnuplot(plot);
  if (!options.compare_results.empty()) return PlotComparison(options, plot);

  // Read and check every input before writing anything.
  std::vector<renders::MethodTrack> tracks;
  if (!options.results.empty()) tracks = renders::GroupByMethod(core::ReadEstimatesCsv(options.results));
  std::optional<core::MeasurementLog> log;
  renders::RenderData data;
  if (!options.data.empty()) {
    log = LoadLog(options.data, messages, options.invalid_rows);
    data = RenderDataOf(*log, options.data);
  }
  const std::vector<core::Anchor> anchors = renders::AnchorsInData(data);
  plot.scene_name = data.scene_name;
  plot.layout_name = data.layout_name;
  if (!options.scene.empty()) {
    const sim::Scene scene = sim::LoadScene(options.scene);
    const core::StaticSceneSnapshot snap = SnapshotForData(scene, options.layout, data, options.data);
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
    matrix = SpearmanFor(LoadLog(options.spearman, messages, options.invalid_rows));
  } else if (options.spearman_from_data && log && log->columns.true_range_m) {
    matrix = SpearmanFor(*log);
  }
  if (tracks.empty() && !matrix) core::ThrowInputError("plot", "nothing to plot: give results or a log with true ranges");
  // Only now that every input is checked is anything created, and removed again if a figure fails.
  OutputDir out_dir(plot.out_dir, "out_dir");
  out_dir.Create();
  std::vector<std::string> written;
  if (!tracks.empty()) written = renders::PlotLocalization(tracks, truth_t, truth_p, anchors, plot);
  if (matrix) written.push_back(renders::PlotSpearmanHeatmap(*matrix, plot));
  out_dir.Keep();
  return written;
}

}  // namespace uwb::pipeline

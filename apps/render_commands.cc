// `uwbsim render` (an evaluation video or one snapshot, off-screen through OSMesa) and `uwbsim plot`
// (the paper's figures through gnuplot). The simulator provides the scene, people and robot shapes as
// plain snapshot structs; renders/ never sees a sim type.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "renders/frame_renderer.h"
#include "renders/playback.h"
#include "renders/plots.h"
#include "renders/render_inputs.h"
#include "renders/video_output.h"
#include "sim/robot.h"
#include "sim/scene.h"
#include "sim/scene_snapshot.h"

namespace uwb::apps {
namespace {

struct RenderArgs {
  std::string scene;
  std::string anchors;
  std::string robot;
  std::string tag_link = "uwb_tag";
  std::string data;
  std::string results;
  std::string out;
  std::string view = "top";
  std::string size = "1280x720";
  double fps = 30.0;
  double speed = 1.0;
  double snapshot_s = core::kNaN;
  double trail_s = 0.0;
  std::string preset = "veryfast";
  bool quiet = false;
};

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

void MakeDirectories(const std::string& path) {
  std::string partial;
  size_t start = 0;
  while (start <= path.size()) {
    size_t slash = path.find('/', start);
    if (slash == std::string::npos) slash = path.size();
    partial = path.substr(0, slash);
    if (!partial.empty() && !IsDirectory(partial) && ::mkdir(partial.c_str(), 0755) != 0) {
      core::ThrowInputError("--out " + path, "cannot create directory '" + partial + "'");
    }
    start = slash + 1;
  }
}

// The corridor's layouts are subsets of each other, so data of layout 5 matches layout 9's anchors:
// say so when some anchors of the layout never appear, rather than draw them as lost all run long.
void WarnAboutUnheardAnchors(const core::StaticSceneSnapshot& scene, const renders::RenderData& data) {
  std::string unheard;
  for (const core::Anchor& a : scene.anchors) {
    const bool heard = std::any_of(data.rows.begin(), data.rows.end(), [&](const renders::RayRow& r) { return r.anchor_id == a.id; });
    if (!heard) unheard += (unheard.empty() ? "" : ", ") + std::to_string(a.id);
  }
  if (!unheard.empty()) {
    std::fprintf(stderr, "render: warning: anchors %s of layout %s never appear in %s (drawn as lost); was it generated with another --anchors?\n",
                 unheard.c_str(), scene.layout_name.c_str(), data.source.c_str());
  }
}

void RunRender(const RenderArgs& args) {
  renders::PlaybackOptions playback;
  renders::RenderOptions& options = playback.frame;
  if (!renders::ParseView(args.view, &options.view)) {
    core::ThrowInputError("--view", "expected top, 3d or both, got '" + args.view + "'");
  }
  renders::ParseSize(args.size, "--size", &options.width_px, &options.height_px);
  options.trail_s = args.trail_s;
  // Text scales with the frame: 16 px at 720p, readable but not crowding at 360p or 4K.
  options.font_px = std::clamp(16.0 * options.height_px / 720.0, 10.0, 40.0);
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("--size/--trail", why);
  const bool snapshot = std::isfinite(args.snapshot_s);
  renders::VideoOptions& video = playback.video;
  video.width_px = options.width_px;
  video.height_px = options.height_px;
  video.fps = args.fps;
  video.preset = args.preset;
  if (!video.IsValid(&why)) core::ThrowInputError("--fps/--preset", why);
  if (!(args.speed > 0.0 && args.speed <= 1000.0)) {
    core::ThrowInputError("--speed", "expected a playback speed factor in (0, 1000], got " + std::to_string(args.speed));
  }
  if (snapshot && !renders::EndsWithIgnoreCase(args.out, ".png")) {
    core::ThrowInputError("--out", "--snapshot writes one PNG: expected FILE.png, got '" + args.out + "'");
  }
  playback.speed = args.speed;
  playback.snapshot_s = args.snapshot_s;
  playback.out_path = args.out;

  // Everything is read and checked before anything is written.
  const sim::Scene scene = sim::LoadScene(args.scene);
  renders::SceneContent content;
  content.scene = sim::MakeStaticSceneSnapshot(scene, args.anchors);
  const sim::RobotModel robot = sim::LoadRobot(args.robot.empty() ? sim::DefaultRobotPath() : args.robot, args.tag_link);
  content.robot_shapes_R = sim::RobotVisualSnapshot(robot);
  const renders::RenderData data = renders::ReadRenderData(args.data);
  std::vector<renders::MethodTrack> tracks;
  if (!args.results.empty()) tracks = renders::GroupByMethod(renders::ReadLocalizationResults(args.results));
  renders::CheckInputsMatchScene(content.scene, data, tracks, args.data, args.results);
  WarnAboutUnheardAnchors(content.scene, data);
  const renders::RayTimeline timeline(data, content.scene.anchors);

  const double t0 = timeline.t_begin_s(), t1 = timeline.t_end_s();
  if (snapshot && (args.snapshot_s < t0 - 1e-9 || args.snapshot_s > t1 + 1e-9)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "expected a time within the data's %.3f .. %.3f s, got %.3f", t0, t1, args.snapshot_s);
    core::ThrowInputError("--snapshot", buf);
  }

  // The simulator poses the robot from the recorded tag pose and moves the people; renders/ sees neither.
  auto fill_bodies = [&](double t_s, const Eigen::Vector3d& p_WT, double yaw, core::FrameSnapshot* frame) {
    frame->X_WR = sim::RobotBasePoseFromTag(robot, p_WT, yaw);
    frame->people = sim::PeopleSnapshotAt(scene, t_s);
  };
  auto on_note = [](const std::string& note) { std::fprintf(stderr, "render: %s\n", note.c_str()); };
  const renders::PlaybackSummary summary =
      renders::RenderPlayback(playback, std::move(content), timeline, tracks, fill_bodies, on_note);
  if (args.quiet) return;
  if (snapshot) {
    std::fprintf(stderr, "render: snapshot at t = %.3f s -> %s\n", args.snapshot_s, args.out.c_str());
    return;
  }
  std::fprintf(stderr, "render: %ld frames (%.2f s of data at %gx, %g fps, view %s, %dx%d) -> %s in %.1f s (%.1f fps)\n",
               summary.n_frames, t1 - t0, args.speed, args.fps, args.view.c_str(), options.width_px, options.height_px,
               summary.final_path.c_str(), summary.wall_s, summary.n_frames / std::max(summary.wall_s, 1e-9));
}

struct PlotArgs {
  std::string results;
  std::string data;
  std::string spearman;
  std::string scene;
  std::string anchors;
  std::string title_scene;
  std::string layout;
  std::string out;
  std::string size = "1000x700";
  bool quiet = false;
};

void RunPlot(const PlotArgs& args) {
  if (args.results.empty() && args.spearman.empty() && args.data.empty()) {
    core::ThrowInputError("plot", "expected --results LOCALIZE.csv and/or --spearman FEATURES.csv (or --data)");
  }
  renders::PlotOptions options;
  renders::ParseSize(args.size, "--size", &options.width_px, &options.height_px);
  options.out_dir = args.out;
  renders::RequireGnuplot(options);

  // Read and check every input before writing anything.
  std::vector<renders::MethodTrack> tracks;
  if (!args.results.empty()) tracks = renders::GroupByMethod(renders::ReadLocalizationResults(args.results));
  renders::RenderData data;
  if (!args.data.empty()) data = renders::ReadRenderData(args.data);
  std::vector<core::Anchor> anchors;
  for (const auto& r : data.rows) {
    if (std::none_of(anchors.begin(), anchors.end(), [&](const core::Anchor& a) { return a.id == r.anchor_id; })) {
      anchors.push_back({r.anchor_id, r.p_WA});
    }
  }
  std::sort(anchors.begin(), anchors.end(), [](const core::Anchor& a, const core::Anchor& b) { return a.id < b.id; });
  options.scene_name = data.scene_name;
  if (!args.scene.empty()) {
    const sim::Scene scene = sim::LoadScene(args.scene);
    const core::StaticSceneSnapshot snap = sim::MakeStaticSceneSnapshot(scene, args.anchors);
    renders::RenderData check_data = data;
    if (check_data.rows.empty()) check_data.scene_name.clear();
    renders::CheckInputsMatchScene(snap, check_data, tracks, args.data, args.results);
    options.scene_name = snap.scene_name;
    options.layout_name = snap.layout_name;
    options.footprints_W = snap.walls;
    options.footprints_W.insert(options.footprints_W.end(), snap.obstacles.begin(), snap.obstacles.end());
  }
  if (!args.title_scene.empty()) options.scene_name = args.title_scene;
  if (!args.layout.empty()) options.layout_name = args.layout;
  std::string why;
  std::vector<double> truth_t;
  std::vector<Eigen::Vector3d> truth_p;
  if (!data.rows.empty()) {
    for (const auto& r : data.rows) {
      if (!truth_t.empty() && truth_t.back() == r.t_s) continue;
      truth_t.push_back(r.t_s);
      truth_p.push_back(r.p_WT);
    }
  }
  renders::SpearmanMatrix matrix;
  const std::string spearman_source = !args.spearman.empty() ? args.spearman : args.data;
  bool heatmap = false;
  if (!spearman_source.empty()) {
    try {
      matrix = renders::SpearmanFromCsv(spearman_source);
      heatmap = true;
    } catch (const core::InputError&) {
      if (!args.spearman.empty()) throw;  // asked for explicitly; from --data it is only a bonus
    }
  }
  MakeDirectories(args.out);
  if (!options.IsValid(&why)) core::ThrowInputError("--out/--size", why);

  std::vector<std::string> written;
  if (!tracks.empty()) {
    written = renders::PlotLocalization(tracks, truth_t, truth_p, anchors, options);
  }
  if (heatmap) written.push_back(renders::PlotSpearmanHeatmap(matrix, options));
  if (written.empty()) core::ThrowInputError("plot", "nothing to plot: give --results or a --spearman features CSV");
  if (!args.quiet) {
    for (const auto& w : written) std::fprintf(stderr, "plot: %s (+ .csv, .gp)\n", w.c_str());
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render an evaluation video or snapshot off-screen (OSMesa)");
  cmd->footer("Render an evaluation video (H.264 MP4 through ffmpeg; numbered PNGs when ffmpeg is missing or --out is a\n"
      "directory) or one --snapshot frame, off-screen through OSMesa: walls and obstacles by material, anchors,\n"
      "the robot, people, one ray per anchor coloured by condition, trails of the truth and of each method.");
  cmd->add_option("--scene", args->scene, "Built-in scene (office, lobby, corridor) or a scene YAML file")->required();
  cmd->add_option("--anchors", args->anchors, "Anchor layout name (default: the scene's default_layout)");
  cmd->add_option("--robot", args->robot, "Robot URDF (default: robots/diff_drive.urdf)");
  cmd->add_option("--tag-link", args->tag_link, "URDF link carrying the UWB tag")->capture_default_str();
  cmd->add_option("--data", args->data, "Measurement CSV from `uwbsim generate` (optionally with p_los)")->required();
  cmd->add_option("--results", args->results, "Localize results CSV (t_s,method,x,y,z,status,n_anchors,error_m)");
  cmd->add_option("--out", args->out, "Output: FILE.mp4, a directory for PNG frames, or FILE.png with --snapshot")
      ->required();
  cmd->add_option("--view", args->view, "Camera: top, 3d or both (side by side)")->capture_default_str();
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT, pixels (even)")->capture_default_str();
  cmd->add_option("--fps", args->fps, "Video frames per second")->capture_default_str();
  cmd->add_option("--speed", args->speed, "Playback speed: seconds of data per second of video")->capture_default_str();
  cmd->add_option("--snapshot", args->snapshot_s, "Write only the frame at this time (seconds) to --out FILE.png");
  cmd->add_option("--trail", args->trail_s, "Seconds of trail behind the robot and each estimate (0 = all)")
      ->capture_default_str();
  cmd->add_option("--preset", args->preset, "x264 preset (ultrafast .. veryslow)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stderr");
  cmd->callback([args] { RunRender(*args); });
}

void AddPlotCommand(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Write the paper's figures (CDF, trajectory, error over time, Spearman) as PNG");
  cmd->footer("Write the paper's figures as PNG through gnuplot, each beside its data (.csv) and script (.gp):\n"
      "error_cdf (Figs. 7b/8b), trajectory (Figs. 7a/8a), error_over_time, spearman heatmap (Fig. 3).");
  cmd->add_option("--results", args->results, "Localize results CSV: CDF, trajectory and error over time");
  cmd->add_option("--data", args->data,
                  "Measurement CSV of the same run: ground-truth track and anchors for the trajectory; "
                  "also the Spearman heatmap when --spearman is not given");
  cmd->add_option("--spearman", args->spearman,
                  "Features CSV for the Spearman heatmap (a measurement CSV, or numeric feature columns)");
  cmd->add_option("--scene", args->scene, "Scene (name or YAML) to check the results against and name in titles");
  cmd->add_option("--anchors", args->anchors, "Anchor layout of --scene (default: the scene's default_layout)");
  cmd->add_option("--title-scene", args->title_scene, "Scene name for the titles (overrides --scene and the data)");
  cmd->add_option("--layout", args->layout, "Anchor layout name for the titles");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->required();
  cmd->add_option("--size", args->size, "Figure size WIDTHxHEIGHT, pixels")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No list of written files on stderr");
  cmd->callback([args] { RunPlot(*args); });
}

}  // namespace uwb::apps

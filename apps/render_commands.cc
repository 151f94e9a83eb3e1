// `uwbsim render` (an evaluation video or one snapshot, off-screen through OSMesa) and `uwbsim plot`
// (the paper's figures through gnuplot): flags into pipeline/render.h's options, then one call each.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_flags.h"
#include "core/error.h"
#include "core/text.h"
#include "pipeline/render.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

std::string SizeText(int width_px, int height_px) { return std::to_string(width_px) + "x" + std::to_string(height_px); }

const std::vector<std::pair<std::string, renders::View>> kViews = {
    {"top", renders::View::kTop}, {"3d", renders::View::k3d}, {"both", renders::View::kBoth}};

struct RenderArgs {
  pipeline::RenderJobOptions job;
  std::string size = SizeText(job.playback.frame.width_px, job.playback.frame.height_px);
  bool quiet = false;
};

void RunRender(RenderArgs& args) {
  renders::PlaybackOptions& p = args.job.playback;
  renders::ParseSize(args.size, "--size", &p.frame.width_px, &p.frame.height_px);
  // FILE.mp4, FILE.png or a folder of frames: whichever it is, its parent must exist or be creatable.
  pipeline::CheckOutputFile(p.out_path, "--out", pipeline::Parent::kCreated);
  const pipeline::RenderJobOptions& job = args.job;
  pipeline::CheckOutputsDistinct(pipeline::Uses({{{job.scene, "--scene"}, {job.layout, "--anchors"}, {job.robot_urdf, "--robot"},
                                                  {job.data, "--data"}, {job.results, "--results"}},
                                                 pipeline::Sidecars(job.data, "--data")}),
                                 {{p.out_path, "--out"}});
  const renders::PlaybackSummary s = pipeline::Render(args.job, StderrMessages(args.quiet));
  if (args.quiet) return;
  if (std::isfinite(p.snapshot_s)) {
    std::fprintf(stderr, "render: snapshot at t = %.3f s -> %s\n", p.snapshot_s, EscapeNonPrintable(p.out_path).c_str());
    return;
  }
  std::fprintf(stderr, "render: %ld frames (%.2f s of data at %gx, %g fps, view %s, %dx%d) -> %s in %.1f s (%.1f fps)\n",
               s.n_frames, s.t_end_s - s.t_begin_s, p.speed, p.video.fps, renders::ViewName(p.frame.view),
               p.frame.width_px, p.frame.height_px, EscapeNonPrintable(s.final_path).c_str(), s.wall_s,
               s.n_frames / std::max(s.wall_s, 1e-9));
}

struct PlotArgs {
  pipeline::PlotJobOptions job;
  std::string results;  // one CSV, or several separated by commas (a comparison)
  std::string labels;   // one per results CSV, comma-separated
  std::string size = SizeText(job.plot.width_px, job.plot.height_px);
  bool quiet = false;
};

// The file name without directory and extension: a comparison's default label.
std::string Stem(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

void RunPlot(PlotArgs& args) {
  renders::ParseSize(args.size, "--size", &args.job.plot.width_px, &args.job.plot.height_px);
  pipeline::CheckOutputDir(args.job.plot.out_dir, "--out");
  const std::vector<std::string> results = core::SplitList(args.results, ',');
  // Each figure is <stem>.png beside its <stem>.csv and <stem>.gp; a comparison adds summary.md and .csv.
  std::vector<std::string> files = {"summary.md", "summary.csv"};
  for (const char* stem : {"error_cdf", "error_cdf_compare", "trajectory", "error_over_time", "spearman"}) {
    for (const char* ext : {".png", ".csv", ".gp"}) files.push_back(std::string(stem) + ext);
  }
  std::vector<pipeline::PathUse> inputs = pipeline::Uses(
      {{{args.job.data, "--data"}, {args.job.spearman, "--spearman"}, {args.job.scene, "--scene"},
        {args.job.layout, "--anchors"}},
       pipeline::Sidecars(args.job.data, "--data")});
  for (const std::string& r : results) inputs.push_back({r, "--results"});
  pipeline::CheckOutputsDistinct(inputs, pipeline::FolderOutputs(args.job.plot.out_dir, "--out", files));
  if (results.size() > 1 || !args.labels.empty()) {
    // A comparison: several runs (or one, labelled) on one CDF and one table.
    args.job.compare_results = results;
    if (args.labels.empty()) {
      for (const auto& r : results) args.job.compare_labels.push_back(Stem(r));
    } else {
      args.job.compare_labels = core::SplitList(args.labels, ',');
    }
    if (args.job.compare_labels.size() != results.size()) {
      core::ThrowInputError("--labels", "expected " + std::to_string(results.size()) +
                             " labels, one per --results file, got " + std::to_string(args.job.compare_labels.size()));
    }
  } else {
    args.job.results = args.results;
  }
  const std::vector<std::string> written = pipeline::Plot(args.job, StderrMessages());
  if (args.quiet) return;
  for (const auto& w : written) std::fprintf(stderr, "plot: %s (+ .csv, .gp)\n", EscapeNonPrintable(w).c_str());
  if (!args.job.compare_results.empty()) {
    std::fprintf(stderr, "plot: %s/summary.md (+ summary.csv)\n", EscapeNonPrintable(args.job.plot.out_dir).c_str());
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  pipeline::RenderJobOptions& job = args->job;
  renders::PlaybackOptions& p = job.playback;
  CLI::App* cmd = app.add_subcommand("render", "Render an evaluation video or snapshot off-screen (OSMesa)");
  cmd->footer("Render an evaluation video (H.264 MP4 through ffmpeg; numbered PNGs when ffmpeg is missing or --out is a\n"
      "directory) or one --snapshot frame, off-screen through OSMesa: walls and obstacles by material, anchors,\n"
      "the robot, people, one ray per anchor coloured by condition, trails of the truth and of each method.\n"
      "The data must come from the scene and layout given: by name from its run metadata (<data>.meta.json),\n"
      "or, for logs without one, by anchor positions within 1 cm of the layout's. Without --anchors, the layout\n"
      "is the data's (its run metadata's, or the positions in the CSV). The view frames the scene; an estimate\n"
      "outside it is an arrow at the frame's edge pointing toward it. A video whose upper bound (1.5 bytes per\n"
      "pixel per H.264 frame, the raw RGBA rows per PNG frame) exceeds the free space of --out's file system\n"
      "is refused before the first frame.");
  cmd->add_option("--scene", job.scene, SceneFlagHelp())->required();
  cmd->add_option("--anchors", job.layout,
                  "Anchor layout name (default: the data's, from its run metadata or its anchor positions)");
  cmd->add_option("--robot", job.robot_urdf, "Robot URDF (default: robots/diff_drive.urdf)");
  cmd->add_option("--tag-link", job.tag_link, "URDF link carrying the UWB tag")->capture_default_str();
  cmd->add_option("--data", job.data, "Measurement CSV from `uwbsim generate` (optionally with p_los)")->required();
  cmd->add_option("--results", job.results, "Localize results CSV (t_s,method,x,y,z,status,n_anchors,error_m)");
  cmd->add_option("--out", p.out_path, "Output: FILE.mp4, a directory for PNG frames, or FILE.png with --snapshot")
      ->required();
  cmd->add_option("--view", p.frame.view, "Camera: top, 3d or both (side by side)")
      ->transform(EnumNames(kViews))
      ->default_str(NameOf(kViews, p.frame.view));
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT, pixels (even)")->capture_default_str();
  cmd->add_option("--fps", p.video.fps, "Video frames per second")
      ->check(NumberIn(1.0, 240.0))
      ->capture_default_str();
  cmd->add_option("--speed", p.speed, "Playback speed: seconds of data per second of video")
      ->check(NumberIn(0.01, 1000.0))
      ->capture_default_str();
  cmd->add_option("--snapshot", p.snapshot_s, "Write only the frame at this time (seconds) to --out FILE.png")
      ->check(FiniteNumber());
  cmd->add_option("--trail", p.frame.trail_s, "Seconds of trail behind the robot and each estimate (0 = the whole history)")
      ->check(NumberIn(0.0, kMaxDurationS))
      ->capture_default_str();
  cmd->add_option("--preset", p.video.preset, "x264 preset (ultrafast .. veryslow)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stderr");
  AddInvalidRowFlags(cmd, &args->job.invalid_rows);
  AddBagReadFlags(cmd, &args->job.source, /*anchors_flag=*/false);  // --anchors is the layout here
  cmd->callback([args] { RunRender(*args); });
}

void AddPlotCommand(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  pipeline::PlotJobOptions& job = args->job;
  CLI::App* cmd = app.add_subcommand("plot", "Write the paper's figures (CDF, trajectory, error over time, Spearman) as PNG");
  cmd->footer("Write the paper's figures as PNG through gnuplot, each beside its data (.csv) and script (.gp):\n"
      "error_cdf (Figs. 7b/8b), trajectory (Figs. 7a/8a), error_over_time, spearman heatmap (Fig. 3, the same\n"
      "numbers as `uwbsim features`). Titles name the scene and layout of the data's run metadata, or --scene.\n"
      "The trajectory is framed on the floor plan, anchors and truth; fixes outside are counted and drawn on the\n"
      "border; lines break at failed epochs, time gaps and estimator jumps, and failed epochs are ticks under the\n"
      "error over time.\n"
      "Without --anchors, the anchors are the data's (its run metadata's layout, or the positions in the CSV).\n"
      "Comparing runs or layouts: --results a.csv,b.csv --labels A,B draws their CDFs on one figure\n"
      "(error_cdf_compare.png) and writes summary.md and summary.csv (epochs, availability, mean, median, p95).");
  cmd->add_option("--results", args->results,
                  "Localize results CSV: CDF, trajectory and error over time; several, comma-separated, to compare them");
  cmd->add_option("--labels", args->labels,
                  "Comparison: one label per --results file, comma-separated (default: the file names)");
  cmd->add_option("--data", job.data,
                  "Measurement CSV of the same run: ground-truth track and anchors for the trajectory; "
                  "also the Spearman heatmap when --spearman is not given and it has true ranges");
  cmd->add_option("--spearman", job.spearman, "Measurement log with true ranges for the Spearman heatmap");
  cmd->add_option("--scene", job.scene, "Scene (name or YAML) to check the results against and draw as a floor plan");
  cmd->add_option("--anchors", job.layout,
                  "Anchor layout of --scene (default: the data's, from its run metadata or its anchor positions)");
  cmd->add_option("--title-scene", job.title_scene, "Scene name for the titles (overrides --scene and the data)");
  cmd->add_option("--layout", job.title_layout, "Anchor layout name for the titles");
  cmd->add_option("--out", job.plot.out_dir, "Output directory (created if missing)")->required();
  cmd->add_option("--size", args->size, "Figure size WIDTHxHEIGHT, pixels")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No list of written files on stderr");
  AddInvalidRowFlags(cmd, &args->job.invalid_rows);
  cmd->callback([args] { RunPlot(*args); });
}

}  // namespace uwb::apps

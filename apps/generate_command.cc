// `uwbsim generate`: flags into pipeline::GenerateOptions, then pipeline::Generate.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/data_flags.h"
#include "io/linktrack_log.h"
#include "io/run_metadata.h"
#include "pipeline/generate.h"
#include "pipeline/jobs.h"
#include "pipeline/preflight.h"

namespace uwb::apps {
namespace {

// Named as the run metadata's data_format names them (pipeline::DataFormatName).
const std::vector<std::pair<std::string, pipeline::DataFormat>> kFormats = {
    {pipeline::DataFormatName(pipeline::DataFormat::kCsv), pipeline::DataFormat::kCsv},
    {pipeline::DataFormatName(pipeline::DataFormat::kLinkTrack), pipeline::DataFormat::kLinkTrack},
    {pipeline::DataFormatName(pipeline::DataFormat::kMcap), pipeline::DataFormat::kMcap}};
const std::vector<std::pair<std::string, pipeline::TagPositionMode>> kTagPositionModes = {
    {"nwls", pipeline::TagPositionMode::kNwls}, {"zero", pipeline::TagPositionMode::kZero}};

struct GenerateArgs {
  pipeline::GenerateOptions options;
  std::vector<std::string> sets;
  bool quiet = false;
};

void RunGenerate(GenerateArgs& args) {
  args.options.sets.clear();
  for (const std::string& kv : args.sets) args.options.sets.push_back(pipeline::ParseSet(kv));
  const pipeline::GenerateOptions& o = args.options;
  pipeline::CheckOutputFile(o.out, "--out");
  // OUT and the sidecars written beside it: <out>.meta.json (not beside a device), <out>.anchors.yaml (linktrack).
  std::vector<pipeline::PathUse> outputs = {{o.out, "--out"}};
  for (const pipeline::PathUse& sidecar : pipeline::Sidecars(o.out, "--out")) {
    const bool anchors = sidecar.path == io::LinkTrackAnchorsPath(o.out);
    if (anchors ? o.format == pipeline::DataFormat::kLinkTrack : io::CanHaveRunMetadata(o.out)) outputs.push_back(sidecar);
  }
  pipeline::CheckOutputsDistinct({{o.scene, "--scene"}, {o.layout, "--anchors"}, {o.robot_urdf, "--robot"}}, outputs);
  const pipeline::GenerateReport report = pipeline::Generate(args.options, StderrMessages(args.quiet));
  // Each line escaped on its own: a name's control bytes (a line break in --out) never break the summary.
  if (!args.quiet) {
    for (const std::string& line : report.summary_lines) std::fprintf(stderr, "%s\n", EscapeNonPrintable(line).c_str());
  }
}

}  // namespace

void AddGenerateCommand(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  pipeline::GenerateOptions& o = args->options;
  o.jobs = 0;  // the command uses every core; the library's default is one thread
  CLI::App* cmd = app.add_subcommand("generate", "Simulate a run and write LOS/NLOS-labelled ranges and RSSI");
  cmd->footer(
      "Moves the robot along a trajectory in a scene at the tick rate, ray-casts every anchor through the Bullet\n"
      "world (walls, obstacles, walking people, the robot's own body) and writes what the module reports, one row\n"
      "per anchor heard per tick, with ground truth and the los / nlos_soft / nlos_hard label. Beside the output,\n"
      "<out>.meta.json records the scene, layout, trajectory, seed, every --set, the randomization draws, the robot\n"
      "and the tag height.\n"
      "A summary goes to stderr. Examples:\n"
      "  uwbsim generate --scene office --trajectory train_los --duration 300 --out office_los.csv\n"
      "  uwbsim generate --scene corridor --anchors 9 --seed 3 --set nlos_bias_scale=2 --out corridor_9.csv\n"
      "  uwbsim generate --scene lobby --format linktrack --out lobby.bin");
  cmd->add_option("--scene", o.scene, SceneFlagHelp())->required();
  cmd->add_option("--anchors", o.layout, "Anchor layout name (default: the scene's default_layout)");
  cmd->add_option("--trajectory", o.trajectory, "Trajectory name (default: the scene's default_trajectory)");
  AddDurationAndRateFlags(cmd, &o.duration_s, &o.rate_hz, "Seconds to simulate; 0 = one lap of the trajectory",
                          "Tick rate in Hz (the paper's LinkTrack: 50)");
  cmd->add_option("--seed", o.seed, "Noise seed: the same seed gives byte-identical output")
      ->check(Seed())
      ->capture_default_str();
  cmd->add_option("--set", args->sets,
                  "Override a parameter, key=value, repeatable: a channel key (e.g. nlos_bias_scale=2, sigma_los_m=0.05,\n"
                  "anchor_offset.3=0.1; each key's range is in sim/README.md, e.g. nlos_bias_scale [0, 100]) or\n"
                  "material.<name>.<relative_permittivity [1, 100]|attenuation_db_per_m [0, 10000]|\n"
                  "reflection_loss_db [0, 150]>; decimal numbers");
  cmd->add_flag("--randomize", o.randomize,
                "Domain randomization: draw the parameters that differ between sites and modules (path-loss\n"
                "slopes, multipath richness, noise, material losses, per-anchor antenna delay and gain) from the\n"
                "seed; the draws go to <out>.meta.json (ranges and sources: sim/README.md). --set values win");
  cmd->add_flag("--escort", o.escort,
                "An operator walks with the robot (0.5 m behind, 0.45 m left of the base): people near the tag\n"
                "shadow it for the anchors behind them");
  cmd->add_option("--people", o.people,
                  "Walking people: the first N of the scene's (-1 = all; more than the scene has is an error)")
      ->check(IntegerIn(-1, 10000))
      ->capture_default_str();
  cmd->add_option("--anchor-error", o.anchor_position_error_m,
                  "Anchor survey error, metres: the written anchor positions are the true ones moved horizontally\n"
                  "by exactly this much, each anchor in its own seeded direction (the rays use the true ones)")
      ->check(NumberIn(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--jobs", o.jobs, "Threads casting the rays (0: one per core); the output does not depend on it")
      ->check(IntegerIn(0, pipeline::kMaxJobs))
      ->capture_default_str()
      ->type_name("N");
  cmd->add_option("--robot", o.robot_urdf, "Robot URDF (default: robots/diff_drive.urdf)");
  cmd->add_option("--tag-link", o.tag_link, "URDF link carrying the UWB tag")->capture_default_str();
  cmd->add_option("--format", o.format, "Output format: csv (measurements with ground truth), linktrack\n"
                  "(NodeFrame2 frames, one per tick; anchor positions go to <out>.anchors.yaml) or mcap (a ROS 2\n"
                  "bag: NodeFrame2 messages as a LinkTrack driver publishes them, the true pose, the LOS labels and\n"
                  "the anchors on /tf_static; README \"Use a synthetic run in ROS 2\")")
      ->transform(EnumNames(kFormats))
      ->default_str(NameOf(kFormats, o.format));
  AddBagWriterFlags(cmd, &o.mcap);
  cmd->add_option("--linktrack-pos", o.linktrack_pos,
                  "pos_3d of the NodeFrame2 frames: nwls (the tag's own least-squares fix from the tick's ranges, held\n"
                  "when a tick has none, as a real tag reports) or zero; never the truth, which only the CSV carries")
      ->transform(EnumNames(kTagPositionModes))
      ->default_str(NameOf(kTagPositionModes, o.linktrack_pos));
  cmd->add_option("--out", o.out, "Output file; written to a temporary name and renamed when complete")->required();
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args] { RunGenerate(*args); });
}

}  // namespace uwb::apps

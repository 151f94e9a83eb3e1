// `uwbsim generate`: runs the Bullet world along a trajectory and writes labelled measurements.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "core/linktrack.h"
#include "core/measurement_csv.h"
#include "sim/channel_model.h"
#include "sim/generator.h"
#include "sim/robot.h"
#include "sim/scene.h"

namespace uwb::apps {
namespace {

struct GenerateArgs {
  std::string scene;
  std::string anchors;
  std::string trajectory;
  double duration_s = 0.0;
  double rate_hz = 50.0;
  uint64_t seed = 1;
  std::vector<std::string> sets;
  std::string robot;
  std::string tag_link = "uwb_tag";
  std::string out;
  std::string format = "csv";
  bool quiet = false;
};

// Applies every --set key=value to the scene (material.*) or the channel options; unknown keys fail.
void ApplySets(const std::vector<std::string>& sets, sim::Scene* scene, sim::ChannelOptions* channel) {
  for (const std::string& kv : sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) core::ThrowInputError("--set " + kv, "expected key=value");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    if (sim::ApplySceneOverride(scene, key, value)) continue;
    std::string why;
    if (!channel->Set(key, value, &why)) core::ThrowInputError("--set " + kv, why);
  }
  std::string why;
  if (!channel->IsValid(&why)) core::ThrowInputError("--set", why);
}

// Where ticks go: the measurement CSV, or a LinkTrack NodeFrame2 stream with its anchor sidecar.
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void Write(const sim::Tick& tick) = 0;
  virtual void Commit() = 0;
};

class CsvSink : public TickSink {
 public:
  explicit CsvSink(const std::string& path) : writer_(path) {}
  void Write(const sim::Tick& tick) override {
    for (const sim::GeneratedRow& row : tick.rows) writer_.Write(row.measurement, row.truth, row.p_WReflection);
  }
  void Commit() override { writer_.Commit(); }

 private:
  core::MeasurementCsvWriter writer_;
};

// One frame per tick with the anchors heard as nodes. Frames carry no ground truth: the labels stay
// in the simulator, as with a real tag.
class LinkTrackSink : public TickSink {
 public:
  LinkTrackSink(const std::string& path, const std::vector<core::Anchor>& anchors) : writer_(path) {
    writer_.SetAnchors(anchors);
  }
  void Write(const sim::Tick& tick) override {
    measurements_.clear();
    for (const sim::GeneratedRow& row : tick.rows) measurements_.push_back(row.measurement);
    writer_.WriteTick(tick.t_s, tick.p_WT, measurements_);
  }
  void Commit() override {
    writer_.Commit();
    std::fprintf(stderr, "generate: %ld LinkTrack frames, %ld nodes; anchor positions in %s\n", writer_.frames_written(),
                 writer_.nodes_written(), writer_.sidecar_path().c_str());
  }

 private:
  core::LinkTrackWriter writer_;
  std::vector<core::Measurement> measurements_;
};

void PrintSummary(const GenerateArgs& args, const sim::Scene& scene, const sim::Generator& gen, double wall_s) {
  const sim::GeneratorSummary& s = gen.summary();
  const long attempts = s.rows + s.lost;
  auto pct = [&](long n) { return attempts > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(attempts) : 0.0; };
  auto count = [&](core::Condition c) {
    const auto it = s.rows_by_condition.find(c);
    return it == s.rows_by_condition.end() ? 0L : it->second;
  };
  std::fprintf(stderr,
               "generate: scene %s, layout %s (%zu anchors), trajectory %s, %.2f s at %.0f Hz, seed %llu\n",
               scene.name.c_str(), gen.layout().name.c_str(), gen.layout().anchors.size(),
               gen.trajectory().name.c_str(), gen.duration_s(), args.rate_hz,
               static_cast<unsigned long long>(args.seed));
  std::fprintf(stderr, "  ticks %ld, ranges written %ld, no signal %ld (%.1f %%)\n", s.ticks, s.rows, s.lost, pct(s.lost));
  std::fprintf(stderr, "  los %ld (%.1f %%), nlos_soft %ld (%.1f %%), nlos_hard %ld (%.1f %%)\n",
               count(core::Condition::kLos), pct(count(core::Condition::kLos)), count(core::Condition::kNlosSoft),
               pct(count(core::Condition::kNlosSoft)), count(core::Condition::kNlosHard),
               pct(count(core::Condition::kNlosHard)));
  std::fprintf(stderr, "  per anchor (heard / no signal):");
  for (const core::Anchor& a : gen.layout().anchors) {
    const auto heard = s.rows_by_anchor.count(a.id) ? s.rows_by_anchor.at(a.id) : 0L;
    const auto lost = s.lost_by_anchor.count(a.id) ? s.lost_by_anchor.at(a.id) : 0L;
    std::fprintf(stderr, " %d:%ld/%ld", a.id, heard, lost);
  }
  std::fprintf(stderr, "\n  wrote %s in %.2f s (%.0f ranges/s, %.0fx real time)\n", args.out.c_str(), wall_s,
               wall_s > 0 ? static_cast<double>(s.rows) / wall_s : 0.0, wall_s > 0 ? gen.duration_s() / wall_s : 0.0);
}

void RunGenerate(const GenerateArgs& args) {
  if (args.format != "csv" && args.format != "linktrack") {
    core::ThrowInputError("--format", "expected csv or linktrack, got '" + args.format + "'");
  }
  sim::Scene scene = sim::LoadScene(args.scene);
  sim::ChannelOptions channel;
  ApplySets(args.sets, &scene, &channel);
  const sim::RobotModel robot = sim::LoadRobot(args.robot.empty() ? sim::DefaultRobotPath() : args.robot, args.tag_link);

  sim::GeneratorOptions options;
  options.layout = args.anchors;
  options.trajectory = args.trajectory;
  options.duration_s = args.duration_s;
  options.rate_hz = args.rate_hz;
  options.seed = args.seed;
  sim::Generator gen(scene, robot, channel, options);

  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<TickSink> sink;
  if (args.format == "csv") {
    sink = std::make_unique<CsvSink>(args.out);
  } else {
    sink = std::make_unique<LinkTrackSink>(args.out, gen.layout().anchors);
  }
  sim::Tick tick;
  long done = 0;
  const long progress_every = std::max<long>(1, gen.num_ticks() / 10);
  const bool progress = !args.quiet && gen.num_ticks() >= 50000;
  while (gen.Next(&tick)) {
    sink->Write(tick);
    if (progress && ++done % progress_every == 0) {
      std::fprintf(stderr, "generate: %3.0f %% (t = %.1f s)\n", 100.0 * done / gen.num_ticks(), tick.t_s);
    }
  }
  sink->Commit();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet) PrintSummary(args, scene, gen, wall_s);
}

}  // namespace

void AddGenerateCommand(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "Simulate a run and write LOS/NLOS-labelled ranges and RSSI");
  cmd->footer(
      "Moves the robot along a trajectory in a scene at the tick rate, ray-casts every anchor through the Bullet\n"
      "world (walls, obstacles, walking people, the robot's own body) and writes what the module reports, one row\n"
      "per anchor heard per tick, with ground truth and the los / nlos_soft / nlos_hard label. A summary goes to\n"
      "stderr. Examples:\n"
      "  uwbsim generate --scene office --trajectory train_los --duration 300 --out office_los.csv\n"
      "  uwbsim generate --scene corridor --anchors 9 --seed 3 --set nlos_bias_scale=2 --out corridor_9.csv\n"
      "  uwbsim generate --scene lobby --format linktrack --out lobby.bin");
  cmd->add_option("--scene", args->scene, "Built-in scene (office, lobby, corridor) or a scene YAML file")->required();
  cmd->add_option("--anchors", args->anchors, "Anchor layout name (default: the scene's default_layout)");
  cmd->add_option("--trajectory", args->trajectory, "Trajectory name (default: the scene's default_trajectory)");
  cmd->add_option("--duration", args->duration_s, "Seconds to simulate; 0 = one lap of the trajectory")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--rate", args->rate_hz, "Tick rate in Hz (the paper's LinkTrack: 50)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--seed", args->seed, "Noise seed: the same seed gives byte-identical output")->capture_default_str();
  cmd->add_option("--set", args->sets,
                  "Override a parameter, key=value, repeatable: a channel key (e.g. nlos_bias_scale=2, sigma_los_m=0.05,\n"
                  "anchor_offset.3=0.1; see sim/README.md) or material.<name>.<relative_permittivity|\n"
                  "attenuation_db_per_m|reflection_loss_db>");
  cmd->add_option("--robot", args->robot, "Robot URDF (default: robots/diff_drive.urdf)");
  cmd->add_option("--tag-link", args->tag_link, "URDF link carrying the UWB tag")->capture_default_str();
  cmd->add_option("--format", args->format, "Output format: csv (measurements with ground truth) or linktrack\n"
                  "(NodeFrame2 frames, one per tick; anchor positions go to <out>.anchors.yaml)")->capture_default_str();
  cmd->add_option("--out", args->out, "Output file; written to a temporary name and renamed when complete")->required();
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args] { RunGenerate(*args); });
}

}  // namespace uwb::apps

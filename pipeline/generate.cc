#include "pipeline/generate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/linktrack.h"
#include "core/measurement_csv.h"
#include "core/measurement_table.h"
#include "core/sha256.h"
#include "core/text.h"
#include "io/linktrack_log.h"
#include "io/ros2_bag.h"
#include "pipeline/internal/tag_report.h"
#include "pipeline/jobs.h"
#include "pipeline/preflight.h"
#include "sim/channel_model.h"
#include "sim/generator.h"
#include "sim/robot.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace uwb::pipeline {
namespace {

// The one generator key a set may carry: "diffraction" 0/1 (the physics ablation of bench/fidelity).
bool ApplyGeneratorSet(const std::string& key, const std::string& value, bool* diffraction) {
  if (key != "diffraction") return false;
  if (value != "0" && value != "1") core::ThrowInputError("set " + key + "=" + value, "expected 0 or 1");
  if (diffraction != nullptr) *diffraction = value == "1";
  return true;
}

// Applies every set to the scene (material.*), the generator (diffraction) or the channel options;
// unknown keys fail.
void ApplySets(const std::vector<std::pair<std::string, std::string>>& sets, sim::Scene* scene,
               sim::ChannelOptions* channel, bool* diffraction = nullptr) {
  for (const auto& [key, value] : sets) {
    if (sim::ApplySceneOverride(scene, key, value)) continue;
    if (ApplyGeneratorSet(key, value, diffraction)) continue;
    std::string why;
    if (!channel->Set(key, value, &why)) core::ThrowInputError("set " + key + "=" + value, why);
  }
  std::string why;
  if (!channel->IsValid(&why)) core::ThrowInputError("set", why);
}

// Domain randomization (issue 10): the parameters that differ from site to site and from module to
// module, drawn per run and per anchor from the run's seed. Each range and its source is in sim/README.md
// ("Domain randomization"); the draws are keys of the channel options and the scene's material table, so
// they are applied (and recorded) exactly as --set values are.
class Randomizer {
 public:
  explicit Randomizer(uint64_t seed) : rng_(seed ^ 0x5DEECE66D2F1A3B7ULL) {}
  double Uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double Normal(double sd) {
    // Box-Muller on our own uniforms, so the draws are fixed by the seed on every standard library.
    const double u1 = 1.0 - Uniform(0.0, 1.0), u2 = Uniform(0.0, 1.0);
    return sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 rng_;
};

// Rounded to `quantum` (a power of ten) through its decimal text, so that the value recorded in the
// sidecar is short (0.0409, not 0.040900000000000006) and is exactly the one applied.
double Round(double value, double quantum) {
  char buffer[64];
  const int decimals = std::max(0, static_cast<int>(std::lround(-std::log10(quantum))));
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return std::strtod(buffer, nullptr);
}

std::vector<std::pair<std::string, double>> DrawRandomization(uint64_t seed, const sim::Scene& scene,
                                                              const sim::AnchorLayout& layout) {
  Randomizer r(seed);
  const sim::ChannelOptions defaults;
  std::vector<std::pair<std::string, double>> draws;
  // Path-loss exponent: IEEE 802.15.4a LOS exponents 1.20 (industrial) .. 1.79 (residential) around their
  // mean 1.60 (Molisch et al. 2006, Table I): both slopes scaled by 0.75 .. 1.12.
  const double slope_scale = r.Uniform(0.75, 1.12);
  draws.emplace_back("fp_slope", Round(defaults.fp_slope * slope_scale, 1e-4));
  draws.emplace_back("mp_slope", Round(defaults.mp_slope * slope_scale, 1e-4));
  // Multipath richness of the site: the diffuse energy +-3 dB (assumption, sim/README.md).
  draws.emplace_back("mp_richness_db", Round(r.Uniform(-3.0, 3.0), 0.01));
  // Noise level: the fast LOS range noise x 0.75 .. 1.5 (assumption bounded by Hanyang's fit) and the
  // first-path shadowing x 0.8 .. 1.2.
  draws.emplace_back("sigma_los_m", Round(defaults.sigma_los_m * r.Uniform(0.75, 1.5), 1e-5));
  const double shadow_scale = r.Uniform(0.8, 1.2);
  draws.emplace_back("fp_sigma_los_db", Round(defaults.fp_sigma_los_db * shadow_scale, 0.01));
  draws.emplace_back("fp_sigma_nlos_db", Round(defaults.fp_sigma_nlos_db * shadow_scale, 0.01));
  // Material losses: each scene material's attenuation x 0.7 .. 1.4 (ITU-R P.2040-1 Table 3: conductivity
  // ~ f^d, concrete d = 0.78, so DW1000 channels 1..5 (3.5..6.5 GHz) span x0.9..x1.46 of channel 2; plus
  // the spread between samples of one material).
  for (const sim::Material& m : scene.materials) {
    if (m.attenuation_db_per_m <= 0.0) continue;
    draws.emplace_back("material." + m.name + ".attenuation_db_per_m",
                       Round(m.attenuation_db_per_m * r.Uniform(0.7, 1.4), 0.01));
  }
  // Per anchor: antenna delay offset = module-to-module spread N(0, 0.023 m) (Hanyang per-anchor medians,
  // tools/fit_channel.py) + one site temperature offset, +-10 degC at 2.15 mm/degC (DW1000 User Manual
  // section 8.3); antenna gain +-3 dB (assumption).
  const double temperature_m = r.Uniform(-0.0215, 0.0215);
  for (const core::Anchor& a : layout.anchors) {
    draws.emplace_back("anchor_offset." + std::to_string(a.id), Round(temperature_m + r.Normal(0.023), 1e-4));
    draws.emplace_back("anchor_gain_db." + std::to_string(a.id), Round(r.Uniform(-3.0, 3.0), 0.01));
  }
  return draws;
}

// Where ticks go: the measurement CSV, or a LinkTrack NodeFrame2 stream with its anchor sidecar.
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void Write(const sim::Tick& tick) = 0;
  virtual void Commit(const Messages& messages) = 0;
};

class CsvSink : public TickSink {
 public:
  explicit CsvSink(const std::string& path) : writer_(path) {}
  void Write(const sim::Tick& tick) override {
    for (const sim::GeneratedRow& row : tick.rows) writer_.Write(row.measurement, row.truth);
  }
  void Commit(const Messages&) override { writer_.Commit(); }

 private:
  core::MeasurementCsvWriter writer_;
};

// The rows as the measurement CSV holds them, kept in memory as its columns (GenerateTable).
class TableSink : public TickSink {
 public:
  explicit TableSink(core::MeasurementTableBuilder* builder) : builder_(*builder) {}
  void Write(const sim::Tick& tick) override {
    for (const sim::GeneratedRow& row : tick.rows) {
      core::Measurement m = row.measurement;
      core::GroundTruth g = row.truth;
      double rssd_db = core::kNaN;
      core::RoundAsMeasurementCsv(&m, &g, &rssd_db);
      builder_.Add(m, g, core::kNaN, rssd_db);
    }
  }
  void Commit(const Messages&) override {}

 private:
  core::MeasurementTableBuilder& builder_;
};

// One frame per tick with the anchors heard as nodes. Frames carry no ground truth: the labels stay
// in the simulator, as with a real tag.
// pos_3d is the tag's own report (internal::TagPositionReport), never the truth.
class LinkTrackSink : public TickSink {
 public:
  LinkTrackSink(const std::string& path, const std::vector<core::Anchor>& anchors, TagPositionMode pos_mode,
                double tag_z_m)
      : writer_(path), reported_(pos_mode, tag_z_m) {
    writer_.SetAnchors(anchors);
  }
  void Write(const sim::Tick& tick) override {
    measurements_.clear();
    for (const sim::GeneratedRow& row : tick.rows) measurements_.push_back(row.measurement);
    writer_.WriteTick(tick.t_s, reported_.Next(measurements_), measurements_);
  }
  void Commit(const Messages& messages) override {
    writer_.Commit();
    messages.Note("generate: " + std::to_string(writer_.frames_written()) + " LinkTrack frames, " +
                  std::to_string(writer_.nodes_written()) + " nodes; anchor positions in " + writer_.sidecar_path());
  }

 private:
  io::LinkTrackWriter writer_;
  internal::TagPositionReport reported_;
  std::vector<core::Measurement> measurements_;
};

// A ROS 2 bag (io::Ros2BagWriter): a NodeFrame2 per tick (pos_3d the tag's own report), the true pose and
// the labels on their own topics, the anchors on /tf_static.
class McapSink : public TickSink {
 public:
  McapSink(const std::string& path, const io::Ros2BagWriterOptions& options, const std::vector<core::Anchor>& anchors,
           TagPositionMode pos_mode, double tag_z_m)
      : writer_(path, options), reported_(pos_mode, tag_z_m) {
    writer_.SetAnchors(anchors);
  }
  void Write(const sim::Tick& tick) override {
    measurements_.clear();
    truth_.clear();
    for (const sim::GeneratedRow& row : tick.rows) {
      measurements_.push_back(row.measurement);
      truth_.push_back(row.truth);
    }
    const Eigen::Matrix3d R_WR = tick.X_WR.rotation();
    const double yaw_rad = std::atan2(R_WR(1, 0), R_WR(0, 0));
    writer_.SetRobotPose(tick.X_WR);
    writer_.WriteTick(tick.t_s, reported_.Next(measurements_), measurements_, truth_, tick.p_WT, yaw_rad);
  }
  void Commit(const Messages& messages) override {
    writer_.Commit();
    messages.Note("generate: " + std::to_string(writer_.ticks_written()) + " ticks, " +
                  std::to_string(writer_.messages_written()) + " messages in the ROS 2 bag");
  }

 private:
  io::Ros2BagWriter writer_;
  internal::TagPositionReport reported_;
  std::vector<core::Measurement> measurements_;
  std::vector<core::GroundTruth> truth_;
};

// The bag's "uwbsim" metadata record: the run as its sidecar describes it (seed, scene, layout, the sets
// and draws), every channel parameter the run used (key=value lines), and the version.
std::map<std::string, std::string> BagMetadata(const io::RunMetadata& meta, const sim::ChannelOptions& options) {
  std::string channel;
  for (const auto& [key, value] : options.Values()) channel += key + "=" + core::FormatG(value, 17) + "\n";
  return {{"uwbsim_version", meta.uwbsim_version},
          {"scene", meta.scene},
          {"layout", meta.layout},
          {"trajectory", meta.trajectory},
          {"seed", std::to_string(meta.seed)},
          {"rate_hz", core::FormatG(meta.rate_hz, 17)},
          {"channel_parameters", channel},
          {"run_metadata_json", io::FormatRunMetadata(meta)}};
}

std::string Format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* fmt, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

std::vector<std::string> Summary(const GenerateOptions& options, const sim::Scene& scene, const sim::Generator& gen, double wall_s) {
  const sim::GeneratorSummary& s = gen.summary();
  const long attempts = s.rows + s.lost;
  auto pct = [&](long n) { return attempts > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(attempts) : 0.0; };
  auto count = [&](core::Condition c) {
    const auto it = s.rows_by_condition.find(c);
    return it == s.rows_by_condition.end() ? 0L : it->second;
  };
  std::vector<std::string> lines;
  lines.push_back(Format("generate: scene %s, layout %s (%zu anchors), trajectory %s, %.2f s at %.0f Hz, seed %llu",
                            scene.name.c_str(), gen.layout().name.c_str(), gen.layout().anchors.size(),
                            gen.trajectory().name.c_str(), gen.duration_s(), options.rate_hz,
                            static_cast<unsigned long long>(options.seed)));
  lines.push_back(Format("  ticks %ld, ranges written %ld, no signal %ld (%.1f %%)", s.ticks, s.rows, s.lost, pct(s.lost)));
  // Availability is a share of time: ticks, not anchor-ticks (a tick with no row at all counts, as none).
  auto tick_pct = [&](long n) { return s.ticks > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(s.ticks) : 0.0; };
  lines.push_back(Format("  ticks with >= 3 anchors heard %ld (%.1f %%), with >= 3 LOS anchors heard %ld (%.1f %%)",
                        s.ticks_3_heard, tick_pct(s.ticks_3_heard), s.ticks_3_los, tick_pct(s.ticks_3_los)));
  lines.push_back(Format("  los %ld (%.1f %%), nlos_soft %ld (%.1f %%), nlos_hard %ld (%.1f %%)", count(core::Condition::kLos),
                        pct(count(core::Condition::kLos)), count(core::Condition::kNlosSoft),
                        pct(count(core::Condition::kNlosSoft)), count(core::Condition::kNlosHard),
                        pct(count(core::Condition::kNlosHard))));
  std::string per_anchor = "  per anchor (heard / no signal):";
  for (const core::Anchor& a : gen.layout().anchors) {
    const auto heard = s.rows_by_anchor.count(a.id) ? s.rows_by_anchor.at(a.id) : 0L;
    const auto lost = s.lost_by_anchor.count(a.id) ? s.lost_by_anchor.at(a.id) : 0L;
    per_anchor += Format(" %d:%ld/%ld", a.id, heard, lost);
  }
  lines.push_back(per_anchor);
  lines.push_back(Format("  wrote %s in %.2f s (%.0f ranges/s, %.0fx real time)", options.out.c_str(), wall_s,
                         wall_s > 0 ? static_cast<double>(s.rows) / wall_s : 0.0,
                         wall_s > 0 ? gen.duration_s() / wall_s : 0.0));
  return lines;
}

// A non-looping trajectory stops at its last waypoint; a longer run parks the robot there for the rest.
void WarnIfParked(const GenerateOptions& options, const sim::Generator& gen, const Messages& messages) {
  const sim::Trajectory& t = gen.trajectory();
  if (t.loop || options.duration_s <= 0.0) return;  // 0: one lap, which never outlasts the path
  const double path_s = sim::TrajectoryFollower(t).LapDuration();
  const double parked_s = gen.duration_s() - path_s;
  if (parked_s <= 1.0 / options.rate_hz) return;  // within a tick of the end: nothing parks
  const Eigen::Vector2d& last = t.waypoints_W.back();
  messages.Warn(Format("generate: warning: duration_s %.6g s outlasts trajectory %s, which does not loop (loop: false): it "
                       "reaches its last waypoint (%.4g, %.4g) at %.1f s, so the robot stands parked there for the last "
                       "%.1f s (%.0f %% of the run); set loop: true on it to drive it again, or a duration of at most %.1f s",
                       gen.duration_s(), t.name.c_str(), last.x(), last.y(), path_s, parked_s,
                       100.0 * parked_s / gen.duration_s(), path_s));
}

}  // namespace

void LimitPeople(int people, sim::Scene* scene) {
  if (people < 0) return;
  const size_t available = scene->people.size();
  if (static_cast<size_t>(people) > available) {
    core::ThrowInputError("people", "scene " + scene->name + " has " + std::to_string(available) +
                                        " walking " + (available == 1 ? "person" : "people") + "; expected 0.." +
                                        std::to_string(available) + ", got " + std::to_string(people));
  }
  scene->people.resize(static_cast<size_t>(people));
}

const char* DataFormatName(DataFormat format) {
  switch (format) {
    case DataFormat::kCsv: return "csv";
    case DataFormat::kLinkTrack: return "linktrack";
    case DataFormat::kMcap: return "mcap";
  }
  return "csv";
}

DataFormat RunFileFormat(const std::string& name) {
  return name == DataFormatName(DataFormat::kMcap) ? DataFormat::kMcap : DataFormat::kCsv;
}

bool GenerateOptions::IsValid(std::string* why) const {
  if (scene.empty()) {
    *why = "scene: expected a built-in scene name or a scene YAML file";
    return false;
  }
  if (out.empty()) {
    *why = "out: expected an output file";
    return false;
  }
  if (people < -1) {
    *why = "people: expected a number of walking people >= 0 (-1 = all of the scene's)";
    return false;
  }
  if (!(anchor_position_error_m >= 0.0 && anchor_position_error_m <= 1000.0)) {
    *why = "anchor_position_error_m: expected a survey error in [0, 1000] m";
    return false;
  }
  if (!JobsValid(jobs, why)) return false;
  if (format == DataFormat::kMcap && !mcap.IsValid(why)) {
    *why = "mcap." + *why;
    return false;
  }
  return true;
}

void CheckSet(const sim::Scene& scene, const std::string& key, const std::string& value) {
  sim::Scene copy = scene;
  sim::ChannelOptions channel;
  ApplySets({{key, value}}, &copy, &channel, /*diffraction=*/nullptr);
}

std::pair<std::string, std::string> ParseSet(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) core::ThrowInputError("set " + text, "expected key=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

// Bytes per CSV row for the estimate: the widest data rows of 20 s office, lobby and corridor runs were
// 111..123 bytes (mean ~105; reflection columns filled), so 200 leaves room for positions of hundreds of
// metres and keeps the estimate an upper bound.
constexpr double kCsvMaxBytesPerRow = 200.0;

// An upper bound on the bytes of a run of `ticks` ticks with `anchors` anchors: every anchor heard at every
// tick (a CSV row each, or one NodeFrame2 frame per tick with a node per anchor).
// A bag's tick is three messages (NodeFrame2, pose, labels), each a 31-byte Message record header plus a
// 16-byte MessageIndex entry, and CDR bodies of at most 120 bytes (NodeFrame2 fixed part), 112 (pose with
// "map") and 20 + 16 bytes per node (NodeFrame2) and 32 per label: 512 + 64 per anchor bounds that
// uncompressed, and compression only shrinks it.
constexpr double kMcapMaxBytesPerTick = 512.0;
constexpr double kMcapMaxBytesPerAnchor = 64.0;

double OutputBytesBound(DataFormat format, long ticks, size_t anchors) {
  const auto n = static_cast<double>(anchors);
  double per_tick = 0.0;
  switch (format) {
    case DataFormat::kCsv: per_tick = kCsvMaxBytesPerRow * n; break;
    case DataFormat::kLinkTrack:
      per_tick = static_cast<double>(core::kNodeFrame2MinBytes) + static_cast<double>(core::kNodeFrame2NodeBytes) * n;
      break;
    case DataFormat::kMcap: per_tick = kMcapMaxBytesPerTick + kMcapMaxBytesPerAnchor * n; break;
  }
  return per_tick * static_cast<double>(ticks);
}

// Bytes a row of GenerateTable's table takes: 17 float64 and 2 int64 columns and the condition code.
constexpr double kTableBytesPerRow = 19 * 8 + 1;

// Refuses a run whose output cannot fit the file system it goes to, before anything is written. A device
// or pipe (/dev/null) takes any size.
void CheckRoomFor(const GenerateOptions& options, const sim::Generator& gen) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(options.out, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) return;
  const size_t anchors = gen.surveyed_anchors().size();
  CheckDiskSpace(OutputBytesBound(options.format, gen.num_ticks(), anchors), options.out, "out",
                 Format("a run of %.0f s at %g Hz with %zu anchors", gen.duration_s(), options.rate_hz, anchors));
}

}  // namespace

namespace {

// Generate, or with `table` GenerateTable: the rows go there, and nothing is written.
GenerateReport GenerateInto(const GenerateOptions& options, const Messages& messages, core::MeasurementTable* table) {
  const bool in_memory = table != nullptr;
  std::string why;
  GenerateOptions check = options;
  if (in_memory) check.out = "-";  // no file is written
  if (!check.IsValid(&why)) core::ThrowInputError("generate options", why);
  sim::Scene scene = options.loaded_scene ? *options.loaded_scene : sim::LoadScene(options.scene);
  if (options.extra_layout) {
    for (const sim::AnchorLayout& l : scene.layouts) {
      if (l.name == options.extra_layout->name) {
        core::ThrowInputError("layout", "scene " + scene.name + " already has a layout '" + l.name +
                                            "': a planned layout needs another name");
      }
    }
    scene.layouts.push_back(*options.extra_layout);
  }
  LimitPeople(options.people, &scene);
  sim::ChannelOptions channel;
  std::vector<std::pair<std::string, double>> draws;
  if (options.randomize) {
    // Drawn before the run's own sets, which then win over a drawn value of the same key.
    draws = DrawRandomization(options.seed, scene, scene.Layout(options.layout.empty() ? scene.default_layout : options.layout));
    std::vector<std::pair<std::string, std::string>> as_sets;
    for (const auto& [key, value] : draws) as_sets.emplace_back(key, core::FormatG(value, 17));
    ApplySets(as_sets, &scene, &channel);
  }
  bool diffraction = sim::GeneratorOptions{}.diffraction;
  ApplySets(options.sets, &scene, &channel, &diffraction);
  const sim::RobotModel robot =
      sim::LoadRobot(options.robot_urdf.empty() ? sim::DefaultRobotPath() : options.robot_urdf, options.tag_link);

  sim::GeneratorOptions generator_options;
  generator_options.layout = options.layout;
  generator_options.trajectory = options.trajectory;
  generator_options.duration_s = options.duration_s;
  generator_options.rate_hz = options.rate_hz;
  generator_options.seed = options.seed;
  generator_options.escort = options.escort;
  generator_options.diffraction = diffraction;
  generator_options.anchor_position_error_m = options.anchor_position_error_m;
  static_assert(kMaxJobs <= sim::kMaxThreads);
  generator_options.threads = ThreadsForJobs(options.jobs);
  sim::Generator gen(scene, robot, channel, generator_options);
  // The rows the run may give: an anchor heard on every tick.
  const size_t max_rows = static_cast<size_t>(gen.num_ticks()) * gen.surveyed_anchors().size();
  if (in_memory) {
    // The table's columns for all of them, before any is made.
    CheckMemory(static_cast<double>(max_rows) * kTableBytesPerRow,
                Format("generate: a table of up to %zu rows (%.0f s at %g Hz with %zu anchors)", max_rows,
                       gen.duration_s(), options.rate_hz, gen.surveyed_anchors().size()));
  } else {
    CheckRoomFor(options, gen);
  }
  WarnIfParked(options, gen, messages);

  GenerateReport report;
  io::RunMetadata& meta = report.metadata;
  meta.uwbsim_version = Version();
  meta.scene = scene.name;
  meta.scene_source = options.scene;
  meta.layout = gen.layout().name;
  meta.trajectory = gen.trajectory().name;
  meta.seed = options.seed;
  meta.duration_s = gen.duration_s();
  meta.rate_hz = options.rate_hz;
  // The generator's own schedule (tick k at tick_time_s(k) = t0 + k / rate), so `localize` can count the
  // ticks where no anchor was heard, which leave no row.
  meta.tick_count = gen.num_ticks();
  meta.t0_s = gen.tick_time_s(0);
  meta.sets = options.sets;
  meta.randomized = options.randomize;
  meta.escort = options.escort;
  meta.randomization = draws;
  meta.people = static_cast<int>(scene.people.size());
  meta.anchor_position_error_m = options.anchor_position_error_m;
  // Relative for the built-in robot, so the sidecar's bytes do not depend on where uwbsim is checked out.
  meta.robot_urdf = options.robot_urdf.empty() ? "robots/diff_drive.urdf" : options.robot_urdf;
  meta.tag_link = robot.tag_link;
  // The base frame sits on the floor (sim::BasePose), so the tag link's height in the base frame is its
  // height in W all run long.
  meta.tag_z_m = robot.X_RT.translation().z();
  meta.data_format = DataFormatName(in_memory ? DataFormat::kCsv : options.format);

  const auto start = std::chrono::steady_clock::now();
  // The sidecar's temporary is opened first, so a place where it cannot go (a directory in the way,
  // no write access) fails before any data is written; it is committed right after the data.
  std::unique_ptr<core::AtomicFile> meta_file;
  if (!in_memory && io::CanHaveRunMetadata(options.out)) {
    report.metadata_path = io::RunMetadataPath(options.out);
    meta_file = std::make_unique<core::AtomicFile>(report.metadata_path);
  }
  std::unique_ptr<TickSink> sink;
  std::optional<core::MeasurementTableBuilder> builder;
  if (in_memory) {
    builder.emplace(core::MeasurementCsvSchemaColumns(),
                    "generated " + scene.name + " " + gen.trajectory().name + " seed " + std::to_string(options.seed),
                    max_rows);
    sink = std::make_unique<TableSink>(&*builder);
  } else if (options.format == DataFormat::kCsv) {
    sink = std::make_unique<CsvSink>(options.out);
  } else if (options.format == DataFormat::kMcap) {
    io::Ros2BagWriterOptions bag = options.mcap;
    bag.library = std::string("uwbsim ") + Version();
    bag.tag_frame = meta.tag_link;
    bag.metadata = BagMetadata(meta, channel);
    sink = std::make_unique<McapSink>(options.out, bag, gen.surveyed_anchors(), options.linktrack_pos, meta.tag_z_m);
  } else {
    sink = std::make_unique<LinkTrackSink>(options.out, gen.surveyed_anchors(), options.linktrack_pos, meta.tag_z_m);
  }
  sim::Tick tick;
  long done = 0;
  const long progress_every = std::max<long>(1, gen.num_ticks() / 10);
  const bool progress = gen.num_ticks() >= 50000;
  while (gen.Next(&tick)) {
    sink->Write(tick);
    if (progress && ++done % progress_every == 0) {
      messages.Progress(Format("generate: %3.0f %% (t = %.1f s)", 100.0 * done / gen.num_ticks(), tick.t_s));
    }
  }
  sink->Commit(messages);
  if (in_memory) *table = builder->Finish();
  if (meta_file) {  // none beside a device or pipe (/dev/null, a FIFO)
    meta.data = core::DigestFile(options.out);  // the sidecar vouches for these bytes (resume, merge)
    meta_file->Write(io::FormatRunMetadata(meta));
    meta_file->Commit();
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.rows = gen.summary().rows;
  report.ticks = gen.summary().ticks;
  report.ticks_3_heard = gen.summary().ticks_3_heard;
  report.ticks_3_los = gen.summary().ticks_3_los;
  report.summary_lines = Summary(options, scene, gen, report.wall_s);
  return report;
}

}  // namespace

GenerateReport Generate(const GenerateOptions& options, const Messages& messages) {
  return GenerateInto(options, messages, nullptr);
}

GeneratedTable GenerateTable(const GenerateOptions& options, const Messages& messages) {
  GeneratedTable out;
  out.report = GenerateInto(options, messages, &out.table);
  return out;
}

}  // namespace uwb::pipeline

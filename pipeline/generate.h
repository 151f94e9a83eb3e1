#pragma once
// Generating a run: the Bullet world along a trajectory, written as the measurement CSV or a LinkTrack
// NodeFrame2 stream, with the run metadata sidecar `<out>.meta.json` beside it (io/run_metadata.h).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/measurement_table.h"
#include "io/ros2_bag.h"
#include "io/run_metadata.h"
#include "pipeline/messages.h"
#include "sim/robot.h"
#include "sim/scene.h"

namespace uwb::pipeline {

enum class DataFormat { kCsv, kLinkTrack, kMcap };
// "csv", "linktrack", "mcap" (the run metadata's data_format).
const char* DataFormatName(DataFormat format);
// The format of a run file named as a recipe's `format:` or an experiment's `runs_format:` (io checks the
// name is csv or mcap): kMcap for "mcap", kCsv otherwise.
DataFormat RunFileFormat(const std::string& name);

// What a LinkTrack NodeFrame2 frame (a stream's or a bag's) carries as the tag's own position, pos_3d.
// Never the truth: a real tag reports its own on-board estimate. The truth goes only to the CSV and to a
// bag's ground-truth topic.
enum class TagPositionMode {
  kNwls,  // the tag's own unweighted least-squares fix from the tick's ranges (pipeline/internal/tag_report.h)
  kZero,  // (0, 0, 0), as a tag whose positioning is off (LinkTrack's ranging-only use)
};

struct GenerateOptions {
  std::string scene;                 // built-in name (sim::BuiltInSceneNames) or a scene YAML path
  std::string layout;                // anchor layout; empty = the scene's default_layout
  // A planned layout added to the scene's own before the run (sim::LoadAnchorLayoutFile reads and checks
  // one); `layout` selects it by name. Its name must not be one of the scene's layouts.
  std::optional<sim::AnchorLayout> extra_layout;
  // The scene already parsed (the Python module's Scene, which pickles as its YAML text); when set, it is
  // the run's scene and `scene` only names it in the run metadata.
  std::shared_ptr<const sim::Scene> loaded_scene;
  std::string trajectory;            // empty = the scene's default_trajectory
  double duration_s = 0.0;           // 0 = one lap of the trajectory
  double rate_hz = 50.0;             // tick rate; the paper's LinkTrack ranges at 50 Hz (Section IV-A1)
  uint64_t seed = 1;                 // the same seed gives byte-identical output
  // Overrides, in order: channel keys (sim/README.md) and material.<name>.<field> scene keys.
  std::vector<std::pair<std::string, std::string>> sets;
  std::string robot_urdf;            // empty = robots/diff_drive.urdf
  std::string tag_link = sim::kDefaultTagLink;  // URDF link carrying the tag
  // Domain randomization: draw, per run and per anchor, the parameters that differ between sites and
  // modules (path-loss slopes, multipath richness, noise, material losses, antenna delay and gain; ranges
  // and sources in sim/README.md, "Domain randomization"), from `seed`, recorded in the run metadata's
  // `randomization`. Applied before `sets`, so an explicit set wins.
  bool randomize = false;
  // An operator walks with the robot (sim::GeneratorOptions::escort): people near the tag. Recorded in
  // the run metadata.
  bool escort = false;
  // Walking people: the first `people` of the scene's (in its YAML order); -1 = all of them. More than
  // the scene has is an error naming how many it has. Recorded in the run metadata.
  int people = -1;
  // Survey error of the anchor positions, metres (sim::GeneratorOptions::anchor_position_error_m): the
  // rays run to the true anchors, the written anchor_x/y/z (and a LinkTrack stream's anchor sidecar)
  // carry positions moved horizontally by exactly this much, each anchor in its own direction drawn from
  // `seed`. Recorded in the run metadata. Random packet loss is the channel key packet_loss_probability.
  double anchor_position_error_m = 0.0;
  // Threads casting the rays (sim::GeneratorOptions::threads), 0..64, 0 = one per core (ThreadsForJobs).
  // The output does not depend on it.
  int jobs = 1;
  DataFormat format = DataFormat::kCsv;
  TagPositionMode linktrack_pos = TagPositionMode::kNwls;  // pos_3d of linktrack frames and mcap NodeFrame2 messages
  // format mcap: compression, NodeFrame2 package, topics and the epoch of t = 0 (io/ros2_bag.h). Its
  // library and metadata are Generate's own.
  io::Ros2BagWriterOptions mcap;
  std::string out;                   // output file; written to a temporary name and renamed when complete

  // False with the reason for an empty scene or out, people < -1, a negative or non-finite survey error, or
  // jobs outside 0..64.
  bool IsValid(std::string* why) const;
};

struct GenerateReport {
  io::RunMetadata metadata;  // as written to <out>.meta.json
  std::string metadata_path;
  std::vector<std::string> summary_lines;  // the human summary, a line each (counts per condition and anchor, speed)
  long rows = 0;
  // Ticks run, and of them those with >= 3 anchors heard and with >= 3 LOS anchors heard
  // (sim::GeneratorSummary::ticks_3_heard, ticks_3_los); the summary prints their shares.
  long ticks = 0;
  long ticks_3_heard = 0;
  long ticks_3_los = 0;
  double wall_s = 0.0;
};

// Runs the whole generation. Progress lines (every 10 % for long runs) and the LinkTrack frame count go
// to messages.note; a warning goes to messages.warning when `duration_s` outlasts a trajectory that does
// not loop (naming how long the robot stands parked at its last waypoint). Throws core::InputError for a bad scene, robot, key or value (naming the field; a
// --set key is named "set <key>").
GenerateReport Generate(const GenerateOptions& options, const Messages& messages = {});

struct GeneratedTable {
  GenerateReport report;       // metadata as the sidecar would hold it (data_format "csv"); metadata_path empty
  core::MeasurementTable table;  // every column of the CSV's schema
};

// Runs the generation as Generate does, into memory: the columns a CSV of the run holds
// (core::ToMeasurementTable's), its values rounded as the CSV's writer prints them
// (core::RoundAsMeasurementCsv), so they equal that CSV read back. Nothing is written: options.out and
// options.format are not used. Throws as Generate.
GeneratedTable GenerateTable(const GenerateOptions& options, const Messages& messages = {});

// Checks one override as Generate applies it (a scene material key, the generator's "diffraction" 0/1, or
// a channel key with a valid value), without running anything. Throws core::InputError naming the key.
void CheckSet(const sim::Scene& scene, const std::string& key, const std::string& value);

// Keeps the first `people` walking people of the scene (-1: all). Throws core::InputError "people: scene
// <name> has N walking people; expected 0..N, got M" for more than it has.
void LimitPeople(int people, sim::Scene* scene);

// Parses "key=value" (as --set gives it). Throws core::InputError "set <text>: expected key=value".
std::pair<std::string, std::string> ParseSet(const std::string& text);

}  // namespace uwb::pipeline

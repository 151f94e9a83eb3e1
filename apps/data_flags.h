#pragma once
// The flags every command that reads measurement rows shares (what to do with an invalid row; which
// topic and anchors of a ROS 2 bag), and those of every command that writes a run as a bag.
#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "core/csv.h"
#include "io/ros2_bag.h"

namespace uwb::apps {

// --skip-invalid-rows and --max-invalid-fraction into `options` (core::InvalidRowOptions, whose IsValid
// the pipeline call checks).
inline void AddInvalidRowFlags(CLI::App* cmd, core::InvalidRowOptions* options) {
  cmd->add_flag("--skip-invalid-rows", options->skip,
                "drop CSV rows with a non-finite, empty, out-of-range or malformed field instead of refusing the\n"
                "file; prints one line counting them by reason (value ranges: core/README.md)");
  cmd->add_option("--max-invalid-fraction", options->max_fraction,
                  "with --skip-invalid-rows, still refuse a file when more than this share of its rows is invalid")
      ->capture_default_str();
}

// --topic and --anchors: how a ROS 2 bag (or, for --anchors, a LinkTrack stream) is read.
// `anchors_flag` false leaves out --anchors, for a command whose --anchors means something else (render).
inline void AddBagReadFlags(CLI::App* cmd, io::BagReadOptions* source, bool anchors_flag = true) {
  cmd->add_option("--topic", source->topic,
                  "a ROS 2 bag's NodeFrame2 topic (default: /nlink_linktrack_nodeframe2, or the bag's only\n"
                  "LinktrackNodeframe2 topic)");
  if (anchors_flag) {
    cmd->add_option("--anchors", source->anchors_path,
                    "anchor positions for a bag or LinkTrack stream, YAML in the LinkTrack sidecar form\n"
                    "(io/linktrack_log.h; default: the bag's /tf_static uwb_anchor_<id> frames, the stream's sidecar)");
  }
}

inline const std::vector<std::pair<std::string, io::McapCompression>>& McapCompressionNames() {
  static const std::vector<std::pair<std::string, io::McapCompression>> names = {
      {"zstd", io::McapCompression::kZstd}, {"lz4", io::McapCompression::kLz4}, {"none", io::McapCompression::kNone}};
  return names;
}

// The --format mcap flags: compression, NodeFrame2 package, topics, epoch (io::Ros2BagWriterOptions).
inline void AddBagWriterFlags(CLI::App* cmd, io::Ros2BagWriterOptions* bag) {
  cmd->add_option("--mcap-compression", bag->compression, "mcap: chunk compression, zstd, lz4 or none")
      ->transform(EnumNames(McapCompressionNames()))
      ->default_str(NameOf(McapCompressionNames(), bag->compression));
  cmd->add_option("--ros-msg-package", bag->ros_msg_package,
                  "mcap: the interface package of LinktrackNodeframe2, for a driver port that names it otherwise")
      ->capture_default_str();
  cmd->add_option("--nodeframe-topic", bag->topics.nodeframe, "mcap: the NodeFrame2 topic")->capture_default_str();
  cmd->add_option("--truth-topic", bag->topics.ground_truth, "mcap: the ground-truth pose topic (PoseStamped, frame map)")
      ->capture_default_str();
  cmd->add_option("--labels-topic", bag->topics.labels, "mcap: the LOS labels topic (uwbsim_msgs/msg/RangeLabels)")
      ->capture_default_str();
  cmd->add_option("--epoch-ns", bag->epoch_ns,
                  "mcap: the bag time of simulated t = 0, ns since the Unix epoch (every message's log and publish\n"
                  "time is this plus the simulated time)")
      ->check(IntegerIn(0, 2147483647L * 1000000000L - 1))
      ->capture_default_str();
}

}  // namespace uwb::apps

#pragma once
// A run as a ROS 2 bag (MCAP, rosbag2's default storage): what `uwbsim generate --format mcap` writes, and
// how `classify`, `localize`, `render` and `frames` read a bag, ours or a real robot's, as a measurement
// log. The container is io/mcap.h, the message bytes io/ros2_messages.h.
//
// Topics of a bag we write (defaults; BagTopics renames them):
//   /nlink_linktrack_nodeframe2  <package>/msg/LinktrackNodeframe2, one per tick: what a LinkTrack driver
//                                publishes (nodes = the anchors heard; pos_3d = the tag's own estimate)
//   /uwb/ground_truth            geometry_msgs/msg/PoseStamped, frame "map": the true tag pose per tick
//   /uwb/labels                  uwbsim_msgs/msg/RangeLabels: per anchor heard, LOS, condition, true range
//   /tf_static                   tf2_msgs/msg/TFMessage, once at the start: "map" -> "uwb_anchor_<id>"
//   /tf                          tf2_msgs/msg/TFMessage, per tick with a robot pose (SetRobotPose):
//                                "map" -> "base_link" -> the tag frame (the URDF's tag link)
// Every message's log time = publish time = header stamp (when it has one) = epoch_ns + the simulated
// time. A metadata record "uwbsim" carries the run (seed, scene, channel parameters, version, epoch_ns).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/measurement.h"
#include "io/mcap.h"

namespace uwb::io {

// Topic names of a run's bag.
struct BagTopics {
  std::string nodeframe = "/nlink_linktrack_nodeframe2";
  std::string ground_truth = "/uwb/ground_truth";
  std::string labels = "/uwb/labels";
  // False with *why unless each is a ROS 2 topic name: '/' then [A-Za-z0-9_/], no "//", no trailing '/',
  // no token starting with a digit; and all distinct and neither /tf_static nor /tf.
  bool IsValid(std::string* why) const;
};

// The anchor frame name in /tf_static: "uwb_anchor_<id>".
std::string AnchorFrameName(int anchor_id);

struct Ros2BagWriterOptions {
  McapCompression compression = McapCompression::kZstd;
  uint64_t chunk_size_bytes = 1 << 20;  // uncompressed bytes per chunk (McapWriterOptions)
  // The interface package of LinktrackNodeframe2: the community ROS 2 port's by default; another port's
  // name when it calls it something else. A ROS 2 package name: [a-z][a-z0-9_]*, no "__", no trailing '_'.
  std::string ros_msg_package = "nlink_parser_ros2_interfaces";
  BagTopics topics;
  uint64_t epoch_ns = 0;              // bag time of simulated t = 0, ns since the Unix epoch
  std::string base_frame = "base_link";  // the robot's frame on /tf (REP-105)
  std::string tag_frame = "uwb_tag";     // the tag's frame on /tf, child of base_frame: the URDF's tag link
  std::string library = "uwbsim";     // the MCAP header's library field (e.g. "uwbsim 0.1.0")
  uint8_t tag_id = 0;                 // NodeFrame2 id
  double voltage_v = 5.0;             // NodeFrame2 voltage
  std::map<std::string, std::string> metadata;  // entries of the "uwbsim" metadata record (epoch_ns is added)
  bool IsValid(std::string* why) const;
};

// Streams a run into a bag through io::McapWriter: nothing appears under `path` before Commit().
class Ros2BagWriter {
 public:
  // Throws core::InputError for invalid options or an output that cannot be written.
  Ros2BagWriter(const std::string& path, const Ros2BagWriterOptions& options);
  ~Ros2BagWriter();
  Ros2BagWriter(const Ros2BagWriter&) = delete;
  Ros2BagWriter& operator=(const Ros2BagWriter&) = delete;

  // The anchors for /tf_static (p_WA in W = "map", metres), written once before the first tick. Call
  // before the first WriteTick; without it /tf_static lists the anchors of the first tick's measurements.
  void SetAnchors(const std::vector<core::Anchor>& anchors);

  // The robot base's true pose X_WB (W = "map", metres) at the next WriteTick, which then also writes /tf:
  // map -> base_frame = X_WB, base_frame -> tag_frame = p_WT_true in the base frame (no rotation). A tick
  // without it has no /tf message.
  void SetRobotPose(const Eigen::Isometry3d& X_WB);
  // One tick at t_s (seconds >= 0): a NodeFrame2 with a node per measurement with a finite range (range,
  // powers as float32; pos_3d = p_WT_reported, the tag's own estimate), the true pose p_WT_true / yaw_rad
  // on the ground-truth topic (skipped when not finite), and the labels of `truth` (same size as
  // `measurements`) on the labels topic. Throws core::InputError for a negative or non-finite t_s, an
  // anchor id outside 0..255, more than 255 measurements, or a time past the int32 seconds of ROS time.
  void WriteTick(double t_s, const Eigen::Vector3d& p_WT_reported, const std::vector<core::Measurement>& measurements,
                 const std::vector<core::GroundTruth>& truth, const Eigen::Vector3d& p_WT_true, double yaw_rad);

  // Writes the metadata record and the summary, then renames onto `path`.
  void Commit();

  long ticks_written() const;
  long messages_written() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// How to read a bag as a measurement log.
struct BagReadOptions {
  // The NodeFrame2 topic; empty: /nlink_linktrack_nodeframe2, or else the one channel whose schema is a
  // LinktrackNodeframe2 (ros2::IsNodeFrame2Schema).
  std::string topic;
  // Anchor positions, a YAML file in the LinkTrack sidecar form (io/linktrack_log.h); empty: the bag's
  // /tf_static "uwb_anchor_<id>" frames, when it has them. A real bag has none: positions are then NaN
  // and a consumer that needs them (localize) refuses, naming --anchors.
  std::string anchors_path;
};

// The run metadata our bags carry (the "uwbsim" record's run_metadata_json, io/run_metadata.h's format),
// as text; nullopt for a bag without it (a real one). Throws as io::ReadMcap.
std::optional<std::string> BagRunMetadataJson(const std::string& path);

// Reads a bag into a log: one row per node of each intact NodeFrame2 message on the topic, t_s = its log
// time less the run's epoch_ns (our bags; a real bag's times stay since the Unix epoch), in seconds;
// range_m = dis, powers as stored; p_WA from the anchors; range_std_m NaN. Ground truth from the
// ground-truth and labels topics when the bag has them (matched by time and anchor id), unknown otherwise.
// *note (optional) gets one line: the messages read and what was skipped (damaged chunks, a truncated
// tail, undecodable messages). Throws core::InputError naming the file for damage before any intact
// message (io::ParseMcap), no NodeFrame2 topic (listing the topics there are), a topic whose schema is not
// a LinktrackNodeframe2, a bad anchors file, or no intact message with a range.
core::MeasurementLog ReadRos2BagLog(const std::string& path, const BagReadOptions& options = {},
                                    std::string* note = nullptr);

// ReadRos2BagLog on a bag already read (io::ParseMcap); `path` names it in messages.
core::MeasurementLog Ros2BagLogOf(const McapFile& bag, const std::string& path, const BagReadOptions& options = {},
                                  std::string* note = nullptr);

// What `uwbsim bag-info` prints: the file's size, profile, library, message count and time range (exact:
// seconds with 9 decimals, from the integer nanoseconds), a line saying how to set --epoch-ns when the
// times lie before 2000, one line per topic (type, message count, first and last time), the metadata
// records' names and keys, the attachments (name, media type, size, log and create times), then what
// reading skipped. Throws as io::ReadMcap (a bag cut before its first message included).
std::string FormatBagInfo(const std::string& path);

}  // namespace uwb::io

#include "io/ros2_bag.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <unordered_map>

#include "core/error.h"
#include "core/linktrack.h"
#include "io/internal/nodeframe_schema.h"
#include "io/linktrack_log.h"
#include "io/ros2_messages.h"

namespace uwb::io {

using core::ThrowInputError;

namespace {

constexpr char kTfStaticTopic[] = "/tf_static";
constexpr char kTfTopic[] = "/tf";
constexpr char kMapFrame[] = "map";
constexpr char kAnchorFramePrefix[] = "uwb_anchor_";
constexpr char kMetadataName[] = "uwbsim";
// ROS time holds seconds in an int32 (builtin_interfaces/msg/Time).
constexpr double kMaxRosTimeNs = 2147483647.0 * 1e9;

// The QoS rosbag2 records in each channel's "offered_qos_profiles" (rmw enums: history 3 unknown,
// reliability 1 reliable, durability 1 transient local / 2 volatile, liveliness 1 automatic), so that
// `ros2 bag play` offers the same: /tf_static must be transient local, or late subscribers never see it.
std::string QosProfile(bool transient_local) {
  return std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") + (transient_local ? "1" : "2") +
         "\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n"
         "    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n"
         "    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n";
}

bool IsValidTopicName(const std::string& topic, std::string* why) {
  if (topic.size() < 2 || topic[0] != '/') {
    *why = "expected a ROS 2 topic name starting with '/', got '" + topic + "'";
    return false;
  }
  if (topic.back() == '/' || topic.find("//") != std::string::npos) {
    *why = "expected no empty name token ('//' or a trailing '/') in '" + topic + "'";
    return false;
  }
  for (size_t i = 0; i < topic.size(); ++i) {
    const char c = topic[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) {
      *why = "expected only letters, digits, '_' and '/' in '" + topic + "'";
      return false;
    }
    if (topic[i - (i > 0)] == '/' && std::isdigit(static_cast<unsigned char>(c))) {
      *why = "expected no name token starting with a digit in '" + topic + "'";
      return false;
    }
  }
  return true;
}

// A ROS 2 package name (REP-144): lower case letters, digits and '_', starting with a letter, no "__",
// no trailing '_'.
bool IsValidPackageName(const std::string& name) {
  if (name.empty() || !std::islower(static_cast<unsigned char>(name[0])) || name.back() == '_') return false;
  if (name.find("__") != std::string::npos) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

// What a LinkTrack driver publishes is the wire value: dis to 1 mm, powers to 0.5 dB in -127.5..0 dBm.
float WireDistance(double m) { return static_cast<float>(std::round(m * 1000.0) / 1000.0); }
float WirePower(double dbm) {
  if (!std::isfinite(dbm)) return -127.5f;
  return static_cast<float>(std::clamp(std::round(dbm * 2.0) / 2.0, -127.5, 0.0));
}

std::array<double, 4> YawQuaternion(double yaw_rad) { return {0.0, 0.0, std::sin(yaw_rad / 2.0), std::cos(yaw_rad / 2.0)}; }

// A float32 field as the decimal it was written from: the shortest decimal that reads back as the same
// float (std::to_chars), then parsed as a double. 1.234f becomes 1.234, not 1.2339999675750732, so a bag's
// 1 mm ranges give the same fixes as the CSV of the same run.
double DecimalOf(float value) {
  if (!std::isfinite(value)) return static_cast<double>(value);
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

double YawOf(const std::array<double, 4>& q) {
  return std::atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
}

}  // namespace

std::string AnchorFrameName(int anchor_id) { return kAnchorFramePrefix + std::to_string(anchor_id); }

bool BagTopics::IsValid(std::string* why) const {
  const std::pair<const char*, const std::string*> topics[] = {
      {"nodeframe topic", &nodeframe}, {"ground-truth topic", &ground_truth}, {"labels topic", &labels}};
  std::set<std::string> seen{kTfStaticTopic, kTfTopic};
  for (const auto& [what, topic] : topics) {
    std::string reason;
    if (!IsValidTopicName(*topic, &reason)) {
      *why = std::string(what) + ": " + reason;
      return false;
    }
    if (!seen.insert(*topic).second) {
      *why = std::string(what) + ": '" + *topic + "' is already another topic of the bag; expected distinct topics";
      return false;
    }
  }
  return true;
}

bool Ros2BagWriterOptions::IsValid(std::string* why) const {
  if (!IsValidPackageName(ros_msg_package)) {
    *why = "ros_msg_package: expected a ROS 2 package name ([a-z][a-z0-9_]*, no '__', no trailing '_'), got '" +
           ros_msg_package + "'";
    return false;
  }
  if (static_cast<double>(epoch_ns) >= kMaxRosTimeNs) {
    *why = "epoch_ns: expected a time before 2038-01-19 (ROS time holds int32 seconds)";
    return false;
  }
  McapWriterOptions container;
  container.chunk_size_bytes = chunk_size_bytes;
  if (!container.IsValid(why)) return false;
  if (!(voltage_v >= 0.0 && voltage_v <= 65.535)) {
    *why = "voltage_v: expected 0..65.535 V";
    return false;
  }
  for (const auto& [what, frame] : {std::pair<const char*, const std::string*>{"base_frame", &base_frame},
                                    {"tag_frame", &tag_frame}}) {
    if (frame->empty() || *frame == kMapFrame || frame->find_first_of(" /") != std::string::npos) {
      *why = std::string(what) + ": expected a tf2 frame name (not empty, no '/' or space, not 'map'), got '" +
             *frame + "'";
      return false;
    }
  }
  if (base_frame == tag_frame) {
    *why = "tag_frame: '" + tag_frame + "' is the base frame too; expected distinct frames";
    return false;
  }
  return topics.IsValid(why);
}

// ---- Writer -----------------------------------------------------------------------------------------

struct Ros2BagWriter::State {
  State(const std::string& path, const Ros2BagWriterOptions& o)
      : options(o), path(path), mcap(path, McapOptionsOf(o)) {}

  static McapWriterOptions McapOptionsOf(const Ros2BagWriterOptions& o) {
    McapWriterOptions m;
    m.profile = "ros2";
    m.library = o.library;
    m.compression = o.compression;
    m.chunk_size_bytes = o.chunk_size_bytes;
    return m;
  }

  Ros2BagWriterOptions options;
  std::string path;
  McapWriter mcap;
  uint16_t nodeframe = 0, ground_truth = 0, labels = 0, tf_static = 0, tf = 0;
  uint32_t nodeframe_seq = 0, ground_truth_seq = 0, labels_seq = 0, tf_seq = 0;
  std::optional<Eigen::Isometry3d> X_WB;  // SetRobotPose's, for the next tick's /tf
  std::vector<core::Anchor> anchors;
  bool anchors_set = false;
  bool tf_written = false;
  long ticks = 0;
  std::vector<uint8_t> buffer;
  ros2::LinktrackNodeframe2 frame;
  ros2::PoseStamped pose;
  ros2::RangeLabels range_labels;

  void Write(uint16_t channel, uint32_t* sequence, uint64_t time_ns) {
    mcap.WriteMessage(channel, (*sequence)++, time_ns, time_ns, buffer.data(), buffer.size());
  }

  void WriteTfStatic(const std::vector<core::Anchor>& list) {
    ros2::TfMessage tf;
    const ros2::Time stamp = ros2::TimeFromNs(options.epoch_ns);
    std::vector<core::Anchor> sorted = list;
    std::sort(sorted.begin(), sorted.end(), [](const core::Anchor& a, const core::Anchor& b) { return a.id < b.id; });
    for (const core::Anchor& a : sorted) {
      ros2::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = kMapFrame;
      t.child_frame_id = AnchorFrameName(a.id);
      t.translation = {a.p_WA.x(), a.p_WA.y(), a.p_WA.z()};
      tf.transforms.push_back(t);
    }
    ros2::Encode(tf, &buffer);
    uint32_t sequence = 0;
    Write(tf_static, &sequence, options.epoch_ns);
    tf_written = true;
  }
};

Ros2BagWriter::Ros2BagWriter(const std::string& path, const Ros2BagWriterOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) ThrowInputError(path, why);
  state_ = std::make_unique<State>(path, options);
  State& s = *state_;
  McapWriter& w = s.mcap;
  const std::string& package = options.ros_msg_package;
  const std::map<std::string, std::string> volatile_qos{{"offered_qos_profiles", QosProfile(false)}};
  const std::map<std::string, std::string> latched_qos{{"offered_qos_profiles", QosProfile(true)}};
  s.nodeframe = w.AddChannel(w.AddSchema(ros2::NodeFrame2SchemaName(package), "ros2msg", ros2::NodeFrame2Definition(package)),
                             options.topics.nodeframe, "cdr", volatile_qos);
  s.ground_truth = w.AddChannel(w.AddSchema(ros2::PoseStampedSchemaName(), "ros2msg", ros2::PoseStampedDefinition()),
                                options.topics.ground_truth, "cdr", volatile_qos);
  s.labels = w.AddChannel(w.AddSchema(ros2::RangeLabelsSchemaName(), "ros2msg", ros2::RangeLabelsDefinition()),
                          options.topics.labels, "cdr", volatile_qos);
  const uint16_t tf_schema = w.AddSchema(ros2::TfMessageSchemaName(), "ros2msg", ros2::TfMessageDefinition());
  s.tf_static = w.AddChannel(tf_schema, kTfStaticTopic, "cdr", latched_qos);
  s.tf = w.AddChannel(tf_schema, kTfTopic, "cdr", volatile_qos);
  s.frame.role = static_cast<uint8_t>(core::LinkTrackRole::kTag);
  s.frame.id = options.tag_id;
  s.frame.voltage = static_cast<float>(options.voltage_v);
  s.frame.quaternion = {1.0f, 0.0f, 0.0f, 0.0f};  // as the LinkTrack stream: w, x, y, z, identity
  s.pose.header.frame_id = kMapFrame;
  s.range_labels.header.frame_id = kMapFrame;
  // The metadata record goes first, before any chunk, so a bag cut short (a killed recorder's) keeps it.
  std::map<std::string, std::string> entries = options.metadata;
  entries["epoch_ns"] = std::to_string(options.epoch_ns);
  // The topics by role, so a reader finds the truth of a bag whose topics were renamed.
  entries["topic.nodeframe"] = options.topics.nodeframe;
  entries["topic.ground_truth"] = options.topics.ground_truth;
  entries["topic.labels"] = options.topics.labels;
  w.WriteMetadata(kMetadataName, entries);
}

Ros2BagWriter::~Ros2BagWriter() = default;

void Ros2BagWriter::SetAnchors(const std::vector<core::Anchor>& anchors) {
  for (const core::Anchor& a : anchors) {
    if (a.id < 0 || a.id > 255) {
      ThrowInputError(state_->path, "anchor id: expected 0..255 for a NodeFrame2 bag, got " + std::to_string(a.id));
    }
  }
  state_->anchors = anchors;
  state_->anchors_set = true;
}

void Ros2BagWriter::SetRobotPose(const Eigen::Isometry3d& X_WB) { state_->X_WB = X_WB; }

void Ros2BagWriter::WriteTick(double t_s, const Eigen::Vector3d& p_WT_reported,
                              const std::vector<core::Measurement>& measurements,
                              const std::vector<core::GroundTruth>& truth, const Eigen::Vector3d& p_WT_true,
                              double yaw_rad) {
  State& s = *state_;
  if (!std::isfinite(t_s) || t_s < 0.0) {
    ThrowInputError(s.path, "t_s: expected a finite time >= 0 s, got " + std::to_string(t_s));
  }
  // In integers: a double holds ns since 1970 only to 256 ns.
  if (s.options.epoch_ns + t_s * 1e9 >= kMaxRosTimeNs) {
    ThrowInputError(s.path, "t_s: past the int32 seconds of ROS time (2038-01-19)");
  }
  const uint64_t time_ns = s.options.epoch_ns + static_cast<uint64_t>(std::llround(t_s * 1e9));
  if (measurements.size() > core::kNodeFrame2MaxNodes) {
    ThrowInputError(s.path, "a NodeFrame2 holds at most 255 anchors, got " + std::to_string(measurements.size()));
  }
  UWB_CHECK(truth.size() == measurements.size());
  if (!s.tf_written) {
    std::vector<core::Anchor> list = s.anchors;
    if (!s.anchors_set) {
      for (const core::Measurement& m : measurements) {
        if (m.p_WA.allFinite()) list.push_back({m.anchor_id, m.p_WA});
      }
    }
    s.WriteTfStatic(list);
  }

  // The module's clocks are u32 milliseconds, as in the LinkTrack stream.
  const auto time_ms = static_cast<uint32_t>(std::fmod(std::round(t_s * 1000.0), 4294967296.0));
  ros2::LinktrackNodeframe2& f = s.frame;
  f.system_time = time_ms;
  f.local_time = time_ms;
  for (int k = 0; k < 3; ++k) f.pos_3d[k] = std::isfinite(p_WT_reported[k]) ? WireDistance(p_WT_reported[k]) : 0.0f;
  f.nodes.clear();
  ros2::RangeLabels& l = s.range_labels;
  l.labels.clear();
  for (size_t i = 0; i < measurements.size(); ++i) {
    const core::Measurement& m = measurements[i];
    if (m.anchor_id < 0 || m.anchor_id > 255) {
      ThrowInputError(s.path, "anchor_id: expected 0..255 for a NodeFrame2 bag, got " + std::to_string(m.anchor_id));
    }
    if (!std::isfinite(m.range_m)) continue;  // not heard
    ros2::LinktrackNode2 n;
    n.role = static_cast<uint8_t>(core::LinkTrackRole::kAnchor);
    n.id = static_cast<uint8_t>(m.anchor_id);
    n.dis = WireDistance(m.range_m);
    n.fp_rssi = WirePower(m.fp_rssi_dbm);
    n.rx_rssi = WirePower(m.rx_rssi_dbm);
    f.nodes.push_back(n);
    const core::GroundTruth& g = truth[i];
    ros2::RangeLabel label;
    label.anchor_id = n.id;
    label.los = g.los == 1;
    label.condition = static_cast<uint8_t>(g.condition);
    label.range_m = m.range_m;
    label.true_range_m = g.true_range_m;
    l.labels.push_back(label);
  }
  ros2::Encode(f, &s.buffer);
  s.Write(s.nodeframe, &s.nodeframe_seq, time_ns);
  const ros2::Time stamp = ros2::TimeFromNs(time_ns);
  if (p_WT_true.allFinite() && std::isfinite(yaw_rad)) {
    s.pose.header.stamp = stamp;
    s.pose.position = {p_WT_true.x(), p_WT_true.y(), p_WT_true.z()};
    s.pose.orientation_xyzw = YawQuaternion(yaw_rad);
    ros2::Encode(s.pose, &s.buffer);
    s.Write(s.ground_truth, &s.ground_truth_seq, time_ns);
  }
  l.header.stamp = stamp;
  ros2::Encode(l, &s.buffer);
  s.Write(s.labels, &s.labels_seq, time_ns);
  // The robot's frames, as a robot's state publisher gives them: map -> base_link (the base's true pose) and
  // base_link -> the tag link (the tag's true position in the base frame; the base's orientation).
  if (s.X_WB && s.X_WB->matrix().allFinite() && p_WT_true.allFinite()) {
    const Eigen::Isometry3d& X_WB = *s.X_WB;
    const Eigen::Quaterniond q_WB(X_WB.rotation());
    const Eigen::Vector3d p_BT = X_WB.inverse() * p_WT_true;
    ros2::TfMessage tf;
    ros2::TransformStamped base;
    base.header.stamp = stamp;
    base.header.frame_id = kMapFrame;
    base.child_frame_id = s.options.base_frame;
    base.translation = {X_WB.translation().x(), X_WB.translation().y(), X_WB.translation().z()};
    base.rotation_xyzw = {q_WB.x(), q_WB.y(), q_WB.z(), q_WB.w()};
    ros2::TransformStamped tag;
    tag.header.stamp = stamp;
    tag.header.frame_id = s.options.base_frame;
    tag.child_frame_id = s.options.tag_frame;
    tag.translation = {p_BT.x(), p_BT.y(), p_BT.z()};
    tf.transforms = {base, tag};
    ros2::Encode(tf, &s.buffer);
    s.Write(s.tf, &s.tf_seq, time_ns);
  }
  s.X_WB.reset();
  ++s.ticks;
}

void Ros2BagWriter::Commit() {
  State& s = *state_;
  if (!s.tf_written) s.WriteTfStatic(s.anchors);
  s.mcap.Commit();
}

long Ros2BagWriter::ticks_written() const { return state_->ticks; }
long Ros2BagWriter::messages_written() const { return state_->mcap.messages_written(); }

// ---- Reader -----------------------------------------------------------------------------------------

namespace {

const McapChannel* FindTopic(const McapFile& bag, const std::string& topic) {
  for (const auto& [id, channel] : bag.channels) {
    if (channel.topic == topic) return &channel;
  }
  return nullptr;
}

const McapSchema* SchemaOf(const McapFile& bag, const McapChannel& channel) {
  const auto it = bag.schemas.find(channel.schema_id);
  return it == bag.schemas.end() ? nullptr : &it->second;
}

std::string TopicList(const McapFile& bag) {
  std::string text;
  for (const auto& [id, channel] : bag.channels) {
    const McapSchema* schema = SchemaOf(bag, channel);
    text += (text.empty() ? "" : ", ") + channel.topic + " (" + (schema ? schema->name : "no schema") + ")";
  }
  return text.empty() ? "none" : text;
}

// An entry of our "uwbsim" metadata record; `fallback` for a bag without it (a real one).
std::string OurMetadata(const McapFile& bag, const std::string& key, const std::string& fallback) {
  for (const McapMetadata& m : bag.metadata) {
    if (m.name != kMetadataName) continue;
    const auto it = m.entries.find(key);
    if (it != m.entries.end()) return it->second;
  }
  return fallback;
}

uint64_t EpochNs(const McapFile& bag) {
  const std::string text = OurMetadata(bag, "epoch_ns", "0");
  if (text.empty() || text.size() > 20 || !std::all_of(text.begin(), text.end(), ::isdigit)) return 0;
  try {
    return std::stoull(text);
  } catch (const std::exception&) {
    return 0;  // out of range: a damaged record; times then stay as stored
  }
}

// The topic of a role: as our metadata record names it, else the default.
BagTopics TopicsOf(const McapFile& bag) {
  const BagTopics defaults;
  BagTopics t;
  t.nodeframe = OurMetadata(bag, "topic.nodeframe", defaults.nodeframe);
  t.ground_truth = OurMetadata(bag, "topic.ground_truth", defaults.ground_truth);
  t.labels = OurMetadata(bag, "topic.labels", defaults.labels);
  return t;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A channel's schema as a NodeFrame2, compiled; false with *why when it is not one.
bool NodeFrameSchemaOf(const McapSchema& schema, internal::NodeFrameSchema* compiled, std::string* why) {
  if (!EndsWith(schema.name, "/LinktrackNodeframe2")) {
    *why = "expected a <package>/msg/LinktrackNodeframe2";
    return false;
  }
  return compiled->Compile(schema.data, why);
}

// The NodeFrame2 channel: the requested topic, else the default, else the only NodeFrame2 channel; and its
// schema compiled (*compiled), whatever the driver port's layout.
const McapChannel& NodeFrameChannel(const McapFile& bag, const std::string& path, const std::string& requested,
                                    internal::NodeFrameSchema* compiled) {
  const std::string wanted = requested.empty() ? TopicsOf(bag).nodeframe : requested;
  const McapChannel* channel = FindTopic(bag, wanted);
  if (channel == nullptr && requested.empty()) {
    for (const auto& [id, c] : bag.channels) {
      const McapSchema* schema = SchemaOf(bag, c);
      std::string ignored;
      if (schema != nullptr && NodeFrameSchemaOf(*schema, compiled, &ignored)) {
        if (channel != nullptr) {
          ThrowInputError(path, "more than one LinktrackNodeframe2 topic (" + channel->topic + ", " + c.topic +
                                    "); expected --topic to name one");
        }
        channel = &c;
      }
    }
  }
  if (channel == nullptr) {
    ThrowInputError(path, "no topic " + wanted + (requested.empty() ? " and no other LinktrackNodeframe2 topic" : "") +
                              "; the bag has: " + TopicList(bag));
  }
  const McapSchema* schema = SchemaOf(bag, *channel);
  std::string why;
  if (schema == nullptr) ThrowInputError(path, "topic " + channel->topic + ": no schema; expected a LinktrackNodeframe2");
  if (schema->encoding != "ros2msg" || channel->message_encoding != "cdr") {
    ThrowInputError(path, "topic " + channel->topic + ": schema encoding '" + schema->encoding + "', message encoding '" +
                              channel->message_encoding + "'; expected ros2msg and cdr (a ROS 2 bag)");
  }
  if (!NodeFrameSchemaOf(*schema, compiled, &why)) {
    ThrowInputError(path, "topic " + channel->topic + ": schema " + schema->name +
                              " is not a LinktrackNodeframe2 as nlink_parser's ports define it: " + why);
  }
  return *channel;
}

// The channel of `topic` when the bag has it with the schema named `schema_name`; nullptr otherwise.
const McapChannel* OptionalChannel(const McapFile& bag, const std::string& topic, const std::string& schema_name) {
  const McapChannel* channel = FindTopic(bag, topic);
  if (channel == nullptr) return nullptr;
  const McapSchema* schema = SchemaOf(bag, *channel);
  return schema != nullptr && schema->name == schema_name && channel->message_encoding == "cdr" ? channel : nullptr;
}

std::map<int, Eigen::Vector3d> AnchorsFromTf(const McapFile& bag, long* undecodable) {
  std::map<int, Eigen::Vector3d> anchors;
  const McapChannel* tf = OptionalChannel(bag, kTfStaticTopic, ros2::TfMessageSchemaName());
  if (tf == nullptr) return anchors;
  ros2::TfMessage message;
  for (const McapMessage& m : bag.messages) {
    if (m.channel_id != tf->id) continue;
    if (!ros2::Decode(m.data.data(), m.data.size(), &message, nullptr)) {
      ++*undecodable;
      continue;
    }
    for (const ros2::TransformStamped& t : message.transforms) {
      const std::string& child = t.child_frame_id;
      if (child.rfind(kAnchorFramePrefix, 0) != 0) continue;
      const std::string digits = child.substr(sizeof kAnchorFramePrefix - 1);
      if (digits.empty() || digits.size() > 3 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
      const Eigen::Vector3d p(t.translation[0], t.translation[1], t.translation[2]);
      if (p.allFinite()) anchors[std::stoi(digits)] = p;
    }
  }
  return anchors;
}

}  // namespace

core::MeasurementLog ReadRos2BagLog(const std::string& path, const BagReadOptions& options, std::string* note) {
  return Ros2BagLogOf(ReadMcap(path), path, options, note);
}

core::MeasurementLog Ros2BagLogOf(const McapFile& bag, const std::string& path, const BagReadOptions& options,
                                  std::string* note) {
  internal::NodeFrameSchema schema;
  const McapChannel& frames = NodeFrameChannel(bag, path, options.topic, &schema);
  long undecodable = 0;
  std::map<int, Eigen::Vector3d> anchors;
  if (!options.anchors_path.empty()) {
    for (const core::Anchor& a : ReadLinkTrackAnchors(options.anchors_path)) anchors[a.id] = a.p_WA;
  } else {
    anchors = AnchorsFromTf(bag, &undecodable);
  }
  const uint64_t epoch_ns = EpochNs(bag);
  // Seconds as the nearest double to the exact decimal "S.NNNNNNNNN", as a CSV reader parses "15.020": a
  // product (ns * 1e-9) can be an ulp off, which moves samples across the 0.5 s STD window's edge.
  auto seconds = [&](uint64_t ns) {
    const bool before = ns < epoch_ns;
    const uint64_t d = before ? epoch_ns - ns : ns - epoch_ns;
    char text[48];
    std::snprintf(text, sizeof text, "%s%llu.%09llu", before ? "-" : "", static_cast<unsigned long long>(d / 1000000000),
                  static_cast<unsigned long long>(d % 1000000000));
    return std::strtod(text, nullptr);
  };

  // Ground truth, when the bag has it: the pose and the labels of each stamp.
  const BagTopics topics = TopicsOf(bag);
  const McapChannel* truth_channel = OptionalChannel(bag, topics.ground_truth, ros2::PoseStampedSchemaName());
  const McapChannel* labels_channel = OptionalChannel(bag, topics.labels, ros2::RangeLabelsSchemaName());
  std::unordered_map<uint64_t, ros2::PoseStamped> poses;
  std::unordered_map<uint64_t, ros2::RangeLabels> labels;
  for (const McapMessage& m : bag.messages) {
    if (truth_channel != nullptr && m.channel_id == truth_channel->id) {
      ros2::PoseStamped pose;
      // A stamp before 1970 matches no message time (log times are unsigned): such a pose is undecodable.
      if (ros2::Decode(m.data.data(), m.data.size(), &pose, nullptr) && pose.header.stamp.sec >= 0) {
        poses[ros2::TimeToNs(pose.header.stamp)] = pose;
      } else {
        ++undecodable;
      }
    } else if (labels_channel != nullptr && m.channel_id == labels_channel->id) {
      ros2::RangeLabels l;
      if (ros2::Decode(m.data.data(), m.data.size(), &l, nullptr) && l.header.stamp.sec >= 0) {
        labels[ros2::TimeToNs(l.header.stamp)] = std::move(l);
      } else {
        ++undecodable;
      }
    }
  }

  core::MeasurementLog log;
  log.source = path;
  long messages = 0, empty_nodes = 0;
  internal::NodeFrameFields frame;
  for (const McapMessage& m : bag.messages) {
    if (m.channel_id != frames.id) continue;
    if (!schema.Decode(m.data.data(), m.data.size(), &frame, nullptr)) {
      ++undecodable;
      continue;
    }
    ++messages;
    const ros2::PoseStamped* pose = nullptr;
    const ros2::RangeLabels* tick_labels = nullptr;
    if (const auto it = poses.find(m.log_time_ns); it != poses.end()) pose = &it->second;
    if (const auto it = labels.find(m.log_time_ns); it != labels.end()) tick_labels = &it->second;
    for (const internal::NodeFrameNode& n : frame.nodes) {
      if (!std::isfinite(n.dis)) {
        ++empty_nodes;
        continue;
      }
      core::Measurement r;
      r.t_s = seconds(m.log_time_ns);
      r.anchor_id = n.id;
      r.range_m = DecimalOf(n.dis);
      r.fp_rssi_dbm = DecimalOf(n.fp_rssi);
      r.rx_rssi_dbm = DecimalOf(n.rx_rssi);
      if (const auto it = anchors.find(n.id); it != anchors.end()) r.p_WA = it->second;
      core::GroundTruth g;
      if (pose != nullptr) {
        g.p_WT = Eigen::Vector3d(pose->position[0], pose->position[1], pose->position[2]);
        g.tag_yaw_rad = YawOf(pose->orientation_xyzw);
      }
      if (tick_labels != nullptr) {
        for (const ros2::RangeLabel& label : tick_labels->labels) {
          if (label.anchor_id != n.id) continue;
          g.los = label.los ? 1 : 0;
          g.condition = label.condition <= 3 ? static_cast<core::Condition>(label.condition) : core::Condition::kUnknown;
          g.true_range_m = label.true_range_m;
          break;
        }
      }
      log.measurements.push_back(r);
      log.truth.push_back(g);
    }
  }
  if (log.measurements.empty()) {
    ThrowInputError(path, "no intact LinktrackNodeframe2 message with a range on " + frames.topic + " (" +
                              std::to_string(messages) + " messages; " + bag.stats.Summary() +
                              "); expected at least one");
  }
  core::MeasurementColumns& c = log.columns;
  c.t_s = c.anchor_id = c.range_m = c.rx_rssi_dbm = c.fp_rssi_dbm = true;
  c.anchor_position = std::all_of(log.measurements.begin(), log.measurements.end(),
                                  [](const core::Measurement& r) { return r.p_WA.allFinite(); });
  auto all_truth = [&](auto known) { return std::all_of(log.truth.begin(), log.truth.end(), known); };
  c.tag_position = c.tag_yaw = all_truth([](const core::GroundTruth& g) { return g.p_WT.allFinite(); });
  c.los = c.condition = c.true_range_m = all_truth([](const core::GroundTruth& g) { return g.los >= 0; });
  if (note != nullptr) {
    *note = path + ": " + std::to_string(messages) + " NodeFrame2 messages on " + frames.topic + ", " +
            std::to_string(log.measurements.size()) + " ranges" + (c.los ? ", with ground truth" : "") + "; " +
            bag.stats.Summary();
    if (undecodable > 0) *note += "; skipped " + std::to_string(undecodable) + " undecodable messages";
    if (empty_nodes > 0) *note += "; skipped " + std::to_string(empty_nodes) + " nodes without a finite range";
  }
  return log;
}

std::optional<std::string> BagRunMetadataJson(const std::string& path) {
  const McapFile bag = ReadMcap(path);
  const std::string json = OurMetadata(bag, "run_metadata_json", "");
  if (json.empty()) return std::nullopt;
  return json;
}

// ---- bag-info ---------------------------------------------------------------------------------------

namespace {

// Nanoseconds since the epoch as exact decimal seconds ("1700000000.123456789"): a double holds today's
// times only to about 0.24 us.
std::string SecondsText(uint64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%llu.%09llu", static_cast<unsigned long long>(ns / 1000000000),
                static_cast<unsigned long long>(ns % 1000000000));
  return text;
}

// The first second of 2000 (UTC), ns: stamps before it are times since the start of a run, not wall-clock time.
constexpr uint64_t kYear2000Ns = uint64_t{946684800} * 1000000000;

}  // namespace

std::string FormatBagInfo(const std::string& path) {
  const McapFile bag = ReadMcap(path);
  struct TopicCount {
    long messages = 0;
    uint64_t first_ns = 0, last_ns = 0;
  };
  std::map<uint16_t, TopicCount> counts;
  uint64_t first = 0, last = 0;
  for (const McapMessage& m : bag.messages) {
    TopicCount& t = counts[m.channel_id];
    if (t.messages == 0 || m.log_time_ns < t.first_ns) t.first_ns = m.log_time_ns;
    t.last_ns = std::max(t.last_ns, m.log_time_ns);
    ++t.messages;
  }
  for (const auto& [id, t] : counts) {
    if (first == 0 && last == 0) first = t.first_ns;
    first = std::min(first, t.first_ns);
    last = std::max(last, t.last_ns);
  }
  char line[512];
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::string text;
  std::snprintf(line, sizeof line, "file:      %s (%llu bytes)\nprofile:   %s\nlibrary:   %s\n", path.c_str(),
                static_cast<unsigned long long>(ec ? 0 : bytes), bag.profile.c_str(), bag.library.c_str());
  text += line;
  text += "messages:  " + std::to_string(bag.messages.size()) + "\n";
  text += "duration:  " + SecondsText(bag.messages.empty() ? 0 : last - first) + " s\n";
  text += "start:     " + SecondsText(first) + " s\n";
  text += "end:       " + SecondsText(last) + " s\n";
  if (!bag.messages.empty() && last < kYear2000Ns) {
    text += "times:     since the start of the run, not wall-clock time (uwbsim's default --epoch-ns 0); for tools "
            "that compare stamps with the clock, generate with --epoch-ns $(date +%s%N)\n";
  }
  text += "topics:\n";
  for (const auto& [id, channel] : bag.channels) {
    const McapSchema* schema = SchemaOf(bag, channel);
    const TopicCount t = counts.count(id) ? counts.at(id) : TopicCount{};
    std::snprintf(line, sizeof line, "  %-30s %-52s %8ld msgs  %s .. %s s  (%s)\n", channel.topic.c_str(),
                  schema ? schema->name.c_str() : "(no schema)", t.messages, SecondsText(t.first_ns).c_str(),
                  SecondsText(t.last_ns).c_str(), channel.message_encoding.c_str());
    text += line;
  }
  for (const McapMetadata& m : bag.metadata) {
    text += "metadata " + m.name + ":\n";
    for (const auto& [key, value] : m.entries) {
      // A long or multi-line value (the run's JSON) is summarised: the listing stays one line per key.
      const long lines = static_cast<long>(std::count(value.begin(), value.end(), '\n'));
      const std::string shown = value.empty() ? "(empty)"
                                : lines > 0 || value.size() > 80
                                    ? "(" + std::to_string(value.size()) + " bytes, " + std::to_string(lines + 1) + " lines)"
                                    : value;
      std::snprintf(line, sizeof line, "  %-22s %s\n", key.c_str(), shown.c_str());
      text += line;
    }
  }
  for (const McapAttachment& a : bag.attachments) {
    text += "attachment " + a.name + ": " + (a.media_type.empty() ? "(no media type)" : a.media_type) + ", " +
            std::to_string(a.data.size()) + " bytes, log time " + SecondsText(a.log_time_ns) + " s, created " +
            SecondsText(a.create_time_ns) + " s\n";
  }
  text += "read:      " + bag.stats.Summary();
  return text;
}

}  // namespace uwb::io

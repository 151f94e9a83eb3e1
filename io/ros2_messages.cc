#include "io/ros2_messages.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string_view>
#include <type_traits>

#include "core/error.h"

namespace uwb::io::ros2 {
namespace {

constexpr std::uint64_t kNsPerS = 1000000000ull;

// ---- One field list per message, for both directions --------------------------------------------------
// Fields(cdr, message) names a message's fields in wire order; the writer and the reader below both walk
// it, so encoding and decoding cannot disagree. M is the message type, const when encoding.

template <class M, class T>
using IfMessage = std::enable_if_t<std::is_same_v<std::remove_const_t<M>, T>>;

// The fewest bytes one element of each sequence takes on the wire (a guard against absurd counts, not a
// size: alignment padding only adds to it).
constexpr std::size_t kMinNodeBytes = 1 + 1 + 3 * 4;  // role, id, dis, fp_rssi, rx_rssi
constexpr std::size_t kMinLabelBytes = 1 + 1 + 1 + 2 * 8;  // anchor_id, los, condition, 2 float64
constexpr std::size_t kMinTransformBytes = 4 + 4 + 5 + 5 + 7 * 8;  // stamp, 2 empty strings, 7 float64

// c.Field(f) for each field f, in order.
template <class Cdr, class... F>
void Each(Cdr& c, F&... fields) {
  (c.Field(fields), ...);
}

template <class Cdr, class M>
IfMessage<M, Time> Fields(Cdr& c, M& t) {
  Each(c, t.sec, t.nanosec);
}

template <class Cdr, class M>
IfMessage<M, Header> Fields(Cdr& c, M& h) {
  Fields(c, h.stamp);
  c.Field(h.frame_id);
}

template <class Cdr, class M>
IfMessage<M, LinktrackNode2> Fields(Cdr& c, M& n) {
  Each(c, n.role, n.id, n.dis, n.fp_rssi, n.rx_rssi);
}

template <class Cdr, class M>
IfMessage<M, LinktrackNodeframe2> Fields(Cdr& c, M& m) {
  Each(c, m.role, m.id, m.local_time, m.system_time, m.voltage, m.pos_3d, m.eop_3d, m.vel_3d, m.angle_3d,
       m.quaternion, m.imu_gyro_3d, m.imu_acc_3d);
  c.Sequence(m.nodes, kMinNodeBytes);
}

// geometry_msgs/Pose inside PoseStamped: Point position, Quaternion orientation.
template <class Cdr, class M>
IfMessage<M, PoseStamped> Fields(Cdr& c, M& m) {
  Fields(c, m.header);
  Each(c, m.position, m.orientation_xyzw);
}

template <class Cdr, class M>
IfMessage<M, RangeLabel> Fields(Cdr& c, M& l) {
  Each(c, l.anchor_id, l.los, l.condition, l.range_m, l.true_range_m);
}

template <class Cdr, class M>
IfMessage<M, RangeLabels> Fields(Cdr& c, M& m) {
  Fields(c, m.header);
  c.Sequence(m.labels, kMinLabelBytes);
}

// geometry_msgs/Transform inside TransformStamped: Vector3 translation, Quaternion rotation.
template <class Cdr, class M>
IfMessage<M, TransformStamped> Fields(Cdr& c, M& t) {
  Fields(c, t.header);
  Each(c, t.child_frame_id, t.translation, t.rotation_xyzw);
}

template <class Cdr, class M>
IfMessage<M, TfMessage> Fields(Cdr& c, M& m) {
  c.Sequence(m.transforms, kMinTransformBytes);
}

// ---- CDR writer ---------------------------------------------------------------------------------------
// XCDR1 ("plain CDR", what rmw_fastrtps_cpp writes for ROS 2): each primitive is aligned to its own size,
// counted from the end of the 4-byte encapsulation header; float64 aligns to 8 (XCDR2 would align it to 4).
class CdrWriter {
 public:
  explicit CdrWriter(std::vector<std::uint8_t>* out) : out_(*out) {
    out_.clear();
    out_.resize(4, 0x00);  // the encapsulation header 00 01 00 00: CDR, little-endian, no options
    out_[1] = 0x01;
  }

  void Field(std::uint8_t v) { out_.push_back(v); }
  void Field(bool v) { out_.push_back(v ? 1 : 0); }
  void Field(std::uint32_t v) { Little(v, 4); }
  void Field(std::int32_t v) { Little(static_cast<std::uint32_t>(v), 4); }
  void Field(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    Little(bits, 4);
  }
  void Field(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    Little(bits, 8);
  }
  // uint32 length counting the terminating NUL, the bytes, the NUL.
  void Field(const std::string& s) {
    Field(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  // A fixed-size array: its elements, no count.
  template <class T, std::size_t N>
  void Field(const std::array<T, N>& a) {
    for (const T& x : a) Field(x);
  }
  // A sequence: uint32 count, then each element.
  template <class T>
  void Sequence(const std::vector<T>& v, std::size_t /*min_element_bytes*/) {
    Field(static_cast<std::uint32_t>(v.size()));
    for (const T& x : v) Fields(*this, x);
  }

 private:
  void Little(std::uint64_t bits, std::size_t bytes) {
    out_.resize(out_.size() + (bytes - (out_.size() - 4) % bytes) % bytes, 0);  // padding
    for (std::size_t i = 0; i < bytes; ++i) out_.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  }

  std::vector<std::uint8_t>& out_;
};

// ---- CDR reader ---------------------------------------------------------------------------------------
// Reads with bounds checks; the first failure is kept, and every later read is a no-op that yields 0, so a
// message is read through and asked once at the end (a failed sequence count reads as 0 elements).
class CdrReader {
 public:
  CdrReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    if (size_ < 4) {
      Fail(0, std::to_string(size_) + " bytes, shorter than the 4-byte CDR encapsulation header");
    } else if (data_[0] != 0x00 || (data_[1] != 0x00 && data_[1] != 0x01)) {
      Fail(0, "encapsulation " + Hex(data_[0]) + " " + Hex(data_[1]) +
                  ", expected 00 01 (CDR little-endian) or 00 00 (CDR big-endian)");
    } else {
      big_endian_ = data_[1] == 0x00;
    }
  }

  void Field(std::uint8_t& v) { v = static_cast<std::uint8_t>(Bits(1, "uint8")); }
  void Field(bool& v) {
    const std::size_t at = pos_;
    std::uint8_t byte = 0;
    Field(byte);
    if (byte > 1) Fail(at, "bool value " + std::to_string(byte) + ", expected 0 or 1");
    v = byte == 1;
  }
  void Field(std::uint32_t& v) { v = static_cast<std::uint32_t>(Bits(4, "uint32")); }
  void Field(std::int32_t& v) { v = static_cast<std::int32_t>(static_cast<std::uint32_t>(Bits(4, "int32"))); }
  void Field(float& v) {
    const auto bits = static_cast<std::uint32_t>(Bits(4, "float32"));
    std::memcpy(&v, &bits, 4);
  }
  void Field(double& v) {
    const std::uint64_t bits = Bits(8, "float64");
    std::memcpy(&v, &bits, 8);
  }
  void Field(std::string& s) {
    s.clear();
    const std::size_t at = Aligned(4);
    std::uint32_t length = 0;
    Field(length);
    if (!ok()) return;
    if (length == 0) {
      Fail(at, "string length 0, expected at least 1 (the terminating NUL)");
    } else if (length > size_ - pos_) {
      Fail(at, "string length " + std::to_string(length) + " past the end (" + std::to_string(size_) + " bytes)");
    } else if (data_[pos_ + length - 1] != 0) {
      Fail(at, "string of length " + std::to_string(length) + " not NUL-terminated");
    } else {
      s.assign(reinterpret_cast<const char*>(data_ + pos_), length - 1);
      pos_ += length;
    }
  }
  template <class T, std::size_t N>
  void Field(std::array<T, N>& a) {
    for (T& x : a) Field(x);
  }
  // The count is refused when even `min_element_bytes` per element would not fit in what is left, so that no
  // absurd count reaches the resize.
  template <class T>
  void Sequence(std::vector<T>& v, std::size_t min_element_bytes) {
    const std::size_t at = Aligned(4);
    std::uint32_t n = 0;
    Field(n);
    if (ok() && static_cast<std::uint64_t>(n) * min_element_bytes > size_ - pos_) {
      Fail(at, "sequence length " + std::to_string(n) + " past the end (" + std::to_string(size_) + " bytes)");
    }
    v.resize(ok() ? n : 0);
    for (T& x : v) Fields(*this, x);
  }

  bool ok() const { return error_.empty(); }
  bool Finish(std::string* why) const {
    if (!ok() && why != nullptr) *why = error_;
    return ok();
  }

 private:
  static std::string Hex(std::uint8_t b) {
    const char* digits = "0123456789abcdef";
    return std::string{digits[b >> 4], digits[b & 15]};
  }

  // Where a value of `bytes` would start: pos_ rounded up to a multiple of `bytes` past the header.
  std::size_t Aligned(std::size_t bytes) const { return pos_ + (bytes - (pos_ - 4) % bytes) % bytes; }

  std::uint64_t Bits(std::size_t bytes, const char* type) {
    if (!ok()) return 0;
    const std::size_t at = Aligned(bytes);
    if (at > size_ || bytes > size_ - at) {
      Fail(at, std::string(type) + " past the end (" + std::to_string(size_) + " bytes)");
      return 0;
    }
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < bytes; ++i) {
      const std::size_t shift = 8 * (big_endian_ ? bytes - 1 - i : i);
      bits |= static_cast<std::uint64_t>(data_[at + i]) << shift;
    }
    pos_ = at + bytes;
    return bits;
  }

  void Fail(std::size_t at, const std::string& message) {
    if (ok()) error_ = "byte " + std::to_string(at) + ": " + message;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 4;  // past the encapsulation header
  bool big_endian_ = false;
  std::string error_;
};

template <class M>
void EncodeMessage(const M& m, std::vector<std::uint8_t>* out) {
  CdrWriter w(out);
  Fields(w, m);
}

template <class M>
bool DecodeMessage(const std::uint8_t* data, std::size_t size, M* m, std::string* why) {
  CdrReader r(data, size);
  Fields(r, *m);
  return r.Finish(why);
}

// ---- ros2msg definitions --------------------------------------------------------------------------------
// Dependency texts are the .msg files of ROS 2 Jazzy as rosbag2 embeds them, checked against complete
// definitions that rosbag2_cpp's LocalMessageDefinitionSource::get_full_text() produced (the PoseStamped one
// quoted in livekit's ros2_livekit_bridge tests; a TFMessage one in kappe's tf settings). The assembly
// follows get_full_text() (ros2/rosbag2, rosbag2_cpp/src/rosbag2_cpp/message_definitions/
// local_message_definition_source.cpp): the top type's text, then each dependency once, depth first, a
// type's dependencies in sorted name order, each after "\n", 80 '=', "\nMSG: <type as referenced>\n".

constexpr const char* kTimeMsg = R"(# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component. 
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
)";

constexpr const char* kHeaderMsg = R"(# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
)";

constexpr const char* kPoseStampedMsg = R"(# A Pose with reference coordinate frame and timestamp

std_msgs/Header header
Pose pose
)";

constexpr const char* kPoseMsg = R"(# A representation of pose in free space, composed of position and orientation.

Point position
Quaternion orientation
)";

constexpr const char* kPointMsg = R"(# This contains the position of a point in free space
float64 x
float64 y
float64 z
)";

constexpr const char* kQuaternionMsg = R"(# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
)";

constexpr const char* kTfMessageMsg = R"(geometry_msgs/TransformStamped[] transforms
)";

constexpr const char* kTransformStampedMsg = R"(# This expresses a transform from coordinate frame header.frame_id
# to the coordinate frame child_frame_id at the time of header.stamp
#
# This message is mostly used by the
# <a href="https://index.ros.org/p/tf2/">tf2</a> package.
# See its documentation for more information.
#
# The child_frame_id is necessary in addition to the frame_id
# in the Header to communicate the full reference for the transform
# in a self contained message.

# The frame id in the header is used as the reference frame of this transform.
std_msgs/Header header

# The frame id of the child frame to which this transform points.
string child_frame_id

# Translation and rotation in 3-dimensions of child_frame_id from header.frame_id.
Transform transform
)";

constexpr const char* kTransformMsg = R"(# This represents the transform between two coordinate frames in free space.

Vector3 translation
Quaternion rotation
)";

constexpr const char* kVector3Msg = R"(# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
)";

// nlink_parser's layout. Checked: nooploop-dev/nlink_parser msg/LinktrackNodeframe2.msg and
// msg/LinktrackNode2.msg (the field list here; ROS 1 revisions name the node fields fpRssi/rxRssi, a
// generated ROS definition of the same layout spells them fp_rssi/rx_rssi), and Porofly/nlink_parser_ros2
// src/nlink_parser_ros2_interfaces (package name, same fields, but its newer revisions put a
// std_msgs/Header header first: those bags do not have this layout).
constexpr const char* kNodeframe2Msg = R"(uint8 role
uint8 id
uint32 local_time
uint32 system_time
float32 voltage
float32[3] pos_3d
float32[3] eop_3d
float32[3] vel_3d
float32[3] angle_3d
float32[4] quaternion
float32[3] imu_gyro_3d
float32[3] imu_acc_3d
LinktrackNode2[] nodes
)";

constexpr const char* kNode2Msg = R"(uint8 role
uint8 id
float32 dis
float32 fp_rssi
float32 rx_rssi
)";

// io/ros2/uwbsim_msgs/msg/RangeLabel.msg and RangeLabels.msg, byte for byte (a test compares them).
constexpr const char* kRangeLabelMsg = R"(# The simulator's label of one anchor's range at one tick (uwbsim generate --format mcap).

# Propagation conditions, the values of uwbsim's core::Condition.
uint8 UNKNOWN=0
uint8 LOS=1
uint8 NLOS_SOFT=2
uint8 NLOS_HARD=3

uint8 anchor_id       # the anchor's LinkTrack node id, 0..255
bool los              # true when condition is LOS
uint8 condition       # one of the constants above
float64 range_m       # the range the module reported, metres (the tick's LinktrackNode2 dis)
float64 true_range_m  # the true tag-anchor distance, metres
)";

constexpr const char* kRangeLabelsMsg = R"(# Every range label of one tick: one per anchor heard, as in the tick's LinktrackNodeframe2.
# header.stamp is the tick time; header.frame_id is "map".
std_msgs/Header header
RangeLabel[] labels
)";

constexpr std::string_view kDelimiterLine =
    "================================================================================";

// One dependency block of a complete definition: "\n", the 80 '=' line, "MSG: <type>", its text.
std::string Dependency(const std::string& type, const char* text) {
  return "\n" + std::string(kDelimiterLine) + "\nMSG: " + type + "\n" + text;
}

std::string HeaderDependencies() {
  return Dependency("std_msgs/Header", kHeaderMsg) + Dependency("builtin_interfaces/Time", kTimeMsg);
}

// ---- Schema check ---------------------------------------------------------------------------------------

struct Field {
  std::string type, name;
};

struct Section {
  std::string type;  // "" for the top-level one, else as after "MSG: "
  std::vector<Field> fields;
};

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// A .msg line's field, or false for a blank line, a comment or a constant ("uint8 LOS=1").
bool ParseField(std::string_view line, Field* field) {
  line = Trim(line.substr(0, line.find('#')));
  const auto space = line.find_first_of(" \t");
  if (line.empty() || space == std::string_view::npos) return false;
  const std::string_view rest = Trim(line.substr(space));
  if (rest.find('=') != std::string_view::npos) return false;
  field->type = std::string(line.substr(0, space));
  field->name = std::string(rest.substr(0, rest.find_first_of(" \t")));  // a third token is a default value
  return true;
}

std::vector<Section> ParseSections(const std::string& definition) {
  std::vector<Section> sections(1);
  bool expect_msg_line = false;
  std::size_t start = 0;
  while (start <= definition.size()) {
    const std::size_t end = std::min(definition.find('\n', start), definition.size());
    const std::string_view line = Trim(std::string_view(definition).substr(start, end - start));
    start = end + 1;
    Field field;
    if (line == kDelimiterLine) {
      sections.emplace_back();
      expect_msg_line = true;
    } else if (expect_msg_line) {
      if (line.rfind("MSG:", 0) == 0) sections.back().type = std::string(Trim(line.substr(4)));
      expect_msg_line = false;
    } else if (ParseField(line, &field)) {
      sections.back().fields.push_back(field);
    }
  }
  return sections;
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// "pkg/LinktrackNode2[]" and "pkg/msg/LinktrackNode2[]" name the same type as "LinktrackNode2[]".
std::string WithoutPackage(const std::string& type) { return type.substr(type.rfind('/') + 1); }

bool FieldsMatch(const std::string& what, const std::vector<Field>& got, const char* expected_text,
                 std::string* why) {
  const std::vector<Field> expected = ParseSections(expected_text).front().fields;
  for (std::size_t i = 0; i < std::max(got.size(), expected.size()); ++i) {
    const std::string number = what + " field " + std::to_string(i + 1);
    if (i >= got.size()) {
      *why = number + ": expected " + expected[i].type + " " + expected[i].name + ", got none (" +
             std::to_string(got.size()) + " fields)";
      return false;
    }
    if (i >= expected.size()) {
      *why = number + ": unexpected " + got[i].type + " " + got[i].name + " (expected " +
             std::to_string(expected.size()) + " fields)";
      return false;
    }
    if (WithoutPackage(got[i].type) != expected[i].type || got[i].name != expected[i].name) {
      *why = number + ": expected " + expected[i].type + " " + expected[i].name + ", got " + got[i].type +
             " " + got[i].name;
      return false;
    }
  }
  return true;
}

}  // namespace

// ---- Time -----------------------------------------------------------------------------------------------

Time TimeFromNs(std::uint64_t ns) {
  UWB_CHECK_MSG(ns / kNsPerS <= static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()),
                "time " + std::to_string(ns) + " ns does not fit builtin_interfaces/Time's int32 sec");
  return Time{static_cast<std::int32_t>(ns / kNsPerS), static_cast<std::uint32_t>(ns % kNsPerS)};
}

std::uint64_t TimeToNs(const Time& t) {
  UWB_CHECK_MSG(t.sec >= 0, "negative time " + std::to_string(t.sec) + " s");
  return static_cast<std::uint64_t>(t.sec) * kNsPerS + t.nanosec;
}

// ---- Encode, Decode -------------------------------------------------------------------------------------

void Encode(const LinktrackNodeframe2& m, std::vector<std::uint8_t>* out) { EncodeMessage(m, out); }
void Encode(const PoseStamped& m, std::vector<std::uint8_t>* out) { EncodeMessage(m, out); }
void Encode(const RangeLabels& m, std::vector<std::uint8_t>* out) { EncodeMessage(m, out); }
void Encode(const TfMessage& m, std::vector<std::uint8_t>* out) { EncodeMessage(m, out); }

bool Decode(const std::uint8_t* data, std::size_t size, LinktrackNodeframe2* m, std::string* why) {
  return DecodeMessage(data, size, m, why);
}
bool Decode(const std::uint8_t* data, std::size_t size, PoseStamped* m, std::string* why) {
  return DecodeMessage(data, size, m, why);
}
bool Decode(const std::uint8_t* data, std::size_t size, RangeLabels* m, std::string* why) {
  return DecodeMessage(data, size, m, why);
}
bool Decode(const std::uint8_t* data, std::size_t size, TfMessage* m, std::string* why) {
  return DecodeMessage(data, size, m, why);
}

// ---- Schemas --------------------------------------------------------------------------------------------

std::string NodeFrame2SchemaName(const std::string& package) { return package + "/msg/LinktrackNodeframe2"; }

std::string NodeFrame2Definition(const std::string& package) {
  return kNodeframe2Msg + Dependency(package + "/LinktrackNode2", kNode2Msg);
}

std::string PoseStampedSchemaName() { return "geometry_msgs/msg/PoseStamped"; }

std::string PoseStampedDefinition() {
  return kPoseStampedMsg + Dependency("geometry_msgs/Pose", kPoseMsg) +
         Dependency("geometry_msgs/Point", kPointMsg) + Dependency("geometry_msgs/Quaternion", kQuaternionMsg) +
         HeaderDependencies();
}

std::string RangeLabelsSchemaName() { return "uwbsim_msgs/msg/RangeLabels"; }

std::string RangeLabelsDefinition() {
  return kRangeLabelsMsg + HeaderDependencies() + Dependency("uwbsim_msgs/RangeLabel", kRangeLabelMsg);
}

std::string TfMessageSchemaName() { return "tf2_msgs/msg/TFMessage"; }

std::string TfMessageDefinition() {
  return kTfMessageMsg + Dependency("geometry_msgs/TransformStamped", kTransformStampedMsg) +
         Dependency("geometry_msgs/Transform", kTransformMsg) +
         Dependency("geometry_msgs/Quaternion", kQuaternionMsg) + Dependency("geometry_msgs/Vector3", kVector3Msg) +
         HeaderDependencies();
}

bool IsNodeFrame2Schema(const std::string& name, const std::string& definition, std::string* why) {
  std::string reason;
  std::string* out = why != nullptr ? why : &reason;
  if (!EndsWith(name, "/msg/LinktrackNodeframe2")) {
    *out = "schema name " + name + " does not end in /msg/LinktrackNodeframe2";
    return false;
  }
  const std::vector<Section> sections = ParseSections(definition);
  if (!FieldsMatch("LinktrackNodeframe2", sections.front().fields, kNodeframe2Msg, out)) return false;
  for (std::size_t i = 1; i < sections.size(); ++i) {
    if (WithoutPackage(sections[i].type) == "LinktrackNode2") {
      return FieldsMatch("LinktrackNode2", sections[i].fields, kNode2Msg, out);
    }
  }
  *out = "no \"MSG: <package>/LinktrackNode2\" definition in the schema";
  return false;
}

}  // namespace uwb::io::ros2

#pragma once
// ROS 2 messages as bytes: the few message types uwbsim writes to and reads from ROS 2 bags (MCAP with
// schema encoding "ros2msg" and message encoding "cdr"), their CDR codecs, and their full ros2msg
// definitions as rosbag2 embeds them in an MCAP schema record. Plain bytes only: no ROS installation,
// no MCAP container (that is io/mcap.h). Our own interface package is io/ros2/uwbsim_msgs/.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace uwb::io::ros2 {

// ---- Messages ---------------------------------------------------------------------------------------

// builtin_interfaces/msg/Time: sec + nanosec, nanosec in [0, 1e9).
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};

// Nanoseconds since the epoch to a Time. Precondition: ns < 2^31 * 1e9 (the year 2038 limit of int32 sec).
Time TimeFromNs(std::uint64_t ns);  // aborts when the precondition fails
// A Time to nanoseconds since the epoch. Precondition: t.sec >= 0.
std::uint64_t TimeToNs(const Time& t);  // aborts when the precondition fails

// std_msgs/msg/Header.
struct Header {
  Time stamp;
  std::string frame_id;
};

// <package>/msg/LinktrackNode2: one anchor's range in a NodeFrame2 (nlink_parser's layout).
// dis in metres, fp_rssi / rx_rssi in dBm; role as core::LinkTrackRole.
struct LinktrackNode2 {
  std::uint8_t role = 0, id = 0;
  float dis = 0, fp_rssi = 0, rx_rssi = 0;
};

// <package>/msg/LinktrackNodeframe2: one tag frame (nlink_parser's layout; no header field). Times in ms
// as the module sends them, voltage in V, pos_3d etc. as core::NodeFrame2.
struct LinktrackNodeframe2 {
  std::uint8_t role = 0, id = 0;
  std::uint32_t local_time = 0, system_time = 0;
  float voltage = 0;
  std::array<float, 3> pos_3d{}, eop_3d{}, vel_3d{}, angle_3d{};
  std::array<float, 4> quaternion{};
  std::array<float, 3> imu_gyro_3d{}, imu_acc_3d{};
  std::vector<LinktrackNode2> nodes;
};

// geometry_msgs/msg/PoseStamped: position in metres, orientation a unit quaternion (x, y, z, w), both in
// header.frame_id.
struct PoseStamped {
  Header header;
  std::array<double, 3> position{};
  std::array<double, 4> orientation_xyzw{0, 0, 0, 1};
};

// uwbsim_msgs/msg/RangeLabel: the simulator's label of one anchor's range at a tick. condition is
// core::Condition's value (0 unknown, 1 LOS, 2 soft NLOS, 3 hard NLOS); ranges in metres.
struct RangeLabel {
  std::uint8_t anchor_id = 0;
  bool los = false;
  std::uint8_t condition = 0;
  double range_m = 0, true_range_m = 0;
};

// uwbsim_msgs/msg/RangeLabels: every label of one tick (header.stamp = the tick time, frame_id "map").
struct RangeLabels {
  Header header;
  std::vector<RangeLabel> labels;
};

// geometry_msgs/msg/TransformStamped: the pose of child_frame_id in header.frame_id (metres, unit
// quaternion x, y, z, w).
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  std::array<double, 3> translation{};
  std::array<double, 4> rotation_xyzw{0, 0, 0, 1};
};

// tf2_msgs/msg/TFMessage.
struct TfMessage {
  std::vector<TransformStamped> transforms;
};

// ---- CDR codecs -------------------------------------------------------------------------------------
// Encode: CDR (XCDR1, little-endian, the 4-byte encapsulation header 00 01 00 00), as rmw_fastrtps
// writes it: primitives aligned to their size relative to the end of the encapsulation header, strings
// as uint32 length (counting the NUL) + bytes + NUL, sequences as uint32 count + elements. *out is
// cleared first; its capacity is reused, so encoding into a buffer that is large enough allocates nothing.
void Encode(const LinktrackNodeframe2& m, std::vector<std::uint8_t>* out);
void Encode(const PoseStamped& m, std::vector<std::uint8_t>* out);
void Encode(const RangeLabels& m, std::vector<std::uint8_t>* out);
void Encode(const TfMessage& m, std::vector<std::uint8_t>* out);

// Decode: never throws, never reads out of bounds. Accepts little-endian (00 01) and big-endian (00 00)
// encapsulation; bytes after the message are ignored (CDR pads to 4). On a short or malformed buffer
// returns false with *why (optional) one line naming the byte offset from the start of the buffer, e.g.
// "byte 37: sequence length 4000000000 past the end (63 bytes)"; *m is then unspecified.
bool Decode(const std::uint8_t* data, std::size_t size, LinktrackNodeframe2* m, std::string* why);
bool Decode(const std::uint8_t* data, std::size_t size, PoseStamped* m, std::string* why);
bool Decode(const std::uint8_t* data, std::size_t size, RangeLabels* m, std::string* why);
bool Decode(const std::uint8_t* data, std::size_t size, TfMessage* m, std::string* why);

// ---- Schemas ----------------------------------------------------------------------------------------
// Schema names ("pkg/msg/Type") and complete ros2msg definitions exactly as rosbag2 embeds them in MCAP:
// the top type's .msg text, then for each dependency a line of 80 '=', a line "MSG: pkg/msg/Type" and
// that type's .msg text.

// The package nlink_parser's ROS 2 ports publish NodeFrame2 from.
inline constexpr const char* kDefaultNodeFrame2Package = "nlink_parser_ros2_interfaces";

std::string NodeFrame2SchemaName(const std::string& package = kDefaultNodeFrame2Package);
std::string NodeFrame2Definition(const std::string& package = kDefaultNodeFrame2Package);
std::string PoseStampedSchemaName();
std::string PoseStampedDefinition();
std::string RangeLabelsSchemaName();
std::string RangeLabelsDefinition();
std::string TfMessageSchemaName();
std::string TfMessageDefinition();

// For real bags: true when a schema (its name and ros2msg text) is a LinktrackNodeframe2 with the field
// layout above in any package: the name ends in "/msg/LinktrackNodeframe2", and the top-level fields and
// those of the node type match in type and order (comments, blank lines and constants ignored). False
// with *why (optional) naming the first difference, e.g. "LinktrackNode2 field 4: expected float32
// fp_rssi, got float32 fpRssi".
bool IsNodeFrame2Schema(const std::string& name, const std::string& definition, std::string* why);

}  // namespace uwb::io::ros2

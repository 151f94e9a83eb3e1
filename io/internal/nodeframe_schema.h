#pragma once
// Reading a LinktrackNodeframe2 by the schema the bag itself embeds, not by one fixed layout: the ROS 2
// ports of nlink_parser differ (the community port without a header, others with `std_msgs/Header header`
// first, nooploop's newer master with an `int64 unix_timestamp`; ROS 1 names the node powers fpRssi /
// rxRssi). A plan is compiled from the ros2msg text (with its dependencies, as rosbag2 embeds them) and
// walks the CDR bytes, skipping every field uwbsim does not use and keeping those it does.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace uwb::io::internal {

// The fields uwbsim reads from one NodeFrame2 message.
struct NodeFrameNode {
  uint8_t id = 0;
  float dis = 0, fp_rssi = 0, rx_rssi = 0;  // metres, dBm
};
struct NodeFrameFields {
  std::vector<NodeFrameNode> nodes;
};

class NodeFrameSchema {
 public:
  // Compiles `definition` (ros2msg, the top type first, then "====...", "MSG: pkg/Type" sections). The
  // top type must have a sequence or array of a message type whose fields include `id` (an integer),
  // `dis`, and `fp_rssi`/`fpRssi`, `rx_rssi`/`rxRssi` (float32 or float64). False with *why naming what
  // is missing or unparsable.
  bool Compile(const std::string& definition, std::string* why);

  // Decodes one CDR message (either byte order). Never throws, never reads out of bounds; false with
  // *why naming the byte on a short or malformed buffer.
  bool Decode(const uint8_t* data, size_t size, NodeFrameFields* out, std::string* why) const;

  NodeFrameSchema();
  ~NodeFrameSchema();
  NodeFrameSchema(NodeFrameSchema&&) noexcept;
  NodeFrameSchema& operator=(NodeFrameSchema&&) noexcept;

 private:
  struct Plan;
  std::unique_ptr<Plan> plan_;
};

}  // namespace uwb::io::internal

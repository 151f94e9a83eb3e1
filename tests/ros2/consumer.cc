// Built by colcon_build_test.sh against the C++ headers that ROS 2's generator wrote for uwbsim_msgs: the
// messages of uwbsim's bags as a ROS 2 node's code sees them. Prints the rosidl-generated YAML of one
// RangeLabels message.
#include <iostream>

#include "uwbsim_msgs/msg/range_labels.hpp"

int main() {
  uwbsim_msgs::msg::RangeLabels labels;
  labels.header.stamp.sec = 12;
  labels.header.stamp.nanosec = 340000000u;
  labels.header.frame_id = "map";
  uwbsim_msgs::msg::RangeLabel label;
  label.anchor_id = 3;
  label.los = false;
  label.condition = uwbsim_msgs::msg::RangeLabel::NLOS_HARD;
  label.range_m = 7.25;
  label.true_range_m = 6.5;
  labels.labels.push_back(label);
  std::cout << uwbsim_msgs::msg::to_yaml(labels);
  return 0;
}

#pragma once
// Inspecting a LinkTrack NodeFrame2 stream (a real tag's or ours), or the NodeFrame2 topic of a ROS 2 bag,
// and converting it to the measurement CSV.
#include <string>

#include "core/measurement.h"
#include "io/ros2_bag.h"

namespace uwb::pipeline {

struct FramesOptions {
  // NodeFrame2 stream, always decoded as frames whatever its extension; or a ROS 2 bag (io::IsMcapFile),
  // whose NodeFrame2 topic is read (with its ground truth, when it has some).
  std::string in;
  std::string out;  // optional measurement CSV
  io::BagReadOptions source;  // a bag's topic and anchors; anchors also replace a stream's sidecar
};

struct FramesReport {
  std::string text;  // what `uwbsim frames` prints: the frame counts, rows, anchors heard, time span
  long rows = 0;
};

// Throws core::InputError for an empty or unreadable stream, a stream with no intact frame (the error is
// then the only output: its message carries the frame counts), or a bad anchor sidecar.
FramesReport Frames(const FramesOptions& options);

}  // namespace uwb::pipeline

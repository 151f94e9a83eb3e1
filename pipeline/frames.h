#pragma once
// Inspecting a LinkTrack NodeFrame2 stream (a real tag's or ours) and converting it to the measurement CSV.
#include <string>

#include "core/measurement.h"

namespace uwb::pipeline {

struct FramesOptions {
  std::string in;   // NodeFrame2 stream; always decoded as frames, whatever its extension
  std::string out;  // optional measurement CSV
};

struct FramesReport {
  std::string text;  // what `uwbsim frames` prints: the frame counts, rows, anchors heard, time span
  long rows = 0;
};

// Throws core::InputError for an empty or unreadable stream, a stream with no intact frame (the error is
// then the only output: its message carries the frame counts), or a bad anchor sidecar.
FramesReport Frames(const FramesOptions& options);

}  // namespace uwb::pipeline

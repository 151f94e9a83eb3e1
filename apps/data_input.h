#pragma once
// Loading measurement logs for the commands: measurement CSV (ours, eWINE, Hanyang) and LinkTrack
// NodeFrame2 binary streams (real tags or `uwbsim generate --format linktrack`).
#include <string>

#include "core/measurement.h"

namespace uwb::apps {

// True when `path` is read as a LinkTrack NodeFrame2 stream: its name ends in ".bin", or its first two
// bytes are the NodeFrame2 header 0x55 0x04.
bool IsLinkTrackFile(const std::string& path);

// Reads `path` into a log.
// - A LinkTrack file (IsLinkTrackFile) is decoded as a NodeFrame2 stream, with anchor positions from
//   its sidecar `<path>.anchors.yaml` when present (core/linktrack.h). A one-line count of frames read
//   and skipped goes to stderr. A stream with no good frame returns an EMPTY log (not an error), so
//   commands must handle zero rows; an empty file is an error.
// - Anything else is read as a measurement CSV (core::ReadMeasurementCsv), which refuses zero rows.
// Throws core::InputError naming the file on bad input.
core::MeasurementLog LoadMeasurementLog(const std::string& path);

}  // namespace uwb::apps

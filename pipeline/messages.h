#pragma once
// Where a whole-scenario call reports what happens while it runs: progress and notes for a person
// (stderr in the CLI), and warnings. Nothing here decides output bytes; files are written by the calls.
#include <functional>
#include <string>

namespace uwb::pipeline {

struct Messages {
  std::function<void(const std::string&)> note;     // progress and summaries; default: dropped
  std::function<void(const std::string&)> warning;  // something the user should know; default: dropped
  // A transient status of a long step ("train office-all: epoch 3/10 [######    ]"), replaced by the next
  // one: the CLI redraws it in place on a terminal and drops it otherwise; default: dropped.
  std::function<void(const std::string&)> progress;
  void Note(const std::string& text) const {
    if (note) note(text);
  }
  void Warn(const std::string& text) const {
    if (warning) warning(text);
  }
  void Progress(const std::string& text) const {
    if (progress) progress(text);
  }
};

// The uwbsim version, e.g. "0.1.0" (CMake's project version).
const char* Version();

}  // namespace uwb::pipeline

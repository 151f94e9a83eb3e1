#pragma once
// `uwbsim merge DIR... --out DIR`: one entry point for every sharded command. A dataset's partials
// (pipeline/dataset.h) and the job partials of experiment, stress and layout-check (pipeline/jobs.h) are
// told apart by their partial manifest, and each is finished by its own command's code.
#include <string>

#include "pipeline/dataset.h"
#include "pipeline/messages.h"

namespace uwb::pipeline {

// Merges the partial folders and returns what to print: one line ("wrote DIR/summary.json: ..."), after the
// limit table for a layout-check. Every shard's files are checked against the SHA-256 their records hold
// before any is copied; a merge that fails removes every file and folder it wrote (`out` too when it
// created it), so it can simply be run again.
// Throws core::InputError as MergeDatasets / MergeJobs do, and for partials of a kind this build does not
// know.
std::string Merge(const MergeOptions& options, const Messages& messages = {});

}  // namespace uwb::pipeline

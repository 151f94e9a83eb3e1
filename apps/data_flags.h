#pragma once
// The flags every command that reads measurement rows shares: what to do with an invalid row.
#include <CLI/CLI.hpp>

#include "core/csv.h"

namespace uwb::apps {

// --skip-invalid-rows and --max-invalid-fraction into `options` (core::InvalidRowOptions, whose IsValid
// the pipeline call checks).
inline void AddInvalidRowFlags(CLI::App* cmd, core::InvalidRowOptions* options) {
  cmd->add_flag("--skip-invalid-rows", options->skip,
                "drop CSV rows with a non-finite, empty, out-of-range or malformed field instead of refusing the\n"
                "file; prints one line counting them by reason (value ranges: core/README.md)");
  cmd->add_option("--max-invalid-fraction", options->max_fraction,
                  "with --skip-invalid-rows, still refuse a file when more than this share of its rows is invalid")
      ->capture_default_str();
}

}  // namespace uwb::apps

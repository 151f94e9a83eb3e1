#pragma once
// Internal to renders/: what every gnuplot figure shares (plots.cc, sweep_plots.cc): quoting, the script
// header, and running gnuplot into <stem>.png beside <stem>.csv and <stem>.gp.
#include <string>

#include "renders/plots.h"

namespace uwb::renders::internal {

// A gnuplot single-quoted string literal ('' escapes a quote; newlines become spaces).
std::string GnuplotQuote(const std::string& s);

// The first lines of a figure's script: terminal (pngcairo at the options' size), output, CSV separator,
// title, grid and key box. `datafile` and `outfile` may be overridden with `gnuplot -e`.
std::string GnuplotScriptHeader(const std::string& stem, const PlotOptions& options, const std::string& title);

// Writes <out_dir>/<stem>.csv and .gp, runs gnuplot into a temporary PNG and renames it onto <stem>.png.
// Returns the PNG path. Throws core::InputError for an unwritable out_dir, gnuplot not found (naming the
// Debian package), or gnuplot failing (with the tail of its output).
std::string RunGnuplot(const std::string& stem, const std::string& csv, const std::string& script,
                       const PlotOptions& options);

}  // namespace uwb::renders::internal

#pragma once
// Localizing a log and evaluating it: P(LOS) from a model or from classify's p_los column, the tag
// height from --tag-z or the run's metadata, estimation (localization::Localize, which never sees truth)
// and then, when the log has truth, evaluation (localization::Evaluate).
#include <optional>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/estimate.h"
#include "core/measurement.h"
#include "io/ros2_bag.h"
#include "io/run_metadata.h"
#include "localization/error_statistics.h"
#include "localization/localizer.h"
#include "model/classifier.h"
#include "pipeline/messages.h"

namespace uwb::pipeline {

struct LocalizeJobOptions {
  std::string data;   // measurement log (CSV or LinkTrack)
  std::string model;  // classifier model file; optional when the log has classify's p_los column
  // Methods; empty = nwls,robust, plus wls-paper,wls when P(LOS) is available (a model or a p_los column).
  std::vector<core::Method> methods;
  // localize.tag_z_m NaN = take the tag height from the run metadata <data>.meta.json (2-D needs one).
  localization::LocalizeOptions localize;
  std::string out;            // results CSV
  bool condition_column = false;
  std::string summary_json;   // optional: the table's statistics as JSON
  core::InvalidRowOptions invalid_rows;
  io::BagReadOptions source;         // a ROS 2 bag's topic and anchors (io/ros2_bag.h); --anchors also a stream's

  bool IsValid(std::string* why) const;
};

// Where the tag height came from.
enum class TagZSource { kNotUsed, kOption, kRunMetadata };

struct LocalizeReport {
  std::string source;
  long ranges = 0;
  // The epochs localized: with a tick schedule, one per tick (heard or not); without, those the rows form.
  int epochs = 0;
  // The tick schedule used: the caller's (localize.ticks), else the run metadata's (tick_count, t0_s,
  // rate_hz) when the epoch window is 0; nothing for a real log or an old sidecar.
  std::optional<localization::TickSchedule> ticks;
  double tag_z_m = core::kNaN;
  TagZSource tag_z_source = TagZSource::kNotUsed;
  bool p_los_from_column = false;  // P(LOS) came from the log's p_los column rather than a model
  bool evaluated = false;          // the log had ground-truth positions
  std::vector<core::EpochEstimate> estimates;  // as written (with error_m when evaluated)
  std::vector<localization::MethodSummary> summaries;
  int dims = 2;                // the solve's dimensions
  double epoch_window_s = 0.0;  // the epoch window used
};

// Runs the whole job and writes the results (and the JSON summary, with each method's availability, the
// share of epochs solved "ok"). A log without a tick schedule gets a note (messages.note) that availability
// counts the epochs present, not ticks with no anchor heard. Warnings (an ignored p_los column, a log that
// is not tick-synchronised, mostly degenerate 3-D epochs) go to messages.warning.
// Throws core::InputError naming the field: "methods" for a weighted method without P(LOS), "tag_z_m"
// for 2-D without a tag height, and whatever the readers and the localizer refuse.
LocalizeReport LocalizeAndEvaluate(const LocalizeJobOptions& options, const Messages& messages = {});

// LocalizeAndEvaluate on a log in memory (the Python module's table): `meta` stands for its run metadata
// (the tag height and tick schedule), `classifier` (may be null) for options.model. Writes nothing:
// options.data, model, out and summary_json are not used. Throws as LocalizeAndEvaluate.
LocalizeReport LocalizeLog(const core::MeasurementLog& log, const std::optional<io::RunMetadata>& meta,
                           const model::Classifier* classifier, const LocalizeJobOptions& options,
                           const Messages& messages = {});

struct EvaluateJobOptions {
  std::string results;       // results CSV
  std::string cdf_out;       // optional: method,error_m,cdf
  std::string summary_json;  // optional
};

struct EvaluateReport {
  std::vector<localization::MethodSummary> summaries;
};

EvaluateReport EvaluateResults(const EvaluateJobOptions& options);

}  // namespace uwb::pipeline

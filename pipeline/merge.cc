#include "pipeline/merge.h"

#include "core/error.h"
#include "pipeline/experiment.h"
#include "pipeline/jobs.h"
#include "pipeline/layout_check.h"
#include "pipeline/stress.h"

namespace uwb::pipeline {

std::string Merge(const MergeOptions& options, const Messages& messages) {
  if (options.inputs.empty()) core::ThrowInputError("inputs", "expected at least one partial output folder");
  if (!IsJobsPartial(options.inputs.front())) {
    const DatasetReport r = MergeDatasets(options, messages);
    return "wrote " + r.manifest + ": " + std::to_string(r.runs_planned) + " run(s), " + std::to_string(r.rows) + " rows";
  }
  const MergedJobs merged = MergeJobs(options.inputs, options.out, messages);
  if (merged.kind == "experiment") {
    const ExperimentReport r = FinishMergedExperiment(merged, options.out, messages);
    return "wrote " + r.report_md + " and " + r.summary_json + ": " + std::to_string(r.jobs_planned) + " job(s)";
  }
  if (merged.kind == "layout-check") {
    const LayoutCheckReport r = FinishMergedLayoutCheck(merged, options.out, messages);
    return r.table + "wrote " + r.summary_json + " and " + r.junit_xml + ": " + std::to_string(r.jobs_planned) +
           " seed(s), " + (r.pass ? "every limit holds" : "a limit FAILED");
  }
  if (merged.kind == "stress") {
    const StressReport r = FinishMergedStress(merged, options.out, messages);
    return "wrote " + r.table_csv + ", " + r.table_md + " and " + r.summary_json + ": " + std::to_string(r.jobs_planned) + " job(s)";
  }
  core::ThrowInputError(options.inputs.front(), "partial results of kind '" + merged.kind + "', which this uwbsim cannot merge");
}

}  // namespace uwb::pipeline

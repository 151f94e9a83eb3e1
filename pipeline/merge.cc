#include "pipeline/merge.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <vector>

#include "core/error.h"
#include "pipeline/experiment.h"
#include "pipeline/jobs.h"
#include "pipeline/layout_check.h"
#include "pipeline/stress.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;

// What `out` held before a merge, so a failed merge can take back everything it wrote: the files and
// folders it added (a new `out` itself included). Files that were there before are left as they were.
class OutputSnapshot {
 public:
  explicit OutputSnapshot(const std::string& out) : out_(out) {
    std::error_code ec;
    existed_ = fs::exists(out_, ec);
    if (!existed_ || !fs::is_directory(out_, ec)) return;
    for (auto it = fs::recursive_directory_iterator(out_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      before_.insert(it->path().string());
    }
  }

  // Removes what was added since the snapshot (deepest first), and `out` when the merge created it.
  void Restore() const {
    std::error_code ec;
    if (!fs::exists(out_, ec)) return;
    if (!existed_) {
      fs::remove_all(out_, ec);
      return;
    }
    std::vector<fs::path> added;
    for (auto it = fs::recursive_directory_iterator(out_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (!before_.count(it->path().string())) added.push_back(it->path());
    }
    std::sort(added.begin(), added.end(), [](const fs::path& a, const fs::path& b) { return a.string() > b.string(); });
    for (const fs::path& p : added) fs::remove_all(p, ec);
  }

 private:
  std::string out_;
  bool existed_ = false;
  std::set<std::string> before_;
};

std::string MergeInto(const MergeOptions& options, const Messages& messages) {
  if (!IsJobsPartial(options.inputs.front())) {
    const DatasetReport r = MergeDatasets(options, messages);
    return "wrote " + r.manifest + ": " + std::to_string(r.runs_planned) + " run(s), " + std::to_string(r.rows) + " rows";
  }
  const MergedJobs merged = MergeJobs(options.inputs, options.out, messages);
  std::string line;
  if (merged.kind == "experiment") {
    const ExperimentReport r = FinishMergedExperiment(merged, options.out, messages);
    line = "wrote " + r.report_md + " and " + r.summary_json + ": " + std::to_string(r.jobs_planned) + " job(s)";
  } else if (merged.kind == "layout-check") {
    const LayoutCheckReport r = FinishMergedLayoutCheck(merged, options.out, messages);
    line = r.table + "wrote " + r.summary_json + " and " + r.junit_xml + ": " + std::to_string(r.jobs_planned) +
           " seed(s), " + (r.pass ? "every limit holds" : "a limit FAILED");
  } else if (merged.kind == "stress") {
    const StressReport r = FinishMergedStress(merged, options.out, messages);
    line = "wrote " + r.table_csv + ", " + r.table_md + " and " + r.summary_json + ": " + std::to_string(r.jobs_planned) +
           " job(s)";
  } else {
    core::ThrowInputError(options.inputs.front(),
                          "partial results of kind '" + merged.kind + "', which this uwbsim cannot merge");
  }
  // The merged folder is whole now: a partial manifest left in it (when out is an input) would make it look
  // like a shard. Removed last, so a merge that failed before can be run again.
  RemoveJobsPartial(options.out);
  return line;
}

}  // namespace

std::string Merge(const MergeOptions& options, const Messages& messages) {
  if (options.inputs.empty()) core::ThrowInputError("inputs", "expected at least one partial output folder");
  const OutputSnapshot snapshot(options.out);
  try {
    return MergeInto(options, messages);
  } catch (...) {
    snapshot.Restore();
    throw;
  }
}

}  // namespace uwb::pipeline

#pragma once
// A command's work as a fixed list of independent jobs (experiment: a model and its tests; stress: a sweep
// point and seed; layout-check: a seed), run whole or as shard K of N (pipeline/shard.h), resumable after a
// kill, and merged back into exactly what an unsharded run writes.
//
// Every job writes its own files into the output folder (atomically, core/atomic_file.h) and finishes
// with `jobs/<id>.json`, written last:
//   {"format": "uwbsim-job", "kind": "experiment", "fingerprint": "<16 hex>", "job": "<id>",
//    "files": [{"path": "runs/seed-1.csv", "bytes": 81234, "sha256": "<64 hex>"}, ...],
//    "result": {...}}
// where "files" are the files the job wrote or used (JobFiles::Add), relative to the folder, in path order,
// with the size and SHA-256 they had when the job finished. A job is complete exactly when its JSON exists
// with the plan's fingerprint and every file it lists still has that size and SHA-256: --resume keeps only
// such jobs and runs the rest again, and merge copies a shard's file only after checking it. A whole run then builds its
// summary from every job's result; a shard K of N instead writes `partial-K-of-N.json`:
//   {"format": "uwbsim-partial", "kind": ..., "fingerprint": ..., "uwbsim_version": ..., "shard": "K/N",
//    "jobs_planned": J, "config": {...the resolved configuration...}, "job_ids": [every id],
//    "jobs": ["<id>", ...], "seconds": {"<id>": wall seconds, ...}}
// and MergeJobs combines N such folders: it checks one fingerprint and every shard once, copies every file
// (a file two shards both wrote, such as a shared training run, must be byte-identical), and returns the
// configuration and all results for the command to build the same summary.
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "pipeline/messages.h"
#include "pipeline/shard.h"

namespace uwb::pipeline {

struct JobsPlan {
  std::string kind;                  // "experiment", "stress", "layout-check"
  std::string config_json;           // the resolved configuration (JSON text), stored in partials for merge
  std::vector<std::string> job_ids;  // unique, [A-Za-z0-9_.-] (they name files)
  // FNV-1a 64 (hex) of kind, config_json, the job ids and the uwbsim version. Set by Fingerprint().
  std::string fingerprint;

  // Sets fingerprint from the other fields.
  void Fingerprint();
};

// A command's `jobs` option (threads): 0 = one per core, else 1..kMaxJobs.
inline constexpr int kMaxJobs = 64;
// False with "jobs: expected 0 (one per core) to 64, got <jobs>" outside 0..kMaxJobs.
bool JobsValid(int jobs, std::string* why);
// Threads for a valid `jobs`: `jobs` itself when positive, 0 = one per core (at least 1, at most kMaxJobs).
int ThreadsForJobs(int jobs);

// The files one job vouches for, and the files this resume found intact. Each job has its own JobFiles,
// used from the job's thread only.
class JobFiles {
 public:
  // Records `path` (a file inside the output folder, as the job names it: out_dir + "/" + rel) in the job's
  // record: its size and SHA-256 are taken when the job returns. A file the job removes again must not be added.
  void Add(const std::string& path);
  // True under --resume for a file inside the output folder that a job record of this plan lists and that
  // still has the size and SHA-256 recorded: a file jobs share (a training run, a model) may be reused only then.
  bool Verified(const std::string& path) const;

  // Every file added, relative to the output folder, sorted and unique.
  std::vector<std::string> Added() const;
  JobFiles(std::string out_dir, const std::set<std::string>* verified) : out_dir_(std::move(out_dir)), verified_(verified) {}

 private:
  std::string Relative(const std::string& path) const;
  std::string out_dir_;
  const std::set<std::string>* verified_;  // relative paths; never null
  std::set<std::string> added_;
};

// Runs one job: writes its files under `out_dir` and returns its result as JSON text (an object).
using JobFn = std::function<std::string(size_t job, const std::string& out_dir)>;
// The same for a job that vouches for its files (adds every file it writes or uses to `files`).
using JobWithFilesFn = std::function<std::string(size_t job, const std::string& out_dir, JobFiles& files)>;

struct JobsOptions {
  std::string out;     // output folder (created)
  ShardSpec shard;     // 1/1 = every job
  bool resume = false; // keep jobs whose jobs/<id>.json is complete with this plan's fingerprint
  // Jobs run at once (>= 1), each on its own thread, claimed in plan order; run_job must then be safe to
  // call concurrently. The results are the same for any count.
  int parallel = 1;

  bool IsValid(std::string* why) const;
};

struct JobsRun {
  // Result JSON text of every job of this shard, by job index (empty for jobs of other shards).
  std::vector<std::string> results;
  // Wall seconds of each job run now, by job index (NaN for jobs kept or of other shards). Never part of a
  // job's result: results must be the same bytes on any host.
  std::vector<double> seconds;
  int run = 0;   // jobs run now
  int kept = 0;  // jobs kept (resume)
  std::string partial;  // the partial manifest written (shards only), else empty
};

// Runs the plan's jobs of `options.shard` in order, `options.parallel` at a time; `run_job` does the work.
// One note per job ("<kind>: job i/J <id> (<s> s elapsed)"), never two at once. Without resume, existing
// job results are ignored and redone. With resume, a job is kept only when its record and every file it
// lists are intact (a note names a damaged file; the job runs again), and the folder is refused (InputError
// naming the file) when it was made with other settings: a job record of another kind or fingerprint
// (another configuration, seed or uwbsim version), a record of a job outside `options.shard`, or a
// partial-K-of-N.json other than the one this run writes. Throws core::InputError for invalid options or an
// unwritable folder, and the first exception a job throws (no job starts after it; the running ones finish).
JobsRun RunJobs(const JobsPlan& plan, const JobsOptions& options, const JobWithFilesFn& run_job,
                const Messages& messages = {});
// A job without files to vouch for.
JobsRun RunJobs(const JobsPlan& plan, const JobsOptions& options, const JobFn& run_job, const Messages& messages = {});

// The path of job `id`'s result inside `out_dir`.
std::string JobResultPath(const std::string& out_dir, const std::string& id);

struct MergedJobs {
  std::string kind;
  std::string config_json;
  std::string fingerprint;
  std::vector<std::string> job_ids;
  std::vector<std::string> results;  // every job's result JSON, by job index
  std::vector<double> seconds;       // wall seconds each shard recorded per job (NaN when kept or unknown)
};

// True when `dir` holds a job partial (partial-K-of-N.json of format uwbsim-partial).
bool IsJobsPartial(const std::string& dir);

// Combines partial folders into `out` (which may be one of them): the job records and the files they list,
// each checked against its record's size and SHA-256 before anything is written. Throws core::InputError
// naming the folder for a missing or malformed partial, partials of different kinds, configurations or
// versions, a shard given twice or missing, and naming the shard's file for a job result missing or a file
// missing or not the size and SHA-256 its record holds, or a file two partials hold with different bytes.
// The partial manifest of `out`, when it is an input, is left for the caller to remove once the command's
// summary is written (RemoveJobsPartial), so a failed merge can be run again.
MergedJobs MergeJobs(const std::vector<std::string>& dirs, const std::string& out, const Messages& messages = {});

// Removes the partial manifest of `dir` (the merged folder, when it was an input): it is whole now. Nothing
// when there is none.
void RemoveJobsPartial(const std::string& dir);

}  // namespace uwb::pipeline

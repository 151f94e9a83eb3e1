#include "pipeline/jobs.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/hash.h"

namespace uwb::pipeline {

bool JobsValid(int jobs, std::string* why) {
  if (jobs >= 0 && jobs <= kMaxJobs) return true;
  *why = "jobs: expected 0 (one per core) to " + std::to_string(kMaxJobs) + ", got " + std::to_string(jobs);
  return false;
}

int ThreadsForJobs(int jobs) {
  return jobs > 0 ? jobs : std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, kMaxJobs);
}

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kJobFormat = "uwbsim-job";
constexpr const char* kPartialFormat = "uwbsim-partial";

std::string PartialName(const ShardSpec& shard) {
  return "partial-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json";
}

// The result of a complete job file with `fingerprint`, or empty when absent, partial or of another plan.
std::string ReadJobResult(const std::string& path, const std::string& fingerprint, const std::string& id) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return "";
  const Json j = Json::parse(core::ReadWholeFile(path), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("format", "") != kJobFormat || j.value("fingerprint", "") != fingerprint ||
      j.value("job", "") != id || !j.contains("result") || !j["result"].is_object()) {
    return "";
  }
  return j["result"].dump();
}

bool SameBytes(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::file_size(a, ec) != fs::file_size(b, ec)) return false;
  return core::ReadWholeFile(a.string()) == core::ReadWholeFile(b.string());
}

}  // namespace

void JobsPlan::Fingerprint() {
  std::string canonical = kind + "\n" + config_json + "\n" + Version() + "\n";
  for (const std::string& id : job_ids) canonical += id + "\n";
  fingerprint = core::Hex64(core::Fnv1a64(canonical));
}

std::string JobResultPath(const std::string& out_dir, const std::string& id) {
  return (fs::path(out_dir) / "jobs" / (id + ".json")).string();
}

bool JobsOptions::IsValid(std::string* why) const {
  if (out.empty()) {
    *why = "out: expected an output folder";
    return false;
  }
  if (parallel < 1 || parallel > 64) {
    *why = "jobs: expected 1..64 jobs at once, got " + std::to_string(parallel);
    return false;
  }
  return true;
}

namespace {

// Removes what killed runs left in `dir` and every folder below it, with the one line per folder that every
// sweep prints ("removed N stale temp files of killed runs in DIR"). A stale temporary folder (a killed PNG
// render's frames) goes whole, not entered.
void SweepStaleTemporariesBelow(const std::string& dir) {
  std::vector<std::string> dirs = {dir};
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_directory(ec)) continue;
    if (core::IsStaleTemporaryName(it->path().filename().string())) {
      it.disable_recursion_pending();
    } else {
      dirs.push_back(it->path().string());
    }
  }
  for (const std::string& d : dirs) core::SweepStaleTemporariesOnce(d);
}

}  // namespace

JobsRun RunJobs(const JobsPlan& plan, const JobsOptions& options, const JobFn& run_job, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("jobs options", why);
  std::error_code ec;
  fs::create_directories(fs::path(options.out) / "jobs", ec);
  if (ec) core::ThrowInputError(options.out, "cannot create the output folder (" + ec.message() + ")");
  if (options.resume) SweepStaleTemporariesBelow(options.out);
  const auto t0 = std::chrono::steady_clock::now();
  JobsRun run;
  run.results.resize(plan.job_ids.size());
  run.seconds.assign(plan.job_ids.size(), std::nan(""));
  std::vector<size_t> mine;  // this shard's jobs, in plan order
  for (size_t i = 0; i < plan.job_ids.size(); ++i) {
    if (options.shard.Contains(i)) mine.push_back(i);
  }
  // Workers claim the jobs in plan order; each job's result lands in its own slot, so the results do not
  // depend on how many run at once. Notes are serialized; after a job throws, no new job starts.
  std::mutex mu;
  std::atomic<size_t> next{0};
  std::atomic<int> run_now{0}, kept{0};
  std::exception_ptr error;
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto note = [&](const std::string& text) {
    std::lock_guard<std::mutex> lock(mu);
    messages.Note(text);
  };
  const auto worker = [&] {
    for (size_t n; (n = next++) < mine.size();) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (error) return;
      }
      const size_t i = mine[n];
      const std::string& id = plan.job_ids[i];
      const std::string path = JobResultPath(options.out, id);
      char line[512];
      try {
        if (options.resume) {
          std::string kept_result = ReadJobResult(path, plan.fingerprint, id);
          if (!kept_result.empty()) {
            run.results[i] = std::move(kept_result);
            ++kept;
            std::snprintf(line, sizeof line, "%s: job %zu/%zu %s: complete, kept (%.1f s elapsed)", plan.kind.c_str(),
                          n + 1, mine.size(), id.c_str(), elapsed());
            note(line);
            continue;
          }
        }
        std::snprintf(line, sizeof line, "%s: job %zu/%zu %s (%.1f s elapsed)", plan.kind.c_str(), n + 1, mine.size(),
                      id.c_str(), elapsed());
        note(line);
        const auto job_t0 = std::chrono::steady_clock::now();
        const std::string result = run_job(i, options.out);
        run.seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - job_t0).count();
        Json parsed = Json::parse(result);
        Json j = {{"format", kJobFormat}, {"kind", plan.kind}, {"fingerprint", plan.fingerprint}, {"job", id},
                  {"result", parsed}};
        core::WriteFileAtomically(path, j.dump(2) + "\n");
        run.results[i] = parsed.dump();
        ++run_now;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  const int parallel = std::max(1, std::min<int>(options.parallel, static_cast<int>(mine.size())));
  std::vector<std::thread> others;
  for (int t = 1; t < parallel; ++t) others.emplace_back(worker);
  worker();
  for (std::thread& t : others) t.join();
  if (error) std::rethrow_exception(error);
  run.run = run_now;
  run.kept = kept;
  if (!options.shard.whole()) {
    Json ids = Json::array();
    Json seconds = Json::object();
    for (size_t i = 0; i < plan.job_ids.size(); ++i) {
      if (!options.shard.Contains(i)) continue;
      ids.push_back(plan.job_ids[i]);
      if (std::isfinite(run.seconds[i])) seconds[plan.job_ids[i]] = run.seconds[i];
    }
    Json partial = {{"format", kPartialFormat},
                    {"kind", plan.kind},
                    {"fingerprint", plan.fingerprint},
                    {"uwbsim_version", Version()},
                    {"shard", options.shard.ToString()},
                    {"jobs_planned", plan.job_ids.size()},
                    {"config", Json::parse(plan.config_json)},
                    {"job_ids", Json(plan.job_ids)},
                    {"jobs", ids},
                    {"seconds", seconds}};
    run.partial = (fs::path(options.out) / PartialName(options.shard)).string();
    core::WriteFileAtomically(run.partial, partial.dump(2) + "\n");
  }
  return run;
}

namespace {

// The one partial manifest in `dir` (any format), or empty.
std::string FindPartial(const std::string& dir) {
  std::error_code ec;
  std::string found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("partial-", 0) == 0 && e.path().extension() == ".json") {
      if (!found.empty()) core::ThrowInputError(dir, "holds more than one partial-K-of-N.json");
      found = e.path().string();
    }
  }
  return found;
}

}  // namespace

bool IsJobsPartial(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  std::string path;
  try {
    path = FindPartial(dir);
  } catch (const core::InputError&) {
    return false;
  }
  if (path.empty()) return false;
  const Json j = Json::parse(core::ReadWholeFile(path), nullptr, false);
  return j.is_object() && j.value("format", "") == kPartialFormat;
}

MergedJobs MergeJobs(const std::vector<std::string>& dirs, const std::string& out, const Messages& messages) {
  if (dirs.empty()) core::ThrowInputError("inputs", "expected at least one partial output folder");
  if (out.empty()) core::ThrowInputError("out", "expected an output folder");
  MergedJobs merged;
  std::set<int> shards_seen;
  int shard_count = 0;
  std::string version;
  std::map<std::string, std::string> job_dir;  // job id -> the folder holding its result
  std::map<std::string, double> job_seconds;
  for (const std::string& dir : dirs) {
    const std::string path = FindPartial(dir);
    if (path.empty()) core::ThrowInputError(dir, "no partial-K-of-N.json: not the output of a --shard K/N run");
    const Json j = Json::parse(core::ReadWholeFile(path), nullptr, false);
    if (!j.is_object() || j.value("format", "") != kPartialFormat || !j.contains("config") ||
        !j.contains("jobs") || !j.contains("job_ids") || !j.contains("shard")) {
      core::ThrowInputError(path, "expected a uwbsim-partial manifest (format, kind, fingerprint, shard, config, jobs)");
    }
    const std::string kind = j.value("kind", "");
    const std::string fingerprint = j.value("fingerprint", "");
    if (merged.kind.empty()) {
      merged.kind = kind;
      merged.fingerprint = fingerprint;
      merged.config_json = j["config"].dump();
      merged.job_ids = j["job_ids"].get<std::vector<std::string>>();
      version = j.value("uwbsim_version", "");
    } else if (kind != merged.kind) {
      core::ThrowInputError(path, "is a partial " + kind + " result; the first folder holds a partial " + merged.kind);
    } else if (fingerprint != merged.fingerprint || j.value("uwbsim_version", "") != version) {
      core::ThrowInputError(path, "comes from a different configuration or uwbsim version (fingerprint " + fingerprint +
                                      ", expected " + merged.fingerprint + "): partials must come from one run");
    }
    const ShardSpec shard = ParseShard(j.value("shard", ""));
    if (shard_count == 0) shard_count = shard.count;
    if (shard.count != shard_count) {
      core::ThrowInputError(path, "is shard " + shard.ToString() + "; the others are of " + std::to_string(shard_count));
    }
    if (!shards_seen.insert(shard.index).second) {
      core::ThrowInputError(path, "shard " + shard.ToString() + " is given twice");
    }
    for (const std::string& id : j["jobs"].get<std::vector<std::string>>()) job_dir[id] = dir;
    if (j.contains("seconds") && j["seconds"].is_object()) {
      for (const auto& [id, v] : j["seconds"].items()) {
        if (v.is_number()) job_seconds[id] = v.get<double>();
      }
    }
  }
  if (static_cast<int>(shards_seen.size()) != shard_count) {
    std::string missing;
    for (int k = 1; k <= shard_count; ++k) {
      if (!shards_seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    }
    core::ThrowInputError("inputs", "shard(s) " + missing + " of " + std::to_string(shard_count) + " missing");
  }
  merged.results.resize(merged.job_ids.size());
  merged.seconds.assign(merged.job_ids.size(), std::nan(""));
  for (size_t i = 0; i < merged.job_ids.size(); ++i) {
    const auto it = job_seconds.find(merged.job_ids[i]);
    if (it != job_seconds.end()) merged.seconds[i] = it->second;
  }
  for (size_t i = 0; i < merged.job_ids.size(); ++i) {
    const std::string& id = merged.job_ids[i];
    const auto it = job_dir.find(id);
    if (it == job_dir.end()) core::ThrowInputError("inputs", "no partial holds job " + id);
    merged.results[i] = ReadJobResult(JobResultPath(it->second, id), merged.fingerprint, id);
    if (merged.results[i].empty()) {
      core::ThrowInputError(JobResultPath(it->second, id), "missing or incomplete job result (rerun that shard with --resume)");
    }
  }
  // Copy every file (job results included) but the partial manifests and temporaries.
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) core::ThrowInputError(out, "cannot create the output folder (" + ec.message() + ")");
  long copied = 0;
  for (const std::string& dir : dirs) {
    if (fs::equivalent(dir, out, ec)) continue;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string name = e.path().filename().string();
      if (name[0] == '.' || (e.path().parent_path() == fs::path(dir) && name.rfind("partial-", 0) == 0)) continue;
      const fs::path rel = fs::relative(e.path(), dir);
      const fs::path to = fs::path(out) / rel;
      if (fs::exists(to, ec)) {
        if (!SameBytes(e.path(), to)) {
          core::ThrowInputError(e.path().string(), "differs from " + to.string() +
                                                       ", which another partial wrote: the shards did not run the same "
                                                       "configuration deterministically");
        }
        continue;
      }
      fs::create_directories(to.parent_path(), ec);  // AtomicFile names the folder when it is missing
      core::CopyFileAtomically(e.path().string(), to.string());
      ++copied;
    }
  }
  // The merged folder is whole now: a partial manifest left in it (when out is an input) would make it look
  // like a shard.
  for (const std::string& dir : dirs) {
    if (fs::equivalent(dir, out, ec)) fs::remove(FindPartial(dir), ec);
  }
  messages.Note("merge: " + std::to_string(dirs.size()) + " partial(s), " + std::to_string(merged.job_ids.size()) +
                " job(s), " + std::to_string(copied) + " file(s) copied");
  return merged;
}

}  // namespace uwb::pipeline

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
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/hash.h"
#include "core/plain_name.h"
#include "core/sha256.h"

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

// A job record as read back: its result and the files it vouches for.
struct JobRecord {
  std::string result;  // JSON text of the result object
  std::map<std::string, core::FileDigest> files;  // relative path -> size and SHA-256
};

// A file path a record may list: relative, inside the folder, no "." / ".." parts.
bool IsInsidePath(const std::string& rel) {
  const fs::path p(rel);
  if (rel.empty() || p.is_absolute()) return false;
  for (const fs::path& part : p) {
    if (part == "." || part == ".." || part.empty()) return false;
  }
  return true;
}

// The job file at `path` when it is a complete record of job `id` with `fingerprint` (files well formed),
// else nothing: absent, damaged or of another plan.
std::optional<JobRecord> ReadJobRecord(const std::string& path, const std::string& fingerprint, const std::string& id) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  const Json j = Json::parse(core::ReadConfigFile(path), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("format", "") != kJobFormat || j.value("fingerprint", "") != fingerprint ||
      j.value("job", "") != id || !j.contains("result") || !j["result"].is_object() || !j.contains("files") ||
      !j["files"].is_array()) {
    return std::nullopt;
  }
  JobRecord record;
  record.result = j["result"].dump();
  for (const Json& f : j["files"]) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string() || !f.contains("bytes") ||
        !f["bytes"].is_number_unsigned() || !f.contains("sha256") || !f["sha256"].is_string() ||
        !IsInsidePath(f["path"].get<std::string>()) || !core::IsSha256Hex(f["sha256"].get<std::string>())) {
      return std::nullopt;
    }
    record.files[f["path"].get<std::string>()] = {f["bytes"].get<uint64_t>(), f["sha256"].get<std::string>()};
  }
  return record;
}

// True when `path` is a regular file of exactly `digest`'s size and SHA-256 (the size is checked first).
bool Intact(const std::string& path, const core::FileDigest& digest) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) != digest.bytes) return false;
  try {
    return core::DigestFile(path) == digest;
  } catch (const core::InputError&) {
    return false;
  }
}

// The first file of `record` under `dir` that is missing or not the size and SHA-256 recorded, or empty.
std::string FirstDamagedFile(const std::string& dir, const JobRecord& record) {
  for (const auto& [rel, digest] : record.files) {
    const std::string path = (fs::path(dir) / rel).string();
    if (!Intact(path, digest)) return path;
  }
  return "";
}

// The partial manifests (partial-*.json) directly in `dir`, by name.
std::vector<std::string> PartialNamesIn(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("partial-", 0) == 0 && e.path().extension() == ".json") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// --resume: refuses a folder made with other settings (InputError naming the file), and returns the kept
// jobs' records by job index and the files found intact (relative paths).
std::map<size_t, JobRecord> CheckResumedFolder(const JobsPlan& plan, const JobsOptions& options,
                                               std::set<std::string>* verified, const Messages& messages) {
  const std::string own_partial = options.shard.whole() ? "" : PartialName(options.shard);
  for (const std::string& name : PartialNamesIn(options.out)) {
    if (name == own_partial) continue;
    core::ThrowInputError((fs::path(options.out) / name).string(),
                          "was written by a run of other --shard settings (this run is " +
                              (options.shard.whole() ? std::string("the whole plan") : "shard " + options.shard.ToString()) +
                              "): expected a folder of the same settings (or a new --out)");
  }
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < plan.job_ids.size(); ++i) index[plan.job_ids[i]] = i;
  std::vector<std::string> records;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(options.out) / "jobs", ec)) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.' && e.path().extension() == ".json" && e.is_regular_file(ec)) records.push_back(e.path().string());
  }
  std::sort(records.begin(), records.end());
  std::map<size_t, JobRecord> kept;
  for (const std::string& path : records) {
    const Json j = Json::parse(core::ReadConfigFile(path), nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || j.value("format", "") != kJobFormat) continue;  // damaged: its job runs again
    const std::string kind = j.value("kind", ""), fingerprint = j.value("fingerprint", ""), id = j.value("job", "");
    if (kind != plan.kind || fingerprint != plan.fingerprint) {
      core::ThrowInputError(path, "was written with other settings (" + kind + " fingerprint " + fingerprint + "; this " +
                                      plan.kind + " run's is " + plan.fingerprint +
                                      "): expected a folder of the same settings and uwbsim version (or a new --out)");
    }
    const auto it = index.find(id);
    if (it == index.end() || fs::path(path).filename() != id + ".json") continue;  // not a record of this plan's
    if (!options.shard.Contains(it->second)) {
      core::ThrowInputError(path, "is job " + id + ", which shard " + options.shard.ToString() +
                                      " does not hold: the folder was made with other --shard settings; expected "
                                      "the same --shard (or a new --out)");
    }
    std::optional<JobRecord> record = ReadJobRecord(path, plan.fingerprint, id);
    if (!record) continue;
    const std::string damaged = FirstDamagedFile(options.out, *record);
    if (!damaged.empty()) {
      messages.Note(plan.kind + ": job " + id + ": " + damaged +
                    " is missing or not the size and SHA-256 its record holds: the job runs again");
      // The job's other files may still be intact and shared with kept jobs; only those checked count.
      for (const auto& [rel, digest] : record->files) {
        const std::string file = (fs::path(options.out) / rel).string();
        if (file != damaged && Intact(file, digest)) verified->insert(rel);
      }
      continue;
    }
    for (const auto& [rel, digest] : record->files) verified->insert(rel);
    kept[it->second] = std::move(*record);
  }
  return kept;
}

}  // namespace

void JobsPlan::Fingerprint() {
  std::string canonical = kind + "\n" + config_json + "\n" + Version() + "\n";
  for (const std::string& id : job_ids) canonical += id + "\n";
  fingerprint = core::Hex64(core::Fnv1a64(canonical));
}

std::string JobFiles::Relative(const std::string& path) const {
  return fs::path(path).lexically_normal().lexically_relative(fs::path(out_dir_).lexically_normal()).generic_string();
}

void JobFiles::Add(const std::string& path) {
  const std::string rel = Relative(path);
  UWB_CHECK_MSG(IsInsidePath(rel), "a job vouches for a file outside its output folder");
  added_.insert(rel);
}

bool JobFiles::Verified(const std::string& path) const { return verified_->count(Relative(path)) > 0; }

std::vector<std::string> JobFiles::Added() const { return {added_.begin(), added_.end()}; }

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
  for (const std::string& d : dirs) core::SweepStaleTemporaries(d);
}

}  // namespace

JobsRun RunJobs(const JobsPlan& plan, const JobsOptions& options, const JobFn& run_job, const Messages& messages) {
  return RunJobs(
      plan, options, [&](size_t i, const std::string& out, JobFiles&) { return run_job(i, out); }, messages);
}

JobsRun RunJobs(const JobsPlan& plan, const JobsOptions& options, const JobWithFilesFn& run_job,
                const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("jobs options", why);
  std::error_code ec;
  fs::create_directories(fs::path(options.out) / "jobs", ec);
  if (ec) core::ThrowInputError(options.out, "cannot create the output folder (" + ec.message() + ")");
  if (options.resume) SweepStaleTemporariesBelow(options.out);
  std::set<std::string> verified;  // read-only once the jobs start
  std::map<size_t, JobRecord> kept_records;
  if (options.resume) kept_records = CheckResumedFolder(plan, options, &verified, messages);
  // Digests of files jobs share (a training run): each is read once. A file is never rewritten after a
  // job used it, so a digest stays true for the run.
  std::map<std::string, core::FileDigest> digests;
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
          const auto record = kept_records.find(i);
          if (record != kept_records.end()) {
            run.results[i] = record->second.result;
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
        JobFiles job_files(options.out, &verified);
        const std::string result = run_job(i, options.out, job_files);
        run.seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - job_t0).count();
        Json parsed = Json::parse(result);
        Json files = Json::array();
        for (const std::string& rel : job_files.Added()) {
          std::optional<core::FileDigest> digest;
          {
            std::lock_guard<std::mutex> lock(mu);
            if (const auto it = digests.find(rel); it != digests.end()) digest = it->second;
          }
          if (!digest) {
            digest = core::DigestFile((fs::path(options.out) / rel).string());
            std::lock_guard<std::mutex> lock(mu);
            digests.emplace(rel, *digest);
          }
          files.push_back({{"path", rel}, {"bytes", digest->bytes}, {"sha256", digest->sha256}});
        }
        Json j = {{"format", kJobFormat}, {"kind", plan.kind}, {"fingerprint", plan.fingerprint}, {"job", id},
                  {"files", files}, {"result", parsed}};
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
  const Json j = Json::parse(core::ReadConfigFile(path), nullptr, false);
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
    const Json j = Json::parse(core::ReadConfigFile(path), nullptr, false);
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
      for (const std::string& id : merged.job_ids) {
        if (!core::IsPlainName(id)) core::ThrowInputError(path, "job_ids: " + core::PlainNameProblem(id));
      }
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
    for (const std::string& id : j["jobs"].get<std::vector<std::string>>()) {
      // Job ids name the result files read and copied: a partial's are input like any file's.
      if (!core::IsPlainName(id)) core::ThrowInputError(path, "jobs: " + core::PlainNameProblem(id));
      job_dir[id] = dir;
    }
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
  // Every job's record and every file it lists are checked in its shard before anything is written, so a
  // damaged shard is named (not its copy) and leaves no merged folder behind.
  struct Copy {
    std::string from;  // the shard's file
    core::FileDigest digest;
  };
  std::map<std::string, Copy> copies;  // relative path -> where it comes from
  std::error_code ec;
  for (size_t i = 0; i < merged.job_ids.size(); ++i) {
    const std::string& id = merged.job_ids[i];
    const auto it = job_dir.find(id);
    if (it == job_dir.end()) core::ThrowInputError("inputs", "no partial holds job " + id);
    const std::string record_path = JobResultPath(it->second, id);
    const std::optional<JobRecord> record = ReadJobRecord(record_path, merged.fingerprint, id);
    if (!record) {
      core::ThrowInputError(record_path, "missing or incomplete job result (rerun that shard with --resume)");
    }
    const std::string damaged = FirstDamagedFile(it->second, *record);
    if (!damaged.empty()) {
      core::ThrowInputError(damaged, "is missing or not the size and SHA-256 that " + record_path +
                                         " records: the shard is damaged (rerun that shard with --resume)");
    }
    merged.results[i] = record->result;
    std::vector<std::pair<std::string, Copy>> files;
    for (const auto& [rel, digest] : record->files) files.push_back({rel, {(fs::path(it->second) / rel).string(), digest}});
    files.push_back({fs::path("jobs").append(id + ".json").generic_string(), {record_path, core::DigestFile(record_path)}});
    for (auto& [rel, copy] : files) {
      const auto [at, inserted] = copies.emplace(rel, copy);
      if (!inserted && at->second.digest != copy.digest) {
        core::ThrowInputError(copy.from, "differs from " + at->second.from +
                                             ": the shards did not run the same configuration deterministically");
      }
    }
  }
  // A file already in `out` (an input, or one a shard shares with it) must be the same bytes.
  for (const auto& [rel, copy] : copies) {
    const fs::path to = fs::path(out) / rel;
    if (fs::exists(to, ec) && !fs::equivalent(copy.from, to, ec) && core::DigestFile(to.string()) != copy.digest) {
      core::ThrowInputError(copy.from, "differs from " + to.string() +
                                           ", which another partial wrote: the shards did not run the same "
                                           "configuration deterministically");
    }
  }
  fs::create_directories(out, ec);
  if (ec) core::ThrowInputError(out, "cannot create the output folder (" + ec.message() + ")");
  long copied = 0;
  for (const auto& [rel, copy] : copies) {
    const fs::path to = fs::path(out) / rel;
    if (fs::exists(to, ec)) continue;  // the same bytes (checked above)
    fs::create_directories(to.parent_path(), ec);  // AtomicFile names the folder when it is missing
    core::CopyFileAtomically(copy.from, to.string());
    ++copied;
  }
  messages.Note("merge: " + std::to_string(dirs.size()) + " partial(s), " + std::to_string(merged.job_ids.size()) +
                " job(s), " + std::to_string(copied) + " file(s) copied");
  return merged;
}

void RemoveJobsPartial(const std::string& dir) {
  std::error_code ec;
  const std::string path = FindPartial(dir);
  if (!path.empty()) fs::remove(path, ec);
}

}  // namespace uwb::pipeline

#include "pipeline/dataset.h"

#include "pipeline/generate.h"
#include "pipeline/jobs.h"

#include <signal.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/hash.h"
#include "core/sha256.h"
#include "io/measurement_log.h"
#include "io/run_metadata.h"
#include "sim/channel_model.h"
#include "sim/scene.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kManifestFormat = "uwbsim-dataset-manifest";
constexpr int kManifestVersion = 1;
constexpr const char* kManifestName = "manifest.json";
constexpr size_t kMaxRuns = 100000;

using core::Hex64;
using core::SplitMix64;

// [A-Za-z0-9_.] kept, anything else '_', so names are safe in any shell and file system.
std::string SafeName(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ? c : '_';
  return out.empty() ? "_" : out;
}

std::string Fixed3(double v) {
  std::string s;
  core::AppendFixed(&s, v, 3);
  return s;
}

// The value of `v` for one run: the scalar, or a draw in [min, max] keyed by the run's identity.
std::string Resolve(const io::RecipeValue& v, const std::string& identity, const std::string& key) {
  if (!v.is_range) return v.text;
  const uint64_t h = SplitMix64(core::Fnv1a64(identity + "|" + key));
  const double u = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
  return Fixed3(v.min + u * (v.max - v.min));
}

std::string SceneSource(const io::Recipe& recipe, const std::string& scene) {
  for (const std::string& b : sim::BuiltInSceneNames()) {
    if (scene == b) return scene;
  }
  if (scene.empty() || scene[0] == '/' || recipe.dir == ".") return scene;
  return recipe.dir + "/" + scene;
}

// Checks that every set key and value (both ends of a range) is accepted by the scene or the channel.
void CheckSets(const io::Recipe& recipe, const io::RecipeEntry& e, const std::string& where, const sim::Scene& scene) {
  for (const auto& [key, value] : e.sets) {
    std::vector<std::string> texts;
    if (value.is_range) {
      texts = {Fixed3(value.min), Fixed3(value.max)};
    } else {
      texts = {value.text};
    }
    for (const std::string& text : texts) {
      try {
        CheckSet(scene, key, text);
      } catch (const core::InputError& error) {
        core::ThrowInputError(io::RecipeWhere(recipe, value.line), where + ".set." + key + ": " + error.what());
      }
    }
  }
}

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

long FileSize(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

std::string Join(const std::string& dir, const std::string& name) { return dir + "/" + name; }

std::string PartialName(const ShardSpec& s) {
  return "partial-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) + ".json";
}

// "shard K/N" or "the whole recipe", for messages.
std::string ShardWhat(const ShardSpec& s) { return s.whole() ? "the whole recipe" : "shard " + s.ToString(); }

bool IsPartialName(const std::string& name) { return name.rfind("partial-", 0) == 0 && name.size() > 13 && name.substr(name.size() - 5) == ".json"; }

std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// What the manifest says about a run (also what a partial manifest carries).
// `meta` carries the run file's digest (its sidecar was written with it); `meta_digest` is the sidecar's own.
Json RunEntry(const DatasetRun& run, const io::RunMetadata& meta, const RowCounts& counts,
              const core::FileDigest& meta_digest) {
  UWB_CHECK(meta.data.has_value());
  Json sets = Json::array();
  for (const auto& [k, v] : run.generate.sets) sets.push_back(Json{{"key", k}, {"value", v}});
  return Json{{"index", run.index},
              {"file", run.file},
              {"meta", io::RunMetadataPath(run.file)},
              {"scene", run.scene},
              {"scene_source", run.generate.scene},
              {"layout", meta.layout},
              {"trajectory", meta.trajectory},
              {"seed", run.generate.seed},
              {"parameters",
               {{"duration_s", meta.duration_s},
                {"rate_hz", run.generate.rate_hz},
                {"randomize", run.generate.randomize},
                {"sets", sets}}},
              {"bytes", meta.data->bytes},
              {"sha256", meta.data->sha256},
              {"meta_sha256", meta_digest.sha256},
              {"rows", counts.rows},
              {"rows_by_class", {{"los", counts.los}, {"nlos", counts.nlos}}},
              {"rows_by_condition",
               {{"los", counts.cond_los}, {"nlos_soft", counts.nlos_soft}, {"nlos_hard", counts.nlos_hard}}}};
}

long GetLong(const Json& j, const char* a, const char* b = nullptr) {
  const Json& v = b == nullptr ? j.at(a) : j.at(a).at(b);
  return v.get<long>();
}

// The whole manifest (shard 1/1) or a partial one: runs in index order, then totals.
std::string FormatManifest(const std::string& fingerprint, int runs_planned, const ShardSpec& shard,
                           const std::vector<Json>& runs) {
  long rows = 0, bytes = 0, los = 0, nlos = 0, c_los = 0, soft = 0, hard = 0;
  for (const Json& r : runs) {
    rows += GetLong(r, "rows");
    bytes += GetLong(r, "bytes");
    los += GetLong(r, "rows_by_class", "los");
    nlos += GetLong(r, "rows_by_class", "nlos");
    c_los += GetLong(r, "rows_by_condition", "los");
    soft += GetLong(r, "rows_by_condition", "nlos_soft");
    hard += GetLong(r, "rows_by_condition", "nlos_hard");
  }
  Json j = {{"format", kManifestFormat}, {"version", kManifestVersion}, {"uwbsim_version", Version()},
            {"fingerprint", fingerprint}};
  if (!shard.whole()) j["shard"] = shard.ToString();
  j["runs_planned"] = runs_planned;
  j["runs"] = runs;
  j["totals"] = {{"runs", static_cast<long>(runs.size())},
                 {"rows", rows},
                 {"bytes", bytes},
                 {"rows_by_class", {{"los", los}, {"nlos", nlos}}},
                 {"rows_by_condition", {{"los", c_los}, {"nlos_soft", soft}, {"nlos_hard", hard}}}};
  return j.dump(2) + "\n";
}

struct Manifest {
  std::string path;
  std::string fingerprint;
  std::string uwbsim_version;
  ShardSpec shard;
  int runs_planned = 0;
  std::vector<Json> runs;
};

Manifest ReadManifest(const std::string& path) {
  Manifest m;
  m.path = path;
  Json j;
  try {
    j = Json::parse(core::ReadConfigFile(path));
  } catch (const Json::parse_error& e) {
    core::ThrowInputError(path, std::string("invalid JSON: ") + e.what());
  }
  try {
    if (!j.is_object() || j.value("format", "") != kManifestFormat) {
      core::ThrowInputError(path, std::string("field 'format': expected \"") + kManifestFormat + "\"");
    }
    if (j.at("version").get<int>() != kManifestVersion) {
      core::ThrowInputError(path, "field 'version': expected " + std::to_string(kManifestVersion));
    }
    m.fingerprint = j.at("fingerprint").get<std::string>();
    m.uwbsim_version = j.at("uwbsim_version").get<std::string>();
    if (j.contains("shard")) m.shard = ParseShard(j.at("shard").get<std::string>());
    m.runs_planned = j.at("runs_planned").get<int>();
    for (const Json& r : j.at("runs")) {
      r.at("index").get<int>();
      r.at("file").get<std::string>();
      r.at("meta").get<std::string>();
      GetLong(r, "bytes");
      m.runs.push_back(r);
    }
  } catch (const Json::exception& e) {
    core::ThrowInputError(path, std::string("not a dataset manifest: ") + e.what());
  }
  return m;
}

// The metadata generate writes for this run, where the plan fixes it.
bool MatchesPlan(const DatasetRun& run, const io::RunMetadata& meta) {
  const GenerateOptions& g = run.generate;
  return meta.uwbsim_version == Version() && meta.scene == run.scene && meta.scene_source == g.scene &&
         (g.layout.empty() || meta.layout == g.layout) && (g.trajectory.empty() || meta.trajectory == g.trajectory) &&
         meta.seed == g.seed && meta.rate_hz == g.rate_hz && (g.duration_s == 0.0 || meta.duration_s == g.duration_s) &&
         meta.sets == g.sets && meta.data_format == DataFormatName(g.format);
}

// Every bag option that changes a bag's bytes, one line, for the plan's fingerprint.
std::string BagOptionsIdentity(const io::Ros2BagWriterOptions& o) {
  return std::string("mcap|") + io::McapCompressionName(o.compression) + "|" + std::to_string(o.chunk_size_bytes) + "|" +
         o.ros_msg_package + "|" + o.topics.nodeframe + "|" + o.topics.ground_truth + "|" + o.topics.labels + "|" +
         std::to_string(o.epoch_ns) + "\n";
}

// A non-CSV run (a bag) read whole: its rows, counted by their ground truth.
RowCounts CountLogRows(const std::string& path) {
  const core::MeasurementLog log = io::LoadMeasurementLog(path);
  RowCounts c;
  c.rows = static_cast<long>(log.measurements.size());
  for (const core::GroundTruth& t : log.truth) {
    c.los += t.los == 1;
    c.nlos += t.los == 0;
    c.cond_los += t.condition == core::Condition::kLos;
    c.nlos_soft += t.condition == core::Condition::kNlosSoft;
    c.nlos_hard += t.condition == core::Condition::kNlosHard;
  }
  return c;
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

// The partial manifest read from folder `dir` (each input holds one).
const std::string& PartialManifestOf(const std::vector<std::pair<Manifest, std::string>>& partials,
                                     const std::string& dir) {
  for (const auto& [m, d] : partials) {
    if (d == dir) return m.path;
  }
  UWB_CHECK_MSG(false, "a run of a folder without a partial manifest");
  return partials.front().first.path;
}

}  // namespace

// ---- plan ---------------------------------------------------------------------------------------

DataFormat RecipeDataFormat(const io::Recipe& recipe) {
  return RunFileFormat(recipe.format);
}

DatasetPlan PlanDataset(const io::Recipe& recipe, DataFormat format, const io::Ros2BagWriterOptions& mcap) {
  DatasetPlan plan;
  std::string canonical = std::string("uwbsim ") + Version() + "\n";
  if (format == DataFormat::kMcap) canonical += BagOptionsIdentity(mcap);
  for (size_t i = 0; i < recipe.entries.size(); ++i) {
    const io::RecipeEntry& e = recipe.entries[i];
    const std::string where = "runs[" + std::to_string(i) + "]";
    const std::string source = SceneSource(recipe, e.scene);
    sim::Scene scene;
    try {
      scene = sim::LoadScene(source);
    } catch (const core::InputError& error) {
      core::ThrowInputError(io::RecipeWhere(recipe, e.scene_line), where + ".scene: '" + e.scene + "': " + error.what());
    }
    std::vector<std::string> layouts = e.layouts.empty() ? std::vector<std::string>{scene.default_layout} : e.layouts;
    std::vector<std::string> trajectories =
        e.trajectories.empty() ? std::vector<std::string>{scene.default_trajectory} : e.trajectories;
    try {
      for (const std::string& l : layouts) scene.Layout(l);
    } catch (const core::InputError& error) {
      core::ThrowInputError(io::RecipeWhere(recipe, e.layouts_line), where + ".layouts: " + error.what());
    }
    try {
      for (const std::string& t : trajectories) scene.FindTrajectory(t);
    } catch (const core::InputError& error) {
      core::ThrowInputError(io::RecipeWhere(recipe, e.trajectories_line), where + ".trajectories: " + error.what());
    }
    CheckSets(recipe, e, where, scene);
    const uint64_t seeds = e.seed_last - e.seed_first + 1;
    if (seeds > kMaxRuns || plan.runs.size() + layouts.size() * trajectories.size() * seeds > kMaxRuns) {
      core::ThrowInputError(io::RecipeWhere(recipe, e.seeds_line),
                            where + ".seeds: expected at most " + std::to_string(kMaxRuns) + " runs in a recipe");
    }
    for (const std::string& layout : layouts) {
      for (const std::string& trajectory : trajectories) {
        for (uint64_t seed = e.seed_first; seed <= e.seed_last; ++seed) {
          DatasetRun run;
          run.index = static_cast<int>(plan.runs.size());
          run.scene = scene.name;
          run.line = e.line;
          const std::string identity =
              std::to_string(i) + "|" + layout + "|" + trajectory + "|" + std::to_string(seed);
          GenerateOptions& g = run.generate;
          g.scene = source;
          g.layout = layout;
          g.trajectory = trajectory;
          g.seed = seed;
          g.duration_s = std::stod(Resolve(e.duration_s, identity, "duration_s"));
          g.rate_hz = std::stod(Resolve(e.rate_hz, identity, "rate_hz"));
          g.randomize = e.randomize;
          for (const auto& [key, value] : e.sets) g.sets.emplace_back(key, Resolve(value, identity, "set." + key));
          char prefix[32];
          std::snprintf(prefix, sizeof prefix, "run-%04d-", run.index);
          run.file = prefix + SafeName(scene.name) + "-" + SafeName(layout) + "-" + SafeName(trajectory) + "-s" +
                     std::to_string(seed) + "." + DataFormatName(format);
          g.format = format;
          g.mcap = mcap;
          g.out = run.file;
          canonical += run.file + "|" + g.scene + "|" + run.scene + "|" + layout + "|" + trajectory + "|" +
                       std::to_string(seed) + "|" + Fixed3(g.duration_s) + "|" + Fixed3(g.rate_hz) + "|" +
                       (g.randomize ? "r" : "-");
          for (const auto& [k, v] : g.sets) canonical += "|" + k + "=" + v;
          canonical += "\n";
          plan.runs.push_back(std::move(run));
        }
      }
    }
  }
  plan.fingerprint = Hex64(core::Fnv1a64(canonical));
  return plan;
}

// ---- run ----------------------------------------------------------------------------------------

bool DatasetOptions::IsValid(std::string* why) const {
  if (recipe.empty()) {
    *why = "recipe: expected a recipe YAML file";
    return false;
  }
  if (out.empty()) {
    *why = "out: expected an output folder";
    return false;
  }
  return JobsValid(jobs, why);
}

RowCounts CountRows(const std::string& path) {
  if (!io::IsMeasurementCsv(path)) return CountLogRows(path);
  core::CsvReader csv(path);
  const int c_los = csv.ColumnIndex("los");
  const int c_cond = csv.ColumnIndex("condition");
  if (c_los < 0 || c_cond < 0) core::ThrowInputError(path + ":1", "expected columns 'los' and 'condition'");
  csv.SetLastUsedColumn(std::max(c_los, c_cond));
  RowCounts c;
  while (csv.Next()) {
    ++c.rows;
    const std::string_view los = csv.Field(c_los);
    if (los == "1") ++c.los;
    if (los == "0") ++c.nlos;
    const std::string_view cond = csv.Field(c_cond);
    if (cond == "los") ++c.cond_los;
    if (cond == "nlos_soft") ++c.nlos_soft;
    if (cond == "nlos_hard") ++c.nlos_hard;
  }
  return c;
}

DatasetReport Dataset(const DatasetOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("dataset options", why);
  const io::Recipe recipe = io::ReadRecipe(options.recipe);
  const DataFormat format = options.format.value_or(RecipeDataFormat(recipe));
  if (format == DataFormat::kMcap && !options.mcap.IsValid(&why)) core::ThrowInputError("dataset options", "mcap." + why);
  const DatasetPlan plan = PlanDataset(recipe, format, options.mcap);
  for (const DatasetRun& run : plan.runs) {
    GenerateOptions check = run.generate;
    if (!check.IsValid(&why)) {
      core::ThrowInputError(io::RecipeWhere(recipe, run.line), why);
    }
  }
  const std::string& dir = options.out;
  const std::string manifest_path = Join(dir, options.shard.whole() ? kManifestName : PartialName(options.shard));
  // The sidecar digests the folder's own manifest records (a resumed complete folder), by run file name.
  std::map<std::string, std::string> recorded_meta_sha256;
  if (IsDirectory(dir)) {
    const std::vector<std::string> names = Entries(dir);
    if (!options.resume && !names.empty()) {
      core::ThrowInputError("out", "folder '" + dir + "' is not empty: expected a new or empty folder (or resume, "
                                   "to finish a killed run of the same recipe)");
    }
    for (const std::string& name : names) {
      if (name != kManifestName && !IsPartialName(name)) continue;
      const Manifest m = ReadManifest(Join(dir, name));
      if (m.fingerprint != plan.fingerprint) {
        core::ThrowInputError(Join(dir, name), "fingerprint " + m.fingerprint + " is another recipe's (this one is " +
                                                   plan.fingerprint + "): expected a folder of the same recipe");
      }
      if (Join(dir, name) != manifest_path) {
        core::ThrowInputError(Join(dir, name), "was written by a run of " + ShardWhat(m.shard) + ", this one is of " +
                                                   ShardWhat(options.shard) +
                                                   ": expected a folder of the same --shard (or a new --out)");
      }
      for (const Json& r : m.runs) {
        if (r.contains("meta_sha256") && r["meta_sha256"].is_string()) {
          recorded_meta_sha256[r.at("file").get<std::string>()] = r["meta_sha256"].get<std::string>();
        }
      }
    }
    // Runs of another recipe, or of another shard, would be left beside this run's as stale files.
    std::set<std::string> planned;
    for (const DatasetRun& run : plan.runs) {
      planned.insert(run.file);
      planned.insert(io::RunMetadataPath(run.file));
    }
    for (const std::string& name : names) {
      if (name.rfind("run-", 0) == 0 && !planned.count(name)) {
        core::ThrowInputError(Join(dir, name), "is not a run of this recipe: the folder was made with other "
                                               "settings; expected a folder of this recipe (or a new --out)");
      }
    }
    for (const DatasetRun& run : plan.runs) {
      if (options.shard.Contains(run.index)) continue;
      for (const std::string& name : {run.file, io::RunMetadataPath(run.file)}) {
        if (IsFile(Join(dir, name))) {
          core::ThrowInputError(Join(dir, name), "is run " + std::to_string(run.index) + ", which " +
                                                     ShardWhat(options.shard) + " does not hold: the folder was made "
                                                     "with other --shard settings; expected the same --shard (or a new --out)");
        }
      }
    }
  } else if (fs::exists(dir)) {
    core::ThrowInputError("out", "'" + dir + "' exists and is not a folder");
  } else {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) core::ThrowInputError("out", "cannot create folder '" + dir + "': " + ec.message());
  }
  // What a killed run left is removed with the one line every sweep prints (core/atomic_file.h).
  if (options.resume) core::SweepStaleTemporaries(dir);

  DatasetReport report;
  report.runs_planned = static_cast<int>(plan.runs.size());
  for (const DatasetRun& run : plan.runs) report.runs_in_shard += options.shard.Contains(run.index);
  Messages quiet;
  quiet.warning = messages.warning;
  std::vector<Json> entries;
  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  for (const DatasetRun& run : plan.runs) {
    if (!options.shard.Contains(run.index)) continue;
    ++done;
    const std::string path = Join(dir, run.file);
    const std::string meta_path = io::RunMetadataPath(path);
    bool kept = false;
    io::RunMetadata meta;
    RowCounts counts;
    if (options.resume && IsFile(path) && IsFile(meta_path)) {
      bool parsed = false;
      try {
        meta = io::ReadRunMetadata(meta_path);
        parsed = true;
      } catch (const core::InputError&) {
        // damaged: generated again
      }
      // A run this plan's own manifest lists is of this recipe: a sidecar that does not match is damaged.
      const auto recorded = recorded_meta_sha256.find(run.file);
      if (parsed && recorded != recorded_meta_sha256.end() && core::DigestFile(meta_path).sha256 != recorded->second) {
        parsed = false;
        messages.Note("dataset: " + io::RunMetadataPath(run.file) + " is not the SHA-256 " + manifest_path +
                      " records: generated again");
      }
      if (parsed && !MatchesPlan(run, meta)) {
        core::ThrowInputError(meta_path, "describes another run (scene " + meta.scene + ", layout " + meta.layout +
                                             ", trajectory " + meta.trajectory + ", seed " + std::to_string(meta.seed) +
                                             ", uwbsim " + meta.uwbsim_version +
                                             "): the folder was made with other settings; expected a folder of this "
                                             "recipe (or a new --out)");
      }
      // Kept only when the file is exactly what its sidecar vouches for: a truncated or altered run (or one
      // whose sidecar has no digest) is generated again.
      if (parsed && io::DataMatchesRunMetadata(meta, path)) {
        try {
          counts = CountRows(path);
          kept = true;
        } catch (const core::InputError&) {
          kept = false;
        }
      } else if (parsed) {
        messages.Note("dataset: " + run.file + " is not the size and SHA-256 its sidecar records: generated again");
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!kept) {
      std::remove(meta_path.c_str());  // never a stale sidecar beside a new CSV
      GenerateOptions g = run.generate;
      g.out = path;
      g.jobs = options.jobs;
      meta = Generate(g, quiet).metadata;
      counts = CountRows(path);
      ++report.runs_generated;
    } else {
      ++report.runs_kept;
    }
    report.rows += counts.rows;
    entries.push_back(RunEntry(run, meta, counts, core::DigestFile(meta_path)));
    char line[512];
    std::snprintf(line, sizeof line, "dataset: [%d/%d] %s: %ld rows (%ld LOS, %ld NLOS), %s in %.1f s", done,
                  report.runs_in_shard, run.file.c_str(), counts.rows, counts.los, counts.nlos,
                  kept ? "complete, kept" : "generated",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    messages.Note(line);
  }
  core::WriteFileAtomically(manifest_path,
                            FormatManifest(plan.fingerprint, report.runs_planned, options.shard, entries));
  report.manifest = manifest_path;
  char line[256];
  std::snprintf(line, sizeof line, "dataset: %d run(s), %ld rows in %.1f s; wrote %s", report.runs_in_shard,
                report.rows, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                manifest_path.c_str());
  messages.Note(line);
  return report;
}

// ---- merge --------------------------------------------------------------------------------------

DatasetReport MergeDatasets(const MergeOptions& options, const Messages& messages) {
  if (options.inputs.empty()) core::ThrowInputError("inputs", "expected at least one partial output folder");
  if (options.out.empty()) core::ThrowInputError("out", "expected an output folder");
  std::vector<std::pair<Manifest, std::string>> partials;  // manifest, its folder
  for (const std::string& dir : options.inputs) {
    if (!IsDirectory(dir)) core::ThrowInputError(dir, "expected a folder written by dataset with a shard");
    bool any = false;
    for (const std::string& name : Entries(dir)) {
      if (!IsPartialName(name)) continue;
      partials.emplace_back(ReadManifest(Join(dir, name)), dir);
      any = true;
    }
    if (!any) core::ThrowInputError(dir, "no partial-K-of-N.json in the folder: expected the output of a dataset shard");
  }
  const Manifest& first = partials.front().first;
  std::map<int, std::string> shards;  // K -> manifest path
  for (const auto& [m, dir] : partials) {
    const auto differs = [&](const std::string& what) {
      core::ThrowInputError(m.path, what + " differs from " + first.path + "'s: expected partial outputs of one recipe");
    };
    if (m.fingerprint != first.fingerprint) differs("the recipe fingerprint " + m.fingerprint);
    if (m.uwbsim_version != first.uwbsim_version) differs("uwbsim_version " + m.uwbsim_version);
    if (m.shard.count != first.shard.count) differs("the shard count " + std::to_string(m.shard.count));
    if (m.runs_planned != first.runs_planned) differs("runs_planned");
    if (!shards.emplace(m.shard.index, m.path).second) {
      core::ThrowInputError(m.path, "shard " + m.shard.ToString() + " is also in " + shards[m.shard.index] +
                                        ": expected each shard once");
    }
  }
  for (int k = 1; k <= first.shard.count; ++k) {
    if (!shards.count(k)) {
      core::ThrowInputError("inputs", "shard " + std::to_string(k) + "/" + std::to_string(first.shard.count) +
                                          " is missing: expected all " + std::to_string(first.shard.count) + " partial outputs");
    }
  }
  std::vector<std::pair<Json, std::string>> runs;  // entry, source folder
  for (const auto& [m, dir] : partials) {
    for (const Json& r : m.runs) runs.emplace_back(r, dir);
  }
  std::sort(runs.begin(), runs.end(),
            [](const auto& a, const auto& b) { return a.first.at("index").template get<int>() < b.first.at("index").template get<int>(); });
  if (static_cast<int>(runs.size()) != first.runs_planned) {
    core::ThrowInputError("inputs", "the partial outputs hold " + std::to_string(runs.size()) + " runs: expected " +
                                        std::to_string(first.runs_planned));
  }
  bool out_is_input = false;
  for (const std::string& dir : options.inputs) out_is_input = out_is_input || SameFile(dir, options.out);
  if (IsDirectory(options.out) && !out_is_input) {
    // What a killed merge of these partials leaves (some of their run files, temporaries) may be merged
    // into again; anything else is another dataset's.
    std::set<std::string> ours;
    for (const auto& [r, dir] : runs) {
      ours.insert(r.at("file").get<std::string>());
      ours.insert(r.at("meta").get<std::string>());
    }
    for (const std::string& name : Entries(options.out)) {
      if (ours.count(name) || core::IsStaleTemporaryName(name)) continue;
      core::ThrowInputError("out", "folder '" + options.out + "' is not empty: expected a new or empty folder, or one "
                                   "of the partial folders");
    }
  }
  DatasetReport report;
  report.runs_planned = first.runs_planned;
  std::vector<Json> entries;
  // Every run is checked in its shard before anything is written: the run file and its sidecar must have
  // the size and SHA-256 the partial manifest records.
  for (size_t i = 0; i < runs.size(); ++i) {
    const Json& r = runs[i].first;
    if (r.at("index").get<int>() != static_cast<int>(i)) {
      core::ThrowInputError(runs[i].second, "run " + std::to_string(i) + " is missing or given twice");
    }
    const std::string& manifest = PartialManifestOf(partials, runs[i].second);
    const std::string from = Join(runs[i].second, r.at("file").get<std::string>());
    const std::string meta = Join(runs[i].second, r.at("meta").get<std::string>());
    if (!r.contains("sha256") || !r["sha256"].is_string() || !r.contains("meta_sha256") || !r["meta_sha256"].is_string()) {
      core::ThrowInputError(manifest, "run " + std::to_string(i) + ": no sha256 and meta_sha256 (written by an "
                                      "older uwbsim): run that shard again");
    }
    const core::FileDigest recorded{static_cast<uint64_t>(GetLong(r, "bytes")), r["sha256"].get<std::string>()};
    const auto damaged = [&](const std::string& path, const std::string& what) {
      core::ThrowInputError(path, "is missing or not the " + what + " that " + manifest +
                                      " records: the shard is damaged (run that shard again with --resume)");
    };
    if (!IsFile(from) || FileSize(from) != GetLong(r, "bytes") || core::DigestFile(from) != recorded) {
      damaged(from, "size (" + std::to_string(recorded.bytes) + " bytes) and SHA-256");
    }
    if (!IsFile(meta) || core::DigestFile(meta).sha256 != r["meta_sha256"].get<std::string>()) {
      damaged(meta, "SHA-256");
    }
  }
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (!IsDirectory(options.out)) core::ThrowInputError("out", "cannot create folder '" + options.out + "'");
  for (size_t i = 0; i < runs.size(); ++i) {
    const Json& r = runs[i].first;
    for (const std::string& name : {r.at("file").get<std::string>(), r.at("meta").get<std::string>()}) {
      const std::string src = Join(runs[i].second, name);
      const std::string dst = Join(options.out, name);
      if (!SameFile(src, dst)) core::CopyFileAtomically(src, dst);
    }
    report.rows += GetLong(r, "rows");
    entries.push_back(r);
    ++report.runs_kept;
  }
  report.runs_in_shard = report.runs_planned;
  report.manifest = Join(options.out, kManifestName);
  core::WriteFileAtomically(report.manifest, FormatManifest(first.fingerprint, first.runs_planned, ShardSpec{}, entries));
  // The merged folder is whole now: an input's partial manifest left in it would describe a shard.
  for (const auto& [m, dir] : partials) {
    if (SameFile(dir, options.out)) std::remove(m.path.c_str());
  }
  messages.Note("merge: " + std::to_string(partials.size()) + " partial output(s), " + std::to_string(entries.size()) +
                " runs, " + std::to_string(report.rows) + " rows; wrote " + report.manifest);
  return report;
}

// ---- training inputs ----------------------------------------------------------------------------

std::vector<std::string> ExpandDatasetPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    std::string manifest;
    if (IsDirectory(p)) {
      manifest = Join(p, kManifestName);
      if (!IsFile(manifest)) {
        for (const std::string& name : Entries(p)) {
          if (IsPartialName(name)) {
            core::ThrowInputError(p, "holds " + name + " but no manifest.json: a shard's partial output; merge the "
                                     "shards first");
          }
        }
        core::ThrowInputError(p, "a folder without manifest.json: expected a dataset folder or data files");
      }
    } else if (p.size() >= 5 && p.substr(p.size() - 5) == ".json") {
      manifest = p;
    } else {
      out.push_back(p);
      continue;
    }
    const Manifest m = ReadManifest(manifest);
    if (!m.shard.whole()) {
      core::ThrowInputError(manifest, "a partial manifest (shard " + m.shard.ToString() + "): merge the shards first");
    }
    const size_t slash = manifest.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : manifest.substr(0, slash);
    if (m.runs.empty()) core::ThrowInputError(manifest, "lists no runs");
    for (const Json& r : m.runs) out.push_back(Join(dir, r.at("file").get<std::string>()));
  }
  return out;
}

}  // namespace uwb::pipeline

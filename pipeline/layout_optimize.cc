#include "pipeline/layout_optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/plain_name.h"
#include "core/text_table.h"
#include "localization/error_statistics.h"
#include "pipeline/internal/cell_samples_file.h"
#include "pipeline/internal/coverage_cells.h"
#include "pipeline/internal/parallel_for.h"
#include "pipeline/jobs.h"
#include "renders/coverage_plots.h"
#include "sim/scene.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCandidates = "uwbsim-candidates";


const char* ObjectiveName(LayoutObjective o) {
  switch (o) {
    case LayoutObjective::kP95: return "p95";
    case LayoutObjective::kMean: return "mean";
    case LayoutObjective::kAvailability: return "availability";
  }
  return "?";
}

struct Score {
  double objective = INFINITY;  // lower is better
  double cost = 0.0;
  CoverageStats stats;
};

class Search {
 public:
  Search(const LayoutOptimizeOptions& options, const internal::CoverageSetup& setup,
         const std::vector<internal::CellSamples>& cells, const std::vector<sim::Mount>& mounts, double penalty_m)
      : options_(options), setup_(setup), cells_(cells), mounts_(mounts), penalty_m_(penalty_m),
        threads_(ThreadsForJobs(options.sampling.jobs)) {}

  // Scores the layout of mounts `chosen` (indices into mounts).
  Score Evaluate(const std::vector<int>& chosen) {
    ++evaluations_;
    std::vector<core::Anchor> anchors;
    double cost = 0.0;
    for (int i : chosen) {
      anchors.push_back({mounts_[i].id, mounts_[i].p_WA});
      cost += mounts_[i].cost;
    }
    std::vector<internal::CellResult> results(cells_.size());
    internal::ParallelFor(cells_.size(), threads_, [&](size_t c, int) {
      results[c] = internal::EvaluateCell(options_.sampling, setup_, cells_[c], anchors);
    });
    std::vector<const internal::CellResult*> all;
    std::vector<double> with_misses;
    for (const internal::CellResult& r : results) {
      all.push_back(&r);
      with_misses.insert(with_misses.end(), r.errors_m.begin(), r.errors_m.end());
      with_misses.insert(with_misses.end(), static_cast<size_t>(r.ticks - r.fixes), penalty_m_);
    }
    Score s;
    s.cost = cost;
    s.stats = internal::PoolCells(options_.name, "", all);
    const localization::ErrorStatistics e = localization::ComputeErrorStatistics(with_misses);
    switch (options_.objective) {
      case LayoutObjective::kP95: s.objective = e.p95_m; break;
      case LayoutObjective::kMean: s.objective = e.mean_m; break;
      // Availability first; the p95 (in units of the penalty, < 1) breaks ties between equal shares.
      case LayoutObjective::kAvailability: s.objective = (1.0 - s.stats.p_fix) + 1e-3 * e.p95_m / penalty_m_; break;
    }
    return s;
  }

  int evaluations() const { return evaluations_; }

 private:
  const LayoutOptimizeOptions& options_;
  const internal::CoverageSetup& setup_;
  const std::vector<internal::CellSamples>& cells_;
  const std::vector<sim::Mount>& mounts_;
  double penalty_m_;
  int threads_;
  int evaluations_ = 0;
};

// The lower objective; on a tie (a p95 that misses still pin at the penalty, early in the growth) the higher
// availability, then the lower mean error, then the cheaper layout.
bool Better(const Score& a, const Score& b) {
  constexpr double kTie = 1e-9;
  if (std::abs(a.objective - b.objective) > kTie) return a.objective < b.objective;
  if (std::abs(a.stats.p_fix - b.stats.p_fix) > kTie) return a.stats.p_fix > b.stats.p_fix;
  const double ma = std::isfinite(a.stats.error_mean_m) ? a.stats.error_mean_m : INFINITY;
  const double mb = std::isfinite(b.stats.error_mean_m) ? b.stats.error_mean_m : INFINITY;
  if (std::abs(ma - mb) > kTie) return ma < mb;
  return a.cost < b.cost - kTie;
}

// Farthest-point sampling in the floor plane: the mount farthest from the centroid, then each time the
// mount farthest from those chosen (ties to the lower index).
std::vector<int> FarthestPoints(const std::vector<sim::Mount>& mounts, int k) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const sim::Mount& m : mounts) centroid += m.p_WA.head<2>();
  centroid /= static_cast<double>(mounts.size());
  std::vector<int> chosen;
  std::vector<double> nearest(mounts.size(), INFINITY);
  for (size_t i = 0; i < mounts.size(); ++i) nearest[i] = (mounts[i].p_WA.head<2>() - centroid).norm();
  while (static_cast<int>(chosen.size()) < k) {
    int best = -1;
    for (size_t i = 0; i < mounts.size(); ++i) {
      if (std::find(chosen.begin(), chosen.end(), static_cast<int>(i)) != chosen.end()) continue;
      if (best < 0 || nearest[i] > nearest[best]) best = static_cast<int>(i);
    }
    chosen.push_back(best);
    for (size_t i = 0; i < mounts.size(); ++i) {
      nearest[i] = std::min(chosen.size() == 1 ? INFINITY : nearest[i], (mounts[i].p_WA - mounts[best].p_WA).head<2>().norm());
    }
  }
  return chosen;
}

std::string LayoutYaml(const std::string& scene_name, const std::string& name, const std::vector<sim::Mount>& mounts,
                       const std::vector<int>& chosen, const std::string& comment) {
  std::string y = "# " + comment + "\nscene: " + scene_name + "\nanchor_layouts:\n  " + name + ":\n";
  for (int i : chosen) {
    const sim::Mount& m = mounts[i];
    y += "    - {id: " + std::to_string(m.id) + ", position: [" + core::FormatFixed(m.p_WA.x(), 3) + ", " + core::FormatFixed(m.p_WA.y(), 3) +
         ", " + core::FormatFixed(m.p_WA.z(), 3) + "]}   # " + m.source + ", cost " + core::FormatFixed(m.cost, 2) + "\n";
  }
  return y;
}

}  // namespace

bool LayoutOptimizeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    *why = m;
    return false;
  };
  if (scene.empty()) return fail("scene: expected a built-in scene name or a scene YAML file");
  if (mounts.empty()) return fail("mounts: expected a candidate mounts file");
  if (count < 3) return fail("count: expected at least 3 anchors (a 2-D fix needs 3), got " + std::to_string(count));
  if (!(budget_s > 0.0) || !std::isfinite(budget_s)) return fail("budget: expected a positive number of seconds");
  if (out.empty()) return fail("out: expected a layout file to write");
  if (!core::IsPlainName(name)) return fail("name: " + core::PlainNameProblem(name));  // a key of the YAML written
  if (!shard.whole() && !cells.empty()) return fail("shard: expected either --shard (simulate) or --cells (search), not both");
  if (!shard.whole() && out.size() >= 5 && out.compare(out.size() - 5, 5, ".yaml") == 0) {
    return fail("out: a shard writes a cells file, not a layout: expected a name like part1.uwbcells, got '" + out + "'");
  }
  CoverageOptions s = sampling;
  s.scene = scene;
  s.model = model;
  s.method = method;
  s.layouts = {"-"};
  s.out = "-";
  return s.IsValid(why);
}

LayoutOptimizeReport RunLayoutOptimize(const LayoutOptimizeOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("layout-optimize options", why);
  const sim::Scene scene = sim::LoadScene(options.scene);
  const std::vector<sim::Mount> mounts = sim::LoadMountsFile(options.mounts, scene);
  if (options.count > static_cast<int>(mounts.size())) {
    core::ThrowInputError("count", "expected at most the " + std::to_string(mounts.size()) + " mounts of " +
                                       options.mounts + ", got " + std::to_string(options.count));
  }
  for (const sim::AnchorLayout& l : scene.layouts) {
    if (l.name == options.name) {
      core::ThrowInputError("name", "scene " + scene.name + " has a layout '" + l.name + "' of its own, expected another name");
    }
  }
  sim::AnchorLayout candidates;
  candidates.name = kCandidates;
  for (const sim::Mount& m : mounts) candidates.anchors.push_back({m.id, m.p_WA});
  CoverageOptions sampling = options.sampling;
  sampling.scene = options.scene;
  sampling.model = options.model;
  sampling.method = options.method;
  sampling.layouts = {kCandidates};
  const internal::CoverageSetup setup = internal::PrepareCoverage(sampling, {candidates});
  const std::string report_dir =
      options.report.empty() ? (fs::path(options.out).parent_path() / (fs::path(options.out).stem().string() + "-report")).string()
                             : options.report;

  // Simulate every reachable cell once with all the candidates (this shard's cells only), or load them.
  std::vector<size_t> cell_ids;
  for (size_t c = 0; c < setup.sampled.size(); ++c) {
    if (setup.sampled[c]) cell_ids.push_back(c);
  }
  const std::string fingerprint = internal::CellFingerprint(sampling, options.mounts);
  LayoutOptimizeReport report;
  const auto t_sim = std::chrono::steady_clock::now();
  std::vector<internal::CellSamples> cells;
  if (!options.cells.empty()) {
    cells = internal::LoadCellShards(options.cells, fingerprint);
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i >= cell_ids.size() || cells[i].cell != cell_ids[i]) {
        core::ThrowInputError("cells", "the files' cells are not the " + std::to_string(cell_ids.size()) +
                                           " cells this scene and grid sample");
      }
    }
    messages.Note("layout-optimize: " + std::to_string(cells.size()) + " cells with all " + std::to_string(mounts.size()) +
                  " mounts from " + std::to_string(options.cells.size()) + " cells file(s)");
  } else {
    std::vector<size_t> mine;
    for (size_t i = 0; i < cell_ids.size(); ++i) {
      if (options.shard.Contains(i)) mine.push_back(cell_ids[i]);
    }
    messages.Note("layout-optimize: simulating " + std::to_string(mine.size()) + " cells with all " +
                  std::to_string(mounts.size()) + " mounts" +
                  (options.shard.whole() ? "" : " (shard " + options.shard.ToString() + " of " +
                                                    std::to_string(cell_ids.size()) + " cells)"));
    cells.resize(mine.size());
    const int threads = ThreadsForJobs(sampling.jobs);
    std::vector<sim::Scene> scenes(static_cast<size_t>(threads), setup.scene);  // each thread moves its own cell path
    internal::ParallelFor(mine.size(), threads, [&](size_t i, int w) {
      cells[i] = internal::SimulateCell(sampling, setup, &scenes[static_cast<size_t>(w)], kCandidates, mine[i]);
    });
    report.cells_simulated = static_cast<int>(mine.size());
    const std::string cells_out = options.shard.whole() ? options.save_cells : options.out;
    if (!cells_out.empty()) {
      internal::CellSamplesFile file;
      file.fingerprint = fingerprint;
      file.shard = options.shard;
      file.total_cells = cell_ids.size();
      file.cells = cells;
      if (!fs::path(cells_out).parent_path().empty()) fs::create_directories(fs::path(cells_out).parent_path());
      internal::WriteCellSamples(cells_out, file);
      report.cells_written = cells_out;
    }
    if (!options.shard.whole()) return report;
  }
  const double sim_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sim).count();
  const Eigen::AlignedBox3d b = setup.scene.Bounds();
  const double penalty_m = (b.max() - b.min()).head<2>().norm();
  Search search(options, setup, cells, mounts, penalty_m);

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto record = [&](const Score& s, const char* phase) {
    report.progress.push_back({search.evaluations(), elapsed(), s.objective, phase});
    messages.Note(std::string("layout-optimize: ") + phase + ", " + std::to_string(search.evaluations()) +
                  " layouts scored, " + ObjectiveName(options.objective) + " objective " + core::FormatFixed(s.objective, 4) +
                  " (" + core::FormatFixed(elapsed(), 1) + " s)");
  };

  // 1. Geometric start; 2. greedy growth to `count`.
  std::vector<int> chosen = FarthestPoints(mounts, 3);
  Score best = search.Evaluate(chosen);
  record(best, "start");
  while (static_cast<int>(chosen.size()) < options.count && elapsed() < options.budget_s) {
    Score step;
    int pick = -1;
    for (size_t i = 0; i < mounts.size(); ++i) {
      if (std::find(chosen.begin(), chosen.end(), static_cast<int>(i)) != chosen.end()) continue;
      std::vector<int> trial = chosen;
      trial.push_back(static_cast<int>(i));
      const Score s = search.Evaluate(trial);
      if (pick < 0 || Better(s, step)) {
        step = s;
        pick = static_cast<int>(i);
      }
    }
    chosen.push_back(pick);
    best = step;
    record(best, "grow");
  }
  while (static_cast<int>(chosen.size()) < options.count) {  // the budget ran out while growing
    for (size_t i = 0; i < mounts.size() && static_cast<int>(chosen.size()) < options.count; ++i) {
      if (std::find(chosen.begin(), chosen.end(), static_cast<int>(i)) == chosen.end()) chosen.push_back(static_cast<int>(i));
    }
    best = search.Evaluate(chosen);
    report.budget_hit = true;
  }
  // 3. Swaps: the best improving swap of each pass.
  for (bool improved = true; improved && !report.budget_hit;) {
    improved = false;
    Score pass_best = best;
    std::vector<int> pass_layout;
    for (size_t out = 0; out < chosen.size() && !report.budget_hit; ++out) {
      for (size_t i = 0; i < mounts.size(); ++i) {
        if (std::find(chosen.begin(), chosen.end(), static_cast<int>(i)) != chosen.end()) continue;
        if (elapsed() >= options.budget_s) {
          report.budget_hit = true;
          break;
        }
        std::vector<int> trial = chosen;
        trial[out] = static_cast<int>(i);
        const Score s = search.Evaluate(trial);
        if (Better(s, pass_best)) {
          pass_best = s;
          pass_layout = trial;
        }
      }
    }
    if (!pass_layout.empty()) {
      chosen = pass_layout;
      best = pass_best;
      improved = true;
      record(best, "swap");
    }
  }
  std::sort(chosen.begin(), chosen.end(), [&](int a, int c) { return mounts[a].id < mounts[c].id; });
  for (int i : chosen) report.chosen_ids.push_back(mounts[i].id);
  report.objective = best.objective;
  report.chosen = best.stats;
  report.evaluations = search.evaluations();
  const double search_s = elapsed();

  // The layout, then the report: coverage maps of the chosen layout beside the scene's of the same size.
  const std::string comment = "uwbsim layout-optimize: " + std::to_string(options.count) + " of " +
                              std::to_string(mounts.size()) + " mounts in " + options.mounts + ", objective " +
                              ObjectiveName(options.objective) + " = " + core::FormatFixed(best.objective, 4);
  const std::string yaml = LayoutYaml(scene.name, options.name, mounts, chosen, comment);
  if (!fs::path(options.out).parent_path().empty()) fs::create_directories(fs::path(options.out).parent_path());
  core::WriteFileAtomically(options.out, yaml);
  report.layout_yaml = options.out;
  std::error_code ec;
  fs::create_directories(report_dir, ec);
  if (ec) core::ThrowInputError(report_dir, "cannot create the report folder (" + ec.message() + ")");
  for (const sim::AnchorLayout& l : scene.layouts) {
    if (static_cast<int>(l.anchors.size()) == options.count && report.compared_with.empty()) report.compared_with = l.name;
  }
  CoverageOptions maps = sampling;
  maps.layouts = report.compared_with.empty() ? std::vector<std::string>{options.out}
                                              : std::vector<std::string>{report.compared_with, options.out};
  maps.out = (fs::path(report_dir) / "coverage").string();
  const CoverageReport coverage = RunCoverage(maps, Messages{});

  std::vector<std::pair<double, double>> curve;
  for (const LayoutOptimizeStep& s : report.progress) curve.emplace_back(s.evaluation, s.objective);
  curve.emplace_back(report.evaluations, best.objective);  // the search's end
  renders::PlotOptions plot;
  plot.out_dir = report_dir;
  const std::string progress_png = renders::PlotSearchProgress(
      curve, std::string("Search progress (") + ObjectiveName(options.objective) + ", " + scene.name + ")",
      options.objective == LayoutObjective::kAvailability ? "1 - availability (+ p95 tie-break)"
                                                          : std::string(ObjectiveName(options.objective)) + " error, misses counted as " + core::FormatFixed(penalty_m, 1) + " m (m)",
      plot);

  std::string md = "# layout-optimize: " + scene.name + ", " + std::to_string(options.count) + " anchors\n\n";
  md += "Chose " + std::to_string(options.count) + " of the " + std::to_string(mounts.size()) + " mounts in `" +
        options.mounts + "` for the " + ObjectiveName(options.objective) + " objective, on a " +
        core::FormatFixed(sampling.grid_m, 2) + " m grid (" + std::to_string(cells.size()) + " cells, " +
        std::to_string(sampling.draws) + " draw(s) of " + core::FormatFixed(sampling.dwell_s, 1) + " s each). ";
  md += "Objective " + std::string(ObjectiveName(options.objective)) + " = " + core::FormatFixed(best.objective, 4) + " after " +
        std::to_string(report.evaluations) + " layouts scored in " + core::FormatFixed(search_s, 1) + " s (" +
        (options.cells.empty() ? "the cells took " + core::FormatFixed(sim_s, 1) + " s to simulate"
                               : "the cells came from " + std::to_string(options.cells.size()) + " cells file(s)") + ")" + (report.budget_hit ? "; the time budget ran out" : "; no swap improves it") +
        ". Layout: `" + options.out + "`.\n\n";
  md += "| layout | cells | >= 3 heard | >= 3 LOS | P(fix) | mean (m) | p95 (m) | median HDOP |\n|---|---|---|---|---|---|---|---|\n";
  for (const CoverageStats& s : coverage.floors) {
    md += "| " + s.layout + " | " + std::to_string(s.cells) + " | " + core::FormatFixed(100 * s.heard3, 1) + " % | " +
          core::FormatFixed(100 * s.los3, 1) + " % | " + core::FormatFixed(100 * s.p_fix, 1) + " % | " + core::FormatFixed(s.error_mean_m, 2) + " | " +
          core::FormatFixed(s.error_p95_m, 2) + " | " + core::FormatFixed(s.hdop_median, 2) + " |\n";
  }
  md += "\nThe objective counts a tick without a fix as an error of " + core::FormatFixed(penalty_m, 1) +
        " m (the floor's diagonal); the table's errors are over the fixes only.\n";
  md += "\n(The maps re-simulate the floor with each layout alone, so their figures differ a little from the "
        "search's own, which reuse the candidates' rows.)\n\n";
  for (const std::string& png : coverage.pngs) {
    md += "![" + fs::path(png).stem().string() + "](" + fs::relative(png, report_dir).string() + ")\n";
  }
  md += "\n![progress](" + fs::relative(progress_png, report_dir).string() + ")\n";
  report.report_md = (fs::path(report_dir) / "report.md").string();
  core::WriteFileAtomically(report.report_md, md);

  report.table = "chosen mounts (ids): ";
  for (size_t i = 0; i < report.chosen_ids.size(); ++i) report.table += (i ? ", " : "") + std::to_string(report.chosen_ids[i]);
  report.table += "\n" + md.substr(md.find("| layout |"), md.find("\n\n(The maps") - md.find("| layout |")) + "\n";
  return report;
}

}  // namespace uwb::pipeline

#include "pipeline/coverage.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include <Eigen/Dense>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/hash.h"
#include "localization/error_statistics.h"
#include "localization/localizer.h"
#include "localization/method.h"
#include "model/classifier.h"
#include "pipeline/generate.h"
#include "pipeline/internal/json_numbers.h"
#include "renders/coverage_plots.h"
#include "sim/generator.h"
#include "sim/robot.h"
#include "sim/scene.h"
#include "sim/scene_snapshot.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

using internal::NumberOrNull;

constexpr const char* kCellTrajectory = "uwbsim-coverage-cell";
constexpr const char* kSummaryFormat = "uwbsim-coverage";

// What one cell gave, pooled over its draws.
struct CellResult {
  bool sampled = false;
  long ticks = 0;
  long heard_sum = 0, los_sum = 0;  // anchor-ticks
  long heard3 = 0, los3 = 0, fixes = 0;  // ticks
  double hdop = core::kNaN;
  std::vector<double> errors_m;  // of the fixes
};

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Horizontal dilution of precision at p_WT of the anchors at p_WA, for a 2-D fix with the height known:
// each range's gradient in (x, y) is the horizontal part of the unit vector to the anchor, so
// HDOP = sqrt(trace((H^T H)^-1)). NaN for fewer than 3 anchors or a singular geometry.
double Hdop(const Eigen::Vector3d& p_WT, const std::vector<Eigen::Vector3d>& p_WA) {
  if (p_WA.size() < 3) return core::kNaN;
  Eigen::Matrix2d hth = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& a : p_WA) {
    const Eigen::Vector3d d = a - p_WT;
    const double r = d.norm();
    if (r < 1e-6) continue;
    const Eigen::Vector2d g = d.head<2>() / r;
    hth += g * g.transpose();
  }
  if (std::abs(hth.determinant()) < 1e-9) return core::kNaN;
  return std::sqrt(hth.inverse().trace());
}

// Whether the robot can stand at (x, y): its footprint clears every solid that is not passable (a rack's
// whole footprint, not its parts, as the path check does).
bool RobotFits(const sim::Scene& scene, const Eigen::Vector2d& p_W) {
  auto clear = [&](const sim::Solid& s) {
    if (s.passable) return true;
    const sim::Solid& body = s.rack_index >= 0 ? scene.racks[s.rack_index].footprint : s;
    return sim::FootprintDistance(body, p_W, p_W) >= scene.robot_radius_m;
  };
  return std::all_of(scene.walls.begin(), scene.walls.end(), clear) &&
         std::all_of(scene.obstacles.begin(), scene.obstacles.end(), clear);
}

// The cells the robot can reach: a flood fill over the cells where it fits, from the cells of the scene's
// trajectory waypoints, stepping to a 4-neighbour only when the step between the two centres clears every
// solid that is not passable. So the floor outside the building (inside its bounding box, beyond the walls)
// and closed rooms no trajectory enters are not sampled. A scene whose waypoints all lie in cells where the
// robot does not fit falls back to every cell where it fits.
std::vector<char> ReachableCells(const sim::Scene& scene, const renders::CoverageGrid& grid) {
  const size_t n = static_cast<size_t>(grid.nx) * grid.ny;
  auto centre = [&](size_t c) {
    return Eigen::Vector2d(grid.x0_m + static_cast<double>(c % grid.nx) * grid.step_m,
                           grid.y0_m + static_cast<double>(c / grid.nx) * grid.step_m);
  };
  std::vector<char> fits(n);
  for (size_t c = 0; c < n; ++c) fits[c] = RobotFits(scene, centre(c));
  auto step_clear = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    auto clear = [&](const sim::Solid& s) {
      if (s.passable) return true;
      const sim::Solid& body = s.rack_index >= 0 ? scene.racks[s.rack_index].footprint : s;
      return sim::FootprintDistance(body, a, b) >= scene.robot_radius_m;
    };
    return std::all_of(scene.walls.begin(), scene.walls.end(), clear) &&
           std::all_of(scene.obstacles.begin(), scene.obstacles.end(), clear);
  };
  std::vector<char> reached(n, 0);
  std::vector<size_t> queue;
  for (const sim::Trajectory& t : scene.trajectories) {
    for (const Eigen::Vector2d& p : t.waypoints_W) {
      const long ix = std::lround((p.x() - grid.x0_m) / grid.step_m), iy = std::lround((p.y() - grid.y0_m) / grid.step_m);
      if (ix < 0 || iy < 0 || ix >= grid.nx || iy >= grid.ny) continue;
      const size_t c = static_cast<size_t>(iy) * grid.nx + static_cast<size_t>(ix);
      if (fits[c] && !reached[c]) {
        reached[c] = 1;
        queue.push_back(c);
      }
    }
  }
  if (queue.empty()) return fits;
  for (size_t head = 0; head < queue.size(); ++head) {
    const size_t c = queue[head];
    const long ix = static_cast<long>(c % grid.nx), iy = static_cast<long>(c / grid.nx);
    const long next[4][2] = {{ix + 1, iy}, {ix - 1, iy}, {ix, iy + 1}, {ix, iy - 1}};
    for (const auto& q : next) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= grid.nx || q[1] >= grid.ny) continue;
      const size_t d = static_cast<size_t>(q[1]) * grid.nx + static_cast<size_t>(q[0]);
      if (reached[d] || !fits[d] || !step_clear(centre(c), centre(d))) continue;
      reached[d] = 1;
      queue.push_back(d);
    }
  }
  return reached;
}

struct Setup {
  sim::Scene scene;                // with the layouts asked for (anchors files added) and the cell trajectory
  std::vector<std::string> layout_names;
  sim::RobotModel robot;
  model::Classifier classifier;
  renders::CoverageGrid grid;
  std::vector<char> sampled;       // by cell
  double tag_z_m = 0.0;
};

Setup Prepare(const CoverageOptions& options) {
  Setup s;
  s.scene = sim::LoadScene(options.scene);
  LimitPeople(options.people, &s.scene);
  for (const std::string& l : options.layouts) {
    bool known = false;
    for (const sim::AnchorLayout& have : s.scene.layouts) known = known || have.name == l;
    if (known) {
      s.layout_names.push_back(l);
      continue;
    }
    std::error_code ec;
    if (!fs::is_regular_file(l, ec)) {
      std::string names;
      for (const sim::AnchorLayout& have : s.scene.layouts) names += (names.empty() ? "" : ", ") + have.name;
      core::ThrowInputError("anchors", "'" + l + "' is neither a layout of scene " + s.scene.name + " (" + names +
                                           ") nor an anchors file");
    }
    sim::AnchorLayout planned = sim::LoadAnchorLayoutFile(l, s.scene);
    for (const std::string& taken : s.layout_names) {
      if (taken == planned.name) core::ThrowInputError(l, "layout name '" + planned.name + "' is given twice");
    }
    s.layout_names.push_back(planned.name);
    s.scene.layouts.push_back(std::move(planned));
  }
  for (size_t i = 0; i < s.layout_names.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (s.layout_names[i] == s.layout_names[j]) {
        core::ThrowInputError("anchors", "layout '" + s.layout_names[i] + "' is given twice");
      }
    }
  }
  s.robot = sim::LoadRobot(sim::DefaultRobotPath());
  if (std::isfinite(options.height_m)) s.robot.X_RT.translation().z() = options.height_m;
  s.tag_z_m = s.robot.X_RT.translation().z();
  s.classifier = model::Classifier::Load(options.model);


  const Eigen::AlignedBox3d b = s.scene.Bounds();
  s.grid.step_m = options.grid_m;
  s.grid.nx = std::max(1, static_cast<int>(std::floor((b.max().x() - b.min().x()) / options.grid_m)));
  s.grid.ny = std::max(1, static_cast<int>(std::floor((b.max().y() - b.min().y()) / options.grid_m)));
  // Centre the cells in the footprint.
  s.grid.x0_m = 0.5 * (b.min().x() + b.max().x()) - 0.5 * (s.grid.nx - 1) * options.grid_m;
  s.grid.y0_m = 0.5 * (b.min().y() + b.max().y()) - 0.5 * (s.grid.ny - 1) * options.grid_m;
  std::string why;
  if (!s.grid.IsValid(&why)) core::ThrowInputError("grid", why);
  s.sampled = ReachableCells(s.scene, s.grid);
  const long any = std::count(s.sampled.begin(), s.sampled.end(), 1);
  if (any == 0) {
    core::ThrowInputError("grid", "scene " + s.scene.name + " has no cell of " + Fixed(options.grid_m, 2) +
                                      " m where the robot (radius " + Fixed(s.scene.robot_radius_m, 2) +
                                      " m) can stand: expected an open floor");
  }
  // The still tag's path, moved to each cell in turn (after the flood fill: it must not seed it).
  sim::Trajectory cell;
  cell.name = kCellTrajectory;
  cell.waypoints_W = {Eigen::Vector2d::Zero(), Eigen::Vector2d(1e-3, 0.0)};
  cell.speed_mps = 1e-3;
  s.scene.trajectories.push_back(cell);
  return s;
}

// Simulates, classifies and localizes one cell with one layout. `scene` is the caller's own copy (the cell
// trajectory is moved to the cell).
CellResult RunCell(const CoverageOptions& options, const Setup& setup, sim::Scene* scene, size_t layout, size_t cell) {
  const int ix = static_cast<int>(cell % setup.grid.nx), iy = static_cast<int>(cell / setup.grid.nx);
  const Eigen::Vector2d p_W(setup.grid.x0_m + ix * setup.grid.step_m, setup.grid.y0_m + iy * setup.grid.step_m);
  sim::Trajectory& path = scene->trajectories.back();
  CellResult r;
  r.sampled = true;
  const sim::AnchorLayout& anchors = scene->Layout(setup.layout_names[layout]);
  std::map<int, long> heard_by_anchor;
  Eigen::Vector3d p_WT_first = Eigen::Vector3d::Constant(core::kNaN);
  for (int d = 0; d < options.draws; ++d) {
    // The robot faces another way in every draw, so its body shadows other anchors.
    const double yaw = 2.0 * M_PI * d / options.draws;
    path.waypoints_W = {p_W, p_W + 1e-3 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw))};
    sim::GeneratorOptions g;
    g.layout = setup.layout_names[layout];
    g.trajectory = kCellTrajectory;
    g.duration_s = options.dwell_s;
    g.rate_hz = options.rate_hz;
    // A seed per (seed, draw, cell): neighbouring cells do not share one noise sequence.
    g.seed = core::SplitMix64(options.seed + 0x9e3779b97f4a7c15ULL * (d + 1) + 0xbf58476d1ce4e5b9ULL * cell);
    sim::Generator gen(*scene, setup.robot, sim::ChannelOptions{}, g);
    core::MeasurementLog log;
    log.source = "coverage cell (" + Fixed(p_W.x(), 2) + ", " + Fixed(p_W.y(), 2) + ")";
    log.columns.t_s = log.columns.anchor_id = log.columns.range_m = true;
    log.columns.rx_rssi_dbm = log.columns.fp_rssi_dbm = log.columns.range_std_m = true;
    std::vector<Eigen::Vector3d> truth;
    sim::Tick tick;
    while (gen.Next(&tick)) {
      int los = 0;
      for (const sim::GeneratedRow& row : tick.rows) {
        log.measurements.push_back(row.measurement);
        log.truth.push_back(row.truth);
        los += row.truth.condition == core::Condition::kLos;
        ++heard_by_anchor[row.measurement.anchor_id];
      }
      const int heard = static_cast<int>(tick.rows.size());
      r.heard_sum += heard;
      r.los_sum += los;
      r.heard3 += heard >= 3;
      r.los3 += los >= 3;
      truth.push_back(tick.p_WT);
      if (!std::isfinite(p_WT_first.x())) p_WT_first = tick.p_WT;
    }
    r.ticks += static_cast<long>(truth.size());
    if (log.measurements.empty()) continue;  // nothing heard: no fix at any tick
    localization::RangeWeights weights;
    if (localization::MethodNeedsModel(options.method)) {
      weights.p_los = setup.classifier.PredictLos(log);
    }
    localization::LocalizeOptions l;
    l.methods = {options.method};
    l.tag_z_m = setup.tag_z_m;
    l.ticks = localization::TickSchedule{gen.tick_time_s(0), options.rate_hz, gen.num_ticks()};
    const localization::LocalizeRun run = localization::Localize(log.source, log.measurements, weights, l);
    for (size_t e = 0; e < run.estimates.size() && e < truth.size(); ++e) {
      const core::EpochEstimate& est = run.estimates[e];
      if (est.status != core::SolveStatus::kOk) continue;
      ++r.fixes;
      r.errors_m.push_back((est.p_WT.head<2>() - truth[e].head<2>()).norm());
    }
  }
  // HDOP of the anchors a fix can count on: those heard in at least half the ticks.
  std::vector<Eigen::Vector3d> reliable;
  for (const core::Anchor& a : anchors.anchors) {
    const auto it = heard_by_anchor.find(a.id);
    if (it != heard_by_anchor.end() && 2 * it->second >= r.ticks) reliable.push_back(a.p_WA);
  }
  r.hdop = Hdop(p_WT_first, reliable);
  return r;
}

CoverageStats Pool(const std::string& layout, const std::string& zone, const std::vector<const CellResult*>& cells) {
  CoverageStats s;
  s.layout = layout;
  s.zone = zone;
  std::vector<double> errors, hdops;
  for (const CellResult* c : cells) {
    ++s.cells;
    s.ticks += c->ticks;
    s.heard3 += c->heard3;
    s.los3 += c->los3;
    s.p_fix += c->fixes;
    errors.insert(errors.end(), c->errors_m.begin(), c->errors_m.end());
    if (std::isfinite(c->hdop)) hdops.push_back(c->hdop);
  }
  if (s.ticks > 0) {
    s.heard3 /= s.ticks;
    s.los3 /= s.ticks;
    s.p_fix /= s.ticks;
  }
  if (!errors.empty()) {
    const localization::ErrorStatistics e = localization::ComputeErrorStatistics(errors);
    s.error_mean_m = e.mean_m;
    s.error_p95_m = e.p95_m;
  }
  if (!hdops.empty()) {
    std::nth_element(hdops.begin(), hdops.begin() + hdops.size() / 2, hdops.end());
    s.hdop_median = hdops[hdops.size() / 2];
  }
  return s;
}

Json StatsJson(const CoverageStats& s) {
  Json j = {{"layout", s.layout}};
  if (!s.zone.empty()) j["zone"] = s.zone;
  j["cells"] = s.cells;
  j["ticks"] = s.ticks;
  j["heard3"] = s.heard3;
  j["los3"] = s.los3;
  j["p_fix"] = s.p_fix;
  j["error_mean_m"] = NumberOrNull(s.error_mean_m);
  j["error_p95_m"] = NumberOrNull(s.error_p95_m);
  j["hdop_median"] = NumberOrNull(s.hdop_median);
  return j;
}

std::string StatsRow(const CoverageStats& s) {
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %-14s %5d %9.1f %% %9.1f %% %9.1f %% %9s %9s %7s\n", s.layout.c_str(),
                s.zone.empty() ? "(floor)" : s.zone.c_str(), s.cells, 100.0 * s.heard3, 100.0 * s.los3,
                100.0 * s.p_fix, Fixed(s.error_mean_m, 2).c_str(), Fixed(s.error_p95_m, 2).c_str(),
                Fixed(s.hdop_median, 2).c_str());
  return line;
}

}  // namespace

bool CoverageOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    *why = m;
    return false;
  };
  if (scene.empty()) return fail("scene: expected a built-in scene name or a scene YAML file");
  if (layouts.empty()) return fail("anchors: expected at least one layout or anchors file");
  if (model.empty() && localization::MethodNeedsModel(method)) return fail("model: expected a model file for " + std::string(core::MethodName(method)));
  if (out.empty()) return fail("out: expected an output folder");
  if (!(grid_m >= 0.05 && grid_m <= 10.0)) return fail("grid: expected 0.05..10 m, got " + Fixed(grid_m, 3));
  if (!std::isnan(height_m) && !(height_m >= 0.05 && height_m <= 10.0)) {
    return fail("height: expected 0.05..10 m, got " + Fixed(height_m, 3));
  }
  if (!(dwell_s >= 0.5 && dwell_s <= 60.0)) return fail("dwell: expected 0.5..60 s, got " + Fixed(dwell_s, 3));
  if (!(rate_hz >= 1.0 && rate_hz <= 1000.0)) return fail("rate: expected 1..1000 Hz, got " + Fixed(rate_hz, 3));
  if (draws < 1 || draws > 100) return fail("draws: expected 1..100, got " + std::to_string(draws));
  if (people < -1) return fail("people: expected -1 (all) or more, got " + std::to_string(people));
  if (jobs < 0 || jobs > 64) return fail("jobs: expected 0 (one per core) to 64, got " + std::to_string(jobs));
  if (localization::MethodNeedsTruthLabels(method)) return fail("method: oracle needs true labels; a coverage map uses what a module reports");
  return true;
}

CoverageReport RunCoverage(const CoverageOptions& options, const Messages& messages) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("coverage options", why);
  const Setup setup = Prepare(options);
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec) core::ThrowInputError(options.out, "cannot create the output folder (" + ec.message() + ")");

  const size_t cells = setup.sampled.size();
  const size_t layouts = setup.layout_names.size();
  std::vector<size_t> work;  // (layout, cell) pairs, cell-major so progress is even across layouts
  for (size_t c = 0; c < cells; ++c) {
    if (!setup.sampled[c]) continue;
    for (size_t l = 0; l < layouts; ++l) work.push_back(l * cells + c);
  }
  std::vector<CellResult> results(layouts * cells);
  const int threads = options.jobs > 0 ? options.jobs : std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 64);
  std::atomic<size_t> next{0}, done{0};
  std::mutex mu;
  std::exception_ptr error;
  messages.Note("coverage: " + std::to_string(work.size() / layouts) + " cells of " + Fixed(options.grid_m, 2) + " m x " +
                std::to_string(layouts) + " layout(s), " + std::to_string(options.draws) + " draw(s) of " +
                Fixed(options.dwell_s, 1) + " s each");
  auto worker = [&] {
    sim::Scene scene = setup.scene;  // each thread moves its own cell trajectory
    for (size_t k; (k = next++) < work.size();) {
      try {
        results[work[k]] = RunCell(options, setup, &scene, work[k] / cells, work[k] % cells);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = work.size();
        return;
      }
      const size_t n = ++done;
      if (n % std::max<size_t>(1, work.size() / 10) == 0) {
        std::lock_guard<std::mutex> lock(mu);
        messages.Note("coverage: " + std::to_string(100 * n / work.size()) + " %");
      }
    }
  };
  std::vector<std::thread> others;
  for (int t = 1; t < threads; ++t) others.emplace_back(worker);
  worker();
  for (std::thread& t : others) t.join();
  if (error) std::rethrow_exception(error);

  CoverageReport report;
  report.nx = setup.grid.nx;
  report.ny = setup.grid.ny;
  report.cells_sampled = static_cast<int>(work.size() / layouts);

  // Cells: one row per layout and sampled cell.
  std::string csv = "layout,x_m,y_m,heard,los,heard3,los3,hdop,p_fix,error_m,error_p95_m\n";
  for (size_t l = 0; l < layouts; ++l) {
    for (size_t c = 0; c < cells; ++c) {
      const CellResult& r = results[l * cells + c];
      if (!r.sampled) continue;
      const double t = static_cast<double>(std::max(1L, r.ticks));
      const localization::ErrorStatistics e = localization::ComputeErrorStatistics(r.errors_m);
      csv += setup.layout_names[l] + "," + Fixed(setup.grid.x0_m + (c % setup.grid.nx) * setup.grid.step_m, 3) + "," +
             Fixed(setup.grid.y0_m + (c / setup.grid.nx) * setup.grid.step_m, 3) + "," + Fixed(r.heard_sum / t, 3) +
             "," + Fixed(r.los_sum / t, 3) + "," + Fixed(r.heard3 / t, 4) + "," + Fixed(r.los3 / t, 4) + "," +
             Fixed(r.hdop, 3) + "," + Fixed(r.fixes / t, 4) + "," + Fixed(r.errors_m.empty() ? core::kNaN : e.mean_m, 4) +
             "," + Fixed(r.errors_m.empty() ? core::kNaN : e.p95_m, 4) + "\n";
    }
  }

  // Pooled statistics: the floor, then each zone.
  report.table = "layout           zone           cells  >=3 heard   >=3 LOS      fixes  mean (m)   p95 (m)   HDOP\n";
  for (size_t l = 0; l < layouts; ++l) {
    std::vector<const CellResult*> all;
    for (size_t c = 0; c < cells; ++c) {
      if (results[l * cells + c].sampled) all.push_back(&results[l * cells + c]);
    }
    report.floors.push_back(Pool(setup.layout_names[l], "", all));
    report.table += StatsRow(report.floors.back());
    for (const sim::Zone& z : setup.scene.zones) {
      std::vector<const CellResult*> in;
      for (size_t c = 0; c < cells; ++c) {
        const double x = setup.grid.x0_m + (c % setup.grid.nx) * setup.grid.step_m;
        const double y = setup.grid.y0_m + (c / setup.grid.nx) * setup.grid.step_m;
        if (results[l * cells + c].sampled && z.Contains(x, y)) in.push_back(&results[l * cells + c]);
      }
      report.zones.push_back(Pool(setup.layout_names[l], z.name, in));
      report.table += StatsRow(report.zones.back());
    }
  }
  std::string zones_csv = "layout,zone,cells,ticks,heard3,los3,p_fix,error_mean_m,error_p95_m,hdop_median\n";
  for (const CoverageStats& s : report.zones) {
    zones_csv += s.layout + "," + s.zone + "," + std::to_string(s.cells) + "," + std::to_string(s.ticks) + "," +
                 Fixed(s.heard3, 4) + "," + Fixed(s.los3, 4) + "," + Fixed(s.p_fix, 4) + "," + Fixed(s.error_mean_m, 4) +
                 "," + Fixed(s.error_p95_m, 4) + "," + Fixed(s.hdop_median, 3) + "\n";
  }

  // The maps: one figure per metric, every layout on one colour scale.
  renders::PlotOptions plot;
  plot.out_dir = options.out;
  plot.scene_name = setup.scene.name;
  const core::StaticSceneSnapshot snapshot = sim::MakeStaticSceneSnapshot(setup.scene, setup.layout_names[0]);
  plot.footprints_W = snapshot.walls;
  plot.footprints_W.insert(plot.footprints_W.end(), snapshot.obstacles.begin(), snapshot.obstacles.end());
  const double aspect = static_cast<double>(setup.grid.ny) / setup.grid.nx;
  plot.width_px = std::clamp(static_cast<int>(120 + 620 * layouts), 400, 8000);
  // Each panel's plot area is about its width less 150 px (axis labels, colour bar) wide, at the floor's aspect.
  plot.height_px = std::clamp(static_cast<int>(190 + 470 * aspect), 300, 8000);
  std::vector<renders::ZoneOutline> zones;
  for (const sim::Zone& z : setup.scene.zones) zones.push_back({z.name, z.polygon_W});
  size_t most_anchors = 0;
  double worst_p95 = 0.1;
  for (size_t l = 0; l < layouts; ++l) {
    most_anchors = std::max(most_anchors, setup.scene.Layout(setup.layout_names[l]).anchors.size());
    if (std::isfinite(report.floors[l].error_p95_m)) worst_p95 = std::max(worst_p95, report.floors[l].error_p95_m);
  }
  const std::string method = core::MethodName(options.method);
  struct MetricDef {
    renders::CoverageMetric metric;
    std::function<double(const CellResult&)> value;
  };
  const std::vector<MetricDef> metrics = {
      {{"coverage_p_fix", "Probability of a fix (" + method + "), " + setup.scene.name, "P(fix)", 0.0, 1.0, true},
       [](const CellResult& r) { return static_cast<double>(r.fixes) / std::max(1L, r.ticks); }},
      {{"coverage_error", "Mean 2-D error of the fixes (" + method + "), " + setup.scene.name, "error (m)", 0.0,
        worst_p95, false},
       [](const CellResult& r) {
         if (r.errors_m.empty()) return core::kNaN;
         double sum = 0.0;
         for (double e : r.errors_m) sum += e;
         return sum / static_cast<double>(r.errors_m.size());
       }},
      {{"coverage_heard", "Anchors heard per tick, " + setup.scene.name, "anchors heard", 0.0,
        static_cast<double>(most_anchors), true},
       [](const CellResult& r) { return static_cast<double>(r.heard_sum) / std::max(1L, r.ticks); }},
      {{"coverage_los", "Anchors in line of sight per tick, " + setup.scene.name, "LOS anchors", 0.0,
        static_cast<double>(most_anchors), true},
       [](const CellResult& r) { return static_cast<double>(r.los_sum) / std::max(1L, r.ticks); }},
      {{"coverage_hdop", "HDOP of the anchors heard in >= half the ticks, " + setup.scene.name, "HDOP (clipped at 5)",
        1.0, 5.0, false},
       [](const CellResult& r) { return r.hdop; }},
  };
  for (const MetricDef& m : metrics) {
    std::vector<renders::CoveragePanel> panels;
    for (size_t l = 0; l < layouts; ++l) {
      renders::CoveragePanel p;
      p.label = setup.layout_names[l];
      p.anchors = setup.scene.Layout(p.label).anchors;
      p.values.assign(cells, core::kNaN);
      for (size_t c = 0; c < cells; ++c) {
        if (results[l * cells + c].sampled) p.values[c] = m.value(results[l * cells + c]);
      }
      panels.push_back(std::move(p));
    }
    report.pngs.push_back(renders::PlotCoverageMaps(setup.grid, panels, m.metric, zones, plot));
  }

  Json j;
  j["format"] = kSummaryFormat;
  j["version"] = 1;
  j["scene"] = setup.scene.name;
  j["layouts"] = setup.layout_names;
  j["method"] = method;
  j["grid"] = {{"step_m", options.grid_m}, {"nx", setup.grid.nx}, {"ny", setup.grid.ny},
               {"x0_m", setup.grid.x0_m}, {"y0_m", setup.grid.y0_m}, {"cells_sampled", report.cells_sampled}};
  j["tag_z_m"] = setup.tag_z_m;
  j["dwell_s"] = options.dwell_s;
  j["rate_hz"] = options.rate_hz;
  j["draws"] = options.draws;
  j["seed"] = options.seed;
  j["people"] = static_cast<int>(setup.scene.people.size());
  Json floors = Json::array(), zone_list = Json::array();
  for (const CoverageStats& s : report.floors) floors.push_back(StatsJson(s));
  for (const CoverageStats& s : report.zones) zone_list.push_back(StatsJson(s));
  j["floor"] = floors;
  j["zones"] = zone_list;
  report.csv = (fs::path(options.out) / "coverage.csv").string();
  report.zones_csv = (fs::path(options.out) / "zones.csv").string();
  report.summary_json = (fs::path(options.out) / "summary.json").string();
  core::WriteFileAtomically(report.csv, csv);
  core::WriteFileAtomically(report.zones_csv, zones_csv);
  core::WriteFileAtomically(report.summary_json, j.dump(2) + "\n");
  return report;
}

}  // namespace uwb::pipeline

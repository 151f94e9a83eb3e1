#include "localization/localizer.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "localization/epochs.h"

namespace uwb::localization {
namespace {

std::string Row(const core::MeasurementLog& log, size_t i) {
  return log.source + ": data row " + std::to_string(i + 1);
}

void ValidateLog(const core::MeasurementLog& log, const std::vector<Method>& methods, const std::vector<double>& p_los) {
  if (methods.empty()) core::ThrowInputError("--methods", "expected at least one method");
  if (!log.columns.anchor_position) {
    core::ThrowInputError(log.source, "anchor_x/anchor_y/anchor_z: expected anchor positions, the log has none");
  }
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const core::Measurement& m = log.measurements[i];
    if (!std::isfinite(m.range_m) || m.range_m < 0.0) {
      core::ThrowInputError(Row(log, i), "range_m: expected a finite range >= 0 m, got " + std::to_string(m.range_m));
    }
    if (!m.p_WA.allFinite()) core::ThrowInputError(Row(log, i), "anchor_x/y/z: expected a finite anchor position");
    if (!std::isfinite(m.t_s)) core::ThrowInputError(Row(log, i), "t_s: expected a finite time stamp");
  }
  const bool needs_model = std::any_of(methods.begin(), methods.end(), MethodNeedsModel);
  if (needs_model && p_los.empty()) {
    for (Method m : methods) {
      if (MethodNeedsModel(m)) {
        core::ThrowInputError("--methods " + std::string(MethodName(m)),
                              "needs P(LOS) from a classifier: pass --model MODEL (nwls, robust and oracle run without one)");
      }
    }
  }
  if (!p_los.empty()) {
    if (p_los.size() != log.measurements.size()) {
      core::ThrowInputError(log.source, "P(LOS): expected one value per measurement (" +
                                            std::to_string(log.measurements.size()) + "), got " +
                                            std::to_string(p_los.size()));
    }
    for (size_t i = 0; i < p_los.size(); ++i) {
      if (!(p_los[i] >= 0.0 && p_los[i] <= 1.0)) {
        core::ThrowInputError(Row(log, i), "P(LOS): expected a probability in [0, 1], got " + std::to_string(p_los[i]));
      }
    }
  }
  if (std::any_of(methods.begin(), methods.end(), MethodNeedsTruthLabels)) {
    for (size_t i = 0; i < log.truth.size(); ++i) {
      if (log.truth[i].los != 0 && log.truth[i].los != 1) {
        core::ThrowInputError(Row(log, i), "oracle: expected a true LOS label (column los or nlos), the log has none");
      }
    }
  }
}

double DefaultTagZ(const core::MeasurementLog& log) {
  std::vector<double> z;
  for (const core::GroundTruth& t : log.truth) {
    if (std::isfinite(t.p_WT.z())) z.push_back(t.p_WT.z());
  }
  if (z.empty()) return 0.0;
  const size_t mid = z.size() / 2;
  std::nth_element(z.begin(), z.begin() + mid, z.end());
  return z[mid];
}

}  // namespace

bool LocalizeOptions::IsValid(std::string* why) const {
  if (!solver.IsValid(why)) return false;
  if (!(epoch_window_s >= 0.0) || !std::isfinite(epoch_window_s)) {
    if (why != nullptr) *why = "epoch_window_s: expected a finite window >= 0 s";
    return false;
  }
  if (has_start && !(std::isfinite(p_WT_start.x()) && std::isfinite(p_WT_start.y()) &&
                     (solver.dims == 2 || std::isfinite(p_WT_start.z())))) {
    if (why != nullptr) *why = "start: expected a finite position";
    return false;
  }
  if (!std::isnan(tag_z_m) && !std::isfinite(tag_z_m)) {
    if (why != nullptr) *why = "tag_z_m: expected a finite height";
    return false;
  }
  return true;
}

LocalizeRun Localize(const core::MeasurementLog& log, const std::vector<Method>& methods,
                     const std::vector<double>& p_los, const LocalizeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("localize options", why);
  ValidateLog(log, methods, p_los);
  const std::vector<Epoch> epochs = GroupEpochs(log, options.epoch_window_s);  // throws on duplicates

  const int dims = options.solver.dims;
  LocalizeRun run;
  run.n_epochs = static_cast<int>(epochs.size());
  run.tag_z_m = std::isnan(options.tag_z_m) ? DefaultTagZ(log) : options.tag_z_m;
  EpochSolver solver(options.solver);

  // One seed per method: each method's chain of estimates is independent, as each would run alone.
  std::vector<std::optional<Eigen::Vector3d>> seed(methods.size());
  if (options.has_start) {
    Eigen::Vector3d start = options.p_WT_start;
    if (dims == 2) start.z() = run.tag_z_m;
    for (auto& s : seed) s = start;
  }

  run.results.reserve(epochs.size() * methods.size());
  EpochProblem problem;
  for (const Epoch& epoch : epochs) {
    problem.p_WA.clear();
    problem.range_m.clear();
    problem.tag_z_m = run.tag_z_m;
    Eigen::Vector3d truth_sum = Eigen::Vector3d::Zero();
    int truth_count = 0;
    for (int r : epoch.rows) {
      problem.p_WA.push_back(log.measurements[r].p_WA);
      problem.range_m.push_back(log.measurements[r].range_m);
      const Eigen::Vector3d& p_true = log.truth[r].p_WT;
      if (p_true.allFinite()) {
        truth_sum += p_true;
        ++truth_count;
      }
    }
    const bool has_truth = truth_count > 0;
    const Eigen::Vector3d p_WT_true = has_truth ? Eigen::Vector3d(truth_sum / truth_count) : Eigen::Vector3d::Zero();

    for (size_t k = 0; k < methods.size(); ++k) {
      const Method method = methods[k];
      problem.beta.clear();
      if (MethodNeedsModel(method)) {
        for (int r : epoch.rows) problem.beta.push_back(p_los[r]);
      } else if (MethodNeedsTruthLabels(method)) {
        for (int r : epoch.rows) problem.beta.push_back(log.truth[r].los == 1 ? 1.0 : 0.0);
      }
      Eigen::Vector3d initial;
      if (seed[k]) {
        initial = *seed[k];
      } else if (!LinearizedMultilateration(problem, dims, &initial)) {
        // No usable linear fix (too few or badly placed anchors): start at the anchors' centroid, lifted off
        // them in 3-D, and let the solver's status say whether the epoch is solvable.
        initial = Eigen::Vector3d::Zero();
        for (const auto& a : problem.p_WA) initial += a;
        if (!problem.p_WA.empty()) initial /= static_cast<double>(problem.p_WA.size());
        initial.z() = dims == 2 ? run.tag_z_m : initial.z() - 1.0;
      }
      const EpochSolution solution = solver.Solve(method, problem, initial);
      EpochResult result;
      result.t_s = epoch.t_s;
      result.method = method;
      result.status = solution.status;
      result.n_anchors = solution.n_anchors;
      result.condition_number = solution.condition_number;
      if (solution.status == SolveStatus::kOk) {
        result.p_WT = solution.p_WT;
        seed[k] = solution.p_WT;
        if (has_truth) {
          result.error_m = dims == 2 ? (solution.p_WT.head<2>() - p_WT_true.head<2>()).norm()
                                     : (solution.p_WT - p_WT_true).norm();
        }
      }
      run.results.push_back(result);
    }
  }
  return run;
}

}  // namespace uwb::localization

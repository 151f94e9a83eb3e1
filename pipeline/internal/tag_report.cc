#include "pipeline/internal/tag_report.h"

#include <cmath>

#include "localization/epoch_solver.h"

namespace uwb::pipeline::internal {

struct TagPositionReport::Impl {
  Impl(TagPositionMode m, double z) : mode(m), tag_z_m(z) {}
  TagPositionMode mode;
  double tag_z_m;
  localization::EpochSolver solver{localization::SolverOptions{}};  // dims 2: the tag height is known
  localization::EpochProblem problem;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  bool has_fix = false;
};

TagPositionReport::TagPositionReport(TagPositionMode mode, double tag_z_m)
    : impl_(std::make_unique<Impl>(mode, tag_z_m)) {}

TagPositionReport::~TagPositionReport() = default;

Eigen::Vector3d TagPositionReport::Next(const std::vector<core::Measurement>& measurements) {
  Impl& s = *impl_;
  if (s.mode == TagPositionMode::kZero) return Eigen::Vector3d::Zero();
  s.problem.p_WA.clear();
  s.problem.range_m.clear();
  s.problem.tag_z_m = s.tag_z_m;
  for (const core::Measurement& m : measurements) {
    if (!std::isfinite(m.range_m) || !m.p_WA.allFinite()) continue;
    s.problem.p_WA.push_back(m.p_WA);
    s.problem.range_m.push_back(m.range_m);
  }
  if (s.problem.p_WA.size() < 3) return s.last;
  // Start from the last fix, as a tracking module does; the first from the closed-form fix, which a
  // tag without a previous position has no better start than.
  Eigen::Vector3d start = s.last;
  if (!s.has_fix && !localization::LinearizedMultilateration(s.problem, 2, &start)) return s.last;
  const localization::EpochSolution fix = s.solver.Solve(core::Method::kNwls, s.problem, start);
  if (fix.status != core::SolveStatus::kOk) return s.last;
  s.last = fix.p_WT;
  s.has_fix = true;
  return s.last;
}

}  // namespace uwb::pipeline::internal

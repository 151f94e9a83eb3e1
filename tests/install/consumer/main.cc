// Built against the installed package only: one weighted least-squares fix from 4 anchors with exact
// ranges, and P(LOS) from a small classifier made in memory and read back from its model-file bytes.
// Prints "fix <status> <x> <y> <z> error_m <e>" and "p_los <made> <read back>" (install_test.sh checks them).
#include <cstdio>

#include "localization/epoch_solver.h"
#include "model/classifier.h"

int main() {
  namespace loc = uwb::localization;
  namespace model = uwb::model;
  const Eigen::Vector3d p_WT(2.0, 3.0, 1.0);  // the true tag position in W, metres
  loc::EpochProblem problem;
  problem.tag_z_m = p_WT.z();  // 2-D fix: the tag height is known
  for (const Eigen::Vector3d p_WA : {Eigen::Vector3d(0, 0, 2.5), Eigen::Vector3d(8, 0, 2.5),
                                     Eigen::Vector3d(8, 6, 2.8), Eigen::Vector3d(0, 6, 2.2)}) {
    problem.p_WA.push_back(p_WA);
    problem.range_m.push_back((p_WA - p_WT).norm());
    problem.beta.push_back(0.9);  // P(LOS) of each range
  }
  loc::EpochSolver solver(loc::SolverOptions{});
  const loc::EpochSolution fix = solver.Solve(loc::Method::kWls, problem, Eigen::Vector3d(4.0, 3.0, 1.0));
  std::printf("fix %s %.6f %.6f %.6f error_m %.3g\n", loc::SolveStatusName(fix.status), fix.p_WT.x(),
              fix.p_WT.y(), fix.p_WT.z(), (fix.p_WT - p_WT).norm());

  model::FeatureSpec features;
  features.names = {"rx", "fp"};
  model::Mlp mlp(2, {4});
  mlp.InitHe(/*seed=*/1);
  const model::Classifier made(features, model::Standardizer{{-80.0f, -85.0f}, {5.0f, 5.0f}}, mlp, {});
  const model::Classifier read = model::Classifier::Deserialize(made.Serialize(), "consumer model");
  const model::FeatureMatrix x{1, 2, {-78.0f, -81.0f}};  // one row: rx, fp in dBm
  std::printf("p_los %.6f %.6f\n", made.PredictFeatures(x)[0], read.PredictFeatures(x)[0]);
}

// Generates 2-D range problems (5, 8 and 9 anchors), solves each with nwls and wls-paper through
// localization::EpochSolver, and writes the problems and the solutions with per-solve times, so that
// scipy_solve.py can solve exactly the same problems from the same initial guesses.
//
//   localization_bench --problems P.csv --solutions S.csv [--per-size 200] [--repeats 20] [--seed 1]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "localization/epoch_solver.h"

namespace {

using uwb::localization::EpochProblem;
using uwb::localization::EpochSolver;
using uwb::localization::Method;

// Anchor layouts in a 30 m x 8 m corridor-like area at mixed heights (like the paper's 5/8/9-anchor runs).
std::vector<Eigen::Vector3d> Layout(int n) {
  const std::vector<Eigen::Vector3d> all = {{0, 0, 2.4},  {30, 0, 2.2}, {30, 8, 2.4}, {0, 8, 2.2},  {15, -0.5, 1.8},
                                            {15, 8.5, 1.6}, {7.5, 0, 2.0}, {22.5, 8, 2.0}, {22.5, 0, 1.2}};
  return std::vector<Eigen::Vector3d>(all.begin(), all.begin() + n);
}

struct BenchProblem {
  int id = 0;
  EpochProblem problem;
  Eigen::Vector3d p_WT_true;
  Eigen::Vector3d p_WT_initial;
};

std::vector<BenchProblem> MakeProblems(int per_size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<BenchProblem> problems;
  int id = 0;
  for (int n : {5, 8, 9}) {
    for (int k = 0; k < per_size; ++k) {
      BenchProblem b;
      b.id = id++;
      b.p_WT_true = Eigen::Vector3d(1.0 + 28.0 * unit(rng), 0.5 + 7.0 * unit(rng), 0.3);
      b.problem.p_WA = Layout(n);
      b.problem.tag_z_m = 0.3;
      for (const Eigen::Vector3d& a : b.problem.p_WA) {
        // 30 % NLOS: positive bias and a low P(LOS); LOS: 5 cm noise and a high P(LOS).
        const bool nlos = unit(rng) < 0.3;
        const double range = (b.p_WT_true - a).norm() + 0.05 * normal(rng) + (nlos ? 0.3 + 1.7 * unit(rng) : 0.0);
        b.problem.range_m.push_back(std::max(0.0, range));
        b.problem.beta.push_back(nlos ? 0.05 + 0.45 * unit(rng) : 0.6 + 0.4 * unit(rng));
      }
      // The previous epoch's estimate: within about half a metre.
      b.p_WT_initial = b.p_WT_true + Eigen::Vector3d(0.4 * normal(rng), 0.4 * normal(rng), 0.0);
      problems.push_back(b);
    }
  }
  return problems;
}

void WriteProblems(const std::string& path, const std::vector<BenchProblem>& problems) {
  std::string out = "problem_id,n_anchors,anchor_x,anchor_y,anchor_z,range_m,beta,tag_z,x0,y0,true_x,true_y\n";
  for (const BenchProblem& b : problems) {
    for (size_t i = 0; i < b.problem.p_WA.size(); ++i) {
      uwb::core::AppendInt(&out, b.id);
      out += ',';
      uwb::core::AppendInt(&out, static_cast<long>(b.problem.p_WA.size()));
      for (double v : {b.problem.p_WA[i].x(), b.problem.p_WA[i].y(), b.problem.p_WA[i].z(), b.problem.range_m[i],
                       b.problem.beta[i], b.problem.tag_z_m, b.p_WT_initial.x(), b.p_WT_initial.y(), b.p_WT_true.x(),
                       b.p_WT_true.y()}) {
        out += ',';
        // 17 significant digits survive the round trip through text exactly.
        char buf[40];
        std::snprintf(buf, sizeof(buf), "%.17g", v);
        out += buf;
      }
      out += '\n';
    }
  }
  uwb::core::WriteFileAtomically(path, out);
}

// Rounds the problem data through "%.17g" so both sides solve bit-identical inputs.
void RoundTrip(EpochProblem* p, Eigen::Vector3d* x0) {
  auto rt = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return std::strtod(buf, nullptr);
  };
  for (auto& a : p->p_WA) a = Eigen::Vector3d(rt(a.x()), rt(a.y()), rt(a.z()));
  for (auto& d : p->range_m) d = rt(d);
  for (auto& b : p->beta) b = rt(b);
  p->tag_z_m = rt(p->tag_z_m);
  *x0 = Eigen::Vector3d(rt(x0->x()), rt(x0->y()), x0->z());
}

}  // namespace

int main(int argc, char** argv) {
  std::string problems_path, solutions_path;
  int per_size = 200, repeats = 20;
  uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--problems") problems_path = value;
    else if (flag == "--solutions") solutions_path = value;
    else if (flag == "--per-size") per_size = std::atoi(value.c_str());
    else if (flag == "--repeats") repeats = std::atoi(value.c_str());
    else if (flag == "--seed") seed = std::strtoull(value.c_str(), nullptr, 10);
    else {
      std::fprintf(stderr, "localization_bench: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (problems_path.empty() || solutions_path.empty() || per_size < 1 || repeats < 1) {
    std::fprintf(stderr, "usage: localization_bench --problems P.csv --solutions S.csv [--per-size N] [--repeats R] [--seed S]\n");
    return 2;
  }
  std::vector<BenchProblem> problems = MakeProblems(per_size, seed);
  WriteProblems(problems_path, problems);
  for (BenchProblem& b : problems) RoundTrip(&b.problem, &b.p_WT_initial);

  // 2-D, the options `uwbsim localize` uses; "tiny" is its default (ceres::TinySolver), "solve" the general
  // ceres::Solve path (Problem + Solver::Options, LEVENBERG_MARQUARDT, DENSE_QR) it uses for robust losses.
  uwb::localization::SolverOptions tiny_options;
  uwb::localization::SolverOptions solve_options;
  solve_options.small_problem_solver = false;
  EpochSolver tiny(tiny_options);
  EpochSolver general(solve_options);
  std::string out = "problem_id,n_anchors,method,backend,x,y,status,iterations,time_us\n";
  for (Method method : {Method::kNwls, Method::kWlsPaper}) {
    for (EpochSolver* solver : {&tiny, &general}) {
    for (const BenchProblem& b : problems) {
      uwb::localization::EpochSolution s;
      // Best of `repeats` back-to-back solves of the same problem: the steady-state cost of one solve.
      double best_us = 1e300;
      for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        s = solver->Solve(method, b.problem, b.p_WT_initial);
        const auto t1 = std::chrono::steady_clock::now();
        best_us = std::min(best_us, std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
      char line[256];
      std::snprintf(line, sizeof(line), "%d,%zu,%s,%s,%.12f,%.12f,%s,%d,%.3f\n", b.id, b.problem.p_WA.size(),
                    uwb::localization::MethodName(method), solver == &tiny ? "tiny" : "solve", s.p_WT.x(), s.p_WT.y(),
                    uwb::localization::SolveStatusName(s.status), s.iterations, best_us);
      out += line;
    }
    }
  }
  uwb::core::WriteFileAtomically(solutions_path, out);
  std::fprintf(stderr, "localization_bench: %zu problems x 2 methods x 2 backends -> %s\n", problems.size(), solutions_path.c_str());
  return 0;
}

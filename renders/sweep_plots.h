#pragma once
// The figures of a stress sweep (`uwbsim stress`), drawn by gnuplot (pngcairo) as plots.h's are: each
// <stem>.png beside its data <stem>.csv and script <stem>.gp, under its final name only when complete.
// renders/ only draws: the numbers come from pipeline/stress.cc.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "renders/plots.h"

namespace uwb::renders {

// One method along a swept parameter. Per point: the mean over seeds of each run's mean (and p95) error,
// metres, with the smallest and largest run value (the seeds' spread), and the mean availability (0..1).
// All vectors have x.size() entries; NaN where no run of that point had an error value.
struct SweepCurve {
  std::string method;
  std::vector<double> x;
  std::vector<double> mean_m, mean_lo_m, mean_hi_m;
  std::vector<double> p95_m, p95_lo_m, p95_hi_m;
  std::vector<double> availability;
};

struct SweepPlot {
  std::string stem;     // file stem, e.g. "sweep-people"
  std::string title;
  std::string x_label;  // the parameter with its unit, e.g. "Anchor position error [m]"
  std::string note;     // one line under the panels, e.g. "bars: min..max over 3 seeds"
  std::vector<SweepCurve> curves;
};

// Three panels side by side: mean error, p95 error (each curve with error bars from the seeds' min to
// max) and availability, against the parameter. Returns the PNG path. Throws core::InputError for no
// curve with a finite value, curves of mismatched lengths, or gnuplot failing.
std::string PlotSweep(const SweepPlot& plot, const PlotOptions& options);

// A value over a two-parameter grid, e.g. the WLS mean error.
struct SweepHeatmap {
  std::string stem;
  std::string title;
  std::string x_label, y_label;  // with units
  std::string value_label;       // colour bar, with unit
  std::vector<double> x, y;      // the grid's parameter values, in sweep order
  Eigen::MatrixXd value;         // y.size() rows x x.size() columns; NaN where undefined (drawn blank)
};

// The grid as coloured cells labelled with their values (when there are at most 400 cells), axis tics at
// the parameter values. Returns the PNG path. Throws core::InputError for a value matrix that does not
// match x and y, or gnuplot failing.
std::string PlotSweepHeatmap(const SweepHeatmap& heatmap, const PlotOptions& options);

}  // namespace uwb::renders

#include "renders/plots.h"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/empirical_cdf.h"
#include "core/find_executable.h"
#include "renders/internal/gnuplot.h"
#include "renders/video_output.h"

namespace uwb::renders {
namespace {

std::string Quote(const std::string& s) { return internal::GnuplotQuote(s); }

std::string Title(const std::string& what, const PlotOptions& o) {
  std::string t = what;
  if (!o.scene_name.empty()) t += " - scene " + o.scene_name;
  if (!o.layout_name.empty()) t += ", anchors " + o.layout_name;
  return t;
}

std::string ScriptHeader(const std::string& stem, const PlotOptions& o, const std::string& title) {
  return internal::GnuplotScriptHeader(stem, o, title);
}

using internal::RunGnuplot;

std::string MethodWords(const std::vector<const MethodTrack*>& tracks) {
  std::string w;
  for (const auto* t : tracks) w += (w.empty() ? "" : " ") + t->method;
  return w;
}

void Fixed(std::string* out, double v, int decimals) { core::AppendFixed(out, v, decimals); }

std::string FeatureLabel(const std::string& name) {
  static const std::map<std::string, std::string> kLabels = {
      {"range_m", "Range [m]"},           {"rx_rssi_dbm", "RxRssi [dBm]"},     {"fp_rssi_dbm", "FpRssi [dBm]"},
      {"rssd_db", "RSSD [dB]"},           {"range_std_m", "STD [m]"},          {"los", "LOS label"},
      {"range_error_m", "Ranging error [m]"}, {"ranging_error_m", "Ranging error [m]"},
      {"p_los", "P(LOS)"},                {"true_range_m", "True range [m]"}};
  const auto it = kLabels.find(name);
  return it == kLabels.end() ? name : it->second;
}

}  // namespace

bool PlotOptions::IsValid(std::string* why) const {
  if (width_px < 200 || width_px > 8000 || height_px < 200 || height_px > 8000) {
    *why = "size: expected 200..8000 x 200..8000 pixels, got " + std::to_string(width_px) + "x" +
           std::to_string(height_px);
    return false;
  }
  if (out_dir.empty()) {
    *why = "out_dir: expected an output directory";
    return false;
  }
  return true;
}


void RequireGnuplot(const PlotOptions& options) {
  std::string path;
  if (!core::FindExecutable(options.gnuplot, &path)) {
    core::ThrowInputError(options.gnuplot, "gnuplot not found (Debian package gnuplot-nox)");
  }
}

namespace {

// The CDF's x range. A CDF is read where the curves differ: up to the largest 99th percentile of any curve
// (+10 %), not out to the longest tail (a few gross outliers stretch it to tens of metres); the figure says
// where it was cut and how far the tail goes.
std::string CdfXRange(double largest_p99_m, double largest_m) {
  const double cut_m = 1.1 * largest_p99_m;
  if (!(cut_m > 0.0 && cut_m < largest_m)) return "set xrange [0:*]\n";
  char line[200];
  std::snprintf(line, sizeof line,
                "set xrange [0:%.3f]\nset label 1 'x axis cut at 1.1 x the largest 99th percentile; "
                "largest error %.2f m' at graph 0.98, graph 0.3 right font ',10'\n",
                cut_m, largest_m);
  return line;
}

// The 99th percentile of a CDF's sorted values (the same index rule in every figure).
double P99(const core::EmpiricalCdf& cdf) { return cdf.x[static_cast<size_t>(0.99 * static_cast<double>(cdf.x.size() - 1))]; }

}  // namespace

std::string PlotErrorCdf(const std::vector<MethodTrack>& tracks, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  std::string csv = "method,error_m,cdf\n";
  std::vector<const MethodTrack*> used;
  double x_cut_m = 0.0, x_max_m = 0.0;  // the largest 99th percentile and the largest error of any curve
  for (const auto& t : tracks) {
    const core::EmpiricalCdf cdf = core::MakeEmpiricalCdf(t.error_m);
    if (cdf.x.empty()) continue;
    used.push_back(&t);
    x_cut_m = std::max(x_cut_m, P99(cdf));
    x_max_m = std::max(x_max_m, cdf.x.back());
    // Start each curve at (0, 0) so the step plot begins on the axis.
    csv += t.method + ",0.0000,0.0000\n";
    for (size_t i = 0; i < cdf.x.size(); ++i) {
      csv += t.method + ",";
      Fixed(&csv, cdf.x[i], 4);
      csv += ",";
      Fixed(&csv, cdf.p[i], 6);
      csv += "\n";
    }
  }
  if (used.empty()) core::ThrowInputError("results", "error_m: no finite localization errors to plot a CDF of");
  std::string s = ScriptHeader("error_cdf", o, Title("CDF of localization error", o));
  s += "set xlabel 'Localization error [m]'\nset ylabel 'Cumulative probability'\n";
  s += "set yrange [0:1.02]\nset key bottom right\n";
  s += CdfXRange(x_cut_m, x_max_m);
  s += "methods = " + Quote(MethodWords(used)) + "\n";
  s += "plot for [i=1:words(methods)] datafile skip 1 using (strcol(1) eq word(methods,i) ? $2 : NaN):3 "
       "with steps lw 2 title word(methods,i)\n";
  return RunGnuplot("error_cdf", csv, s, o);
}
std::string PlotErrorCdfComparison(const std::vector<LabeledRun>& runs, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  std::vector<std::string> method_order;  // colour per method, the same in every run
  std::string csv = "series,error_m,cdf\n";
  std::vector<std::string> clauses;
  double x_cut_m = 0.0, x_max_m = 0.0;  // the largest 99th percentile and the largest error of any curve
  for (size_t r = 0; r < runs.size(); ++r) {
    const LabeledRun& run = runs[r];
    if (run.label.find_first_of(",\n\r") != std::string::npos) {
      core::ThrowInputError("labels", "expected a label without comma or newline, got '" + run.label + "'");
    }
    bool any = false;
    for (const MethodTrack& t : run.tracks) {
      const core::EmpiricalCdf cdf = core::MakeEmpiricalCdf(t.error_m);
      if (cdf.x.empty()) continue;
      any = true;
      const auto it = std::find(method_order.begin(), method_order.end(), t.method);
      const size_t colour = static_cast<size_t>(it - method_order.begin()) + 1;
      if (it == method_order.end()) method_order.push_back(t.method);
      const std::string series = run.label + ": " + t.method;
      x_cut_m = std::max(x_cut_m, P99(cdf));
      x_max_m = std::max(x_max_m, cdf.x.back());
      csv += series + ",0.0000,0.0000\n";
      for (size_t i = 0; i < cdf.x.size(); ++i) {
        csv += series + ",";
        Fixed(&csv, cdf.x[i], 4);
        csv += ",";
        Fixed(&csv, cdf.p[i], 6);
        csv += "\n";
      }
      clauses.push_back("datafile skip 1 using (strcol(1) eq " + Quote(series) + " ? $2 : NaN):3 with steps lw 2 lt " +
                        std::to_string(colour) + " dt " + std::to_string(r % 5 + 1) + " title " + Quote(series));
    }
    if (!any) core::ThrowInputError("results of " + run.label, "error_m: no finite localization errors to plot a CDF of");
  }
  if (clauses.empty()) core::ThrowInputError("results", "expected at least one run to compare");
  std::string s = ScriptHeader("error_cdf_compare", o, Title("CDF of localization error, runs compared", o));
  s += "set xlabel 'Localization error [m]'\nset ylabel 'Cumulative probability'\n";
  s += "set yrange [0:1.02]\nset key bottom right\n";
  s += CdfXRange(x_cut_m, x_max_m);
  std::string plot = "plot ";
  for (size_t i = 0; i < clauses.size(); ++i) plot += (i ? ", \\\n     " : "") + clauses[i];
  s += plot + "\n";
  return RunGnuplot("error_cdf_compare", csv, s, o);
}

// gnuplot objects for the scene's floor plan: each wall and obstacle as a filled footprint in its
// material colour, behind the data.
std::string FloorPlanObjects(const std::vector<core::ShapeSnapshot>& shapes) {
  std::string s;
  int id = 1;
  for (const core::ShapeSnapshot& shape : shapes) {
    char colour[16];
    std::snprintf(colour, sizeof(colour), "#%02x%02x%02x", static_cast<int>(255 * shape.rgba[0]),
                  static_cast<int>(255 * shape.rgba[1]), static_cast<int>(255 * shape.rgba[2]));
    const Eigen::Vector3d c = shape.X_PS.translation();
    char line[512];
    if (shape.kind == core::ShapeSnapshot::Kind::kBox) {
      const Eigen::Vector3d ex = shape.X_PS.linear().col(0) * (0.5 * shape.size_m.x());
      const Eigen::Vector3d ey = shape.X_PS.linear().col(1) * (0.5 * shape.size_m.y());
      const Eigen::Vector3d p[4] = {c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey};
      std::snprintf(line, sizeof(line),
                    "set object %d polygon from %.3f,%.3f to %.3f,%.3f to %.3f,%.3f to %.3f,%.3f to %.3f,%.3f "
                    "fc rgb '%s' fs solid 0.45 noborder behind\n",
                    id++, p[0].x(), p[0].y(), p[1].x(), p[1].y(), p[2].x(), p[2].y(), p[3].x(), p[3].y(), p[0].x(),
                    p[0].y(), colour);
    } else {
      std::snprintf(line, sizeof(line), "set object %d circle at %.3f,%.3f size %.3f fc rgb '%s' fs solid 0.45 noborder behind\n",
                    id++, c.x(), c.y(), shape.size_m.x(), colour);
    }
    s += line;
  }
  return s;
}


namespace {

// The floor area the trajectory plot frames, metres in W: the walls' and obstacles' footprints, the
// anchors and the ground truth, grown by a small margin. Empty when there is none of them.
Eigen::AlignedBox2d TrajectoryFrame(const std::vector<core::ShapeSnapshot>& footprints_W,
                                    const std::vector<Eigen::Vector3d>& truth_p_W,
                                    const std::vector<core::Anchor>& anchors) {
  Eigen::AlignedBox2d box;
  for (const core::ShapeSnapshot& shape : footprints_W) {
    const Eigen::Vector3d c = shape.X_PS.translation();
    if (shape.kind == core::ShapeSnapshot::Kind::kBox) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d corner((k & 1) ? 0.5 * shape.size_m.x() : -0.5 * shape.size_m.x(),
                                     (k & 2) ? 0.5 * shape.size_m.y() : -0.5 * shape.size_m.y(), 0.0);
        box.extend((shape.X_PS * corner).head<2>());
      }
    } else {
      const Eigen::Vector2d r = Eigen::Vector2d::Constant(shape.size_m.x());
      box.extend(c.head<2>() - r);
      box.extend(c.head<2>() + r);
    }
  }
  for (const auto& a : anchors) box.extend(a.p_WA.head<2>());
  for (const auto& p : truth_p_W) {
    if (p.head<2>().allFinite()) box.extend(p.head<2>());
  }
  if (box.isEmpty()) return box;
  // 4 % of the larger side plus 0.5 m: room for the anchor markers and labels, no room for outliers.
  const double margin = 0.04 * box.sizes().maxCoeff() + 0.5;
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

void AppendTrajectoryRow(std::string* csv, const std::string& series, double t_s, const Eigen::Vector2d& xy) {
  *csv += series + ",";
  Fixed(csv, t_s, 3);
  *csv += ",";
  Fixed(csv, xy.x(), 3);
  *csv += ",";
  Fixed(csv, xy.y(), 3);
  *csv += ",\n";
}

std::string Words(const std::vector<long>& counts) {
  std::string w;
  for (long c : counts) w += (w.empty() ? "" : " ") + std::to_string(c);
  return w;
}

}  // namespace

std::string PlotTrajectory(const std::vector<MethodTrack>& tracks, const std::vector<double>& truth_t_s,
                           const std::vector<Eigen::Vector3d>& truth_p_W, const std::vector<core::Anchor>& anchors,
                           const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  const Eigen::AlignedBox2d frame = TrajectoryFrame(o.footprints_W, truth_p_W, anchors);
  // Each run of the truth and of each method is a block of rows; a blank line ends it, so gnuplot draws
  // no line across a pause in the data or across failed epochs.
  std::string csv = "series,t_s,x_m,y_m,label\n";
  const size_t n_truth = std::min(truth_p_W.size(), truth_t_s.size());
  if (n_truth > 0) {
    const std::vector<double> t(truth_t_s.begin(), truth_t_s.begin() + static_cast<long>(n_truth));
    std::vector<bool> valid(n_truth);
    for (size_t i = 0; i < n_truth; ++i) valid[i] = truth_p_W[i].head<2>().allFinite();
    for (const IndexRun& run : ContinuousRuns(t, valid, MaxJoinStepS(t))) {
      for (size_t i = run.begin; i < run.end; ++i) AppendTrajectoryRow(&csv, "truth", t[i], truth_p_W[i].head<2>());
      csv += "\n";
    }
  }
  std::vector<const MethodTrack*> used;
  std::vector<long> outside;
  long n_fixes = 0;
  for (const auto& t : tracks) {
    // A fix outside the frame is a marker on its border, not a line's end: lines from the path out to
    // outliers and back would hide the path.
    std::vector<bool> inside(t.t_s.size());
    std::string clipped;
    long n_outside = 0;
    for (size_t i = 0; i < t.t_s.size(); ++i) {
      const Eigen::Vector2d xy = t.p_W[i].head<2>();
      if (!xy.allFinite()) continue;
      ++n_fixes;
      inside[i] = frame.isEmpty() || frame.contains(xy);
      if (inside[i]) continue;
      ++n_outside;
      // Drawn where it left the frame: on the border, at the nearest point.
      AppendTrajectoryRow(&clipped, "outside:" + t.method, t.t_s[i], xy.cwiseMax(frame.min()).cwiseMin(frame.max()));
    }
    const std::vector<IndexRun> runs = SplitAtJumps(ContinuousRuns(t.t_s, inside, MaxJoinStepS(t.t_s)), t.t_s, t.p_W);
    if (runs.empty() && n_outside == 0) continue;
    used.push_back(&t);
    for (const IndexRun& run : runs) {
      for (size_t i = run.begin; i < run.end; ++i) AppendTrajectoryRow(&csv, t.method, t.t_s[i], t.p_W[i].head<2>());
      csv += "\n";
    }
    csv += clipped;
    outside.push_back(n_outside);
  }
  if (used.empty() && n_truth == 0) core::ThrowInputError("results", "x, y: no positions to plot");
  for (const auto& a : anchors) {
    csv += "anchor,,";
    Fixed(&csv, a.p_WA.x(), 3);
    csv += ",";
    Fixed(&csv, a.p_WA.y(), 3);
    csv += ",A" + std::to_string(a.id) + "\n";
  }
  std::string s = ScriptHeader("trajectory", o, Title("Trajectory, top view", o));
  // The key sits right of the axes, so it covers neither an anchor nor the path.
  s += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nset key outside right top vertical\n";
  if (!frame.isEmpty()) {
    char range[160];
    std::snprintf(range, sizeof range, "set xrange [%.3f:%.3f]\nset yrange [%.3f:%.3f]\n", frame.min().x(),
                  frame.max().x(), frame.min().y(), frame.max().y());
    s += range;
  }
  long n_outside_total = 0;
  for (long c : outside) n_outside_total += c;
  if (n_outside_total > 0) {
    s += "set label 1 " +
         Quote(std::to_string(n_outside_total) + " of " + std::to_string(n_fixes) +
               " fixes lie outside this frame: drawn as triangles on its border") +
         " at screen 0.01,0.025 left font ',10'\n";
  }
  s += FloorPlanObjects(o.footprints_W);
  s += "methods = " + Quote(MethodWords(used)) + "\n";
  s += "outside = " + Quote(Words(outside)) + "\n";
  // Drawing order is stacking order: the estimates, their clipped outliers, then the truth on top of
  // them all (an oracle that matches it must not hide it), then the anchors.
  std::vector<std::string> clauses;
  if (!used.empty()) {
    clauses.push_back("for [i=1:words(methods)] datafile skip 1 using (strcol(1) eq word(methods,i) ? $3 : NaN):4 "
                      "with linespoints lt i lw 1.5 pt 7 ps 0.35 pi 5 title word(methods,i)");
    if (n_outside_total > 0) {
      clauses.push_back("for [i=1:words(methods)] datafile skip 1 using "
                        "(strcol(1) eq 'outside:'.word(methods,i) ? $3 : NaN):4 with points lt i pt 9 ps 1.1 "
                        "title (word(outside,i) eq '0' ? '' : word(methods,i).': '.word(outside,i).' outside')");
    }
  }
  if (n_truth > 0) {
    clauses.push_back("datafile skip 1 using (strcol(1) eq 'truth' ? $3 : NaN):4 with lines lw 2.5 lc rgb 'black' "
                      "title 'ground truth'");
  }
  if (!anchors.empty()) {
    clauses.push_back("datafile skip 1 using (strcol(1) eq 'anchor' ? $3 : NaN):4 with points pt 5 ps 1.6 "
                      "lc rgb '#1a2a80' title 'anchors'");
    clauses.push_back("datafile skip 1 using (strcol(1) eq 'anchor' ? $3 : NaN):4:5 with labels offset 1.4,0.9 notitle");
  }
  std::string plot = "plot ";
  for (size_t i = 0; i < clauses.size(); ++i) plot += (i ? ", \\\n     " : "") + clauses[i];
  s += plot + "\n";
  return RunGnuplot("trajectory", csv, s, o);
}

std::string PlotErrorOverTime(const std::vector<MethodTrack>& tracks, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  // A blank line ends each run of errors, so no ramp is drawn across failed epochs or a pause; the failed
  // epochs themselves follow as "failed:<method>" rows, drawn as ticks along the time axis.
  std::string csv = "method,t_s,error_m\n";
  std::vector<const MethodTrack*> used;
  std::vector<long> failed;
  for (const auto& t : tracks) {
    std::vector<bool> valid(t.t_s.size());
    for (size_t i = 0; i < t.t_s.size(); ++i) valid[i] = std::isfinite(t.error_m[i]);
    const std::vector<IndexRun> runs = ContinuousRuns(t.t_s, valid, MaxJoinStepS(t.t_s));
    if (runs.empty()) continue;
    used.push_back(&t);
    for (const IndexRun& run : runs) {
      for (size_t i = run.begin; i < run.end; ++i) {
        csv += t.method + ",";
        Fixed(&csv, t.t_s[i], 3);
        csv += ",";
        Fixed(&csv, t.error_m[i], 4);
        csv += "\n";
      }
      csv += "\n";
    }
    long n_failed = 0;
    for (size_t i = 0; i < t.t_s.size(); ++i) {
      if (t.p_W[i].head<2>().allFinite()) continue;
      ++n_failed;
      csv += "failed:" + t.method + ",";
      Fixed(&csv, t.t_s[i], 3);
      csv += ",\n";
    }
    failed.push_back(n_failed);
  }
  if (used.empty()) core::ThrowInputError("results", "error_m: no finite localization errors to plot");
  long n_failed_total = 0;
  for (long c : failed) n_failed_total += c;
  std::string s = ScriptHeader("error_over_time", o, Title("Localization error over time", o));
  // The time axis is the run's (gnuplot's own rounding adds up to a fifth of empty axis after the last
  // epoch); the key goes under the axes, where it hides no error.
  double t_lo = INFINITY, t_hi = -INFINITY;
  for (const MethodTrack* t : used) {
    for (double v : t->t_s) {
      t_lo = std::min(t_lo, v);
      t_hi = std::max(t_hi, v);
    }
  }
  s += "set xlabel 'Time [s]'\nset ylabel 'Localization error [m]'\nset key below horizontal\n";
  // gnuplot places a key below the axes over the x label unless the bottom margin leaves room for both.
  s += n_failed_total > 0 ? "set bmargin 8\n" : "set bmargin 6\n";
  if (t_hi > t_lo) {
    char range[96];
    std::snprintf(range, sizeof range, "set xrange [%.3f:%.3f]\n", t_lo, t_hi);
    s += range;
  }
  if (n_failed_total == 0) s += "set yrange [0:*]\n";
  s += "methods = " + Quote(MethodWords(used)) + "\n";
  s += "failed = " + Quote(Words(failed)) + "\n";
  // One key entry per method, its failed-epoch count in it: the key stays two rows under the axes.
  std::string plot = "plot for [i=1:words(methods)] datafile skip 1 using (strcol(1) eq word(methods,i) ? $2 : NaN):3 "
                     "with lines lw 1.5 lt i title word(methods,i).(word(failed,i) eq '0' ? '' : "
                     "' ('.word(failed,i).' failed)')";
  if (n_failed_total > 0) {
    // Failed epochs: a tick per epoch in a band under the zero line, one row of ticks per method, so that
    // low errors never hide them. The band is the bottom `band` of the plot: y runs from below 0 up to
    // the largest error, tics start at 0, and the ticks live on a second y axis fixed to 0..1.
    s += "stats datafile skip 1 using 3 nooutput\n"
         "ymax = STATS_max > 0 ? 1.05 * STATS_max : 1.0\n"
         "band = 0.05 * words(methods)\n"
         "set yrange [-ymax * band / (1 - band):ymax]\n"
         "mag = 10.0**floor(log10(ymax)); ratio = ymax / mag\n"
         "set ytics 0, (ratio < 2 ? 0.2 : ratio < 5 ? 0.5 : 1) * mag\n"
         "set y2range [0:1]\nunset y2tics\n"
         "set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead lc rgb '#606060' lw 1\n"
         "set key title 'the ticks under the zero line are the failed epochs, one row per method'\n";
    plot += ", \\\n     for [i=1:words(methods)] datafile skip 1 using "
            "(strcol(1) eq 'failed:'.word(methods,i) ? $2 : NaN):(band * (i - 0.85) / words(methods)):(0):"
            "(0.7 * band / words(methods)) axes x1y2 with vectors nohead lt i lw 1.5 notitle";
  }
  s += plot + "\n";
  return RunGnuplot("error_over_time", csv, s, o);
}

std::vector<std::string> PlotLocalization(const std::vector<MethodTrack>& tracks, const std::vector<double>& truth_t_s,
                                          const std::vector<Eigen::Vector3d>& truth_p_W,
                                          const std::vector<core::Anchor>& anchors, const PlotOptions& options) {
  RequireGnuplot(options);
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("plot options", why);
  return {PlotErrorCdf(tracks, options), PlotTrajectory(tracks, truth_t_s, truth_p_W, anchors, options),
          PlotErrorOverTime(tracks, options)};
}

std::string PlotSpearmanHeatmap(const SpearmanMatrix& m, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  const int k = static_cast<int>(m.names.size());
  if (k < 2) core::ThrowInputError("spearman", "expected at least 2 features, got " + std::to_string(k));
  std::string csv = "col,row,col_name,row_name,rho\n";
  for (int r = 0; r < k; ++r) {
    for (int c = 0; c < k; ++c) {
      csv += std::to_string(c) + "," + std::to_string(r) + "," + m.names[c] + "," + m.names[r] + ",";
      Fixed(&csv, m.rho(r, c), 4);
      csv += "\n";
    }
  }
  std::string s = ScriptHeader("spearman", o,
                               Title("Spearman correlation of features vs ranging error (n = " +
                                         std::to_string(m.n_rows) + ")", o));
  std::string xt, yt;
  for (int i = 0; i < k; ++i) {
    xt += (i ? ", " : "") + Quote(FeatureLabel(m.names[i])) + " " + std::to_string(i);
  }
  s += "set xtics (" + xt + ") rotate by 30 right\nset ytics (" + xt + ")\n";
  s += "set xrange [-0.5:" + std::to_string(k - 0.5) + "]\nset yrange [" + std::to_string(k - 0.5) + ":-0.5]\n";
  s += "set size ratio -1\nunset grid\nunset key\nset tics scale 0\n";
  s += "set xlabel 'Feature'\nset ylabel 'Feature'\n";
  s += "set palette defined (-1 '#3b4cc0', 0 '#f7f7f7', 1 '#b40426')\nset cbrange [-1:1]\n";
  s += "set cblabel \"Spearman's rho (unitless)\"\n";
  s += "plot datafile skip 1 using 1:2:5 with image notitle, \\\n"
       "     datafile skip 1 using 1:2:(sprintf('%.2f', $5)) with labels font ',12' notitle\n";
  return RunGnuplot("spearman", csv, s, o);
}

}  // namespace uwb::renders

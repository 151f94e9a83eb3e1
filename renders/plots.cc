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

std::string PlotErrorCdf(const std::vector<MethodTrack>& tracks, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  std::string csv = "method,error_m,cdf\n";
  std::vector<const MethodTrack*> used;
  for (const auto& t : tracks) {
    const core::EmpiricalCdf cdf = core::MakeEmpiricalCdf(t.error_m);
    if (cdf.x.empty()) continue;
    used.push_back(&t);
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
  s += "set yrange [0:1.02]\nset xrange [0:*]\nset key bottom right\n";
  s += "methods = " + Quote(MethodWords(used)) + "\n";
  s += "plot for [i=1:words(methods)] datafile skip 1 using (strcol(1) eq word(methods,i) ? $2 : NaN):3 "
       "with steps lw 2 title word(methods,i)\n";
  return RunGnuplot("error_cdf", csv, s, o);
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


std::string PlotTrajectory(const std::vector<MethodTrack>& tracks, const std::vector<double>& truth_t_s,
                           const std::vector<Eigen::Vector3d>& truth_p_W, const std::vector<core::Anchor>& anchors,
                           const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  std::string csv = "series,t_s,x_m,y_m,label\n";
  for (size_t i = 0; i < truth_p_W.size() && i < truth_t_s.size(); ++i) {
    csv += "truth,";
    Fixed(&csv, truth_t_s[i], 3);
    csv += ",";
    Fixed(&csv, truth_p_W[i].x(), 3);
    csv += ",";
    Fixed(&csv, truth_p_W[i].y(), 3);
    csv += ",\n";
  }
  std::vector<const MethodTrack*> used;
  for (const auto& t : tracks) {
    bool any = false;
    for (size_t i = 0; i < t.p_W.size(); ++i) {
      if (!t.p_W[i].head<2>().allFinite()) continue;
      any = true;
      csv += t.method + ",";
      Fixed(&csv, t.t_s[i], 3);
      csv += ",";
      Fixed(&csv, t.p_W[i].x(), 3);
      csv += ",";
      Fixed(&csv, t.p_W[i].y(), 3);
      csv += ",\n";
    }
    if (any) used.push_back(&t);
  }
  if (used.empty() && truth_p_W.empty()) core::ThrowInputError("results", "x, y: no positions to plot");
  for (const auto& a : anchors) {
    csv += "anchor,,";
    Fixed(&csv, a.p_WA.x(), 3);
    csv += ",";
    Fixed(&csv, a.p_WA.y(), 3);
    csv += ",A" + std::to_string(a.id) + "\n";
  }
  std::string s = ScriptHeader("trajectory", o, Title("Trajectory, top view", o));
  s += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nset key inside top right\n";
  s += FloorPlanObjects(o.footprints_W);
  s += "methods = " + Quote(MethodWords(used)) + "\n";
  std::string plot = "plot ";
  if (!truth_p_W.empty()) {
    plot += "datafile skip 1 using (strcol(1) eq 'truth' ? $3 : NaN):4 with lines lw 3 lc rgb 'black' "
            "title 'ground truth', \\\n     ";
  }
  if (!used.empty()) {
    plot += "for [i=1:words(methods)] datafile skip 1 using (strcol(1) eq word(methods,i) ? $3 : NaN):4 "
            "with linespoints lt i lw 1.5 pt 7 ps 0.35 pi 5 title word(methods,i), \\\n     ";
  }
  if (!anchors.empty()) {
    plot += "datafile skip 1 using (strcol(1) eq 'anchor' ? $3 : NaN):4 with points pt 9 ps 2.2 "
            "lc rgb '#1a2a80' title 'anchors', \\\n     "
            "datafile skip 1 using (strcol(1) eq 'anchor' ? $3 : NaN):4:5 with labels offset 1.6,0.9 notitle";
  } else {
    plot.erase(plot.size() - 9);  // drop the trailing ", \\\n     "
  }
  s += plot + "\n";
  return RunGnuplot("trajectory", csv, s, o);
}

std::string PlotErrorOverTime(const std::vector<MethodTrack>& tracks, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  std::string csv = "method,t_s,error_m\n";
  std::vector<const MethodTrack*> used;
  for (const auto& t : tracks) {
    bool any = false;
    for (size_t i = 0; i < t.error_m.size(); ++i) {
      if (!std::isfinite(t.error_m[i])) continue;
      any = true;
      csv += t.method + ",";
      Fixed(&csv, t.t_s[i], 3);
      csv += ",";
      Fixed(&csv, t.error_m[i], 4);
      csv += "\n";
    }
    if (any) used.push_back(&t);
  }
  if (used.empty()) core::ThrowInputError("results", "error_m: no finite localization errors to plot");
  std::string s = ScriptHeader("error_over_time", o, Title("Localization error over time", o));
  s += "set xlabel 'Time [s]'\nset ylabel 'Localization error [m]'\nset yrange [0:*]\nset key top right\n";
  s += "methods = " + Quote(MethodWords(used)) + "\n";
  s += "plot for [i=1:words(methods)] datafile skip 1 using (strcol(1) eq word(methods,i) ? $2 : NaN):3 "
       "with lines lw 1.5 title word(methods,i)\n";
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

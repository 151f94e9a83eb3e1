#include "renders/sweep_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/csv.h"
#include "core/error.h"
#include "renders/internal/gnuplot.h"

namespace uwb::renders {
namespace {

using internal::GnuplotQuote;

// A parameter value as a tic label: short (%.6g), the way a user typed it.
std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// A gnuplot double-quoted string, in which "\n" is a line break (titles of two lines).
std::string DoubleQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

void AppendValue(std::string* out, double v, int decimals) {
  if (std::isfinite(v)) {
    core::AppendFixed(out, v, decimals);
  } else {
    *out += "NaN";
  }
}

}  // namespace

std::string PlotSweep(const SweepPlot& plot, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  std::string csv = "method,x,mean_m,mean_lo_m,mean_hi_m,p95_m,p95_lo_m,p95_hi_m,availability_pct\n";
  std::string methods;
  double x_min = HUGE_VAL, x_max = -HUGE_VAL;
  int used = 0;
  bool any_mean = false, any_p95 = false;
  for (const SweepCurve& c : plot.curves) {
    const size_t n = c.x.size();
    if (c.mean_m.size() != n || c.mean_lo_m.size() != n || c.mean_hi_m.size() != n || c.p95_m.size() != n ||
        c.p95_lo_m.size() != n || c.p95_hi_m.size() != n || c.availability.size() != n) {
      core::ThrowInputError("sweep " + c.method, "expected one value per parameter point in every series");
    }
    bool any = false;
    for (size_t i = 0; i < n; ++i) any = any || std::isfinite(c.mean_m[i]) || std::isfinite(c.availability[i]);
    if (!any) continue;
    for (size_t i = 0; i < n; ++i) {
      any_mean = any_mean || std::isfinite(c.mean_m[i]);
      any_p95 = any_p95 || std::isfinite(c.p95_m[i]);
    }
    ++used;
    methods += (methods.empty() ? "" : " ") + c.method;
    for (size_t i = 0; i < n; ++i) {
      x_min = std::min(x_min, c.x[i]);
      x_max = std::max(x_max, c.x[i]);
      csv += c.method + "," + Short(c.x[i]);
      for (double v : {c.mean_m[i], c.mean_lo_m[i], c.mean_hi_m[i], c.p95_m[i], c.p95_lo_m[i], c.p95_hi_m[i]}) {
        csv += ",";
        AppendValue(&csv, v, 4);
      }
      csv += ",";
      AppendValue(&csv, 100.0 * c.availability[i], 2);
      csv += "\n";
    }
  }
  if (used == 0) core::ThrowInputError("sweep", "no method has a finite error or availability to plot");
  // Each method a little to the side of the point, so the seeds' bars of different methods do not hide
  // each other; one point alone gets a unit-wide axis around it.
  const double span = x_max > x_min ? x_max - x_min : 1.0;
  const double lo = x_max > x_min ? x_min - 0.04 * span : x_min - 0.5;
  const double hi = x_max > x_min ? x_max + 0.04 * span : x_max + 0.5;
  const double dx = 0.008 * span;

  std::string s = internal::GnuplotScriptHeader(plot.stem, o, plot.title);
  s += "unset title\n";
  s += "methods = " + GnuplotQuote(methods) + "\n";
  s += "n = words(methods)\n";
  s += "dx = " + Short(dx) + "\n";
  s += "set datafile missing 'NaN'\n";
  s += "set xrange [" + Short(lo) + ":" + Short(hi) + "]\n";
  // Tics at the swept values when there are few of them (people 0, 1, 2, 3 rather than 0, 0.5, ...).
  std::vector<double> xs;
  for (const SweepCurve& c : plot.curves) xs.insert(xs.end(), c.x.begin(), c.x.end());
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  if (xs.size() <= 12) {
    std::string tics;
    for (double x : xs) tics += (tics.empty() ? "" : ", ") + GnuplotQuote(Short(x)) + " " + Short(x);
    s += "set xtics (" + tics + ")\n";
  }
  s += "set xlabel " + GnuplotQuote(plot.x_label) + "\n";
  // The key on top, two methods a row, over headroom kept free of data.
  s += "set key top center horizontal maxcols 2 font ',10'\n";
  s += "set offsets 0, 0, graph 0.3, 0\n";
  s += "set multiplot layout 1,3 title " + DoubleQuoted(plot.title + (plot.note.empty() ? "" : "\n" + plot.note)) +
       " font ',13' margins 0.06,0.98,0.14,0.84 spacing 0.07,0.1\n";
  const std::string xshift = "($2 + (i - (n + 1) / 2.0) * dx)";
  // A panel with no value at all (no run solved an epoch) gets a fixed range and says so: gnuplot cannot
  // autoscale nothing.
  auto y_range = [](bool any) {
    return any ? std::string("set yrange [0:*]\nunset label 1\nset key on\n")
               : std::string("set yrange [0:1]\nset label 1 'no solved epochs' at graph 0.5, 0.5 center\nset key off\n");
  };
  s += "set title 'Mean localization error' font ',12'\nset ylabel 'Error [m]'\n" + y_range(any_mean);
  s += "plot for [i=1:n] datafile skip 1 using (strcol(1) eq word(methods,i) ? " + xshift +
       " : NaN):3:4:5 with yerrorlines lt i lw 2 pt 7 ps 0.8 title word(methods,i)\n";
  s += "set title 'p95 localization error' font ',12'\nset ylabel 'Error [m]'\n" + y_range(any_p95);
  s += "plot for [i=1:n] datafile skip 1 using (strcol(1) eq word(methods,i) ? " + xshift +
       " : NaN):6:7:8 with yerrorlines lt i lw 2 pt 7 ps 0.8 title word(methods,i)\n";
  s += "set title 'Availability (epochs solved)' font ',12'\nset ylabel 'Availability [%]'\n";
  s += "unset label 1\nset key on\nset offsets 0, 0, 0, 0\nset yrange [0:130]\nset ytics 0, 20, 100\n";
  s += "plot for [i=1:n] datafile skip 1 using (strcol(1) eq word(methods,i) ? " + xshift +
       " : NaN):9 with linespoints lt i lw 2 pt 7 ps 0.8 title word(methods,i)\n";
  s += "unset multiplot\n";
  return internal::RunGnuplot(plot.stem, csv, s, o);
}

std::string PlotSweepHeatmap(const SweepHeatmap& h, const PlotOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) core::ThrowInputError("plot options", why);
  const int nx = static_cast<int>(h.x.size()), ny = static_cast<int>(h.y.size());
  if (nx < 1 || ny < 1 || h.value.rows() != ny || h.value.cols() != nx) {
    core::ThrowInputError("sweep heatmap", "expected a " + std::to_string(ny) + " x " + std::to_string(nx) +
                                               " value grid, got " + std::to_string(h.value.rows()) + " x " +
                                               std::to_string(h.value.cols()));
  }
  std::string csv = "col,row,x,y,value\n";
  for (int r = 0; r < ny; ++r) {
    for (int c = 0; c < nx; ++c) {
      csv += std::to_string(c) + "," + std::to_string(r) + "," + Short(h.x[c]) + "," + Short(h.y[r]) + ",";
      AppendValue(&csv, h.value(r, c), 4);
      csv += "\n";
    }
  }
  // Tics at the parameter values, thinned to about 12 per axis so they stay readable.
  auto tics = [](const std::vector<double>& v) {
    const size_t every = std::max<size_t>(1, (v.size() + 11) / 12);
    std::string t;
    for (size_t i = 0; i < v.size(); i += every) {
      t += (t.empty() ? "" : ", ") + GnuplotQuote(Short(v[i])) + " " + std::to_string(i);
    }
    return t;
  };
  std::string s = internal::GnuplotScriptHeader(h.stem, o, h.title);
  s += "set datafile missing 'NaN'\n";
  s += "set xtics (" + tics(h.x) + ")\nset ytics (" + tics(h.y) + ")\n";
  s += "set xrange [-0.5:" + std::to_string(nx - 0.5) + "]\nset yrange [-0.5:" + std::to_string(ny - 0.5) + "]\n";
  s += "unset grid\nunset key\nset tics scale 0\n";
  s += "set xlabel " + GnuplotQuote(h.x_label) + "\nset ylabel " + GnuplotQuote(h.y_label) + "\n";
  s += "set cblabel " + GnuplotQuote(h.value_label) + "\n";
  const bool any = (h.value.array() == h.value.array()).any();  // some cell is not NaN
  s += "set palette defined (0 '#ffffe5', 0.5 '#fec44f', 1 '#e6550d')\n";
  s += any ? "set cbrange [0:*]\n" : "set cbrange [0:1]\nset label 1 'no solved epochs' at graph 0.5, 0.5 center front\n";
  s += "plot datafile skip 1 using 1:2:5 with image notitle";
  if (nx * ny <= 400) {
    s += ", \\\n     datafile skip 1 using 1:2:(strcol(5) eq 'NaN' ? '' : sprintf('%.2f', $5)) with labels "
         "font ',11' notitle";
  }
  s += "\n";
  return internal::RunGnuplot(h.stem, csv, s, o);
}

}  // namespace uwb::renders

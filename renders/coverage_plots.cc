#include "renders/coverage_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "renders/internal/gnuplot.h"

namespace uwb::renders {
namespace {

std::string Number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A box's corners in the floor plane, closed (the first repeated), as a gnuplot polygon's vertices.
std::string BoxPolygon(const core::ShapeSnapshot& shape) {
  const Eigen::Vector3d c = shape.X_PS.translation();
  const Eigen::Vector3d ex = shape.X_PS.linear().col(0) * (0.5 * shape.size_m.x());
  const Eigen::Vector3d ey = shape.X_PS.linear().col(1) * (0.5 * shape.size_m.y());
  const Eigen::Vector3d p[5] = {c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey, c - ex - ey};
  std::string s = "polygon from ";
  for (int k = 0; k < 5; ++k) s += (k ? " to " : "") + Number(p[k].x()) + "," + Number(p[k].y());
  return s;
}

// Walls and obstacles drawn opaque over the cells (a heatmap under a translucent wall reads as a value);
// overhead solids as dotted outlines, so the cells under a ceiling keep their colour.
std::string SolidObjects(const std::vector<core::ShapeSnapshot>& shapes, bool overhead, int* id) {
  const std::string style = overhead ? " front fs empty border lc rgb '#404040' dashtype 3 lw 1.5\n"
                                     : " front fc rgb '#404040' fs solid 1.0 noborder\n";
  std::string s;
  for (const core::ShapeSnapshot& shape : shapes) {
    s += "set object " + std::to_string((*id)++) + " ";
    if (shape.kind == core::ShapeSnapshot::Kind::kBox) {
      s += BoxPolygon(shape);
    } else {
      const Eigen::Vector3d c = shape.X_PS.translation();
      s += "circle at " + Number(c.x()) + "," + Number(c.y()) + " size " + Number(shape.size_m.x());
    }
    s += style;
  }
  return s;
}

std::string ZoneObjects(const std::vector<ZoneOutline>& zones, int* id) {
  std::string s;
  int label = 1;
  for (const ZoneOutline& z : zones) {
    if (z.polygon_W.size() < 3) continue;
    std::string poly = "set object " + std::to_string((*id)++) + " polygon from ";
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (size_t k = 0; k <= z.polygon_W.size(); ++k) {
      const Eigen::Vector2d& p = z.polygon_W[k % z.polygon_W.size()];
      if (k < z.polygon_W.size()) centre += p;
      poly += (k ? " to " : "") + Number(p.x()) + "," + Number(p.y());
    }
    centre /= static_cast<double>(z.polygon_W.size());
    s += poly + " front fs empty border lc rgb '#1f3f8f' dashtype 2 lw 1.5\n";
    // On a white box (readable over any colour), along the zone's longer side (a narrow cross aisle's name
    // runs up it rather than across its neighbours).
    Eigen::Vector2d lo = z.polygon_W[0], hi = z.polygon_W[0];
    for (const Eigen::Vector2d& p : z.polygon_W) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const bool upright = hi.y() - lo.y() > 1.5 * (hi.x() - lo.x());
    s += "set label " + std::to_string(label++) + " " + internal::GnuplotQuote(z.name) + " at " + Number(centre.x()) +
         "," + Number(centre.y()) + " center front tc rgb '#1f3f8f' font ',9' boxed" +
         (upright ? " rotate by 90" : "") + "\n";
  }
  return s;
}

}  // namespace

bool CoverageGrid::IsValid(std::string* why) const {
  if (!(step_m > 0.0) || !std::isfinite(step_m)) {
    *why = "grid: expected a positive cell size";
    return false;
  }
  if (nx < 1 || ny < 1 || static_cast<long>(nx) * ny > 4'000'000) {
    *why = "grid: expected 1..4,000,000 cells, got " + std::to_string(nx) + " x " + std::to_string(ny);
    return false;
  }
  if (!std::isfinite(x0_m) || !std::isfinite(y0_m)) {
    *why = "grid: expected a finite origin";
    return false;
  }
  return true;
}

std::string PlotCoverageMaps(const CoverageGrid& grid, const std::vector<CoveragePanel>& panels,
                             const CoverageMetric& metric, const std::vector<ZoneOutline>& zones,
                             const PlotOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("plot options", why);
  if (!grid.IsValid(&why)) core::ThrowInputError("coverage plot", why);
  if (panels.empty()) core::ThrowInputError("coverage plot", "expected at least one layout");
  if (!(metric.lo < metric.hi) || !std::isfinite(metric.lo) || !std::isfinite(metric.hi)) {
    core::ThrowInputError("coverage plot", metric.stem + ": expected a colour scale lo < hi");
  }
  const size_t cells = static_cast<size_t>(grid.nx) * grid.ny;
  for (const CoveragePanel& p : panels) {
    if (p.values.size() != cells) {
      core::ThrowInputError("coverage plot", p.label + ": expected " + std::to_string(cells) + " values, got " +
                                                 std::to_string(p.values.size()));
    }
  }

  std::string csv = "x_m,y_m";
  for (const CoveragePanel& p : panels) csv += "," + p.label;
  csv += "\n";
  for (int iy = 0; iy < grid.ny; ++iy) {
    for (int ix = 0; ix < grid.nx; ++ix) {
      csv += Number(grid.x0_m + ix * grid.step_m) + "," + Number(grid.y0_m + iy * grid.step_m);
      for (const CoveragePanel& p : panels) csv += "," + Number(p.values[static_cast<size_t>(iy) * grid.nx + ix]);
      csv += "\n";
    }
  }

  // The frame: the grid's cells (they cover the scene's footprint) and a margin.
  const double x_lo = grid.x0_m - grid.step_m, x_hi = grid.x0_m + (grid.nx - 0.0) * grid.step_m;
  const double y_lo = grid.y0_m - grid.step_m, y_hi = grid.y0_m + (grid.ny - 0.0) * grid.step_m;
  const int n = static_cast<int>(panels.size());
  std::string s = internal::GnuplotScriptHeader(metric.stem, options, metric.title);
  s += "unset title\nunset grid\nunset key\n";
  s += "set xrange [" + Number(x_lo) + ":" + Number(x_hi) + "]\nset yrange [" + Number(y_lo) + ":" + Number(y_hi) + "]\n";
  s += "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n";
  s += "set cbrange [" + Number(metric.lo) + ":" + Number(metric.hi) + "]\n";
  s += "set cblabel " + internal::GnuplotQuote(metric.label) + "\n";
  // Red (bad) through yellow to green (good), the same scale on every panel.
  s += metric.higher_is_better ? "set palette defined (0 '#b2182b', 0.5 '#fee08b', 1 '#1a9850')\n"
                               : "set palette defined (0 '#1a9850', 0.5 '#fee08b', 1 '#b2182b')\n";
  s += "set style textbox opaque fc rgb '#ffffff' noborder margins 1,1\n";
  s += "set multiplot layout 1," + std::to_string(n) + " title " + internal::GnuplotQuote(metric.title) + " font ',14'\n";
  for (int i = 0; i < n; ++i) {
    const CoveragePanel& p = panels[i];
    int id = 1;
    s += "unset object\nunset label\n";
    if (i == 0) {
      s += "set label 999 'white: not reached by the robot (not sampled), or no value (no fix); dark grey: walls, racks "
           "and obstacles; dotted: overhead (ceilings, lintels); dashed: zones' at screen 0.01, screen 0.02 left "
           "font ',9' tc rgb '#404040'\n";
    }
    s += SolidObjects(options.footprints_W, false, &id);
    s += SolidObjects(options.overhead_W, true, &id);
    s += ZoneObjects(zones, &id);
    s += "set title " + internal::GnuplotQuote(p.label + " (" + std::to_string(p.anchors.size()) + " anchors)") +
         " font ',12'\n";
    s += "$anchors" + std::to_string(i) + " << EOD\n";
    for (const core::Anchor& a : p.anchors) {
      s += std::to_string(a.id) + "," + Number(a.p_WA.x()) + "," + Number(a.p_WA.y()) + "\n";
    }
    s += "EOD\n";
    const std::string block = "$anchors" + std::to_string(i);
    s += "plot datafile skip 1 using 1:2:" + std::to_string(3 + i) + " with image, \\\n"
         "     " + block + " using 2:3 with points pt 5 ps 1.6 lc rgb '#000000', \\\n"
         "     " + block + " using 2:3:(sprintf('A%d', $1)) with labels offset 0,1.1 font ',10' tc rgb '#000000'\n";
  }
  s += "unset multiplot\n";
  return internal::RunGnuplot(metric.stem, csv, s, options);
}

std::string PlotSearchProgress(const std::vector<std::pair<double, double>>& points, const std::string& title,
                               const std::string& y_label, const PlotOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("plot options", why);
  if (points.empty()) core::ThrowInputError("search progress", "expected at least one point");
  std::string csv = "layouts_scored,objective\n";
  for (const auto& [x, y] : points) csv += Number(x) + "," + Number(y) + "\n";
  std::string s = internal::GnuplotScriptHeader("search_progress", options, title);
  s += "unset key\nset xlabel 'layouts scored'\nset ylabel " + internal::GnuplotQuote(y_label) + "\n";
  s += "set xrange [0:*]\n";
  // A miss penalty makes the first values tens of times the last: a log axis keeps the later gains visible.
  bool positive = true;
  for (const auto& p : points) positive = positive && p.second > 0.0;
  if (positive) s += "set logscale y\n";
  s += "plot datafile skip 1 using 1:2 with steps lw 2 lc rgb '#1f3f8f', datafile skip 1 using 1:2 with points pt 7 "
       "ps 1.2 lc rgb '#1f3f8f'\n";
  return internal::RunGnuplot("search_progress", csv, s, options);
}

}  // namespace uwb::renders

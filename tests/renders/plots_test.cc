#include "renders/plots.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/find_executable.h"
#include "renders/sweep_plots.h"
#include "tests/testing/testing.h"

namespace uwb::renders {
namespace {

bool IsPng(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || st.st_size < 1000) return false;
  return uwb::testing::ReadFile(path).substr(1, 3) == "PNG";
}

std::vector<MethodTrack> TwoMethods() {
  MethodTrack a, b;
  a.method = "nwls";
  b.method = "wls_paper";
  for (int i = 0; i < 50; ++i) {
    const double t = 0.1 * i;
    a.t_s.push_back(t);
    b.t_s.push_back(t);
    a.p_W.push_back({1.0 + 0.1 * i, 2.0 + 0.3 * std::sin(t), 0.7});
    b.p_W.push_back({1.0 + 0.1 * i, 2.0 + 0.1 * std::sin(t), 0.7});
    a.error_m.push_back(0.3 + 0.2 * std::fabs(std::sin(t)));
    b.error_m.push_back(0.1 + 0.05 * std::fabs(std::sin(t)));
  }
  b.error_m[3] = core::kNaN;  // a failed epoch: left out of the CDF
  return {a, b};
}

PlotOptions Options(const std::string& dir) {
  PlotOptions o;
  o.out_dir = dir;
  o.scene_name = "office";
  o.layout_name = "default";
  o.width_px = 640;
  o.height_px = 480;
  return o;
}

// gnuplot is a dependency (scripts/setup.sh installs gnuplot-nox): its absence fails the plot tests.
bool HaveGnuplot() {
  std::string path;
  return core::FindExecutable("gnuplot", &path);
}
constexpr char kNoGnuplot[] = "gnuplot not on PATH: install it with scripts/setup.sh (Debian package gnuplot-nox)";

TEST(Plots, WritesEachFigureBesideItsDataAndScript) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  const PlotOptions o = Options(dir);
  const auto tracks = TwoMethods();
  EXPECT_EQ(PlotErrorCdf(tracks, o), dir + "/error_cdf.png");
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 50; ++i) {
    t.push_back(0.1 * i);
    p.push_back({1.0 + 0.1 * i, 2.0, 0.7});
  }
  PlotTrajectory(tracks, t, p, {{0, {0.5, 0.5, 2.4}}, {1, {6.0, 0.5, 2.4}}}, o);
  PlotErrorOverTime(tracks, o);
  for (const char* stem : {"error_cdf", "trajectory", "error_over_time"}) {
    const std::string base = dir + "/" + stem;
    EXPECT_TRUE(IsPng(base + ".png")) << stem;
    const std::string gp = uwb::testing::ReadFile(base + ".gp");
    EXPECT_NE(gp.find("scene office, anchors default"), std::string::npos) << stem;
    EXPECT_NE(gp.find("set xlabel"), std::string::npos) << stem;
    EXPECT_NE(gp.find("[m]"), std::string::npos) << stem;
  }
  const std::string cdf = uwb::testing::ReadFile(dir + "/error_cdf.csv");
  EXPECT_EQ(cdf.rfind("method,error_m,cdf\n", 0), 0u);
  // 50 nwls errors + origin, 49 finite wls_paper errors + origin.
  // Each curve starts at the origin and the previous one ends at probability 1.
  EXPECT_NE(cdf.find("nwls,0.0000,0.0000\n"), std::string::npos);
  EXPECT_NE(cdf.find(",1.000000\nwls_paper,0.0000,0.0000\n"), std::string::npos);
  EXPECT_EQ(cdf.substr(cdf.size() - 10), ",1.000000\n");
  size_t wls_rows = 0;
  for (size_t pos = cdf.find("wls_paper,"); pos != std::string::npos; pos = cdf.find("wls_paper,", pos + 1)) ++wls_rows;
  EXPECT_EQ(wls_rows, 50u);
  const std::string traj = uwb::testing::ReadFile(dir + "/trajectory.csv");
  EXPECT_NE(traj.find("anchor,,6.000,0.500,A1"), std::string::npos);
  EXPECT_NE(traj.find("truth,0.000,1.000,2.000,"), std::string::npos);
}

// A SIGKILLed plot leaves its gnuplot temporaries under AtomicFile's names, which the next run into the
// folder removes when their process is gone on this host; another host's are kept.
TEST(Plots, ANextRunSweepsTheTemporariesOfAKilledOne) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  const std::string host = core::TemporaryHostName();
  const std::string stale_png = dir + "/.error_cdf.png.tmp." + host + ".2147483646.0.png";
  const std::string stale_log = dir + "/.error_cdf.gnuplot.tmp." + host + ".2147483646.1.log";
  const std::string other_host = dir + "/.error_cdf.png.tmp.another-host.2147483646.0.png";
  for (const std::string& path : {stale_png, stale_log, other_host}) uwb::testing::WriteFile(path, "half");
  EXPECT_EQ(PlotErrorCdf(TwoMethods(), Options(dir)), dir + "/error_cdf.png");
  EXPECT_FALSE(uwb::testing::FileExists(stale_png));
  EXPECT_FALSE(uwb::testing::FileExists(stale_log));
  EXPECT_TRUE(uwb::testing::FileExists(other_host));
  for (const std::string& name : uwb::testing::ListDir(dir)) {
    EXPECT_TRUE(name[0] != '.' || name == ".error_cdf.png.tmp.another-host.2147483646.0.png") << "left " << name;
  }
  // What gnuplot is asked to write is such a temporary: a stand-in gnuplot records its arguments.
  const std::string fake = dir + "/fake-gnuplot";
  uwb::testing::WriteFile(fake, "#!/bin/sh\necho \"$2\" > \"" + dir + "/args\"\nexit 1\n");
  ::chmod(fake.c_str(), 0755);
  PlotOptions o = Options(dir);
  o.gnuplot = fake;
  EXPECT_THROW(PlotErrorCdf(TwoMethods(), o), core::InputError);
  const std::string args = uwb::testing::ReadFile(dir + "/args");
  const std::string prefix = "outfile='" + dir + "/.error_cdf.png.tmp." + host + "." + std::to_string(::getpid()) + ".";
  EXPECT_NE(args.find(prefix), std::string::npos) << args;
}

TEST(Plots, TrajectoryDrawsTheFloorPlan) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  PlotOptions o = Options(dir);
  core::ShapeSnapshot wall;  // 4 m x 0.2 m box centred at (2, 0), axis-aligned
  wall.X_PS.translation() << 2.0, 0.0, 1.5;
  wall.size_m << 4.0, 0.2, 3.0;
  wall.rgba << 1.0f, 0.0f, 0.0f, 0.5f;
  core::ShapeSnapshot pillar;
  pillar.kind = core::ShapeSnapshot::Kind::kCylinder;
  pillar.X_PS.translation() << 5.0, 5.0, 1.5;
  pillar.size_m << 0.3, 0.3, 3.0;
  o.footprints_W = {wall, pillar};
  PlotTrajectory(TwoMethods(), {0.0, 1.0}, {{1, 1, 0.8}, {2, 1, 0.8}}, {}, o);
  const std::string gp = uwb::testing::ReadFile(dir + "/trajectory.gp");
  EXPECT_NE(gp.find("set object 1 polygon from 0.000,-0.100 to 4.000,-0.100 to 4.000,0.100 to 0.000,0.100"),
            std::string::npos) << gp;
  EXPECT_NE(gp.find("fc rgb '#ff0000'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set object 2 circle at 5.000,5.000 size 0.300"), std::string::npos) << gp;
  EXPECT_TRUE(IsPng(dir + "/trajectory.png"));
}

// 10 Hz for 2 s; a failed epoch at 0.5 s, a 5 s pause after 1 s, and two fixes far outside the room.
MethodTrack GappyTrack() {
  MethodTrack t;
  t.method = "nwls";
  for (int i = 0; i < 20; ++i) {
    const double time = i < 10 ? 0.1 * i : 5.0 + 0.1 * i;
    t.t_s.push_back(time);
    t.p_W.push_back({1.0 + 0.1 * i, 1.0, 0.7});
    t.error_m.push_back(0.2);
  }
  t.p_W[5] = Eigen::Vector3d::Constant(core::kNaN);
  t.error_m[5] = core::kNaN;
  t.p_W[12] = {40.0, 1.0, 0.7};
  t.p_W[13] = {1.0, -20.0, 0.7};
  return t;
}

TEST(Plots, TrajectoryBreaksAtGapsFramesTheRoomAndCountsOutliers) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  PlotOptions o = Options(dir);
  core::ShapeSnapshot wall;  // the room's footprint: 0..6 x 0..4 m
  wall.X_PS.translation() << 3.0, 2.0, 1.5;
  wall.size_m << 6.0, 4.0, 3.0;
  o.footprints_W = {wall};
  PlotTrajectory({GappyTrack()}, {0.0, 0.1}, {{1, 1, 0.7}, {1.1, 1, 0.7}}, {{0, {0.0, 0.0, 2.4}}}, o);
  const std::string csv = uwb::testing::ReadFile(dir + "/trajectory.csv");
  // The failed epoch at 0.5 s ends a run: a blank line between the fixes at 0.4 s and 0.6 s.
  EXPECT_NE(csv.find("nwls,0.400,1.400,1.000,\n\nnwls,0.600,1.600,1.000,\n"), std::string::npos) << csv;
  // The 5 s pause ends one too.
  EXPECT_NE(csv.find("nwls,0.900,1.900,1.000,\n\nnwls,6.000,2.000,1.000,\n"), std::string::npos) << csv;
  // Frame: 0..6 x 0..4 grown by 4 % of 6 m + 0.5 m = 0.74 m. The two outliers are drawn on its border.
  EXPECT_NE(csv.find("outside:nwls,6.200,6.740,1.000,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("outside:nwls,6.300,1.000,-0.740,\n"), std::string::npos) << csv;
  const std::string gp = uwb::testing::ReadFile(dir + "/trajectory.gp");
  EXPECT_NE(gp.find("set xrange [-0.740:6.740]\nset yrange [-0.740:4.740]\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("'2 of 19 fixes lie outside this frame"), std::string::npos) << gp;
  EXPECT_NE(gp.find("outside = '2'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set key outside"), std::string::npos) << gp;
  // The truth is drawn after (on top of) the estimates.
  EXPECT_LT(gp.find("word(methods,i) ? $3"), gp.find("'truth' ? $3"));
  EXPECT_TRUE(IsPng(dir + "/trajectory.png"));
}

TEST(Plots, SameInputsGiveTheSameBytes) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string a = uwb::testing::MakeTempDir(), b = uwb::testing::MakeTempDir();
  for (const std::string& dir : {a, b}) {
    PlotTrajectory({GappyTrack()}, {0.0, 0.1}, {{1, 1, 0.7}, {1.1, 1, 0.7}}, {{0, {0.0, 0.0, 2.4}}}, Options(dir));
    PlotErrorOverTime({GappyTrack()}, Options(dir));
  }
  for (const char* file : {"trajectory.csv", "trajectory.gp", "trajectory.png", "error_over_time.csv",
                           "error_over_time.gp", "error_over_time.png"}) {
    EXPECT_EQ(uwb::testing::ReadFile(a + "/" + file), uwb::testing::ReadFile(b + "/" + file)) << file;
  }
}

TEST(Plots, TrajectoryWithoutOutliersHasNoOutlierNote) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  MethodTrack t = GappyTrack();
  t.p_W[12] = {2.2, 1.0, 0.7};
  t.p_W[13] = {2.3, 1.0, 0.7};
  PlotTrajectory({t}, {}, {}, {{0, {0.0, 0.0, 2.4}}, {1, {6.0, 4.0, 2.4}}}, Options(dir));
  const std::string gp = uwb::testing::ReadFile(dir + "/trajectory.gp");
  EXPECT_EQ(gp.find("outside this frame"), std::string::npos) << gp;
  EXPECT_EQ(uwb::testing::ReadFile(dir + "/trajectory.csv").find("outside:"), std::string::npos);
}

TEST(Plots, ErrorOverTimeBreaksAtFailedEpochsAndTicksThem) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  PlotErrorOverTime({GappyTrack()}, Options(dir));
  const std::string csv = uwb::testing::ReadFile(dir + "/error_over_time.csv");
  EXPECT_NE(csv.find("nwls,0.400,0.2000\n\nnwls,0.600,0.2000\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("nwls,0.900,0.2000\n\nnwls,6.000,0.2000\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("failed:nwls,0.500,\n"), std::string::npos) << csv;
  const std::string gp = uwb::testing::ReadFile(dir + "/error_over_time.gp");
  EXPECT_NE(gp.find("failed = '1'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("with vectors nohead"), std::string::npos) << gp;
  EXPECT_TRUE(IsPng(dir + "/error_over_time.png"));
}

TEST(Plots, ComparisonOverlaysEveryRunsCdfsColouredByMethodDashedByRun) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  const std::vector<LabeledRun> runs = {{"default", TwoMethods()}, {"sparse 5", TwoMethods()}};
  EXPECT_EQ(PlotErrorCdfComparison(runs, Options(dir)), dir + "/error_cdf_compare.png");
  EXPECT_TRUE(IsPng(dir + "/error_cdf_compare.png"));
  const std::string csv = uwb::testing::ReadFile(dir + "/error_cdf_compare.csv");
  EXPECT_NE(csv.find("\nsparse 5: wls_paper,0.0000,0.0000\n"), std::string::npos) << csv;
  const std::string gp = uwb::testing::ReadFile(dir + "/error_cdf_compare.gp");
  EXPECT_NE(gp.find("lt 2 dt 2 title 'sparse 5: wls_paper'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("lt 1 dt 1 title 'default: nwls'"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("x axis cut"), std::string::npos) << gp;  // no long tail: the whole range
  EXPECT_THROW(PlotErrorCdfComparison({{"a,b", TwoMethods()}}, Options(dir)), core::InputError);
  // One 50 m outlier among 200 errors under 0.5 m: the axis ends at 1.1 x the 99th percentile, and says so.
  MethodTrack tail;
  tail.method = "nwls";
  for (int i = 0; i < 200; ++i) {
    tail.t_s.push_back(0.1 * i);
    tail.p_W.push_back({1, 1, 0});
    tail.error_m.push_back(i == 100 ? 50.0 : 0.1 + 0.002 * i);
  }
  PlotErrorCdfComparison({{"A", {tail}}, {"B", TwoMethods()}}, Options(dir));
  const std::string cut = uwb::testing::ReadFile(dir + "/error_cdf_compare.gp");
  EXPECT_NE(cut.find("set xrange [0:0.5"), std::string::npos) << cut;  // 1.1 x about 0.5 m
  EXPECT_NE(cut.find("largest error 50.00 m"), std::string::npos) << cut;
}

TEST(Plots, ErrorCdfNeedsSomeErrors) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  const std::string dir = uwb::testing::MakeTempDir();
  auto tracks = TwoMethods();
  for (auto& t : tracks) {
    for (double& e : t.error_m) e = core::kNaN;
  }
  EXPECT_THROW(PlotErrorCdf(tracks, Options(dir)), core::InputError);
  PlotOptions bad = Options(dir + "/missing");
  EXPECT_THROW(PlotErrorCdf(TwoMethods(), bad), core::InputError);
  PlotOptions no_gnuplot = Options(dir);
  no_gnuplot.gnuplot = "/nonexistent/gnuplot";
  try {
    PlotErrorCdf(TwoMethods(), no_gnuplot);
    ADD_FAILURE() << "accepted a missing gnuplot";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
}

TEST(SpearmanHeatmap, DrawsTheGivenMatrixWithUnitLabels) {
  // The matrix comes from model::FeatureErrorSpearman (tests/model); renders only draws it.
  SpearmanMatrix m;
  m.names = {"fp_rssi_dbm", "range_error_m"};
  m.rho.resize(2, 2);
  m.rho << 1.0, -0.75, -0.75, 1.0;
  m.n_rows = 30;
  const std::string dir = uwb::testing::MakeTempDir();
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  PlotSpearmanHeatmap(m, Options(dir));
  EXPECT_TRUE(IsPng(dir + "/spearman.png"));
  EXPECT_NE(uwb::testing::ReadFile(dir + "/spearman.csv").find("0,1,fp_rssi_dbm,range_error_m,-0.7500"),
            std::string::npos);
  const std::string gp = uwb::testing::ReadFile(dir + "/spearman.gp");
  EXPECT_NE(gp.find("'FpRssi [dBm]' 0"), std::string::npos) << gp;
  EXPECT_NE(gp.find("'Ranging error [m]' 1"), std::string::npos) << gp;
  EXPECT_NE(gp.find("(n = 30)"), std::string::npos) << gp;
}

TEST(SpearmanHeatmap, RefusesFewerThanTwoColumns) {
  SpearmanMatrix m;
  m.names = {"x"};
  m.rho = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_THROW(PlotSpearmanHeatmap(m, Options(uwb::testing::MakeTempDir())), core::InputError);
}

SweepCurve Curve(const std::string& method, double scale) {
  SweepCurve c;
  c.method = method;
  for (int i = 0; i < 4; ++i) {
    c.x.push_back(0.1 * i);
    c.mean_m.push_back(scale * (0.2 + 0.1 * i));
    c.mean_lo_m.push_back(scale * (0.15 + 0.1 * i));
    c.mean_hi_m.push_back(scale * (0.3 + 0.1 * i));
    c.p95_m.push_back(scale * (0.5 + 0.2 * i));
    c.p95_lo_m.push_back(scale * (0.4 + 0.2 * i));
    c.p95_hi_m.push_back(scale * (0.7 + 0.2 * i));
    c.availability.push_back(1.0 - 0.2 * i);
  }
  c.mean_m[2] = core::kNaN;  // no run of that point solved an epoch
  return c;
}

TEST(SweepPlots, DrawsEachMethodWithItsSpreadBesideDataAndScript) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  PlotOptions o;
  o.out_dir = uwb::testing::MakeTempDir();
  SweepPlot p;
  p.stem = "sweep-packet_loss";
  p.title = "Stress sweep of packet_loss";
  p.x_label = "Packet loss probability";
  p.note = "bars: smallest..largest run";
  p.curves = {Curve("nwls", 1.0), Curve("wls", 0.8)};
  const std::string png = PlotSweep(p, o);
  EXPECT_EQ(png, o.out_dir + "/sweep-packet_loss.png");
  EXPECT_TRUE(IsPng(png));
  const std::string csv = uwb::testing::ReadFile(o.out_dir + "/sweep-packet_loss.csv");
  EXPECT_EQ(csv.rfind("method,x,mean_m,mean_lo_m,mean_hi_m,p95_m,p95_lo_m,p95_hi_m,availability_pct\n", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nwls,0.2,NaN,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nnwls,0.3,0.5000,0.4500,0.6000,1.1000,1.0000,1.3000,40.00\n"), std::string::npos) << csv;
  const std::string gp = uwb::testing::ReadFile(o.out_dir + "/sweep-packet_loss.gp");
  EXPECT_NE(gp.find("yerrorlines"), std::string::npos);
  EXPECT_NE(gp.find("'Packet loss probability'"), std::string::npos);

  p.curves[1].p95_m.pop_back();
  EXPECT_THROW(PlotSweep(p, o), core::InputError);
}

TEST(SweepPlots, HeatmapNeedsAGridOfTheAxesSize) {
  ASSERT_TRUE(HaveGnuplot()) << kNoGnuplot;
  PlotOptions o;
  o.out_dir = uwb::testing::MakeTempDir();
  SweepHeatmap h;
  h.stem = "heatmap-wls";
  h.title = "wls mean error";
  h.x_label = "Packet loss probability";
  h.y_label = "Anchor position error [m]";
  h.value_label = "Mean localization error [m]";
  h.x = {0.0, 0.3, 0.6};
  h.y = {0.0, 0.5};
  h.value = Eigen::MatrixXd(2, 3);
  h.value << 0.2, 0.25, 0.3, 0.5, core::kNaN, 0.7;
  EXPECT_TRUE(IsPng(PlotSweepHeatmap(h, o)));
  const std::string csv = uwb::testing::ReadFile(o.out_dir + "/heatmap-wls.csv");
  EXPECT_NE(csv.find("\n2,1,0.6,0.5,0.7000\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,1,0.3,0.5,NaN\n"), std::string::npos) << csv;
  h.value = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(PlotSweepHeatmap(h, o), core::InputError);
}

}  // namespace
}  // namespace uwb::renders

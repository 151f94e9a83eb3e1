// `uwbsim render` and `uwbsim plot` end to end, through the built binary (UWBSIM_BIN, set by CTest); and
// render when things go wrong around ffmpeg: a full disk that ffmpeg reports only on stderr, an output
// folder that cannot be written, and runs ended by SIGTERM, SIGINT or SIGKILL (no temporaries left, no
// ffmpeg left running, the next run removes a killed run's leftovers).
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/find_executable.h"
#include "core/text.h"
#include "tests/testing/testing.h"

namespace uwb::renders {
namespace {

// Results that follow the ground truth of `data_csv` with a constant offset, shifted by (dx, dy) on top.
std::string ResultsFromTruth(const std::string& data_csv, double dx, double dy) {
  std::istringstream in(uwb::testing::ReadFile(data_csv));
  std::string line, out = "t_s,method,x,y,z,status,n_anchors,error_m\n", last_t;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() < 16 || f[0] == last_t) continue;
    last_t = f[0];
    const double x = std::atof(f[13].c_str()) + 0.2 + dx, y = std::atof(f[14].c_str()) + dy;
    out += f[0] + ",nwls," + std::to_string(x) + "," + std::to_string(y) + "," + f[15] + ",ok,5,0.2\n";
  }
  return out;
}

// UwbsimCliTest plus a 2 s office log, results that follow its truth, and an empty output folder.
class RenderCli : public uwb::testing::UwbsimCliTest {
 protected:
  void SetUp() override {
    UwbsimCliTest::SetUp();
    if (IsSkipped()) return;
    data_ = dir_ + "/office.csv";
    std::string out;
    ASSERT_EQ(Run("generate --scene office --duration 2 --quiet --out " + data_, &out), 0) << out;
    results_ = dir_ + "/loc.csv";
    uwb::testing::WriteFile(results_, ResultsFromTruth(data_, 0, 0));
    out_dir_ = dir_ + "/out";
    ASSERT_EQ(::mkdir(out_dir_.c_str(), 0755), 0) << out_dir_;
  }
  std::string data_, results_, out_dir_;
};

TEST_F(RenderCli, SnapshotWritesOnePng) {
  std::string out;
  const std::string png = out_dir_ + "/snap.png";
  ASSERT_EQ(Run("render --scene office --data " + data_ + " --results " + results_ + " --view both --size 640x360 "
                "--snapshot 1.0 --out " + png, &out), 0) << out;
  EXPECT_EQ(uwb::testing::ReadFile(png).substr(1, 3), "PNG");
  EXPECT_EQ(uwb::testing::ListDir(out_dir_).size(), 1u);
}

TEST_F(RenderCli, TwoSecondVideoHasTheExpectedFramesAndDuration) {
  std::string ffmpeg;
  if (!core::FindExecutable("ffprobe", &ffmpeg) || !core::FindExecutable("ffmpeg", &ffmpeg)) {
    UWB_SKIP_OR_FAIL_UNDER_CI("ffmpeg/ffprobe not on PATH (Debian package ffmpeg)");
  }
  std::string out;
  const std::string mp4 = out_dir_ + "/run.mp4";
  ASSERT_EQ(Run("render --scene office --data " + data_ + " --results " + results_ +
                " --view top --size 320x240 --fps 30 --preset ultrafast --out " + mp4, &out), 0) << out;
  ASSERT_TRUE(uwb::testing::FileExists(mp4));
  EXPECT_EQ(uwb::testing::ListDir(out_dir_).size(), 1u);
  std::string probe;
  uwb::testing::RunCommand("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                           "stream=width,height,nb_read_frames:format=duration -of default=noprint_wrappers=1 '" + mp4 + "'",
                           &probe);
  EXPECT_NE(probe.find("width=320"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=240"), std::string::npos) << probe;
  // The data spans 0 .. 1.98 s at 50 Hz: frames at 0, 1/30, ..., 59/30 s.
  EXPECT_NE(probe.find("nb_read_frames=60"), std::string::npos) << probe;
  const size_t d = probe.find("duration=");
  ASSERT_NE(d, std::string::npos) << probe;
  EXPECT_NEAR(std::atof(probe.c_str() + d + 9), 2.0, 0.05) << probe;
}

TEST_F(RenderCli, BadInputExitsTwoAndLeavesNothing) {
  // Data from another scene: the lobby's anchors do not match the office layout.
  std::string out;
  const std::string lobby = dir_ + "/lobby.csv";
  ASSERT_EQ(Run("generate --scene lobby --duration 1 --quiet --out " + lobby, &out), 0) << out;
  const std::string far_results = dir_ + "/far.csv";
  uwb::testing::WriteFile(far_results, ResultsFromTruth(data_, 80.0, 60.0));
  const std::string mp4 = out_dir_ + "/bad.mp4";
  const std::string base = "render --data " + data_ + " --out " + mp4;
  struct Row {
    std::string args, expect;
  };
  const std::vector<Row> rows = {
      {"render --scene no_such_scene --data " + data_ + " --out " + mp4, "no_such_scene"},
      {"render --scene office --data " + data_ + " --size 0x0 --out " + mp4, "size"},
      {"render --scene office --data " + data_ + " --size 100000x720 --out " + mp4, "size"},
      {"render --scene office --data " + data_ + " --size big --out " + mp4, "--size"},
      {"render --scene office --data " + data_ + " --view side --out " + mp4, "--view"},
      {"render --scene office --data " + data_ + " --fps 0 --out " + mp4, "fps"},
      {"render --scene office --data " + data_ + " --results " + far_results + " --out " + mp4, "another scene"},
      {"render --scene office --data " + lobby + " --out " + mp4, "another scene"},
      {"render --scene office --data " + dir_ + "/missing.csv --out " + mp4, "missing.csv"},
      {"render --scene office --data " + data_ + " --snapshot 99 --out " + out_dir_ + "/s.png", "--snapshot"},
      {"render --scene office --data " + data_ + " --snapshot 1 --out " + mp4, "FILE.png"},
      {"plot --results " + far_results + " --data " + data_ + " --scene office --out " + out_dir_ + "/plots",
       "another scene"},
      {"plot --out " + out_dir_ + "/plots", "--results"},
  };
  for (const Row& r : rows) {
    const int rc = Run(r.args, &out);
    EXPECT_EQ(rc, 2) << r.args << "\n" << out;
    EXPECT_NE(out.find("uwbsim: error:"), std::string::npos) << r.args << "\n" << out;
    EXPECT_NE(out.find(r.expect), std::string::npos) << r.args << "\n" << out;
    EXPECT_TRUE(uwb::testing::ListDir(out_dir_).empty()) << r.args << ": left " << uwb::testing::ListDir(out_dir_).front();
  }
}

TEST_F(RenderCli, PlotWritesTheFourFigures) {
  // gnuplot is a dependency (scripts/setup.sh installs gnuplot-nox): no skip without it.
  std::string gnuplot;
  ASSERT_TRUE(core::FindExecutable("gnuplot", &gnuplot)) << "gnuplot not on PATH: install it with scripts/setup.sh";
  std::string out;
  const std::string plots = out_dir_ + "/plots";
  ASSERT_EQ(Run("plot --results " + results_ + " --data " + data_ + " --scene office --out " + plots, &out), 0) << out;
  for (const char* stem : {"error_cdf", "trajectory", "error_over_time", "spearman"}) {
    for (const char* ext : {".png", ".csv", ".gp"}) {
      EXPECT_TRUE(uwb::testing::FileExists(plots + "/" + stem + ext)) << stem << ext;
    }
  }
  EXPECT_EQ(uwb::testing::ListDir(plots).size(), 12u);
  EXPECT_NE(uwb::testing::ReadFile(plots + "/trajectory.gp").find("scene office, anchors default"), std::string::npos);
}

TEST_F(RenderCli, WithoutAnchorsTheLayoutComesFromTheData) {
  // A corridor run with its 5-anchor layout (the scene's default is 9): render and plot need no --anchors.
  std::string out;
  const std::string data = dir_ + "/corridor5.csv";
  ASSERT_EQ(Run("generate --scene corridor --anchors 5 --duration 1 --quiet --out " + data, &out), 0) << out;
  const std::string png = out_dir_ + "/c5.png";
  ASSERT_EQ(Run("render --scene corridor --data " + data + " --size 320x240 --snapshot 0.5 --out " + png, &out), 0)
      << out;
  EXPECT_EQ(uwb::testing::ReadFile(png).substr(1, 3), "PNG");
  const std::string results = dir_ + "/c5-loc.csv";
  uwb::testing::WriteFile(results, ResultsFromTruth(data, 0, 0));
  const std::string plots = out_dir_ + "/plots";
  ASSERT_EQ(Run("plot --results " + results + " --data " + data + " --scene corridor --out " + plots, &out), 0) << out;
  EXPECT_NE(uwb::testing::ReadFile(plots + "/trajectory.gp").find("scene corridor, anchors 5"), std::string::npos);
  // An explicit --anchors still wins, and is still checked against the data.
  EXPECT_EQ(Run("plot --results " + results + " --data " + data + " --scene corridor --anchors 9 --out " + plots, &out),
            2) << out;
  EXPECT_NE(out.find("layout '9'"), std::string::npos) << out;
  // Without the run metadata (a real log), the layout whose positions match the CSV's anchors.
  ASSERT_EQ(std::remove((data + ".meta.json").c_str()), 0);
  ASSERT_EQ(Run("plot --results " + results + " --data " + data + " --scene corridor --out " + plots, &out), 0) << out;
  EXPECT_NE(uwb::testing::ReadFile(plots + "/trajectory.gp").find("scene corridor, anchors 5"), std::string::npos);
  // And a log whose anchors match no layout is drawn with its own, named after the file.
  const std::string moved = uwb::testing::ReadFile(data);
  const std::string shifted = dir_ + "/shifted.csv";
  {
    // Anchor 0's x moved by 2 m in every row: no layout of the corridor has it there.
    std::istringstream in(moved);
    std::string line, text;
    std::getline(in, line);
    text = line + "\n";
    const std::vector<std::string> header = core::SplitList(line, ',');
    size_t id_col = 0, x_col = 0;
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == "anchor_id") id_col = i;
      if (header[i] == "anchor_x") x_col = i;
    }
    while (std::getline(in, line)) {
      std::vector<std::string> f = core::SplitList(line, ',');
      if (f.size() > x_col && f[id_col] == "0") f[x_col] = std::to_string(std::atof(f[x_col].c_str()) + 2.0);
      for (size_t i = 0; i < f.size(); ++i) text += (i ? "," : "") + f[i];
      text += "\n";
    }
    uwb::testing::WriteFile(shifted, text);
  }
  ASSERT_EQ(Run("plot --results " + results + " --data " + shifted + " --scene corridor --out " + plots, &out), 0)
      << out;
  EXPECT_NE(uwb::testing::ReadFile(plots + "/trajectory.gp").find("anchors from shifted.csv"), std::string::npos);
}

TEST_F(RenderCli, WithoutMetadataTheTightestMatchingLayoutIsChosen) {
  // The office with a 6-anchor layout listed before its default: both hold the default run's five
  // anchors, and the run is drawn with the five, not with one anchor that never reports.
  std::string yaml = uwb::testing::ReadFile(uwb::testing::SourceDir() + "/scenes/office.yaml");
  const std::string key = "anchor_layouts:\n";
  const size_t at = yaml.find(key);
  ASSERT_NE(at, std::string::npos);
  yaml.insert(at + key.size(),
              "  superset:\n"
              "    - {id: 0, position: [4.5, 0.5, 2.4]}\n"
              "    - {id: 1, position: [11.5, 0.5, 2.7]}\n"
              "    - {id: 2, position: [11.5, 7.5, 2.1]}\n"
              "    - {id: 3, position: [4.5, 7.5, 2.9]}\n"
              "    - {id: 4, position: [8.0, 0.4, 1.9]}\n"
              "    - {id: 5, position: [1.0, 4.0, 2.5]}\n");
  const std::string scene = dir_ + "/office6.yaml";
  uwb::testing::WriteFile(scene, yaml);
  ASSERT_EQ(std::remove((data_ + ".meta.json").c_str()), 0);
  std::string out;
  const std::string plots = out_dir_ + "/plots";
  ASSERT_EQ(Run("plot --results " + results_ + " --data " + data_ + " --scene " + scene + " --out " + plots, &out), 0)
      << out;
  EXPECT_NE(uwb::testing::ReadFile(plots + "/trajectory.gp").find("anchors default"), std::string::npos);
}

TEST_F(RenderCli, PlotComparesRunsOnOneCdfAndOneTable) {
  std::string gnuplot;
  ASSERT_TRUE(core::FindExecutable("gnuplot", &gnuplot)) << "gnuplot not on PATH: install it with scripts/setup.sh";
  std::string out;
  const std::string worse = dir_ + "/worse.csv";
  // The same track 0.5 m off with half its epochs failed.
  std::string text = ResultsFromTruth(data_, 0.3, 0.0);
  std::istringstream in(text);
  std::string line, failed;
  int k = 0;
  while (std::getline(in, line)) {
    if (k++ % 2 == 0 || line.rfind("t_s", 0) == 0) {
      failed += line + "\n";
    } else {
      failed += line.substr(0, line.find(",nwls,")) + ",nwls,,,,too_few_anchors,2,\n";
    }
  }
  uwb::testing::WriteFile(worse, failed);
  const std::string plots = out_dir_ + "/cmp";
  ASSERT_EQ(Run("plot --results " + results_ + "," + worse + " --labels full,lossy --out " + plots, &out), 0) << out;
  EXPECT_TRUE(uwb::testing::FileExists(plots + "/error_cdf_compare.png"));
  const std::string md = uwb::testing::ReadFile(plots + "/summary.md");
  EXPECT_EQ(md.rfind("| run | method | epochs | ok | availability | mean [m] | median [m] | p95 [m] |\n", 0), 0u) << md;
  EXPECT_NE(md.find("| full | nwls | 100 | 100 | 1.000 | 0.200 | 0.200 | 0.200 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| lossy | nwls | 100 | 50 | 0.500 |"), std::string::npos) << md;
  const std::string csv = uwb::testing::ReadFile(plots + "/summary.csv");
  EXPECT_NE(csv.find("\nfull,nwls,100,100,1.000,0.200,0.200,0.200\n"), std::string::npos) << csv;
  // Default labels: the file names.
  ASSERT_EQ(Run("plot --results " + results_ + "," + worse + " --out " + plots, &out), 0) << out;
  EXPECT_NE(uwb::testing::ReadFile(plots + "/summary.csv").find("\nworse,nwls,"), std::string::npos);

  const std::string bad = dir_ + "/bad.csv";
  uwb::testing::WriteFile(bad, "t_s,method,x,y,z,status,n_anchors,error_m\n0.0,nwls,1,2,0.8,maybe,4,0.1\n");
  struct Row {
    std::string args, expect;
  };
  const std::string none = out_dir_ + "/none";
  const std::vector<Row> rows = {
      {"plot --results " + results_ + "," + worse + " --labels one --out " + none, "--labels"},
      {"plot --results " + results_ + "," + bad + " --labels a,b --out " + none, "bad.csv"},
      {"plot --results " + results_ + "," + worse + " --labels a,b --data " + data_ + " --out " + none, "data"},
      {"plot --results " + results_ + ", --labels a,b --out " + none, "results"},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(Run(r.args, &out), 2) << r.args << "\n" << out;
    EXPECT_NE(out.find("uwbsim: error:"), std::string::npos) << r.args << "\n" << out;
    EXPECT_NE(out.find(r.expect), std::string::npos) << r.args << "\n" << out;
    EXPECT_FALSE(uwb::testing::FileExists(none)) << r.args;
  }
}

// `render` of `data` as a 320x240 top-view video into `out` (about 85 kB for a 2 s run).
std::string VideoArgs(const std::string& data, const std::string& out) {
  return "render --scene office --data " + data + " --view top --size 320x240 --preset ultrafast --out " + out;
}

TEST_F(RenderCli, FullDiskFailsWithFfmpegsErrorKeepsItsLogAndLeavesNoVideo) {
  std::string ffmpeg;
  if (!core::FindExecutable("ffmpeg", &ffmpeg)) UWB_SKIP_OR_FAIL_UNDER_CI("ffmpeg not on PATH (Debian package ffmpeg)");
  // A file-size limit stands in for a full disk: with SIGXFSZ ignored, ffmpeg's writes fail with EFBIG, and
  // ffmpeg 5.1 prints "Error writing trailer of ...: File too large" and still exits 0.
  const std::string mp4 = out_dir_ + "/v.mp4";
  const std::string script = "trap '' XFSZ; ulimit -f 24; exec " + uwb::testing::ShellQuote(bin_) + " " + VideoArgs(data_, mp4);
  std::string out;
  EXPECT_EQ(uwb::testing::RunCommand("bash -c " + uwb::testing::ShellQuote(script), &out), 2) << out;
  const std::string log = mp4 + ".ffmpeg.log";
  const std::string prefix = "uwbsim: error: " + mp4 + ": ffmpeg failed (exit 0): ";
  EXPECT_EQ(out.rfind(prefix, 0), 0u) << out;
  EXPECT_NE(out.find("File too large"), std::string::npos) << out;
  const std::string suffix = " (ffmpeg's log: " + log + ")\n";
  ASSERT_GE(out.size(), suffix.size()) << out;
  EXPECT_EQ(out.substr(out.size() - suffix.size()), suffix) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "more than one line:\n" << out;
  EXPECT_FALSE(uwb::testing::FileExists(mp4)) << "an unplayable video under the final name";
  EXPECT_EQ(uwb::testing::ListDir(out_dir_), std::vector<std::string>{"v.mp4.ffmpeg.log"});
  EXPECT_NE(uwb::testing::ReadFile(log).find("File too large"), std::string::npos);
}

TEST_F(RenderCli, UnwritableOutputFolderIsNamedNotFfmpeg) {
  std::string out;
  EXPECT_EQ(Run(VideoArgs(data_, "/sys/v.mp4"), &out), 2) << out;
  EXPECT_EQ(out, "uwbsim: error: --out: cannot write to /sys: Permission denied\n");
}

// True when `pid` has ended (gone, or a zombie nobody reaped yet), waiting up to 20 s for it.
bool ProcessEnds(pid_t pid) {
  for (int i = 0; i < 2000; ++i) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text;
    std::getline(stat, text);
    const size_t paren = text.rfind(')');
    if (paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] == 'Z') return true;
    ::usleep(10 * 1000);
  }
  return false;
}

// A stand-in for ffmpeg, first on PATH, that never reads its input: uwbsim blocks writing the first frame
// with the video's temporaries in place. It writes its pid to <dir>/ffmpeg.pid, then sleeps.
class StuckRenderCli : public RenderCli {
 protected:
  void SetUp() override {
    RenderCli::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    bin_dir_ = dir_ + "/bin";
    ASSERT_EQ(::mkdir(bin_dir_.c_str(), 0755), 0);
    uwb::testing::WriteFile(bin_dir_ + "/ffmpeg", "#!/bin/sh\necho $$ > " + uwb::testing::ShellQuote(dir_ + "/ffmpeg.pid") +
                                                      "\nexec sleep 600\n");
    ASSERT_EQ(::chmod((bin_dir_ + "/ffmpeg").c_str(), 0755), 0);
  }
  void TearDown() override {
    if (ffmpeg_pid_ > 0) ::kill(ffmpeg_pid_, SIGKILL);  // whatever the test found, no sleeper stays
  }

  // Starts the render into out/v.mp4 and waits until the stand-in runs and both temporaries (the video and
  // ffmpeg's log) exist. Sets render_pid_ and ffmpeg_pid_.
  void StartStuckRender() {
    const std::string path = bin_dir_ + ":" + std::getenv("PATH");
    const std::string mp4 = out_dir_ + "/v.mp4";
    render_pid_ = ::fork();
    ASSERT_GE(render_pid_, 0);
    if (render_pid_ == 0) {
      for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, SIG_DFL);  // as from a terminal
      ::setenv("PATH", path.c_str(), 1);
      const int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, STDOUT_FILENO);
      ::dup2(devnull, STDERR_FILENO);
      ::execl(bin_.c_str(), bin_.c_str(), "render", "--scene", "office", "--data", data_.c_str(), "--view", "top",
              "--size", "320x240", "--out", mp4.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const std::string pid_file = dir_ + "/ffmpeg.pid";
    for (int i = 0; i < 6000; ++i) {  // up to 60 s on a loaded machine
      int status = 0;
      ASSERT_NE(::waitpid(render_pid_, &status, WNOHANG), render_pid_) << "render ended by itself: " << status;
      const std::string text = uwb::testing::FileExists(pid_file) ? uwb::testing::ReadFile(pid_file) : "";
      if (!text.empty() && text.back() == '\n' && uwb::testing::ListDir(out_dir_).size() == 2) {
        ffmpeg_pid_ = std::atoi(text.c_str());
        return;
      }
      ::usleep(10 * 1000);
    }
    ::kill(render_pid_, SIGKILL);
    FAIL() << "the stand-in ffmpeg never started";
  }

  // Sends `sig` to the render and returns its wait status.
  int SignalRender(int sig) {
    ::kill(render_pid_, sig);
    int status = 0;
    ::waitpid(render_pid_, &status, 0);
    return status;
  }

  std::string bin_dir_;
  pid_t render_pid_ = -1, ffmpeg_pid_ = -1;
};

TEST_F(StuckRenderCli, TerminateAndInterruptRemoveTheTemporariesAndEndFfmpeg) {
  for (const int sig : {SIGTERM, SIGINT}) {
    ASSERT_NO_FATAL_FAILURE(StartStuckRender());
    const int status = SignalRender(sig);
    ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << sig << ": status " << status;
    EXPECT_EQ(WTERMSIG(status), sig) << "the exit status must still say: killed by the signal";
    EXPECT_TRUE(ProcessEnds(ffmpeg_pid_)) << "signal " << sig << ": ffmpeg " << ffmpeg_pid_ << " still runs";
    const std::vector<std::string> left = uwb::testing::ListDir(out_dir_);
    EXPECT_TRUE(left.empty()) << "signal " << sig << " left " << left.front();
    for (const std::string& name : left) std::remove((out_dir_ + "/" + name).c_str());
    ::kill(ffmpeg_pid_, SIGKILL);
    std::remove((dir_ + "/ffmpeg.pid").c_str());
  }
}

TEST_F(StuckRenderCli, KilledRunsFfmpegDiesWithItAndTheNextRunRemovesOnlyItsOwnHostsLeftovers) {
  ASSERT_NO_FATAL_FAILURE(StartStuckRender());
  const int status = SignalRender(SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_TRUE(ProcessEnds(ffmpeg_pid_)) << "ffmpeg " << ffmpeg_pid_ << " outlived the SIGKILLed uwbsim";
  // SIGKILL cannot be caught: the video's and the log's temporaries stay, named by host and pid.
  const std::string prefix = ".v.mp4.tmp." + core::TemporaryHostName() + "." + std::to_string(render_pid_) + ".";
  const std::vector<std::string> left = uwb::testing::ListDir(out_dir_);
  ASSERT_EQ(left.size(), 2u);
  for (const std::string& name : left) EXPECT_EQ(name.rfind(prefix, 0), 0u) << name;
  // Another host's shard in a shared folder, its process id unknown here: never touched.
  const std::string other_host = ".w.mp4.tmp.otherhost.999999999.0.mp4";
  uwb::testing::WriteFile(out_dir_ + "/" + other_host, "still being written elsewhere");
  std::string out;
  ASSERT_EQ(Run("render --scene office --data " + data_ + " --size 320x240 --snapshot 1 --out " + out_dir_ + "/s.png",
                &out), 0) << out;
  EXPECT_NE(out.find("removed 2 stale temp files of killed runs in " + out_dir_ + "\n"), std::string::npos) << out;
  const std::vector<std::string> names = uwb::testing::ListDir(out_dir_);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), (std::set<std::string>{"s.png", other_host}));
}

// gnuplot is started as ffmpeg is: a stand-in gnuplot, first on PATH, that never ends, dies with a SIGKILLed
// `uwbsim plot` (PR_SET_PDEATHSIG), and the PNG it was to draw never appears under its final name.
TEST_F(RenderCli, KilledPlotsGnuplotDiesWithIt) {
  const std::string bin_dir = dir_ + "/bin", pid_file = dir_ + "/gnuplot.pid";
  ASSERT_EQ(::mkdir(bin_dir.c_str(), 0755), 0);
  uwb::testing::WriteFile(bin_dir + "/gnuplot", "#!/bin/sh\necho $$ > " + uwb::testing::ShellQuote(pid_file) +
                                                    "\nexec sleep 600\n");
  ASSERT_EQ(::chmod((bin_dir + "/gnuplot").c_str(), 0755), 0);
  const std::string path = bin_dir + ":" + std::getenv("PATH");
  const std::string plots = out_dir_ + "/plots";
  const pid_t plot_pid = ::fork();
  ASSERT_GE(plot_pid, 0);
  if (plot_pid == 0) {
    ::setenv("PATH", path.c_str(), 1);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, STDOUT_FILENO);
    ::dup2(devnull, STDERR_FILENO);
    ::execl(bin_.c_str(), bin_.c_str(), "plot", "--results", results_.c_str(), "--data", data_.c_str(), "--scene",
            "office", "--out", plots.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  pid_t gnuplot_pid = -1;
  for (int i = 0; i < 6000 && gnuplot_pid < 0; ++i) {  // up to 60 s on a loaded machine
    int status = 0;
    ASSERT_NE(::waitpid(plot_pid, &status, WNOHANG), plot_pid) << "plot ended by itself: " << status;
    const std::string text = uwb::testing::FileExists(pid_file) ? uwb::testing::ReadFile(pid_file) : "";
    if (!text.empty() && text.back() == '\n') gnuplot_pid = std::atoi(text.c_str());
    if (gnuplot_pid < 0) ::usleep(10 * 1000);
  }
  ::kill(plot_pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(plot_pid, &status, 0), plot_pid);
  ASSERT_GT(gnuplot_pid, 0) << "the stand-in gnuplot never started";
  const bool ended = ProcessEnds(gnuplot_pid);
  ::kill(gnuplot_pid, SIGKILL);  // whatever the test found, no sleeper stays
  EXPECT_TRUE(ended) << "gnuplot " << gnuplot_pid << " outlived the SIGKILLed uwbsim";
  for (const std::string& name : uwb::testing::ListDir(plots)) {
    EXPECT_TRUE(name.size() < 4 || name.substr(name.size() - 4) != ".png" || name[0] == '.') << "a PNG under its final name: " << name;
  }
}

}  // namespace
}  // namespace uwb::renders

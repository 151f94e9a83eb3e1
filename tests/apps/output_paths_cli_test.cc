// Outputs that would destroy an input or another output (pipeline::CheckOutputsDistinct), one table over
// every command that writes: each row runs `uwbsim` with an output that resolves to one of its inputs (or to
// another output, or to another file's sidecar), and expects exit 2, exactly one stderr line naming both
// flags, and every file of the row byte for byte as it was. None of the inputs needs to be valid: the check
// runs before any is read.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "tests/testing/testing.h"

namespace uwb {
namespace {

namespace fs = std::filesystem;
using testing::ShellQuote;

struct Row {
  std::string name;
  std::vector<std::string> files;  // created (relative to the test's folder) with their own name as content
  std::string args;                // after `uwbsim`; {d} is the test's folder
  std::string stderr_re;           // the one stderr line must match it whole ({d} expanded, regex-quoted)
};

void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }

std::string Expand(std::string text, const std::string& value) {
  for (size_t at = text.find("{d}"); at != std::string::npos; at = text.find("{d}", at + value.size())) {
    text.replace(at, 3, value);
  }
  return text;
}

std::string RegexQuoted(const std::string& text) {
  static const std::regex kSpecial(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(text, kSpecial, R"(\$&)");
}

// Every path below `dir`, sorted.
std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  return names;
}

class OutputPathsCli : public testing::UwbsimCliTest, public ::testing::WithParamInterface<Row> {};

TEST_P(OutputPathsCli, RefusesBeforeWritingAndLeavesEveryFileAsItWas) {
  if (IsSkipped()) return;
  const Row& row = GetParam();
  for (const std::string& f : row.files) {
    fs::create_directories(fs::path(dir_ + "/" + f).parent_path());
    testing::WriteFile(dir_ + "/" + f, f + "\n");
  }
  const std::vector<std::string> before = Listing(dir_);
  const std::string args = Expand(row.args, dir_);
  const std::string err_file = dir_ + "/../" + fs::path(dir_).filename().string() + ".stderr";
  std::string ignored;
  const int rc = testing::RunCommand("( " + ShellQuote(bin_) + " " + args + " >/dev/null 2>" + ShellQuote(err_file) + " )",
                                     &ignored);
  const std::string err = testing::ReadFile(err_file);
  fs::remove(err_file);
  EXPECT_EQ(rc, 2) << args << "\n" << err;
  ASSERT_FALSE(err.empty()) << args;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "expected exactly one stderr line: " << args << "\n" << err;
  const std::string line = err.substr(0, err.find('\n'));
  const std::string re = "uwbsim: error: " + Expand(row.stderr_re, RegexQuoted(dir_));
  EXPECT_TRUE(std::regex_match(line, std::regex(re))) << args << "\n  got: " << line << "\n  expected: " << re;
  for (const std::string& f : row.files) {
    EXPECT_EQ(testing::ReadFile(dir_ + "/" + f), f + "\n") << f << " changed by: " << args;
  }
  EXPECT_EQ(Listing(dir_), before) << "files created or removed by: " << args;
}

const std::string kDestroys = R"(: writing it would destroy it, expected another path)";
const std::string kOwnPath = R"('\), expected a path of its own)";

INSTANTIATE_TEST_SUITE_P(
    Table, OutputPathsCli,
    ::testing::Values(
        // localize: the data, its sidecar, another output; through other spellings and links.
        Row{"LocalizeOutIsData", {"a.csv"}, "localize --data {d}/a.csv --out {d}/a.csv",
            "--out: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"LocalizeOutIsDataSpeltOtherwise", {"a.csv", "sub/x"}, "localize --data {d}/./a.csv --out {d}/sub/../a.csv",
            "--out: '{d}/sub/\\.\\./a\\.csv' is the input of --data \\('{d}/\\./a\\.csv'\\)" + kDestroys},
        Row{"LocalizeSummaryIsData", {"a.csv"}, "localize --data {d}/a.csv --out {d}/r.csv --summary {d}/a.csv",
            "--summary: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"LocalizeSummaryIsOut", {"a.csv"}, "localize --data {d}/a.csv --out {d}/r.csv --summary {d}/r.csv",
            "--summary: '{d}/r.csv' is also the output of --out \\('{d}/r.csv" + kOwnPath},
        Row{"LocalizeOutIsTheDatasSidecar", {"a.csv", "a.csv.meta.json"},
            "localize --data {d}/a.csv --out {d}/a.csv.meta.json",
            "--out: '{d}/a.csv.meta.json' is the input of --data's run metadata \\('{d}/a.csv.meta.json'\\)" + kDestroys},
        Row{"LocalizeOutIsTheModel", {"a.csv", "m.uwbmodel"}, "localize --data {d}/a.csv --model {d}/m.uwbmodel --out {d}/m.uwbmodel",
            "--out: '{d}/m.uwbmodel' is the input of --model \\('{d}/m.uwbmodel'\\)" + kDestroys},
        // evaluate
        Row{"EvaluateSummaryIsResults", {"r.csv"}, "evaluate --results {d}/r.csv --summary {d}/r.csv",
            "--summary: '{d}/r.csv' is the input of --results \\('{d}/r.csv'\\)" + kDestroys},
        Row{"EvaluateSummaryIsCdf", {"r.csv"}, "evaluate --results {d}/r.csv --cdf-out {d}/c.csv --summary {d}/c.csv",
            "--summary: '{d}/c.csv' is also the output of --cdf-out \\('{d}/c.csv" + kOwnPath},
        // the classifier's commands
        Row{"TrainOutIsItsData", {"a.csv"}, "train --data {d}/a.csv --out {d}/a.csv",
            "--out: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"TrainOutIsItsSecondFile", {"a.csv", "b.csv"}, "train --data {d}/a.csv,{d}/b.csv --out {d}/b.csv",
            "--out: '{d}/b.csv' is the input of --data \\('{d}/b.csv'\\)" + kDestroys},
        Row{"SweepOutIsItsData", {"a.csv"}, "train --sweep --data {d}/a.csv --out {d}/a.csv",
            "--out: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"ClassifyOutIsData", {"a.csv", "m"}, "classify --model {d}/m --data {d}/a.csv --out {d}/a.csv",
            "--out: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"ClassifyOutIsModel", {"a.csv", "m"}, "classify --model {d}/m --data {d}/a.csv --out {d}/m",
            "--out: '{d}/m' is the input of --model \\('{d}/m'\\)" + kDestroys},
        Row{"FeaturesOutIsData", {"a.csv"}, "features --data {d}/a.csv --out {d}/a.csv",
            "--out: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"ExportOutIsModel", {"m"}, "export --model {d}/m --out {d}/m",
            "--out: '{d}/m' is the input of --model \\('{d}/m'\\)" + kDestroys},
        // frames: the stream and its anchors sidecar
        Row{"FramesOutIsIn", {"a.bin"}, "frames --in {d}/a.bin --out {d}/a.bin",
            "--out: '{d}/a.bin' is the input of --in \\('{d}/a.bin'\\)" + kDestroys},
        Row{"FramesOutIsInsSidecar", {"a.bin", "a.bin.anchors.yaml"}, "frames --in {d}/a.bin --out {d}/a.bin.anchors.yaml",
            "--out: '{d}/a.bin.anchors.yaml' is the input of --in's anchors \\('{d}/a.bin.anchors.yaml'\\)" + kDestroys},
        Row{"FramesOutIsAnchors", {"a.bin", "anchors.yaml"}, "frames --in {d}/a.bin --anchors {d}/anchors.yaml --out {d}/anchors.yaml",
            "--out: '{d}/anchors.yaml' is the input of --anchors \\('{d}/anchors.yaml'\\)" + kDestroys},
        // generate: OUT and the sidecar it writes beside OUT
        Row{"GenerateOutIsItsScene", {"s.yaml"}, "generate --scene {d}/s.yaml --out {d}/s.yaml",
            "--out: '{d}/s.yaml' is the input of --scene \\('{d}/s.yaml'\\)" + kDestroys},
        Row{"GenerateSidecarIsItsScene", {"x.csv.meta.json"}, "generate --scene {d}/x.csv.meta.json --out {d}/x.csv",
            "--out's run metadata: '{d}/x.csv.meta.json' is the input of --scene \\('{d}/x.csv.meta.json'\\)" + kDestroys},
        Row{"GenerateSidecarIsItsRobot", {"x.bin.anchors.yaml"},
            "generate --scene office --robot {d}/x.bin.anchors.yaml --format linktrack --out {d}/x.bin",
            "--out's anchors: '{d}/x.bin.anchors.yaml' is the input of --robot \\('{d}/x.bin.anchors.yaml'\\)" + kDestroys},
        Row{"GenerateOutIsAnotherRunsSidecar", {"b.csv", "b.csv.meta.json"}, "generate --scene office --out {d}/b.csv.meta.json",
            "--out: '{d}/b.csv.meta.json' is the run metadata of '{d}/b.csv', another file's sidecar" + kDestroys},
        // render and plot
        Row{"RenderOutIsData", {"a.csv"}, "render --scene office --data {d}/a.csv --out {d}/a.csv",
            "--out: '{d}/a.csv' is the input of --data \\('{d}/a.csv'\\)" + kDestroys},
        Row{"RenderOutIsResults", {"a.csv", "r.csv"}, "render --scene office --data {d}/a.csv --results {d}/r.csv --out {d}/r.csv",
            "--out: '{d}/r.csv' is the input of --results \\('{d}/r.csv'\\)" + kDestroys},
        Row{"PlotWritesOverItsResults", {"p/error_cdf.csv"}, "plot --results {d}/p/error_cdf.csv --out {d}/p",
            "--out: '{d}/p/error_cdf.csv' is the input of --results \\('{d}/p/error_cdf.csv'\\)" + kDestroys},
        Row{"PlotWritesOverItsData", {"p/trajectory.csv", "r.csv"}, "plot --results {d}/r.csv --data {d}/p/trajectory.csv --out {d}/p",
            "--out: '{d}/p/trajectory.csv' is the input of --data \\('{d}/p/trajectory.csv'\\)" + kDestroys},
        // the folder commands: a file they write in --out, or anything under a subfolder they own
        Row{"DatasetManifestIsTheRecipe", {"ds/manifest.json"}, "dataset --recipe {d}/ds/manifest.json --out {d}/ds",
            "--out: '{d}/ds/manifest.json' is the input of --recipe \\('{d}/ds/manifest.json'\\)" + kDestroys},
        Row{"ExperimentReportIsTheConfig", {"ex/report.md"}, "experiment --config {d}/ex/report.md --out {d}/ex",
            "--out: '{d}/ex/report.md' is the input of --config \\('{d}/ex/report.md'\\)" + kDestroys},
        Row{"ExperimentRunsHoldTheConfig", {"ex/runs/c.yaml"}, "experiment --config {d}/ex/runs/c.yaml --out {d}/ex",
            "--out: '{d}/ex/runs' is the input of --config \\('{d}/ex/runs/c.yaml'\\)" + kDestroys},
        Row{"LayoutCheckSummaryIsTheBaseline", {"m", "lc/summary.json"},
            "layout-check --scene office --anchors default --model {d}/m --baseline {d}/lc/summary.json "
            "--max-regression-pct 10 --out {d}/lc",
            "--out: '{d}/lc/summary.json' is the input of --baseline \\('{d}/lc/summary.json'\\)" + kDestroys},
        Row{"LayoutCheckJsonIsTheBaseline", {"m", "b.json"},
            "layout-check --scene office --anchors default --model {d}/m --baseline {d}/b.json --max-regression-pct 10 "
            "--out {d}/lc --json {d}/b.json",
            "--json: '{d}/b.json' is the input of --baseline \\('{d}/b.json'\\)" + kDestroys},
        Row{"LayoutCheckJsonIsTheJunit", {"m"},
            "layout-check --scene office --anchors default --model {d}/m --out {d}/lc --junit {d}/x --json {d}/x",
            "--json: '{d}/x' is also the output of --junit \\('{d}/x" + kOwnPath},
        Row{"LayoutCheckJunitIsInItsOut", {"m", "lc/notes.md"},
            "layout-check --scene office --anchors default --model {d}/m --out {d}/lc --junit {d}/lc/junit.xml",
            "--junit: '{d}/lc/junit.xml' is also the output of --out \\('{d}/lc/junit.xml" + kOwnPath},
        Row{"LayoutCheckAnchorsFileUnderItsRuns", {"m", "lc/runs/plan.yaml"},
            "layout-check --scene office --anchors-file {d}/lc/runs/plan.yaml --model {d}/m --out {d}/lc",
            "--out: '{d}/lc/runs' is the input of --anchors-file \\('{d}/lc/runs/plan.yaml'\\)" + kDestroys},
        Row{"StressTableIsTheModel", {"st/table.csv"},
            "stress --scene office --model {d}/st/table.csv --vary people=0:1:2 --out {d}/st",
            "--out: '{d}/st/table.csv' is the input of --model \\('{d}/st/table.csv'\\)" + kDestroys},
        Row{"CoverageSummaryIsTheModel", {"cv/summary.json"},
            "coverage --scene office --anchors default --model {d}/cv/summary.json --out {d}/cv",
            "--out: '{d}/cv/summary.json' is the input of --model \\('{d}/cv/summary.json'\\)" + kDestroys},
        Row{"CoverageMapIsAnAnchorsFile", {"m", "cv/coverage_los.csv"},
            "coverage --scene office --anchors default,{d}/cv/coverage_los.csv --model {d}/m --out {d}/cv",
            "--out: '{d}/cv/coverage_los.csv' is the input of --anchors \\('{d}/cv/coverage_los.csv'\\)" + kDestroys},
        Row{"LayoutOptimizeOutIsItsMounts", {"m", "mounts.yaml"},
            "layout-optimize --scene office --mounts {d}/mounts.yaml --count 3 --model {d}/m --out {d}/mounts.yaml",
            "--out: '{d}/mounts.yaml' is the input of --mounts \\('{d}/mounts.yaml'\\)" + kDestroys},
        Row{"LayoutOptimizeSaveCellsIsOut", {"m", "mounts.yaml"},
            "layout-optimize --scene office --mounts {d}/mounts.yaml --count 3 --model {d}/m --out {d}/o.yaml "
            "--save-cells {d}/o.yaml",
            "--save-cells: '{d}/o.yaml' is also the output of --out \\('{d}/o.yaml" + kOwnPath},
        Row{"LayoutOptimizeSaveCellsIsItsCells", {"m", "mounts.yaml", "c.uwbcells"},
            "layout-optimize --scene office --mounts {d}/mounts.yaml --count 3 --model {d}/m --cells {d}/c.uwbcells "
            "--out {d}/o.yaml --save-cells {d}/c.uwbcells",
            "--save-cells: '{d}/c.uwbcells' is the input of --cells \\('{d}/c.uwbcells'\\)" + kDestroys},
        Row{"LayoutOptimizeReportHoldsTheModel", {"o-report/report.md", "mounts.yaml"},
            "layout-optimize --scene office --mounts {d}/mounts.yaml --count 3 --model {d}/o-report/report.md --out {d}/o.yaml",
            "--report: '{d}/o-report/report.md' is the input of --model \\('{d}/o-report/report.md'\\)" + kDestroys},
        // merge: --out may be an input folder (nothing is copied onto itself) but not inside one
        Row{"MergeOutInsideAnInput", {"p1/partial-1-of-1.json"}, "merge {d}/p1 --out {d}/p1/merged",
            "--out: '{d}/p1/merged' is inside the input folder of inputs \\('{d}/p1'\\): writing it would change that "
            "input, expected a path outside it"}),
    [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });

class OutputLinksCli : public testing::UwbsimCliTest {};

// The same file by another name: a symbolic link and a hard link are the input itself.
TEST_F(OutputLinksCli, OutputThroughALinkToTheInputIsRefused) {
  if (IsSkipped()) return;
  testing::WriteFile(dir_ + "/a.csv", "victim\n");
  ASSERT_EQ(::symlink((dir_ + "/a.csv").c_str(), (dir_ + "/soft.csv").c_str()), 0);
  ASSERT_EQ(::link((dir_ + "/a.csv").c_str(), (dir_ + "/hard.csv").c_str()), 0);
  for (const char* name : {"soft.csv", "hard.csv"}) {
    std::string out;
    EXPECT_EQ(Run("localize --data " + ShellQuote(dir_ + "/a.csv") + " --out " + ShellQuote(dir_ + "/" + name), &out), 2)
        << out;
    EXPECT_NE(out.find("is the input of --data"), std::string::npos) << out;
    EXPECT_EQ(testing::ReadFile(dir_ + "/a.csv"), "victim\n");
  }
}

// A dataset folder given to train stands for its runs: each run file is an input.
TEST_F(OutputLinksCli, TrainOutOntoARunOfItsDatasetFolderIsRefused) {
  if (IsSkipped()) return;
  fs::create_directories(dir_ + "/ds");
  testing::WriteFile(dir_ + "/ds/manifest.json",
                     R"({"format": "uwbsim-dataset-manifest", "version": 1, "fingerprint": "f", "uwbsim_version": "v",)"
                     R"( "runs_planned": 1, "runs": [{"index": 0, "file": "run.csv", "meta": "run.csv.meta.json",)"
                     R"( "bytes": 7}]})");
  testing::WriteFile(dir_ + "/ds/run.csv", "victim\n");
  std::string out;
  EXPECT_EQ(Run("train --data " + ShellQuote(dir_ + "/ds") + " --out " + ShellQuote(dir_ + "/ds/run.csv"), &out), 2) << out;
  EXPECT_NE(out.find("--out: '" + dir_ + "/ds/run.csv' is the input of --data ('" + dir_ + "/ds/run.csv')"),
            std::string::npos)
      << out;
  EXPECT_EQ(testing::ReadFile(dir_ + "/ds/run.csv"), "victim\n");
}

// A name from a file that would leave --out (a table id, a test name) is refused at its line before
// anything is written: no --out folder, nothing beside or above it.
TEST_F(OutputLinksCli, ExperimentNamesThatArePathsWriteNothing) {
  if (IsSkipped()) return;
  const std::string minimal =
      "profiles: {quick: {train_duration_s: 1, hidden: 1x4, epochs: 1}}\n"
      "training: {office: {scene: office, los: train_los, nlos: train_nlos}}\n"
      "feature_sets: {all: {features: [rx, fp]}}\n"
      "tests: {t: {scene: office, trajectory: test}}\n"
      "tables:\n"
      "  - id: A\n"
      "    training: office\n"
      "    feature_sets: [all]\n"
      "    tests: [t]\n";
  const std::pair<std::string, std::string> cases[] = {
      {"id: A", "id: \"../../ESCAPED\""}, {"tests: {t:", "tests: {../../../T_ESC:"}};
  for (const auto& [from, to] : cases) {
    fs::create_directories(dir_ + "/w/x");
    std::string yaml = minimal;
    yaml.replace(yaml.find(from), from.size(), to);
    if (from == "tests: {t:") yaml.replace(yaml.find("tests: [t]"), 10, "tests: [../../../T_ESC]");
    testing::WriteFile(dir_ + "/w/x/c.yaml", yaml);
    const std::vector<std::string> before = Listing(dir_);
    std::string out;
    EXPECT_EQ(Run("experiment --config " + ShellQuote(dir_ + "/w/x/c.yaml") + " --out " + ShellQuote(dir_ + "/w/x/o"),
                  &out),
              2)
        << out;
    EXPECT_NE(out.find(dir_ + "/w/x/c.yaml:"), std::string::npos) << out;
    EXPECT_NE(out.find("expected a plain name"), std::string::npos) << out;
    EXPECT_EQ(Listing(dir_), before) << to;
  }
}

}  // namespace
}  // namespace uwb

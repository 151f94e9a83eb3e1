// The CLI's edges (issue 13, "Reliability"), one table: each row runs `uwbsim` with argv, expects its exit
// code, exactly one line on stderr matching a regex, and that none of its outputs exists afterwards.
// Items: 1 (network and batch limits, memory, ulimit -v), 2 (ranges, disk space of generate and render), 3 (every failure one line with exit
// 2 or 3), 8 and 9 (outputs checked before work; none left behind), 12 (nan/inf), 13 (seeds), 16 (readable
// ranges), 19 (one line: urdfdom, held notes, escaped bytes). Item 10 (undefined metrics) has its own tests.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/measurement_csv.h"
#include "tests/model/model_test_util.h"
#include "tests/testing/testing.h"

namespace uwb {
namespace {

using testing::ShellQuote;

struct Row {
  std::string args;     // after `uwbsim`; {dir} stands for the test's folder, {data} for a labelled log
  int exit_code;        // 2 bad input, 3 internal error or out of memory
  std::string stderr_re;  // the single stderr line (without its newline) must match it whole
  std::vector<std::string> not_created;  // paths (with {dir}) that must not exist afterwards
};

std::string Expand(std::string text, const std::string& dir, const std::string& data) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{dir}", dir}, {"{data}", data}}) {
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) {
      text.replace(at, key.size(), value);
    }
  }
  return text;
}

class ReliabilityCli : public testing::UwbsimCliTest {
 protected:
  void SetUp() override {
    UwbsimCliTest::SetUp();
    if (IsSkipped()) return;
    // A labelled log in uwbsim's own schema, both classes (tests/model/model_test_util.h).
    data_ = dir_ + "/labelled.csv";
    const core::MeasurementLog log = model::testing::SeparableLog(600, 3);
    core::MeasurementCsvWriter writer(data_);
    for (size_t i = 0; i < log.measurements.size(); ++i) writer.Write(log.measurements[i], log.truth[i]);
    writer.Commit();
  }

  // Runs `uwbsim <args>` with stderr alone captured; returns the exit status.
  int RunSplit(const std::string& args, std::string* err) const {
    const std::string err_file = dir_ + "/stderr.txt";
    std::string ignored;
    // `timeout`: a guard against a hang only (a read that never ends), far beyond any row's time.
    const int rc = testing::RunCommand("( timeout 300 " + ShellQuote(bin_) + " " + args + " >/dev/null 2>" + ShellQuote(err_file) +
                                           " )",
                                       &ignored);
    *err = testing::ReadFile(err_file);
    return rc;
  }

  void Check(const Row& row) {
    const std::string args = Expand(row.args, dir_, data_);
    std::string err;
    EXPECT_EQ(RunSplit(args, &err), row.exit_code) << args << "\n" << err;
    ASSERT_FALSE(err.empty()) << args;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "expected exactly one stderr line: " << args << "\n" << err;
    const std::string line = err.substr(0, err.find('\n'));
    EXPECT_TRUE(std::regex_match(line, std::regex(row.stderr_re))) << args << "\n  got: " << line
                                                                   << "\n  expected: " << row.stderr_re;
    for (const std::string& path : row.not_created) {
      EXPECT_FALSE(testing::FileExists(Expand(path, dir_, data_))) << path << " exists after: " << args;
    }
  }

  std::string data_;
};

const std::string kSeedRange = R"(expected a decimal integer in \[0, 18446744073709551615\], got )";

TEST_F(ReliabilityCli, EveryRefusedCommandPrintsOneLineAndLeavesNoOutput) {
  const std::string train = "train --data {data} --features rx,fp,rssd ";
  const std::string gen = "generate --scene corridor --duration 2 ";
  const std::string render = "render --scene corridor --data {data} --out {dir}/r.png ";
  const std::vector<Row> rows = {
      // 1: the network and the batch have limits, and a network the machine cannot hold is refused.
      {train + "--hidden 2x100000 --out {dir}/m.uwbmodel", 2,
       R"(uwbsim: error: --hidden: expected at most 32 layers of 1\.\.4096 neurons, got 2x100000)", {"{dir}/m.uwbmodel"}},
      {train + "--hidden 33x10 --out {dir}/m.uwbmodel", 2, R"(uwbsim: error: --hidden: expected at most 32 layers .*)",
       {"{dir}/m.uwbmodel"}},
      {train + "--batch 2000000000 --out {dir}/m.uwbmodel", 2,
       R"(uwbsim: error: --batch: expected an integer in \[1, 1000000\], got '2000000000'.*)", {"{dir}/m.uwbmodel"}},
      {train + "--hidden 32x4096 --threads 256 --epochs 1 --out {dir}/m.uwbmodel", 2,
       R"(uwbsim: error: train: the 32x4096 network with batches of \d+: needs about [\d.]+ [kMGTPE]?B of memory, )"
       R"(but only [\d.]+ [kMGTPE]?B are available \(MemAvailable in /proc/meminfo\))",
       {"{dir}/m.uwbmodel"}},
      // 2: every size, duration, rate, speed, epoch, batch and seed has a range; an output too large for
      // its file system is refused before it is written.
      {gen + "--duration 1e12 --out {dir}/g.csv", 2,
       R"(uwbsim: error: --duration: expected a number in \[0, 86400\], got '1e12'.*)", {"{dir}/g.csv"}},
      {gen + "--rate 20000 --out {dir}/g.csv", 2, R"(uwbsim: error: --rate: expected a number in \(0, 10000\], got '20000'.*)",
       {"{dir}/g.csv"}},
      {"generate --scene corridor --duration 86400 --rate 10000 --out {dir}/g.csv", 2,
       R"(uwbsim: error: --out: a run of 86400 s at 10000 Hz with \d+ anchors needs about [\d.]+ [kMGTPE]?B, but only )"
       R"([\d.]+ [kMGTPE]?B are free on the file system of '.*/g\.csv')",
       {"{dir}/g.csv", "{dir}/g.csv.meta.json"}},
      {render + "--speed 1e-9", 2, R"(uwbsim: error: --speed: expected a number in \[0\.01, 1000\], got '1e-9'.*)",
       {"{dir}/r.png"}},
      {render + "--fps 100000", 2, R"(uwbsim: error: --fps: expected a number in \[1, 240\], got '100000'.*)", {"{dir}/r.png"}},
      {"stress --scene lobby --vary people=0:3:2 --seeds 0 --out {dir}/s", 2,
       R"(uwbsim: error: --seeds: expected an integer in \[1, 10000\], got '0'.*)", {"{dir}/s"}},
      {"layout-check --scene office --anchors default --seeds 0 --out {dir}/lc", 2,
       R"(uwbsim: error: --seeds: expected an integer in \[1, 100000\], got '0')", {"{dir}/lc"}},
      // 3: a parse error is one line too.
      {"generate --scene corridor --no-such-flag --out {dir}/g.csv", 2, R"(uwbsim: error: .*--no-such-flag.*)",
       {"{dir}/g.csv"}},
      // 8: a later output that cannot be written is found before the first is written.
      {"localize --data {data} --tag-z 0.3 --summary /nonexistent/s.json --out {dir}/o.csv", 2,
       R"(uwbsim: error: --summary: cannot write '/nonexistent/s\.json': the directory '/nonexistent' does not exist)",
       {"{dir}/o.csv"}},
      {"plot --results {data} --size 0x0 --out {dir}/p", 2, R"(uwbsim: error: --size: expected 200\.\.8000 x .*)", {"{dir}/p"}},
      {"plot --spearman /nonexistent/log.csv --out {dir}/p2/sub", 2,
       R"(uwbsim: error: .*(/nonexistent/log\.csv|gnuplot).*)", {"{dir}/p2"}},
      // 9: an output path is checked before the work.
      {train + "--out /nonexistent/m.uwbmodel", 2,
       R"(uwbsim: error: --out: cannot write '/nonexistent/m\.uwbmodel': the directory '/nonexistent' does not exist)", {}},
      {train + "--out {dir}", 2, R"(uwbsim: error: --out: cannot write '.*': it is a directory)", {}},
      {"classify --model {dir}/none.uwbmodel --data {data} --out /nonexistent/p.csv", 2,
       R"(uwbsim: error: --out: cannot write '/nonexistent/p\.csv': .*)", {}},
      {"dataset --recipe {dir}/none.yaml --out /proc/1/uwbsim-dataset", 2,
       R"(uwbsim: error: --out: cannot write '/proc/1/uwbsim-dataset': cannot create it in '/proc/1' .*)", {}},
      // 12: nan and inf are never numbers.
      {"localize --data {data} --tag-z nan --out {dir}/o.csv", 2,
       R"(uwbsim: error: --tag-z: expected a finite number, got 'nan'.*)", {"{dir}/o.csv"}},
      {"features --data {data} --std-window nan --out {dir}/f.csv", 2,
       R"(uwbsim: error: --std-window: expected a finite number, got 'nan'.*)", {"{dir}/f.csv"}},
      {render + "--snapshot nan", 2, R"(uwbsim: error: --snapshot: expected a finite number, got 'nan'.*)", {"{dir}/r.png"}},
      {"coverage --scene office --anchors default --grid inf --out {dir}/c", 2,
       R"(uwbsim: error: --grid: expected a finite number, got 'inf')", {"{dir}/c"}},
      {"layout-check --scene office --anchors default --max-p95-m nan --out {dir}/lc", 2,
       R"(uwbsim: error: --max-p95-m: expected a finite number, got 'nan')", {"{dir}/lc"}},
      // 13: seeds are decimal integers in [0, 2^64 - 1], on every command that has one.
      {gen + "--seed -1 --out {dir}/g.csv", 2, "uwbsim: error: --seed: " + kSeedRange + "'-1'.*", {"{dir}/g.csv"}},
      {gen + "--seed 18446744073709551616 --out {dir}/g.csv", 2,
       "uwbsim: error: --seed: " + kSeedRange + "'18446744073709551616'.*", {"{dir}/g.csv"}},
      {gen + "--seed 0x10 --out {dir}/g.csv", 2, "uwbsim: error: --seed: " + kSeedRange + "'0x10'.*", {"{dir}/g.csv"}},
      {train + "--seed -1 --out {dir}/m.uwbmodel", 2, "uwbsim: error: --seed: " + kSeedRange + "'-1'.*",
       {"{dir}/m.uwbmodel"}},
      {"experiment --seed 0x10 --out {dir}/e", 2, "uwbsim: error: --seed: " + kSeedRange + "'0x10'", {"{dir}/e"}},
      {"coverage --scene office --anchors default --seed -1 --out {dir}/c", 2, "uwbsim: error: --seed: " + kSeedRange + "'-1'",
       {"{dir}/c"}},
      {"layout-check --scene office --anchors default --first-seed 1e3 --out {dir}/lc", 2,
       "uwbsim: error: --first-seed: " + kSeedRange + "'1e3'", {"{dir}/lc"}},
      // 16: ranges in words, never "Value 0 not in range 0.000000 to 1797693134862315708...".
      {gen + "--rate 0 --out {dir}/g.csv", 2, R"(uwbsim: error: --rate: expected a number in \(0, 10000\], got '0'.*)",
       {"{dir}/g.csv"}},
      {train + "--epochs 0 --out {dir}/m.uwbmodel", 2, R"(uwbsim: error: --epochs: expected an integer in \[1, 100000\], got '0'.*)",
       {"{dir}/m.uwbmodel"}},
      {train + "--batch 0 --out {dir}/m.uwbmodel", 2, R"(uwbsim: error: --batch: expected an integer in \[1, 1000000\], got '0'.*)",
       {"{dir}/m.uwbmodel"}},
      {"localize --data {data} --dims 4 --out {dir}/o.csv", 2, R"(uwbsim: error: --dims: expected an integer in \[2, 3\], got '4'.*)",
       {"{dir}/o.csv"}},
      // 19: one line, whatever the input: a malformed URDF (urdfdom's own log is silenced) and raw bytes
      // in a path, escaped as \xNN.
      {gen + "--robot {dir}/bad.urdf --out {dir}/g.csv", 2, R"(uwbsim: error: .*bad\.urdf: not a valid URDF .*)",
       {"{dir}/g.csv"}},
      {"localize --data \"$(printf '{dir}/a\\001\\nb.csv')\" --tag-z 0.3 --out {dir}/o.csv", 2,
       R"(uwbsim: error: .*a\\x01\\x0ab\.csv.*)", {"{dir}/o.csv"}},
  };
  testing::WriteFile(dir_ + "/bad.urdf", "<robot name='r'><link name='a'/><joint name='j' type='fixed'><parent link='a'/>");
  for (const Row& row : rows) Check(row);
}

// Issue "Reliability and ecosystem fixes", item 7: reading a device or a FIFO never ends, so every input
// flag refuses what is not a regular file before it reads a byte (a hang is caught by RunSplit's timeout).
TEST_F(ReliabilityCli, EveryInputFlagRefusesADeviceOrFifo) {
  const std::string fifo = dir_ + "/fifo";
  ASSERT_EQ(testing::RunCommand("mkfifo " + ShellQuote(fifo), nullptr), 0);
  const std::string model = dir_ + "/m.uwbmodel";
  std::string out;
  ASSERT_EQ(Run("train --data " + data_ + " --features rx,fp,rssd --hidden 4 --epochs 1 --out " + model, &out), 0)
      << out;
  const std::vector<std::string> commands = {
      "generate --scene {in} --duration 1 --out {dir}/g.csv",
      "generate --scene corridor --duration 1 --robot {in} --tag-link tag --out {dir}/g.csv",
      "dataset --recipe {in} --out {dir}/ds",
      "experiment --config {in} --out {dir}/e",
      "classify --model {in} --data {data} --out {dir}/c.csv",
      "classify --model " + model + " --data {in} --out {dir}/c.csv",
      "train --data {in} --features rx,fp,rssd --out {dir}/m2.uwbmodel",
      "features --data {in}",
      "localize --data {in} --tag-z 0.3 --out {dir}/o.csv",
      "frames --in {in}",
      "bag-info {in}",
      "evaluate --results {in}",
      "layout-optimize --scene office --mounts {in} --count 3 --model " + model + " --out {dir}/l.yaml",
      "layout-check --scene office --anchors-file {in} --model " + model + " --out {dir}/lc",
      "layout-check --scene office --anchors default --model " + model + " --baseline {in} --max-regression-pct 5 --out {dir}/lc",
      "render --scene office --data {in} --out {dir}/r.png",
      "plot --results {in} --out {dir}/p",
  };
  for (const std::string& in : {std::string("/dev/zero"), std::string("/dev/urandom"), fifo}) {
    for (const std::string& command : commands) {
      std::string args = Expand(command, dir_, data_);
      args.replace(args.find("{in}"), 4, in);
      Check({args, 2, "uwbsim: error: (--[a-z-]+: )?" + std::regex_replace(in, std::regex("[.]"), "\\.") +
                          R"(: is not a regular file \(a device, FIFO or socket\), expected a file)",
             {"{dir}/g.csv", "{dir}/ds", "{dir}/e", "{dir}/c.csv", "{dir}/m2.uwbmodel", "{dir}/o.csv", "{dir}/l.yaml",
              "{dir}/lc", "{dir}/r.png", "{dir}/p"}});
    }
  }
}

// Items 8 and 13: one position range, [-1e5, 1e5] m, on every reader and flag (uwbsim must not write a CSV
// its own reader refuses), and a 1 kB alias bomb refused at its first anchor instead of 119 s of CPU.
TEST_F(ReliabilityCli, PositionsBeyond1e5AndYamlAliasesAreRefusedWithTheirLine) {
  testing::WriteFile(dir_ + "/far.yaml", "anchor_layouts:\n  far:\n    - {id: 1, position: [1, 1, 2]}\n"
                                         "    - {id: 2, position: [1e6, 1, 2]}\n    - {id: 3, position: [2, 2, 2]}\n");
  std::string bomb = "name: bomb\nwalls:\n  a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    bomb += "  a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) bomb += std::string(k ? ", " : "") + "*a" + std::to_string(level - 1);
    bomb += "]\n";
  }
  testing::WriteFile(dir_ + "/bomb.yaml", bomb);
  const std::vector<Row> rows = {
      {"localize --data {data} --tag-z 0.3 --start 1e308,1e308 --out {dir}/o.csv", 2,
       R"(uwbsim: error: --start: expected x,y or x,y,z in metres, each in \[-1e5, 1e5\] m, got '1e308,1e308')", {"{dir}/o.csv"}},
      {"layout-check --scene office --anchors-file {dir}/far.yaml --method nwls --out {dir}/lc", 2,
       R"(uwbsim: error: .*/far\.yaml:4: anchor_layouts\.far\[1\]\.position\[0\]: expected a value in \[-1e5, 1e5\] m, got '1e6')",
       {"{dir}/lc"}},
      {"generate --scene {dir}/bomb.yaml --out {dir}/g.csv", 2,
       R"(uwbsim: error: .*/bomb\.yaml:3: YAML anchor '&a0' is not supported, expected every value written out)", {"{dir}/g.csv"}},
  };
  for (const Row& row : rows) Check(row);
}

// Item 9: past `ulimit -f` a write fails with EFBIG instead of SIGXFSZ killing the process without a word:
// one line, exit 2, and no temporary left (a resumable run keeps only its completed jobs).
TEST_F(ReliabilityCli, AnOutputPastUlimitFIsOneLineAndLeavesNoTemporary) {
  testing::WriteFile(dir_ + "/recipe.yaml", "runs:\n  - {scene: corridor, seeds: 1, duration_s: 30}\n");
  testing::WriteFile(dir_ + "/experiment.yaml",
                     "profiles:\n"
                     "  tiny: {train_duration_s: 20, test_duration_s: 20, hidden: 1x8, epochs: 2}\n"
                     "training:\n"
                     "  office: {scene: office, los: train_los, nlos: train_nlos}\n"
                     "feature_sets:\n"
                     "  all: {features: [rx, fp, rssd, std]}\n"
                     "tests: {t: {scene: corridor, layout: '5', trajectory: test}}\n"
                     "tables:\n"
                     "  - {id: A, training: office, feature_sets: [all], tests: [t]}\n");
  const std::vector<std::pair<std::string, std::string>> rows = {
      // (arguments, the output that must not exist)
      {"generate --scene corridor --duration 30 --out {dir}/out/g.csv", "{dir}/out/g.csv"},
      {"train --data {data} --features rx,fp,rssd --hidden 2x300 --epochs 1 --out {dir}/out/m.uwbmodel",
       "{dir}/out/m.uwbmodel"},
      {"dataset --quiet --recipe {dir}/recipe.yaml --out {dir}/out/ds", "{dir}/out/ds/manifest.json"},
      {"experiment --quiet --config {dir}/experiment.yaml --profile tiny --out {dir}/out/e", "{dir}/out/e/summary.json"},
  };
  for (const auto& [command, output] : rows) {
    ASSERT_EQ(testing::RunCommand("rm -rf " + ShellQuote(dir_ + "/out") + " && mkdir " + ShellQuote(dir_ + "/out"), nullptr), 0);
    const std::string err_file = dir_ + "/stderr.txt";
    // 64 KiB: more than every small file (a sidecar, a manifest), less than each command's main output.
    const std::string script = "ulimit -f 64; exec timeout 600 " + ShellQuote(bin_) + " " + Expand(command, dir_, data_) +
                               " >/dev/null 2>" + ShellQuote(err_file);
    std::string ignored;
    EXPECT_EQ(testing::RunCommand("bash -c " + ShellQuote(script), &ignored), 2) << command;
    const std::string err = testing::ReadFile(err_file);
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "expected exactly one stderr line: " << command << "\n" << err;
    EXPECT_TRUE(std::regex_match(err, std::regex("uwbsim: error: .*: write failed: File too large(; .*)?\n"))) << command << "\n" << err;
    EXPECT_FALSE(testing::FileExists(Expand(output, dir_, data_))) << command;
    std::string temporaries;
    testing::RunCommand("find " + ShellQuote(dir_ + "/out") + " -name '*.tmp.*'", &temporaries);
    EXPECT_EQ(temporaries, "") << command;
  }
}

// Issue "Reliability and ecosystem fixes", items 10, 14, 16, 17, 18 and 19: values and files that were
// accepted (or failed with exit 3, or late, or under a flag the user never passed) are refused up front,
// with exit 2 and one line naming the key, field or file:line.
TEST_F(ReliabilityCli, ParsingEdgesAreRefusedUpFrontNamingTheField) {
  const std::string gen = "generate --scene corridor --duration 2 ";
  const std::string train = "train --data {data} --features rx,fp,rssd ";
  std::string out;
  ASSERT_EQ(Run(gen + "--format linktrack --quiet --out " + dir_ + "/run.bin", &out), 0) << out;
  std::string scene = testing::ReadFile(testing::RepoPath("scenes/corridor.yaml"));
  scene.replace(scene.find("name: corridor"), 14, "name: corr\xff\xfeidor");
  testing::WriteFile(dir_ + "/bad_name.yaml", scene);
  testing::WriteFile(dir_ + "/long.yaml", "version: 1\nruns:\n  - scene: corridor\n    duration_s: 86401\n");
  testing::WriteFile(dir_ + "/fast.yaml", "version: 1\nruns:\n  - scene: corridor\n    rate_hz: 1e9\n");
  testing::WriteFile(dir_ + "/typo.yaml", "version: 1\nruns:\n  - scene: corridor\n    duration: 5\n");
  std::string experiment = testing::ReadFile(testing::RepoPath("tests/sharding/small_experiment.yaml"));
  experiment.replace(experiment.find("hidden: 1x8"), 11, "hidden: 33x8");
  testing::WriteFile(dir_ + "/deep.yaml", experiment);
  // A labelled log whose unused columns (for training) hold impossible values; and an anchor id of 256.
  std::string labelled = testing::ReadFile(data_);
  testing::WriteFile(dir_ + "/bad_truth.csv", labelled.substr(0, labelled.find('\n') + 1) + [&] {
    std::string row = labelled.substr(labelled.find('\n') + 1);
    row = row.substr(0, row.find('\n'));
    // true_range_m is the tenth column of uwbsim's schema.
    size_t at = 0;
    for (int k = 0; k < 9; ++k) at = row.find(',', at) + 1;
    return row.substr(0, at) + "-3" + row.substr(row.find(',', at)) + "\n";
  }());
  const std::vector<Row> rows = {
      // 10: every --set key has a range; numbers are decimal.
      {gen + "--set nlos_bias_scale=1e308 --out {dir}/g.csv", 2,
       R"(uwbsim: error: --set: nlos_bias_scale: expected a value in \[0, 100\], got 1e\+308)", {"{dir}/g.csv"}},
      {gen + "--set nlos_bias_scale=0x1 --out {dir}/g.csv", 2,
       R"(uwbsim: error: --set nlos_bias_scale=0x1: nlos_bias_scale: expected a number, got '0x1')", {"{dir}/g.csv"}},
      {gen + "--set anchor_offset.1=1e308 --out {dir}/g.csv", 2,
       R"(uwbsim: error: --set: anchor_offset\.1: expected a value in \[-100, 100\], got 1e\+308)", {"{dir}/g.csv"}},
      {gen + "--set material.concrete.relative_permittivity=1e308 --out {dir}/g.csv", 2,
       R"(uwbsim: error: --set material\.concrete\.relative_permittivity: expected a number in \[1, 100\], got '1e308')",
       {"{dir}/g.csv"}},
      // 14: exit 2, not 3.
      {"frames --in {dir}/run.bin --anchors {dir} --out {dir}/f.csv", 2, R"(uwbsim: error: .*: is a directory, expected a file)",
       {"{dir}/f.csv"}},
      {"generate --scene {dir}/bad_name.yaml --duration 2 --out {dir}/n.csv", 2,
       R"(uwbsim: error: .*bad_name\.yaml:5: name: expected UTF-8 text, got bytes that are not)",
       {"{dir}/n.csv", "{dir}/n.csv.meta.json"}},
      // 16: recipe and experiment limits at their file:line, before --out exists; unknown keys named as keys.
      {"dataset --recipe {dir}/long.yaml --out {dir}/d", 2,
       R"(uwbsim: error: .*long\.yaml:4: .*duration_s: expected seconds in \[0, 86400\].*)", {"{dir}/d"}},
      {"dataset --recipe {dir}/fast.yaml --out {dir}/d", 2,
       R"(uwbsim: error: .*fast\.yaml:4: .*rate_hz: expected a rate in \(0, 10000\] Hz.*)", {"{dir}/d"}},
      {"dataset --recipe {dir}/typo.yaml --out {dir}/d", 2,
       R"(uwbsim: error: .*typo\.yaml:4: .*duration_s, rate_hz.*)", {"{dir}/d"}},
      {"experiment --config {dir}/deep.yaml --profile tiny --out {dir}/e", 2,
       R"(uwbsim: error: .*deep\.yaml:\d+: profiles\.tiny\.hidden: expected at most 32 layers of 1\.\.4096 neurons, got 33x8)", {"{dir}/e"}},
      // 18: empty values, empty list items, a limit twice, a bad environment variable, a mistyped command.
      {train + "--hidden '' --out {dir}/m.uwbmodel", 2, R"(uwbsim: error: --hidden: expected a value, got an empty one)",
       {"{dir}/m.uwbmodel"}},
      {train + "--hidden 0 --out {dir}/m.uwbmodel", 2, R"(uwbsim: error: --hidden: expected LxN .*got '0')",
       {"{dir}/m.uwbmodel"}},
      {"train --data {data} --features rx, --out {dir}/m.uwbmodel", 2,
       R"(uwbsim: error: --features: expected a list separated by ',' without empty items, got 'rx,')", {"{dir}/m.uwbmodel"}},
      {"localize --data {data} --tag-z 0.3 --methods nwls, --out {dir}/o.csv", 2,
       R"(uwbsim: error: --methods: expected a list separated by ',' without empty items, got 'nwls,')", {"{dir}/o.csv"}},
      {gen + "--seed '' --out {dir}/g.csv", 2, R"(uwbsim: error: --seed: expected a value, got an empty one)", {"{dir}/g.csv"}},
      {"experiment --shard= --out {dir}/e", 2, R"(uwbsim: error: --shard: expected a value, got an empty one)", {"{dir}/e"}},
      {"layout-check --scene office --anchors default --zone-limit west_room:max_p95_m=1,max_p95_m=2 --out {dir}/lc", 2,
       R"(uwbsim: error: --zone-limit: zone west_room: 'max_p95_m' is given twice, expected each limit once)", {"{dir}/lc"}},
      {"generat --scene corridor --out {dir}/g.csv", 2,
       R"(uwbsim: error: unknown command 'generat' \(did you mean 'generate'\?\); see `uwbsim --help`)", {"{dir}/g.csv"}},
      {"nosuchcmd --help", 2, R"(uwbsim: error: unknown command 'nosuchcmd'; see `uwbsim --help`)", {}},
      // 19: the training read refuses what the others refuse.
      {"train --data {dir}/bad_truth.csv --features rx,fp,rssd --out {dir}/m.uwbmodel", 2,
       R"(uwbsim: error: .*bad_truth\.csv:2: column 'true_range_m': expected a value in \[0, 1e5\] m, got '-3')",
       {"{dir}/m.uwbmodel"}},
  };
  for (const Row& row : rows) Check(row);

  // 18: UWBSIM_NOTE_HOLD_S is a number of seconds, or the command is refused.
  std::string ignored;
  EXPECT_EQ(testing::RunCommand("( UWBSIM_NOTE_HOLD_S=nan " + ShellQuote(bin_) + " " + gen + "--out " + dir_ +
                                    "/h.csv >/dev/null 2>" + ShellQuote(dir_ + "/hold.txt") + " )",
                                &ignored),
            2);
  EXPECT_EQ(testing::ReadFile(dir_ + "/hold.txt"),
            "uwbsim: error: UWBSIM_NOTE_HOLD_S: expected a number of seconds >= 0, got 'nan'\n");
  EXPECT_FALSE(testing::FileExists(dir_ + "/h.csv"));

  // 17: a relative path whose first folder is named like a flag stays the path in the message.
  ASSERT_EQ(testing::RunCommand("cd " + ShellQuote(dir_) + " && mkdir -p data out && ( " + ShellQuote(bin_) +
                                    " train --data data/x.csv --features rx,fp,rssd --out out/m.uwbmodel >/dev/null 2>" +
                                    "path.txt )",
                                &ignored),
            2);
  const std::string path_error = testing::ReadFile(dir_ + "/path.txt");
  EXPECT_EQ(path_error.rfind("uwbsim: error: data/x.csv", 0), 0u) << path_error;
  EXPECT_EQ(path_error.find("--data/"), std::string::npos) << path_error;
}

TEST_F(ReliabilityCli, ANoteBeforeAFailureIsDroppedAndQuietSilencesLinkTrack) {
  // A LinkTrack log without run metadata: localize prints the decoder's summary as a note, then fails for
  // want of the tag height. Only the error reaches stderr.
  std::string err;
  ASSERT_EQ(RunSplit("generate --scene corridor --duration 2 --format linktrack --quiet --out " + dir_ + "/run.bin", &err), 0)
      << err;
  EXPECT_EQ(err, "") << "--quiet prints nothing, not even the LinkTrack frame count";
  std::remove((dir_ + "/run.bin.meta.json").c_str());
  Check({"localize --data {dir}/run.bin --out {dir}/o.csv", 2, R"(uwbsim: error: .*)", {"{dir}/o.csv"}});
  // Past the hold time (here 0 s) notes stream live, so a long run's log shows its progress; the error is
  // still the last line.
  std::string ignored;
  EXPECT_EQ(testing::RunCommand("( UWBSIM_NOTE_HOLD_S=0 " + ShellQuote(bin_) + " localize --data " + dir_ + "/run.bin --out " +
                                    dir_ + "/o.csv >/dev/null 2>" + ShellQuote(dir_ + "/streamed.txt") + " )", &ignored),
            2);
  const std::string streamed = testing::ReadFile(dir_ + "/streamed.txt");
  EXPECT_NE(streamed.find("LinkTrack NodeFrame2:"), std::string::npos) << streamed;
  EXPECT_EQ(streamed.rfind("uwbsim: error: ", std::string::npos), streamed.find('\n', streamed.find("LinkTrack")) + 1)
      << "the error is the last line: " << streamed;
  EXPECT_FALSE(testing::FileExists(dir_ + "/o.csv"));
  // On success the held notes are printed.
  std::string out;
  ASSERT_EQ(Run("localize --data " + dir_ + "/run.bin --tag-z 0.8 --out " + dir_ + "/o.csv", &out), 0) << out;
  EXPECT_NE(out.find("LinkTrack NodeFrame2:"), std::string::npos) << out;
}

// A name with control characters (an escape sequence, a line break) in a note is escaped as \xNN, as errors
// escape it: the terminal gets no raw escape sequence, and the note stays one line. generate, localize and
// classify name their files in their last line; the sweep of a killed run's temporaries names its folder.
TEST_F(ReliabilityCli, ControlCharactersInNamesAreEscapedInNotes) {
  const std::string odd = dir_ + "/a\x1b[31m\nb";  // ESC [31m (red), then a line break
  ASSERT_EQ(::mkdir(odd.c_str(), 0755), 0);
  const std::string run = odd + "/run.csv";
  std::string out;
  ASSERT_EQ(Run("generate --scene corridor --duration 3 --out " + ShellQuote(run), &out), 0) << out;
  const std::string escaped = dir_ + "/a\\x1b[31m\\x0ab";
  // generate's summary is several lines: each is escaped, and its own line breaks stay.
  EXPECT_NE(out.find("\n  ticks "), std::string::npos) << out;
  EXPECT_NE(out.find("\n  wrote " + escaped + "/run.csv in "), std::string::npos) << out;
  ASSERT_EQ(Run("localize --data " + ShellQuote(run) + " --out " + ShellQuote(odd + "/fix.csv"), &out), 0) << out;
  EXPECT_NE(out.find("localize: " + escaped + "/run.csv: "), std::string::npos) << out;
  EXPECT_NE(out.find("; wrote " + escaped + "/fix.csv\n"), std::string::npos) << out;
  ASSERT_EQ(Run("train --data " + ShellQuote(run) + " --features rx,fp,rssd --hidden 1x4 --epochs 1 --out " +
                    ShellQuote(odd + "/m.uwbmodel"), &out), 0) << out;
  // A killed run's temporary in that folder: the next run's sweep names the folder, escaped.
  testing::WriteFile(odd + "/.c.csv.tmp." + core::TemporaryHostName() + ".2147483646.0", "half");
  std::string err;
  ASSERT_EQ(RunSplit("classify --model " + ShellQuote(odd + "/m.uwbmodel") + " --data " + ShellQuote(run) + " --out " +
                         ShellQuote(odd + "/c.csv"), &err), 0) << err;
  EXPECT_NE(err.find("classified "), std::string::npos) << err;
  EXPECT_NE(err.find(" rows with " + escaped + "/m.uwbmodel ("), std::string::npos) << err;
  EXPECT_NE(err.find("removed 1 stale temp file of killed runs in " + escaped + "\n"), std::string::npos) << err;
  EXPECT_EQ(err.find('\x1b'), std::string::npos) << "a raw escape character reached stderr: " << err;
  // The stdout lines that name the files written escape them too.
  ASSERT_EQ(Run("export --model " + ShellQuote(odd + "/m.uwbmodel") + " --out " + ShellQuote(odd + "/m.onnx"), &out), 0)
      << out;
  EXPECT_NE(out.find("wrote " + escaped + "/m.onnx ("), std::string::npos) << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << "a raw escape character reached stdout: " << out;
}

TEST_F(ReliabilityCli, ANetworkBeyondUlimitVIsRefusedBeforeTraining) {
  // An address-space limit (ulimit -v, 1.5 GB) far below the machine's memory: the 8x4096 network (~2.7 GB
  // with its gradients and Adam's moments) fits MemAvailable but not the address space left under the
  // limit, so it is refused up front (exit 2), not by a failed allocation (exit 3, "out of memory").
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of shadow address space at start-up, which no ulimit -v allows:
  // the uninstrumented build (scripts/test.sh, the first half of .ci/run) runs this test.
  GTEST_SKIP() << "ulimit -v cannot be combined with AddressSanitizer";
#endif
  const std::string err_file = dir_ + "/stderr.txt";
  std::string ignored;
  const int rc = testing::RunCommand("( ulimit -v 1500000; exec " + ShellQuote(bin_) + " train --data " + data_ +
                                         " --features rx,fp,rssd --hidden 8x4096 --threads 1 --epochs 1 --out " + dir_ +
                                         "/m.uwbmodel >/dev/null 2>" + ShellQuote(err_file) + " )",
                                     &ignored);
  EXPECT_EQ(rc, 2);
  const std::string err = testing::ReadFile(err_file);
  EXPECT_TRUE(std::regex_match(
      err, std::regex(R"(uwbsim: error: train: the 8x4096 network with batches of \d+: needs about [\d.]+ GB of memory, )"
                      R"(but only [\d.]+ [kMG]?B are available \(ulimit -v\)\n)")))
      << err;
  EXPECT_FALSE(testing::FileExists(dir_ + "/m.uwbmodel"));
}

// Item 2: a render whose upper bound exceeds the output's free space is refused before the first frame.
// The largest the flags allow (10 minutes of data at --fps 240 and --speed 0.01: about 1.4e7 frames of
// 8192x8192) needs petabytes, more than any disk the test runs on; a PNG folder is checked as a video is.
TEST_F(ReliabilityCli, AVideoLargerThanTheDiskIsRefusedBeforeTheFirstFrame) {
  std::string out;
  ASSERT_EQ(Run("generate --scene corridor --duration 600 --rate 1 --quiet --out " + dir_ + "/run.csv", &out), 0) << out;
  const std::string render = "render --scene corridor --data {dir}/run.csv --size 8192x8192 --fps 240 --speed 0.01 ";
  for (const std::string& target : {std::string("v.mp4"), std::string("frames")}) {
    Check({render + "--out {dir}/" + target, 2,
           R"(uwbsim: error: --out: 14\d{6} frames of 8192x8192 \((H\.264|PNG)\) needs about [\d.]+ [PE]B, but only )"
           R"([\d.]+ [kMGTPE]?B are free on the file system of '.*/)" + target + "'",
           {"{dir}/" + target, "{dir}/v_frames"}});
  }
}

TEST_F(ReliabilityCli, TheLargestSeedRunsAsItself) {
  std::string out;
  ASSERT_EQ(Run("generate --scene corridor --duration 1 --seed 18446744073709551615 --quiet --out " + dir_ + "/g.csv", &out),
            0)
      << out;
  EXPECT_NE(testing::ReadFile(dir_ + "/g.csv.meta.json").find("18446744073709551615"), std::string::npos);
}

TEST_F(ReliabilityCli, ABatchBeyondTheRowsIsOneBatchOfAllAndSaysSo) {
  std::string out;
  ASSERT_EQ(Run("train --data " + data_ + " --features rx,fp,rssd --hidden 1x4 --epochs 1 --batch 100000 --out " + dir_ +
                    "/m.uwbmodel",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("train: batch 100000 is more than the 480 training rows: each epoch is one batch of all of them"),
            std::string::npos)
      << out;
}

TEST_F(ReliabilityCli, ClassifyOnOneClassPrintsUndefinedMetrics) {
  std::string out;
  ASSERT_EQ(Run("train --data " + data_ + " --features rx,fp,rssd --hidden 1x4 --epochs 1 --out " + dir_ + "/m.uwbmodel", &out),
            0)
      << out;
  // Only the LOS rows of the log.
  const core::MeasurementLog log = model::testing::SeparableLog(600, 3);
  core::MeasurementCsvWriter writer(dir_ + "/los.csv");
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    if (log.truth[i].los == 1) writer.Write(log.measurements[i], log.truth[i]);
  }
  writer.Commit();
  ASSERT_EQ(Run("classify --model " + dir_ + "/m.uwbmodel --data " + dir_ + "/los.csv --out " + dir_ + "/p.csv", &out), 0)
      << out;
  EXPECT_NE(out.find("ROC AUC   undefined (no NLOS rows)"), std::string::npos) << out;
  EXPECT_EQ(out.find("ROC AUC   0.5000"), std::string::npos) << out;
}

}  // namespace
}  // namespace uwb

// pipeline/preflight.h: output paths checked before work, and output folders removed when a command fails.
#include "pipeline/preflight.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline {
namespace {

namespace fs = std::filesystem;

// The message CheckOutputFile/CheckOutputDir throws for `path`, or "" when it accepts it.
template <typename Check>
std::string Refusal(Check check, const std::string& path) {
  try {
    check(path, "--out");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

const auto kFile = [](const std::string& p, const std::string& f) { CheckOutputFile(p, f); };
const auto kFileInNewDir = [](const std::string& p, const std::string& f) { CheckOutputFile(p, f, Parent::kCreated); };
const auto kDir = [](const std::string& p, const std::string& f) { CheckOutputDir(p, f); };

TEST(Preflight, AnOutputFileNeedsAnExistingWritableFolder) {
  const std::string dir = testing::MakeTempDir();
  EXPECT_EQ(Refusal(kFile, dir + "/a.csv"), "");
  EXPECT_EQ(Refusal(kFile, "/dev/null"), "");
  EXPECT_EQ(Refusal(kFile, "/nonexistent/a.csv"),
            "--out: cannot write '/nonexistent/a.csv': the directory '/nonexistent' does not exist");
  EXPECT_EQ(Refusal(kFile, dir), "--out: cannot write '" + dir + "': it is a directory");
  EXPECT_EQ(Refusal(kFile, "/proc/1/a.csv"), "--out: cannot write '/proc/1/a.csv': the directory '/proc/1' is not a writable directory");
  // A writer that creates its folders needs only a writable ancestor.
  EXPECT_EQ(Refusal(kFileInNewDir, dir + "/new/sub/a.yaml"), "");
  EXPECT_NE(Refusal(kFileInNewDir, "/proc/1/new/a.yaml"), "");
}

TEST(Preflight, AnOutputFolderExistsWritableOrCanBeCreated) {
  const std::string dir = testing::MakeTempDir();
  EXPECT_EQ(Refusal(kDir, dir), "");
  EXPECT_EQ(Refusal(kDir, dir + "/new/sub"), "");
  testing::WriteFile(dir + "/file", "x");
  EXPECT_EQ(Refusal(kDir, dir + "/file"), "--out: cannot write '" + dir + "/file': it is not a writable directory");
  EXPECT_EQ(Refusal(kDir, dir + "/file/sub"),
            "--out: cannot write '" + dir + "/file/sub': cannot create it in '" + dir + "/file' (not a writable directory)");
}

// The message CheckOutputsDistinct throws, or "" when it accepts the paths.
std::string Collision(const std::vector<PathUse>& inputs, const std::vector<PathUse>& outputs) {
  try {
    CheckOutputsDistinct(inputs, outputs);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Preflight, AnOutputThatIsAnInputByAnyNameIsRefused) {
  const std::string d = testing::MakeTempDir();
  testing::WriteFile(d + "/a.csv", "x");
  fs::create_directories(d + "/sub");
  fs::create_symlink(d + "/a.csv", d + "/soft.csv");
  fs::create_hard_link(d + "/a.csv", d + "/hard.csv");
  fs::create_directory_symlink(d, d + "/dirlink");
  const std::string refused = "--out: '" + d + "/a.csv' is the input of --data ('" + d +
                              "/a.csv'): writing it would destroy it, expected another path";
  EXPECT_EQ(Collision({{d + "/a.csv", "--data"}}, {{d + "/a.csv", "--out"}}), refused);
  for (const std::string& same : {d + "/./a.csv", d + "/sub/../a.csv", d + "/soft.csv", d + "/hard.csv",
                                  d + "/dirlink/a.csv", d + "//a.csv"}) {
    EXPECT_NE(Collision({{d + "/a.csv", "--data"}}, {{same, "--out"}}), "") << same;
    EXPECT_NE(Collision({{same, "--data"}}, {{d + "/a.csv", "--out"}}), "") << same;
  }
  EXPECT_EQ(Collision({{d + "/a.csv", "--data"}}, {{d + "/b.csv", "--out"}}), "");
  // Nothing to destroy: an input that does not exist (a built-in scene's name), empty paths, "-".
  EXPECT_EQ(Collision({{d + "/none.yaml", "--scene"}, {"", "--model"}}, {{d + "/none.yaml", "--out"}, {"", "--summary"}}), "");
  EXPECT_EQ(Collision({{"-", "--data"}}, {{"-", "--out"}}), "");
}

TEST(Preflight, TwoOutputsOfOnePathAreRefusedButDevicesMayTakeSeveral) {
  const std::string d = testing::MakeTempDir();
  EXPECT_EQ(Collision({}, {{d + "/r.csv", "--out"}, {d + "/./r.csv", "--summary"}}),
            "--summary: '" + d + "/./r.csv' is also the output of --out ('" + d + "/r.csv'), expected a path of its own");
  EXPECT_EQ(Collision({}, {{"/dev/null", "--out"}, {"/dev/null", "--summary"}}), "");
  EXPECT_EQ(Collision({{"/dev/null", "--data"}}, {{"/dev/null", "--out"}}), "");
}

TEST(Preflight, AnOutputTreeCoversEverythingBelowIt) {
  const std::string d = testing::MakeTempDir();
  testing::WriteFile(d + "/plan.yaml", "x");
  fs::create_directories(d + "/out/runs/deep");
  testing::WriteFile(d + "/out/runs/deep/c.yaml", "x");
  testing::WriteFile(d + "/out/notes.md", "x");
  const std::vector<PathUse> out = FolderOutputs(d + "/out", "--out", {"summary.json", "runs/"});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].tree);
  EXPECT_TRUE(out[1].tree);
  EXPECT_EQ(Collision({{d + "/out/runs/deep/c.yaml", "--config"}}, out),
            "--out: '" + d + "/out/runs' is the input of --config ('" + d +
                "/out/runs/deep/c.yaml'): writing it would destroy it, expected another path");
  // What the command does not write in its folder is safe there, and a name that only starts like a tree's.
  testing::WriteFile(d + "/out/runs2", "x");
  EXPECT_EQ(Collision({{d + "/out/notes.md", "--config"}, {d + "/out/runs2", "--model"}, {d + "/plan.yaml", "--a"}}, out), "");
  EXPECT_NE(Collision({}, Uses({out, {{d + "/out/runs/x.json", "--json"}}})), "");
  EXPECT_NE(Collision({}, Uses({out, {{d + "/out/summary.json", "--json"}}})), "");
}

TEST(Preflight, AnOutputInsideAnInputTreeIsRefusedButTheTreeItselfMayBeWritten) {
  const std::string d = testing::MakeTempDir();
  fs::create_directories(d + "/part1");
  const PathUse input{d + "/part1", "inputs", /*tree=*/true};
  EXPECT_EQ(Collision({input}, {{d + "/part1/merged", "--out"}}),
            "--out: '" + d + "/part1/merged' is inside the input folder of inputs ('" + d +
                "/part1'): writing it would change that input, expected a path outside it");
  EXPECT_EQ(Collision({input}, {{d + "/part1", "--out"}}), "");
  EXPECT_EQ(Collision({input}, {{d + "/part2", "--out"}}), "");
}

TEST(Preflight, AnOutputMayNotBeAnotherFilesSidecar) {
  const std::string d = testing::MakeTempDir();
  testing::WriteFile(d + "/b.csv", "x");
  EXPECT_EQ(Collision({}, {{d + "/b.csv.meta.json", "--out"}}),
            "--out: '" + d + "/b.csv.meta.json' is the run metadata of '" + d +
                "/b.csv', another file's sidecar: writing it would destroy it, expected another path");
  EXPECT_NE(Collision({}, {{d + "/b.csv.anchors.yaml", "--out"}}), "");
  // Its own output's sidecar is written with it; a sidecar of nothing is a plain file.
  EXPECT_EQ(Collision({}, Uses({{{d + "/b.csv", "--out"}}, Sidecars(d + "/b.csv", "--out")})), "");
  EXPECT_EQ(Collision({}, {{d + "/c.csv.meta.json", "--out"}}), "");
  // An input's sidecar is an input.
  testing::WriteFile(d + "/b.csv.meta.json", "{}");
  EXPECT_EQ(Collision(Uses({{{d + "/b.csv", "--data"}}, Sidecars(d + "/b.csv", "--data")}), {{d + "/b.csv.meta.json", "--out"}}),
            "--out: '" + d + "/b.csv.meta.json' is the input of --data's run metadata ('" + d +
                "/b.csv.meta.json'): writing it would destroy it, expected another path");
}

TEST(Preflight, AFailedCommandLeavesNoFolderItCreatedAndKeepsOneThatExisted) {
  const std::string dir = testing::MakeTempDir();
  try {
    OutputDir out(dir + "/new/sub", "--out");
    out.Create();
    testing::WriteFile(dir + "/new/sub/half.png", "x");
    throw std::runtime_error("the figure failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(testing::FileExists(dir + "/new")) << "the topmost folder Create() made is removed";
  {
    OutputDir out(dir, "--out");
    out.Create();
  }
  EXPECT_TRUE(testing::FileExists(dir)) << "a folder that existed before is never removed";
  {
    OutputDir out(dir + "/kept", "--out");
    out.Create();
    out.Keep();
  }
  EXPECT_TRUE(testing::FileExists(dir + "/kept"));
}

TEST(Preflight, SizesAreCheckedAgainstWhatTheMachineHas) {
  EXPECT_GT(FreeDiskBytes(testing::MakeTempDir()), 0.0);
  EXPECT_GT(MemoryLeft().bytes, 0.0);
  EXPECT_EQ(FormatBytes(1.5e9), "1.5 GB");
  EXPECT_EQ(FormatBytes(999), "999 bytes");
  EXPECT_NO_THROW(CheckMemory(1.0, "job"));
  EXPECT_THROW(CheckMemory(1e30, "job"), core::InputError);
  EXPECT_NO_THROW(CheckDiskSpace(1.0, "/tmp/x", "--out", "a run"));
  EXPECT_THROW(CheckDiskSpace(1e30, "/tmp/x", "--out", "a run"), core::InputError);
}

}  // namespace
}  // namespace uwb::pipeline

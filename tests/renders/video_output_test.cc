#include "renders/video_output.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/find_executable.h"
#include "renders/frame_renderer.h"
#include "tests/renders/test_scene.h"
#include "tests/testing/testing.h"

namespace uwb::renders {
namespace {

std::string Ffprobe(const std::string& args) {
  std::string out;
  uwb::testing::RunCommand("ffprobe -v error " + args, &out);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

VideoOptions SmallVideo() {
  VideoOptions o;
  o.width_px = 320;
  o.height_px = 240;
  o.fps = 30;
  o.preset = "ultrafast";
  return o;
}

TEST(FrameSink, EncodesATwoSecondMp4ThatFfprobeReads) {
  std::string ffmpeg, ffprobe;
  if (!core::FindExecutable("ffmpeg", &ffmpeg) || !core::FindExecutable("ffprobe", &ffprobe)) {
    UWB_SKIP_OR_FAIL_UNDER_CI("ffmpeg/ffprobe not on PATH (Debian package ffmpeg): MP4 encoding not tested");
  }
  const std::string dir = uwb::testing::MakeTempDir();
  const std::string out = dir + "/run.mp4";
  RenderOptions ro;
  ro.width_px = 320;
  ro.height_px = 240;
  ro.view = View::k3d;
  auto renderer = MakeFrameRenderer(ro, testing::SmallScene());
  std::string note;
  auto sink = OpenFrameSink(out, SmallVideo(), &note);
  EXPECT_TRUE(note.empty()) << note;
  core::FrameSnapshot frame = testing::SmallFrame();
  for (int i = 0; i < 60; ++i) {
    frame.t_s = i / 30.0;
    frame.X_WR.translation().x() = 3.0 + 0.03 * i;
    sink->Write(renderer->Render(frame, FrameText{}).data());
    EXPECT_FALSE(uwb::testing::FileExists(out)) << "the final name appeared before Commit()";
  }
  sink->Commit();
  ASSERT_TRUE(uwb::testing::FileExists(out));
  EXPECT_EQ(sink->frames_written(), 60);
  EXPECT_EQ(uwb::testing::ListDir(dir).size(), 1u) << "temporary files left beside the video";
  const std::string stream =
      Ffprobe("-select_streams v:0 -count_frames -show_entries stream=codec_name,width,height,pix_fmt,nb_read_frames "
              "-of default=noprint_wrappers=1 '" + out + "'");
  EXPECT_NE(stream.find("codec_name=h264"), std::string::npos) << stream;
  EXPECT_NE(stream.find("width=320"), std::string::npos) << stream;
  EXPECT_NE(stream.find("height=240"), std::string::npos) << stream;
  EXPECT_NE(stream.find("pix_fmt=yuv420p"), std::string::npos) << stream;
  EXPECT_NE(stream.find("nb_read_frames=60"), std::string::npos) << stream;
  const double duration = std::atof(Ffprobe("-show_entries format=duration -of csv=p=0 '" + out + "'").c_str());
  EXPECT_NEAR(duration, 2.0, 0.05);
}

TEST(FrameSink, AbandonedVideoLeavesNothingUnderTheFinalName) {
  std::string ffmpeg;
  if (!core::FindExecutable("ffmpeg", &ffmpeg)) UWB_SKIP_OR_FAIL_UNDER_CI("ffmpeg not on PATH (Debian package ffmpeg)");
  const std::string dir = uwb::testing::MakeTempDir();
  const std::string out = dir + "/partial.mp4";
  {
    std::string note;
    auto sink = OpenFrameSink(out, SmallVideo(), &note);
    const std::vector<std::uint8_t> grey(320 * 240 * 4, 128);
    for (int i = 0; i < 10; ++i) sink->Write(grey.data());
    // Destroyed without Commit(), as when a later frame throws.
  }
  EXPECT_FALSE(uwb::testing::FileExists(out));
  EXPECT_TRUE(uwb::testing::ListDir(dir).empty()) << uwb::testing::ListDir(dir).front();
}

TEST(FrameSink, WithoutFfmpegWritesNumberedPngsInstead) {
  const std::string dir = uwb::testing::MakeTempDir();
  VideoOptions o = SmallVideo();
  o.ffmpeg = "/nonexistent/ffmpeg";
  std::string note;
  auto sink = OpenFrameSink(dir + "/run.mp4", o, &note);
  EXPECT_NE(note.find("ffmpeg not found"), std::string::npos) << note;
  EXPECT_NE(note.find("run_frames"), std::string::npos) << note;
  const std::vector<std::uint8_t> grey(320 * 240 * 4, 200);
  for (int i = 0; i < 3; ++i) sink->Write(grey.data());
  EXPECT_FALSE(uwb::testing::FileExists(dir + "/run_frames")) << "frames directory visible before Commit()";
  sink->Commit();
  EXPECT_EQ(sink->final_path(), dir + "/run_frames");
  const auto names = uwb::testing::ListDir(dir + "/run_frames");
  EXPECT_EQ(names.size(), 3u);
  EXPECT_TRUE(uwb::testing::FileExists(dir + "/run_frames/frame_000002.png"));
  const std::string png = uwb::testing::ReadFile(dir + "/run_frames/frame_000000.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_FALSE(uwb::testing::FileExists(dir + "/run.mp4"));
}

TEST(FrameSink, RejectsBadOptionsAndOutputs) {
  struct Row {
    int w, h;
    double fps;
    std::string out;
    std::string expect;
  };
  const std::string dir = uwb::testing::MakeTempDir();
  const Row rows[] = {
      {0, 240, 30, dir + "/a.mp4", "size"},
      {100000, 240, 30, dir + "/a.mp4", "size"},
      {321, 240, 30, dir + "/a.mp4", "even"},
      {320, 240, 0, dir + "/a.mp4", "fps"},
      {320, 240, 30, "/nonexistent_dir/a.mp4", "cannot write"},
      {320, 240, 30, dir + "/a.png", "render a snapshot instead"},
      {320, 240, 30, "", "out: expected FILE.mp4 or a directory"},
  };
  for (const Row& r : rows) {
    VideoOptions o = SmallVideo();
    o.width_px = r.w;
    o.height_px = r.h;
    o.fps = r.fps;
    std::string note;
    try {
      OpenFrameSink(r.out, o, &note);
      ADD_FAILURE() << "accepted " << r.w << "x" << r.h << " fps " << r.fps << " " << r.out;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(r.expect), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(uwb::testing::ListDir(dir).empty());
}

// A shell script standing in for ffmpeg at <dir>/<name>: reads all frames, then runs `body` ("$out" is the
// output path ffmpeg was given, its last argument).
std::string FakeFfmpeg(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string path = dir + "/" + name;
  uwb::testing::WriteFile(path, "#!/bin/sh\nfor a; do out=$a; done\ncat > /dev/null\n" + body + "\n");
  ::chmod(path.c_str(), 0755);
  return path;
}

// Opens a sink into `out`, writes `frames` grey frames and commits; returns the InputError's message, or ""
// when Commit() succeeded.
std::string CommitError(const std::string& out, const VideoOptions& o, int frames) {
  std::string note;
  auto sink = OpenFrameSink(out, o, &note);
  const std::vector<std::uint8_t> grey(static_cast<size_t>(o.width_px) * o.height_px * 4, 128);
  try {
    for (int i = 0; i < frames; ++i) sink->Write(grey.data());
    sink->Commit();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameSink, FfmpegErrorLineWithExitZeroFailsAndKeepsItsLog) {
  // ffmpeg 5.1 on a full disk: "Error writing trailer of ...: File too large", and exit code 0.
  const std::string bin = uwb::testing::MakeTempDir(), dir = uwb::testing::MakeTempDir();
  VideoOptions o = SmallVideo();
  o.ffmpeg = FakeFfmpeg(bin, "ffmpeg", "echo \"Error writing trailer of $out: File too large\" >&2\nexit 0");
  const std::string out = dir + "/run.mp4";
  const std::string message = CommitError(out, o, 3);
  const std::string log = out + ".ffmpeg.log";
  const std::string prefix = out + ": ffmpeg failed (exit 0): Error writing trailer of " + dir + "/.run.mp4.tmp.";
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
  const std::string suffix = ".mp4: File too large (ffmpeg's log: " + log + ")";
  EXPECT_EQ(message.substr(message.size() - std::min(message.size(), suffix.size())), suffix) << message;
  EXPECT_FALSE(uwb::testing::FileExists(out));
  EXPECT_EQ(uwb::testing::ListDir(dir), std::vector<std::string>{"run.mp4.ffmpeg.log"});
  EXPECT_NE(uwb::testing::ReadFile(log).find("File too large"), std::string::npos);
}

TEST(FrameSink, UnplayableVideoFromAnEncoderThatClaimsSuccessIsRefused) {
  const std::string bin = uwb::testing::MakeTempDir();
  std::string ffprobe;
  const bool have_ffprobe = core::FindExecutable("ffprobe", &ffprobe);
  struct Row {
    std::string body, ffprobe, expect;
  };
  // An mdat box with no moov: what a trailer that was never written leaves.
  const std::string mdat_only = "printf '\\000\\000\\000\\020mdat12345678' > \"$out\"";
  const std::vector<Row> rows = {
      {"printf junk > \"$out\"", "", "ffmpeg wrote an unplayable video: it ends inside a box header"},
      {mdat_only, "", "ffmpeg wrote an unplayable video: it has no moov atom (the index a player needs)"},
      {"printf '\\000\\000\\000\\100moov' > \"$out\"", "", "ffmpeg wrote an unplayable video: its last box is cut short at byte 0"},
      {mdat_only, have_ffprobe ? "ffprobe" : "", have_ffprobe ? "ffmpeg wrote an unplayable video: ffprobe cannot read it"
                                                              : "it has no moov atom"},
  };
  for (const Row& row : rows) {
    const std::string dir = uwb::testing::MakeTempDir();
    VideoOptions o = SmallVideo();
    o.ffmpeg = FakeFfmpeg(bin, "ffmpeg", row.body);
    o.ffprobe = row.ffprobe;
    const std::string out = dir + "/run.mp4";
    const std::string message = CommitError(out, o, 2);
    EXPECT_EQ(message.rfind(out + ": " + row.expect, 0), 0u) << message;
    EXPECT_NE(message.find(" (ffmpeg's log: " + out + ".ffmpeg.log)"), std::string::npos) << message;
    EXPECT_FALSE(uwb::testing::FileExists(out)) << row.body;
    EXPECT_EQ(uwb::testing::ListDir(dir), std::vector<std::string>{"run.mp4.ffmpeg.log"}) << row.body;
  }
}

TEST(FrameSink, WrongFrameCountIsRefusedWhenFfprobeIsThere) {
  std::string ffmpeg, ffprobe;
  if (!core::FindExecutable("ffmpeg", &ffmpeg) || !core::FindExecutable("ffprobe", &ffprobe)) {
    UWB_SKIP_OR_FAIL_UNDER_CI("ffmpeg/ffprobe not on PATH (Debian package ffmpeg)");
  }
  // A real, playable MP4 of 5 frames, where 8 were written.
  const std::string bin = uwb::testing::MakeTempDir(), dir = uwb::testing::MakeTempDir();
  VideoOptions o = SmallVideo();
  o.ffmpeg = FakeFfmpeg(bin, "ffmpeg", "exec " + ffmpeg + " -v error -nostdin -y -f lavfi -i testsrc=size=320x240:rate=30 "
                                       "-frames:v 5 -c:v libx264 -preset ultrafast -f mp4 \"$out\"");
  const std::string out = dir + "/run.mp4";
  EXPECT_EQ(CommitError(out, o, 8),
            out + ": ffmpeg wrote an unplayable video: ffprobe counts 5 frames in it, 8 were written (ffmpeg's log: " +
                out + ".ffmpeg.log)");
  EXPECT_FALSE(uwb::testing::FileExists(out));
}

TEST(FrameSink, UnwritableOutputFolderIsNamedAsTheProblem) {
  // Not "ffmpeg: cannot start /usr/bin/ffmpeg: Permission denied": the folder is what cannot be written.
  for (const std::string ffmpeg : {"ffmpeg", "/nonexistent/ffmpeg"}) {  // the MP4 and the PNG fallback
    VideoOptions o = SmallVideo();
    o.ffmpeg = ffmpeg;
    std::string note;
    try {
      OpenFrameSink("/sys/v.mp4", o, &note);
      ADD_FAILURE() << "opened /sys/v.mp4";
    } catch (const core::InputError& e) {
      // open() says "Permission denied"; mkdir() in /sys says "Operation not permitted" to root.
      const std::string message = e.what();
      EXPECT_TRUE(message == "out: cannot write to /sys: Permission denied" ||
                  message == "out: cannot write to /sys: Operation not permitted") << message;
    }
  }
}

TEST(Mp4Structure, FinishedVideoPassesAndCutShortOrIndexlessOnesDoNot) {
  std::string ffmpeg;
  if (!core::FindExecutable("ffmpeg", &ffmpeg)) UWB_SKIP_OR_FAIL_UNDER_CI("ffmpeg not on PATH (Debian package ffmpeg)");
  const std::string dir = uwb::testing::MakeTempDir();
  const std::string mp4 = dir + "/ok.mp4";
  std::string log;
  ASSERT_EQ(uwb::testing::RunCommand(ffmpeg + " -v error -nostdin -y -f lavfi -i testsrc=size=160x120:rate=10 -frames:v 5 "
                                     "-c:v libx264 -preset ultrafast -movflags +faststart " + mp4, &log), 0) << log;
  EXPECT_EQ(Mp4StructureProblem(mp4), "");
  const std::string bytes = uwb::testing::ReadFile(mp4);
  uwb::testing::WriteFile(dir + "/cut.mp4", bytes.substr(0, bytes.size() - 10));
  EXPECT_NE(Mp4StructureProblem(dir + "/cut.mp4").find("cut short"), std::string::npos);
  EXPECT_EQ(Mp4StructureProblem(dir + "/missing.mp4"), "cannot be read");
}

TEST(WritePng, WritesAReadablePngAtomically) {
  const std::string dir = uwb::testing::MakeTempDir();
  const std::vector<std::uint8_t> rgba(16 * 16 * 4, 255);
  WritePngAtomically(dir + "/x.png", rgba.data(), 16, 16);
  const std::string png = uwb::testing::ReadFile(dir + "/x.png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(uwb::testing::ListDir(dir).size(), 1u);
  EXPECT_THROW(WritePngAtomically("/nonexistent_dir/x.png", rgba.data(), 16, 16), core::InputError);
}

}  // namespace
}  // namespace uwb::renders

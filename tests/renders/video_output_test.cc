#include "renders/video_output.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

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

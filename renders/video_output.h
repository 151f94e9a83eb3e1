#pragma once
// Where rendered frames go: an H.264 MP4 through ffmpeg, or numbered PNGs in a directory. Every output
// appears under its final name only when complete (write to a temporary name, rename on Commit()).
#include <cstdint>
#include <memory>
#include <string>

namespace uwb::renders {

struct VideoOptions {
  int width_px = 1280;
  int height_px = 720;
  double fps = 30.0;               // frames per second of the output; 1..240
  std::string ffmpeg = "ffmpeg";   // name on PATH or a path
  // Checks the finished MP4 (frame count and duration) before it takes its final name: a name on PATH or a
  // path. When it is empty or not found, the MP4's boxes are checked instead (whole, with a moov atom).
  std::string ffprobe = "ffprobe";
  std::string preset = "veryfast"; // x264 preset: speed against size
  int crf = 23;                    // x264 quality, 0..51 (lower is better)
  bool IsValid(std::string* why) const;
};

// Receives RGBA8 frames (width*height*4 bytes, top row first).
class FrameSink {
 public:
  virtual ~FrameSink() = default;  // an uncommitted sink removes everything it wrote
  // Appends one frame. Throws core::InputError when the encoder fails (its last output in the message).
  virtual void Write(const std::uint8_t* rgba) = 0;
  // Finishes and moves the output onto its final name. Throws core::InputError on failure.
  virtual void Commit() = 0;
  // The final path (file or directory) this sink produces.
  virtual const std::string& final_path() const = 0;
  virtual long frames_written() const = 0;
};

// Opens the sink for `out_path`:
//  - "*.mp4": ffmpeg (libx264, yuv420p) into a temporary file beside it. Commit() fails when ffmpeg exits
//    non-zero, prints any error line (ffmpeg 5.1 exits 0 after failing to write the trailer on a full
//    disk), or leaves a file ffprobe (or the box check) finds unplayable; the failure keeps ffmpeg's log as
//    "<out_path>.ffmpeg.log" and names it in the message. When ffmpeg is not found, writes
//    numbered PNGs into "<out_path without .mp4>_frames/" instead and says so in *note.
//  - anything else: a directory of numbered PNGs frame_000000.png, ... (replaced as a whole on Commit()).
// Throws core::InputError for invalid options, an unwritable directory ("out: cannot write to DIR: <reason>"),
// or ffmpeg failing to start.
std::unique_ptr<FrameSink> OpenFrameSink(const std::string& out_path, const VideoOptions& options, std::string* note);

// Writes one RGBA8 image (top row first) as PNG, atomically. Throws core::InputError on failure.
void WritePngAtomically(const std::string& path, const std::uint8_t* rgba, int width_px, int height_px);

// "" when the MP4 file's top-level boxes are whole and include moov (the index a player needs), else why not
// ("it has no moov atom (...)", "its last box is cut short at byte N", ...).
std::string Mp4StructureProblem(const std::string& path);

// True when `path` ends with `suffix`, ignoring ASCII case.
bool EndsWithIgnoreCase(const std::string& path, const std::string& suffix);

}  // namespace uwb::renders

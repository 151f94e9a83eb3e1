#include "renders/video_output.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <stb_image_write.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/find_executable.h"
#include "renders/internal/subprocess.h"

namespace uwb::renders {
namespace {

std::string DirName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string StripTrailingSlashes(std::string p) {
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

void RemoveTree(const std::string& dir) {
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name == "." || name == "..") continue;
      const std::string p = dir + "/" + name;
      if (IsDirectory(p)) RemoveTree(p);
      else ::unlink(p.c_str());
    }
    ::closedir(d);
  }
  ::rmdir(dir.c_str());
}

void StbWriteToString(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
}

void EncodePng(const std::uint8_t* rgba, int w, int h, std::string* out) {
  // Level 3 is much faster than stb's default 8 and only a little larger.
  stbi_write_png_compression_level = 3;
  out->clear();
  if (stbi_write_png_to_func(StbWriteToString, out, w, h, 4, rgba, w * 4) == 0) {
    core::ThrowInputError("png", "stb_image_write could not encode a " + std::to_string(w) + "x" +
                                     std::to_string(h) + " image");
  }
}

// `key=value` from ffprobe's default output, or "" when absent.
std::string ProbeValue(const std::string& probe, const std::string& key) {
  const size_t at = probe.find(key + "=");
  if (at == std::string::npos) return "";
  const size_t end = probe.find('\n', at);
  return probe.substr(at + key.size() + 1, end == std::string::npos ? std::string::npos : end - at - key.size() - 1);
}

// "" when ffprobe reads `frames` video packets and a duration of about frames/fps from `mp4`, else why not.
std::string ProbedVideoProblem(const std::string& ffprobe, const std::string& mp4, long frames, double fps,
                               const std::string& probe_log) {
  std::string why;
  const int rc = internal::RunToCompletion(
      {ffprobe, "-v", "error", "-select_streams", "v:0", "-count_packets", "-show_entries",
       "stream=nb_read_packets:format=duration", "-of", "default=noprint_wrappers=1", mp4},
      probe_log, &why);
  std::string probe;
  {
    std::ifstream in(probe_log, std::ios::binary);
    probe.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ::unlink(probe_log.c_str());
  if (rc < 0) return "ffprobe: " + why;
  const std::string packets = ProbeValue(probe, "nb_read_packets");
  const double duration_s = std::atof(ProbeValue(probe, "duration").c_str());
  if (rc != 0 || packets.empty()) {
    return "ffprobe cannot read it (exit " + std::to_string(rc) + "): " + internal::OneLine(probe, 300);
  }
  if (std::atol(packets.c_str()) != frames) {
    return "ffprobe counts " + packets + " frames in it, " + std::to_string(frames) + " were written";
  }
  // Each frame lasts 1/fps; allow one frame either way for how the muxer rounds the last one.
  if (!(std::fabs(duration_s - frames / fps) <= 1.0 / fps + 1e-3)) {
    char text[96];
    std::snprintf(text, sizeof text, "ffprobe reads a duration of %.3f s, expected %.3f s", duration_s, frames / fps);
    return text;
  }
  return "";
}

class FfmpegSink final : public FrameSink {
 public:
  FfmpegSink(const std::string& ffmpeg, const std::string& out_path, const VideoOptions& o)
      : final_path_(out_path), frame_bytes_(static_cast<size_t>(o.width_px) * o.height_px * 4), fps_(o.fps) {
    const std::string dir = DirName(out_path);
    core::SweepStaleTemporariesOnce(dir);
    const std::string stem = core::TemporaryPathFor(out_path);
    temp_path_ = stem + ".mp4";
    log_path_ = stem + ".log";
    probe_log_path_ = stem + ".probe.log";
    // Create the output here, before ffmpeg starts, so a folder we cannot write to is named as the
    // problem (not as ffmpeg failing to start), and so the signal cleanup knows the file from the start.
    const int fd = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) core::ThrowInputError("out", "cannot write to " + dir + ": " + std::strerror(errno));
    ::close(fd);
    temp_slot_ = core::RegisterTemporary(temp_path_, /*is_directory=*/false);
    log_slot_ = core::RegisterTemporary(log_path_, /*is_directory=*/false);
    probe_slot_ = core::RegisterTemporary(probe_log_path_, /*is_directory=*/false);
    if (!o.ffprobe.empty()) core::FindExecutable(o.ffprobe, &ffprobe_);
    char fps[32];
    std::snprintf(fps, sizeof fps, "%.6g", o.fps);
    const std::vector<std::string> argv = {
        ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
        "-f", "rawvideo", "-pix_fmt", "rgba", "-s", std::to_string(o.width_px) + "x" + std::to_string(o.height_px),
        "-r", fps, "-i", "pipe:0",
        "-an", "-c:v", "libx264", "-preset", o.preset, "-crf", std::to_string(o.crf),
        "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", temp_path_};
    std::string why;
    if (!process_.Start(argv, true, log_path_, &why)) {
      RemoveTemporaries();
      core::ThrowInputError(out_path, "ffmpeg: " + why);
    }
  }

  ~FfmpegSink() override {
    if (!committed_) process_.Kill();
    RemoveTemporaries();
  }

  void Write(const std::uint8_t* rgba) override {
    if (!process_.Write(rgba, frame_bytes_)) {
      const int rc = process_.Wait();
      Fail("ffmpeg stopped (exit " + std::to_string(rc) + "): " + internal::TailOfFile(log_path_, 400));
    }
    ++frames_;
  }

  void Commit() override {
    const int rc = process_.Wait();
    // ffmpeg 5.1 exits 0 after "Error writing trailer of ...: File too large" (a full disk): with
    // -loglevel error, any line it printed is an error, whatever the exit code says.
    const std::string errors = internal::TailOfFile(log_path_, 400);
    if (rc != 0 || !errors.empty()) Fail("ffmpeg failed (exit " + std::to_string(rc) + "): " + errors);
    const std::string problem = ffprobe_.empty() ? Mp4StructureProblem(temp_path_)
                                                 : ProbedVideoProblem(ffprobe_, temp_path_, frames_, fps_, probe_log_path_);
    if (!problem.empty()) Fail("ffmpeg wrote an unplayable video: " + problem);
    if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
      Fail(std::string("cannot rename the finished video onto its final name: ") + std::strerror(errno));
    }
    committed_ = true;
    RemoveTemporaries();  // the log and the probe's output
  }

  const std::string& final_path() const override { return final_path_; }
  long frames_written() const override { return frames_; }

 private:
  // Throws InputError "<out>: <what> (ffmpeg's log: <out>.ffmpeg.log)": the log, which a failure needs,
  // moves from its hidden temporary name to one beside the output and stays.
  [[noreturn]] void Fail(const std::string& what) {
    const std::string kept = final_path_ + ".ffmpeg.log";
    if (std::rename(log_path_.c_str(), kept.c_str()) == 0) log_path_ = kept;
    log_kept_ = true;
    core::UnregisterTemporary(log_slot_);
    log_slot_ = -1;
    core::ThrowInputError(final_path_, what + " (ffmpeg's log: " + log_path_ + ")");
  }

  // Idempotent: a slot is given back once (another thread may take it next).
  void RemoveTemporaries() {
    if (!committed_) ::unlink(temp_path_.c_str());
    if (!log_kept_) ::unlink(log_path_.c_str());
    ::unlink(probe_log_path_.c_str());
    for (int* slot : {&temp_slot_, &log_slot_, &probe_slot_}) {
      core::UnregisterTemporary(*slot);
      *slot = -1;
    }
  }

  std::string final_path_, temp_path_, log_path_, probe_log_path_, ffprobe_;
  size_t frame_bytes_;
  double fps_;
  int temp_slot_ = -1, log_slot_ = -1, probe_slot_ = -1;
  internal::Subprocess process_;
  bool committed_ = false;
  bool log_kept_ = false;
  long frames_ = 0;
};

class PngDirectorySink final : public FrameSink {
 public:
  PngDirectorySink(const std::string& dir_path, const VideoOptions& o)
      : final_path_(StripTrailingSlashes(dir_path)), w_(o.width_px), h_(o.height_px) {
    const std::string parent = DirName(final_path_);
    core::SweepStaleTemporariesOnce(parent);
    temp_dir_ = core::TemporaryPathFor(final_path_);
    if (::mkdir(temp_dir_.c_str(), 0755) != 0) {
      core::ThrowInputError("out", "cannot write to " + parent + ": " + std::strerror(errno));
    }
    temp_slot_ = core::RegisterTemporary(temp_dir_, /*is_directory=*/true);
    png_.reserve(static_cast<size_t>(w_) * h_ * 2);
  }

  ~PngDirectorySink() override {
    if (!committed_) RemoveTree(temp_dir_);
    core::UnregisterTemporary(temp_slot_);
  }

  void Write(const std::uint8_t* rgba) override {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06ld.png", frames_);
    EncodePng(rgba, w_, h_, &png_);
    const std::string path = temp_dir_ + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    const bool ok = f != nullptr && std::fwrite(png_.data(), 1, png_.size(), f) == png_.size();
    if (f != nullptr && std::fclose(f) != 0) core::ThrowInputError(path, "write failed");
    if (!ok) core::ThrowInputError(path, "write failed");
    ++frames_;
  }

  void Commit() override {
    // Replace a previous run's directory as a whole: move it aside, move ours in, then delete the old one.
    std::string old;
    if (IsDirectory(final_path_)) {
      old = core::TemporaryPathFor(final_path_) + ".old";  // a temporary's name: a killed run's is swept
      if (std::rename(final_path_.c_str(), old.c_str()) != 0) {
        core::ThrowInputError(final_path_, "cannot replace the existing directory");
      }
    }
    if (std::rename(temp_dir_.c_str(), final_path_.c_str()) != 0) {
      if (!old.empty()) std::rename(old.c_str(), final_path_.c_str());
      core::ThrowInputError(final_path_, "cannot rename the finished frames onto their final name");
    }
    committed_ = true;
    if (!old.empty()) RemoveTree(old);
  }

  const std::string& final_path() const override { return final_path_; }
  long frames_written() const override { return frames_; }

 private:
  std::string final_path_, temp_dir_;
  int temp_slot_ = -1;
  int w_, h_;
  std::string png_;
  bool committed_ = false;
  long frames_ = 0;
};

}  // namespace

std::string Mp4StructureProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "cannot be read";
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t at = 0;
  bool moov = false;
  while (at + 8 <= size) {
    unsigned char header[16] = {};
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(header), at + 16 <= size ? 16 : 8);
    std::uint64_t box = 0;
    for (int i = 0; i < 4; ++i) box = box << 8 | header[i];
    if (box == 1) {  // a 64-bit size follows the type
      box = 0;
      for (int i = 8; i < 16; ++i) box = box << 8 | header[i];
    } else if (box == 0) {  // runs to the end of the file
      box = size - at;
    }
    if (box < 8 || box > size - at) return "its last box is cut short at byte " + std::to_string(at);
    moov = moov || std::string(reinterpret_cast<const char*>(header) + 4, 4) == "moov";
    at += box;
  }
  if (at != size) return "it ends inside a box header";
  return moov ? "" : "it has no moov atom (the index a player needs)";
}

bool EndsWithIgnoreCase(const std::string& path, const std::string& suffix) {
  if (path.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(path[path.size() - suffix.size() + i])) !=
        std::tolower(static_cast<unsigned char>(suffix[i]))) {
      return false;
    }
  }
  return true;
}

bool VideoOptions::IsValid(std::string* why) const {
  if (width_px < 16 || width_px > 8192 || height_px < 16 || height_px > 8192 || width_px % 2 || height_px % 2) {
    *why = "size: expected even 16..8192 x 16..8192 pixels, got " + std::to_string(width_px) + "x" +
           std::to_string(height_px);
    return false;
  }
  if (!(fps >= 1.0 && fps <= 240.0)) {
    *why = "fps: expected 1..240, got " + std::to_string(fps);
    return false;
  }
  if (crf < 0 || crf > 51) {
    *why = "crf: expected 0..51, got " + std::to_string(crf);
    return false;
  }
  static const char* const kPresets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                         "medium", "slow", "slower", "veryslow"};
  bool known = false;
  for (const char* p : kPresets) known = known || preset == p;
  if (!known) {
    *why = "preset: expected an x264 preset (ultrafast .. veryslow), got '" + preset + "'";
    return false;
  }
  return true;
}

std::unique_ptr<FrameSink> OpenFrameSink(const std::string& out_path, const VideoOptions& options, std::string* note) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError("video options", why);
  if (out_path.empty()) core::ThrowInputError("out", "expected FILE.mp4 or a directory, got ''");
  note->clear();
  if (EndsWithIgnoreCase(out_path, ".mp4")) {
    std::string ffmpeg;
    if (core::FindExecutable(options.ffmpeg, &ffmpeg)) return std::make_unique<FfmpegSink>(ffmpeg, out_path, options);
    const std::string dir = out_path.substr(0, out_path.size() - 4) + "_frames";
    *note = "ffmpeg not found (" + options.ffmpeg + "; Debian package ffmpeg): writing numbered PNG frames to " +
            dir + "/ instead of " + out_path;
    return std::make_unique<PngDirectorySink>(dir, options);
  }
  if (EndsWithIgnoreCase(out_path, ".png")) {
    core::ThrowInputError("out", "a .png output is a single frame: render a snapshot instead, got '" + out_path + "'");
  }
  return std::make_unique<PngDirectorySink>(out_path, options);
}

void WritePngAtomically(const std::string& path, const std::uint8_t* rgba, int width_px, int height_px) {
  std::string png;
  EncodePng(rgba, width_px, height_px, &png);
  core::WriteFileAtomically(path, png);
}

}  // namespace uwb::renders

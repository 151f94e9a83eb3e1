#include "renders/video_output.h"

#include <atomic>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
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

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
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

std::string UniqueSuffix() {
  static std::atomic<int> counter{0};  // jobs may render at once (experiment --jobs)
  return std::to_string(::getpid()) + "." + std::to_string(counter++);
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

class FfmpegSink final : public FrameSink {
 public:
  FfmpegSink(const std::string& ffmpeg, const std::string& out_path, const VideoOptions& o)
      : final_path_(out_path), frame_bytes_(static_cast<size_t>(o.width_px) * o.height_px * 4) {
    const std::string dir = DirName(out_path);
    if (::access(dir.c_str(), W_OK) != 0) core::ThrowInputError(out_path, "cannot write to directory '" + dir + "'");
    const std::string stem = dir + "/." + BaseName(out_path) + ".tmp." + UniqueSuffix();
    temp_path_ = stem + ".mp4";
    log_path_ = stem + ".log";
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
      ::unlink(log_path_.c_str());
      core::ThrowInputError(out_path, "ffmpeg: " + why);
    }
  }

  ~FfmpegSink() override {
    if (!committed_) {
      process_.Kill();
      ::unlink(temp_path_.c_str());
    }
    ::unlink(log_path_.c_str());
  }

  void Write(const std::uint8_t* rgba) override {
    if (!process_.Write(rgba, frame_bytes_)) {
      const int rc = process_.Wait();
      core::ThrowInputError(final_path_, "ffmpeg stopped (exit " + std::to_string(rc) +
                                             "): " + internal::TailOfFile(log_path_, 400));
    }
    ++frames_;
  }

  void Commit() override {
    const int rc = process_.Wait();
    if (rc != 0) {
      core::ThrowInputError(final_path_, "ffmpeg failed (exit " + std::to_string(rc) +
                                             "): " + internal::TailOfFile(log_path_, 400));
    }
    if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
      core::ThrowInputError(final_path_, "cannot rename the finished video onto its final name");
    }
    committed_ = true;
    ::unlink(log_path_.c_str());
  }

  const std::string& final_path() const override { return final_path_; }
  long frames_written() const override { return frames_; }

 private:
  std::string final_path_, temp_path_, log_path_;
  size_t frame_bytes_;
  internal::Subprocess process_;
  bool committed_ = false;
  long frames_ = 0;
};

class PngDirectorySink final : public FrameSink {
 public:
  PngDirectorySink(const std::string& dir_path, const VideoOptions& o)
      : final_path_(StripTrailingSlashes(dir_path)), w_(o.width_px), h_(o.height_px) {
    const std::string parent = DirName(final_path_);
    if (::access(parent.c_str(), W_OK) != 0) {
      core::ThrowInputError(dir_path, "cannot write to directory '" + parent + "'");
    }
    temp_dir_ = parent + "/." + BaseName(final_path_) + ".tmp." + UniqueSuffix();
    if (::mkdir(temp_dir_.c_str(), 0755) != 0) core::ThrowInputError(dir_path, "cannot create '" + temp_dir_ + "'");
    png_.reserve(static_cast<size_t>(w_) * h_ * 2);
  }

  ~PngDirectorySink() override {
    if (!committed_) RemoveTree(temp_dir_);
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
      old = DirName(final_path_) + "/." + BaseName(final_path_) + ".old." + UniqueSuffix();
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
  int w_, h_;
  std::string png_;
  bool committed_ = false;
  long frames_ = 0;
};

}  // namespace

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

#include "io/internal/mcap_compression.h"

#include <lz4frame.h>
#include <zstd.h>

#include "core/error.h"

namespace uwb::io::mcap {

namespace {
// zstd level -3, one of its negative "fast" levels: measured on the corridor 9 bench (bench/README.md,
// "ROS 2 bags"), the bag writer runs at 0.91x the CSV writer's rows/s with it and 0.74-0.79x with level 1,
// the fastest standard level, for a file 9 % larger (7.42 vs 6.80 MB for 600 s). Readers do not care.
constexpr int kZstdLevel = -3;
}  // namespace

struct ChunkCompressor::Context {
  ChunkCompression compression;
  ZSTD_CCtx* zstd = nullptr;
  std::string out;
};

ChunkCompressor::ChunkCompressor(ChunkCompression compression) : context_(std::make_unique<Context>()) {
  context_->compression = compression;
  if (compression == ChunkCompression::kZstd) {
    context_->zstd = ZSTD_createCCtx();
    UWB_CHECK(context_->zstd != nullptr);
  }
}

ChunkCompressor::~ChunkCompressor() { ZSTD_freeCCtx(context_->zstd); }

const std::string& ChunkCompressor::Compress(const std::string& data) {
  std::string& out = context_->out;
  if (context_->compression == ChunkCompression::kZstd) {
    out.resize(ZSTD_compressBound(data.size()));
    const size_t n = ZSTD_compressCCtx(context_->zstd, out.data(), out.size(), data.data(), data.size(), kZstdLevel);
    UWB_CHECK_MSG(!ZSTD_isError(n), ZSTD_getErrorName(n));
    out.resize(n);
  } else {
    UWB_CHECK(context_->compression == ChunkCompression::kLz4);
    LZ4F_preferences_t preferences = LZ4F_INIT_PREFERENCES;
    preferences.frameInfo.contentSize = data.size();  // lets a reader check the size before decoding
    out.resize(LZ4F_compressFrameBound(data.size(), &preferences));
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), &preferences);
    UWB_CHECK_MSG(!LZ4F_isError(n), LZ4F_getErrorName(n));
    out.resize(n);
  }
  return out;
}

namespace {

// The frame header's content size, when it has one, must match before the output is allocated.
bool DecompressZstd(const uint8_t* in, size_t in_size, size_t out_size, std::string* out, std::string* why) {
  const unsigned long long content_size = ZSTD_getFrameContentSize(in, in_size);
  if (content_size == ZSTD_CONTENTSIZE_ERROR) {
    *why = "zstd: not a zstd frame";
    return false;
  }
  if (content_size != ZSTD_CONTENTSIZE_UNKNOWN && content_size != out_size) {
    *why = "zstd: the frame holds " + std::to_string(content_size) + " bytes, the chunk says " + std::to_string(out_size);
    return false;
  }
  out->resize(out_size);
  const size_t n = ZSTD_decompress(out->data(), out->size(), in, in_size);
  if (ZSTD_isError(n)) {
    *why = std::string("zstd: ") + ZSTD_getErrorName(n);
    return false;
  }
  if (n != out_size) {
    *why = "zstd: " + std::to_string(n) + " bytes decompressed, the chunk says " + std::to_string(out_size);
    return false;
  }
  return true;
}

bool DecompressLz4(const uint8_t* in, size_t in_size, size_t out_size, std::string* out, std::string* why) {
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) {
    *why = "lz4: cannot create a decoder";
    return false;
  }
  // The frame header's content size, when it has one, must match before the output is allocated.
  LZ4F_frameInfo_t info = LZ4F_INIT_FRAMEINFO;
  size_t in_done = in_size;
  size_t hint = LZ4F_getFrameInfo(dctx, &info, in, &in_done);
  if (LZ4F_isError(hint)) {
    *why = std::string("lz4: ") + LZ4F_getErrorName(hint);
  } else if (info.contentSize != 0 && info.contentSize != out_size) {
    *why = "lz4: the frame holds " + std::to_string(info.contentSize) + " bytes, the chunk says " + std::to_string(out_size);
  }
  if (!why->empty()) {
    LZ4F_freeDecompressionContext(dctx);
    return false;
  }
  out->resize(out_size);
  size_t out_done = 0;
  // Feed the frame until the decoder reports it complete (hint 0), the input ends, or the output is full.
  while (hint != 0 && in_done < in_size) {
    size_t in_n = in_size - in_done, out_n = out_size - out_done;
    hint = LZ4F_decompress(dctx, out->data() + out_done, &out_n, in + in_done, &in_n, nullptr);
    if (LZ4F_isError(hint)) {
      *why = std::string("lz4: ") + LZ4F_getErrorName(hint);
      break;
    }
    in_done += in_n;
    out_done += out_n;
    if (in_n == 0 && out_n == 0) {  // no progress: the output is full but the frame goes on
      *why = "lz4: the frame holds more than the chunk's " + std::to_string(out_size) + " bytes";
      break;
    }
  }
  LZ4F_freeDecompressionContext(dctx);
  if (!why->empty()) return false;
  if (hint != 0 || in_done != in_size || out_done != out_size) {
    *why = "lz4: " + std::to_string(out_done) + " bytes decompressed from " + std::to_string(in_done) + " of " +
           std::to_string(in_size) + ", the chunk says " + std::to_string(out_size) +
           (hint != 0 ? " (frame incomplete)" : "");
    return false;
  }
  return true;
}

}  // namespace

bool DecompressChunk(ChunkCompression compression, const uint8_t* compressed, size_t compressed_size,
                     size_t uncompressed_size, std::string* out, std::string* why) {
  why->clear();
  if (compression == ChunkCompression::kZstd) return DecompressZstd(compressed, compressed_size, uncompressed_size, out, why);
  if (compression == ChunkCompression::kLz4) return DecompressLz4(compressed, compressed_size, uncompressed_size, out, why);
  if (compressed_size != uncompressed_size) {
    *why = "uncompressed chunk of " + std::to_string(compressed_size) + " bytes, the chunk says " +
           std::to_string(uncompressed_size);
    return false;
  }
  out->assign(reinterpret_cast<const char*>(compressed), compressed_size);
  return true;
}

}  // namespace uwb::io::mcap

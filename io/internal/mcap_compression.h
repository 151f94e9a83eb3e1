#pragma once
// Chunk compression for MCAP (io/mcap.h): zstd frames and lz4 frames (the LZ4F format the spec names), behind
// plain byte strings so that no zstd or lz4 type leaves io/.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace uwb::io::mcap {

// The Chunk record's compression field: "" (none), "zstd", "lz4".
enum class ChunkCompression { kNone, kZstd, kLz4 };

// Compresses chunks one after another, reusing its context and output buffer.
class ChunkCompressor {
 public:
  explicit ChunkCompressor(ChunkCompression compression);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;
  // The compressed bytes of `data` (kNone: not called). Valid until the next call. Same input, same bytes.
  const std::string& Compress(const std::string& data);

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

// Decompresses `compressed` (a whole zstd or lz4 frame) into *out, which must come out exactly
// `uncompressed_size` bytes (the caller bounds that size). False on any decoder error, a size mismatch or
// trailing bytes; *why then says which.
bool DecompressChunk(ChunkCompression compression, const uint8_t* compressed, size_t compressed_size,
                     size_t uncompressed_size, std::string* out, std::string* why);

}  // namespace uwb::io::mcap

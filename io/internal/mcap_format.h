#pragma once
// The MCAP record layer shared by io/mcap.cc (writer) and io/internal/mcap_reader.cc: opcodes, the
// little-endian field encoders, a bounds-checked cursor over untrusted bytes, and the CRC-32 the format uses.
// https://mcap.dev/spec: a record is opcode (uint8), content length (uint64), content; integers are
// little-endian; a string is a uint32 byte length + bytes; a map or array is a uint32 byte length + entries.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace uwb::io::mcap {

inline constexpr char kMagic[] = "\x89MCAP0\r\n";
inline constexpr size_t kMagicSize = 8;
inline constexpr size_t kRecordPrefixSize = 9;  // opcode + uint64 length
inline constexpr size_t kFooterContentSize = 20;

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// CRC-32 as zlib's crc32() (IEEE 802.3, reflected, polynomial 0xEDB88320): Crc32Update(0, p, n) is the CRC of
// p[0..n), and Crc32Update(Crc32Update(0, a, n), b, m) the CRC of a followed by b.
uint32_t Crc32Update(uint32_t crc, const void* data, size_t size);
// The CRC of a followed by b from their CRCs and b's size, as zlib's crc32_combine(): lets the writer extend
// the data section's CRC over an uncompressed chunk without a second pass over its bytes.
uint32_t Crc32Combine(uint32_t crc_a, uint32_t crc_b, uint64_t size_b);

// ---- Encoding: appends to a byte string --------------------------------------------------------------

template <typename T>
inline void AppendLe(std::string* out, T value) {
  char bytes[sizeof(T)];
  for (size_t i = 0; i < sizeof(T); ++i) bytes[i] = static_cast<char>((static_cast<uint64_t>(value) >> (8 * i)) & 0xFF);
  out->append(bytes, sizeof(T));
}
inline void AppendString(std::string* out, std::string_view s) {
  AppendLe<uint32_t>(out, static_cast<uint32_t>(s.size()));
  out->append(s.data(), s.size());
}
// Starts a record: opcode and a placeholder length; EndRecord fills the length in.
inline size_t BeginRecord(std::string* out, Opcode op) {
  out->push_back(static_cast<char>(op));
  AppendLe<uint64_t>(out, 0);
  return out->size();
}
inline void EndRecord(std::string* out, size_t content_start) {
  const uint64_t length = out->size() - content_start;
  for (size_t i = 0; i < 8; ++i) (*out)[content_start - 8 + i] = static_cast<char>((length >> (8 * i)) & 0xFF);
}
// A uint32 byte-length prefix (for a map or array) to be filled by EndLengthPrefixed.
inline size_t BeginLengthPrefixed(std::string* out) {
  AppendLe<uint32_t>(out, 0);
  return out->size();
}
inline void EndLengthPrefixed(std::string* out, size_t start) {
  const uint32_t length = static_cast<uint32_t>(out->size() - start);
  for (size_t i = 0; i < 4; ++i) (*out)[start - 4 + i] = static_cast<char>((length >> (8 * i)) & 0xFF);
}

// ---- Decoding: a cursor over untrusted bytes -----------------------------------------------------------

// Every read checks the bytes left and returns false (consuming nothing useful) when they are too few, so no
// length read from the file can drive a read or an allocation past the bytes it is in.
class Cursor {
 public:
  Cursor(const uint8_t* begin, const uint8_t* end) : p_(begin), end_(end) {}
  size_t left() const { return static_cast<size_t>(end_ - p_); }
  const uint8_t* position() const { return p_; }

  template <typename T>
  bool Read(T* value) {
    if (left() < sizeof(T)) return false;
    uint64_t v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<uint64_t>(p_[i]) << (8 * i);
    *value = static_cast<T>(v);
    p_ += sizeof(T);
    return true;
  }
  // `size` bytes as a sub-cursor.
  bool Take(uint64_t size, Cursor* sub) {
    if (size > left()) return false;
    *sub = Cursor(p_, p_ + size);
    p_ += size;
    return true;
  }
  bool ReadString(std::string* s) {
    uint32_t size = 0;
    Cursor bytes(nullptr, nullptr);
    if (!Read(&size) || !Take(size, &bytes)) return false;
    s->assign(reinterpret_cast<const char*>(bytes.p_), size);
    return true;
  }
  // A uint32 byte-length prefixed region (map, array).
  bool TakeLengthPrefixed(Cursor* sub) {
    uint32_t size = 0;
    return Read(&size) && Take(size, sub);
  }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

}  // namespace uwb::io::mcap

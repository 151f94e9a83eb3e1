// The MCAP writer (io/mcap.h). The file is written in one pass: magic and Header, then chunks of
// Schema/Channel/Message records each followed by its MessageIndex records, Metadata records between chunks,
// DataEnd, the summary (Schema, Channel, Statistics, ChunkIndex, MetadataIndex groups), SummaryOffset records,
// Footer and the closing magic. Only the open chunk is held in memory.
#include "io/mcap.h"

#include <algorithm>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/internal/mcap_compression.h"
#include "io/internal/mcap_format.h"

namespace uwb::io {

using mcap::AppendLe;
using mcap::AppendString;
using mcap::BeginLengthPrefixed;
using mcap::BeginRecord;
using mcap::EndLengthPrefixed;
using mcap::EndRecord;

const char* McapCompressionName(McapCompression c) {
  switch (c) {
    case McapCompression::kNone: return "none";
    case McapCompression::kZstd: return "zstd";
    case McapCompression::kLz4: return "lz4";
  }
  return "none";
}

bool ParseMcapCompression(const std::string& name, McapCompression* c) {
  for (McapCompression candidate : {McapCompression::kNone, McapCompression::kZstd, McapCompression::kLz4}) {
    if (name == McapCompressionName(candidate)) {
      *c = candidate;
      return true;
    }
  }
  return false;
}

namespace {
constexpr uint64_t kMinChunkBytes = uint64_t{1} << 10;
constexpr uint64_t kMaxChunkBytes = uint64_t{256} << 20;

// What the Chunk record's compression field holds.
std::string_view ChunkCompressionField(McapCompression c) { return c == McapCompression::kNone ? "" : McapCompressionName(c); }

mcap::ChunkCompression ToChunkCompression(McapCompression c) {
  switch (c) {
    case McapCompression::kZstd: return mcap::ChunkCompression::kZstd;
    case McapCompression::kLz4: return mcap::ChunkCompression::kLz4;
    case McapCompression::kNone: break;
  }
  return mcap::ChunkCompression::kNone;
}

void AppendStringMap(std::string* out, const std::map<std::string, std::string>& entries) {
  const size_t start = BeginLengthPrefixed(out);
  for (const auto& [key, value] : entries) {
    AppendString(out, key);
    AppendString(out, value);
  }
  EndLengthPrefixed(out, start);
}
}  // namespace

bool McapWriterOptions::IsValid(std::string* why) const {
  if (chunk_size_bytes < kMinChunkBytes || chunk_size_bytes > kMaxChunkBytes) {
    *why = "MCAP chunk size: expected 1 KiB .. 256 MiB (1024 .. 268435456 bytes), got " + std::to_string(chunk_size_bytes);
    return false;
  }
  return true;
}

// The ChunkIndex fields the summary needs for one written chunk.
struct ChunkRecordInfo {
  uint64_t start_time = 0, end_time = 0;
  uint64_t offset = 0, length = 0;
  std::vector<std::pair<uint16_t, uint64_t>> message_index_offsets;
  uint64_t message_index_length = 0;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

struct McapWriter::State {
  State(const std::string& path, const McapWriterOptions& opts)
      : options(opts), file(path), compressor(ToChunkCompression(opts.compression)) {}

  McapWriterOptions options;
  core::AtomicFile file;
  mcap::ChunkCompressor compressor;
  uint64_t offset = 0;  // bytes written to `file`
  uint32_t crc = 0;     // running CRC of the data section, then (reset) of the summary
  bool committed = false;

  std::vector<std::string> schema_records;   // each Schema record, for the summary
  std::vector<std::string> channel_records;  // each Channel record, by id
  std::vector<uint64_t> channel_message_counts;
  long message_count = 0;
  uint64_t first_time = 0, last_time = 0;

  std::string chunk;  // the open chunk's uncompressed records
  std::vector<std::vector<std::pair<uint64_t, uint64_t>>> chunk_index;  // per channel: (log_time, offset in chunk)
  bool chunk_has_messages = false;
  uint64_t chunk_start_time = 0, chunk_end_time = 0;

  std::vector<ChunkRecordInfo> chunks;
  std::vector<std::string> metadata_index_records;
  std::string scratch;  // record headers and summary records, reused

  void Emit(std::string_view bytes) {
    file.Write(bytes);
    crc = mcap::Crc32Update(crc, bytes.data(), bytes.size());
    offset += bytes.size();
  }
  // Emit() of bytes whose CRC is already known (an uncompressed chunk's records): no second pass over them.
  void EmitWithCrc(std::string_view bytes, uint32_t bytes_crc) {
    file.Write(bytes);
    crc = mcap::Crc32Combine(crc, bytes_crc, bytes.size());
    offset += bytes.size();
  }
  void CloseChunk();
  void WriteMessageIndexes(ChunkRecordInfo* info);
  void WriteSummaryAndFooter();
};

void McapWriter::State::CloseChunk() {
  if (chunk.empty()) return;
  ChunkRecordInfo info;
  if (chunk_has_messages) {
    info.start_time = chunk_start_time;
    info.end_time = chunk_end_time;
  }
  const uint32_t chunk_crc = mcap::Crc32Update(0, chunk.data(), chunk.size());
  const std::string& records =
      options.compression == McapCompression::kNone ? chunk : compressor.Compress(chunk);
  const std::string_view compression = ChunkCompressionField(options.compression);
  scratch.clear();
  scratch.push_back(static_cast<char>(mcap::kChunk));
  AppendLe<uint64_t>(&scratch, 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + records.size());
  AppendLe<uint64_t>(&scratch, info.start_time);
  AppendLe<uint64_t>(&scratch, info.end_time);
  AppendLe<uint64_t>(&scratch, chunk.size());
  AppendLe<uint32_t>(&scratch, chunk_crc);
  AppendString(&scratch, compression);
  AppendLe<uint64_t>(&scratch, records.size());
  info.offset = offset;
  info.length = scratch.size() + records.size();
  info.compressed_size = records.size();
  info.uncompressed_size = chunk.size();
  Emit(scratch);
  if (options.compression == McapCompression::kNone) {
    EmitWithCrc(records, chunk_crc);
  } else {
    Emit(records);
  }
  WriteMessageIndexes(&info);
  chunks.push_back(std::move(info));
  chunk.clear();
  chunk_has_messages = false;
}

// One MessageIndex record per channel with messages in the chunk just written, by channel id.
void McapWriter::State::WriteMessageIndexes(ChunkRecordInfo* info) {
  const uint64_t start = offset;
  for (size_t id = 0; id < chunk_index.size(); ++id) {
    auto& entries = chunk_index[id];
    if (entries.empty()) continue;
    info->message_index_offsets.emplace_back(static_cast<uint16_t>(id), offset);
    scratch.clear();
    const size_t content = BeginRecord(&scratch, mcap::kMessageIndex);
    AppendLe<uint16_t>(&scratch, static_cast<uint16_t>(id));
    const size_t array = BeginLengthPrefixed(&scratch);
    for (const auto& [time, position] : entries) {
      AppendLe<uint64_t>(&scratch, time);
      AppendLe<uint64_t>(&scratch, position);
    }
    EndLengthPrefixed(&scratch, array);
    EndRecord(&scratch, content);
    Emit(scratch);
    entries.clear();
  }
  info->message_index_length = offset - start;
}

void McapWriter::State::WriteSummaryAndFooter() {
  scratch.clear();
  size_t content = BeginRecord(&scratch, mcap::kDataEnd);
  AppendLe<uint32_t>(&scratch, crc);
  EndRecord(&scratch, content);
  Emit(scratch);

  const uint64_t summary_start = offset;
  crc = 0;
  // Each group: its opcode, where it starts and how long it is (for the SummaryOffset records).
  std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
  auto emit_group = [&](mcap::Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = offset;
    for (const std::string& r : records) Emit(r);
    groups.emplace_back(op, start, offset - start);
  };
  emit_group(mcap::kSchema, schema_records);
  emit_group(mcap::kChannel, channel_records);

  std::vector<std::string> group(1);
  std::string& s = group[0];
  content = BeginRecord(&s, mcap::kStatistics);
  AppendLe<uint64_t>(&s, static_cast<uint64_t>(message_count));
  AppendLe<uint16_t>(&s, static_cast<uint16_t>(schema_records.size()));
  AppendLe<uint32_t>(&s, static_cast<uint32_t>(channel_records.size()));
  AppendLe<uint32_t>(&s, 0);  // attachments
  AppendLe<uint32_t>(&s, static_cast<uint32_t>(metadata_index_records.size()));
  AppendLe<uint32_t>(&s, static_cast<uint32_t>(chunks.size()));
  AppendLe<uint64_t>(&s, first_time);
  AppendLe<uint64_t>(&s, last_time);
  size_t map = BeginLengthPrefixed(&s);
  for (size_t id = 0; id < channel_message_counts.size(); ++id) {
    if (channel_message_counts[id] == 0) continue;
    AppendLe<uint16_t>(&s, static_cast<uint16_t>(id));
    AppendLe<uint64_t>(&s, channel_message_counts[id]);
  }
  EndLengthPrefixed(&s, map);
  EndRecord(&s, content);
  emit_group(mcap::kStatistics, group);

  std::vector<std::string> chunk_index_records;
  for (const ChunkRecordInfo& c : chunks) {
    std::string r;
    content = BeginRecord(&r, mcap::kChunkIndex);
    AppendLe<uint64_t>(&r, c.start_time);
    AppendLe<uint64_t>(&r, c.end_time);
    AppendLe<uint64_t>(&r, c.offset);
    AppendLe<uint64_t>(&r, c.length);
    map = BeginLengthPrefixed(&r);
    for (const auto& [id, at] : c.message_index_offsets) {
      AppendLe<uint16_t>(&r, id);
      AppendLe<uint64_t>(&r, at);
    }
    EndLengthPrefixed(&r, map);
    AppendLe<uint64_t>(&r, c.message_index_length);
    AppendString(&r, ChunkCompressionField(options.compression));
    AppendLe<uint64_t>(&r, c.compressed_size);
    AppendLe<uint64_t>(&r, c.uncompressed_size);
    EndRecord(&r, content);
    chunk_index_records.push_back(std::move(r));
  }
  emit_group(mcap::kChunkIndex, chunk_index_records);
  emit_group(mcap::kMetadataIndex, metadata_index_records);

  const uint64_t summary_offset_start = offset;
  for (const auto& [op, start, length] : groups) {
    scratch.clear();
    content = BeginRecord(&scratch, mcap::kSummaryOffset);
    AppendLe<uint8_t>(&scratch, op);
    AppendLe<uint64_t>(&scratch, start);
    AppendLe<uint64_t>(&scratch, length);
    EndRecord(&scratch, content);
    Emit(scratch);
  }
  // The summary CRC covers the summary through the footer's summary_offset_start field.
  scratch.clear();
  scratch.push_back(static_cast<char>(mcap::kFooter));
  AppendLe<uint64_t>(&scratch, mcap::kFooterContentSize);
  AppendLe<uint64_t>(&scratch, summary_start);
  AppendLe<uint64_t>(&scratch, summary_offset_start);
  Emit(scratch);
  scratch.clear();
  AppendLe<uint32_t>(&scratch, crc);
  scratch.append(mcap::kMagic, mcap::kMagicSize);
  Emit(scratch);
}

namespace {
McapWriterOptions ValidOrThrow(const std::string& path, const McapWriterOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) core::ThrowInputError(path, why);
  return options;
}
}  // namespace

McapWriter::McapWriter(const std::string& path, const McapWriterOptions& options)
    : state_(std::make_unique<State>(path, ValidOrThrow(path, options))) {
  State& s = *state_;
  s.chunk.reserve(s.options.chunk_size_bytes + (64 << 10));
  s.scratch.assign(mcap::kMagic, mcap::kMagicSize);
  const size_t content = BeginRecord(&s.scratch, mcap::kHeader);
  AppendString(&s.scratch, s.options.profile);
  AppendString(&s.scratch, s.options.library);
  EndRecord(&s.scratch, content);
  s.Emit(s.scratch);
}

McapWriter::~McapWriter() = default;

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  State& s = *state_;
  UWB_CHECK_MSG(s.schema_records.size() < 0xFFFF, "too many MCAP schemas");
  const auto id = static_cast<uint16_t>(s.schema_records.size() + 1);
  std::string r;
  const size_t content = BeginRecord(&r, mcap::kSchema);
  AppendLe<uint16_t>(&r, id);
  AppendString(&r, name);
  AppendString(&r, encoding);
  AppendString(&r, data);
  EndRecord(&r, content);
  s.chunk += r;
  s.schema_records.push_back(std::move(r));
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  State& s = *state_;
  if (schema_id > s.schema_records.size()) {
    core::ThrowInputError(s.file.final_path(), "MCAP channel " + topic + ": unknown schema id " + std::to_string(schema_id));
  }
  UWB_CHECK_MSG(s.channel_records.size() < 0xFFFF, "too many MCAP channels");
  const auto id = static_cast<uint16_t>(s.channel_records.size());
  std::string r;
  const size_t content = BeginRecord(&r, mcap::kChannel);
  AppendLe<uint16_t>(&r, id);
  AppendLe<uint16_t>(&r, schema_id);
  AppendString(&r, topic);
  AppendString(&r, message_encoding);
  AppendStringMap(&r, metadata);
  EndRecord(&r, content);
  s.chunk += r;
  s.channel_records.push_back(std::move(r));
  s.channel_message_counts.push_back(0);
  s.chunk_index.emplace_back();
  return id;
}

void McapWriter::WriteMessage(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                              const uint8_t* data, size_t size) {
  State& s = *state_;
  if (channel_id >= s.channel_records.size()) {
    core::ThrowInputError(s.file.final_path(), "MCAP message: unknown channel id " + std::to_string(channel_id));
  }
  s.chunk_index[channel_id].emplace_back(log_time_ns, s.chunk.size());
  s.chunk.push_back(static_cast<char>(mcap::kMessage));
  AppendLe<uint64_t>(&s.chunk, 2 + 4 + 8 + 8 + size);
  AppendLe<uint16_t>(&s.chunk, channel_id);
  AppendLe<uint32_t>(&s.chunk, sequence);
  AppendLe<uint64_t>(&s.chunk, log_time_ns);
  AppendLe<uint64_t>(&s.chunk, publish_time_ns);
  s.chunk.append(reinterpret_cast<const char*>(data), size);

  if (!s.chunk_has_messages) {
    s.chunk_has_messages = true;
    s.chunk_start_time = s.chunk_end_time = log_time_ns;
  }
  s.chunk_start_time = std::min(s.chunk_start_time, log_time_ns);
  s.chunk_end_time = std::max(s.chunk_end_time, log_time_ns);
  s.first_time = s.message_count == 0 ? log_time_ns : std::min(s.first_time, log_time_ns);
  s.last_time = s.message_count == 0 ? log_time_ns : std::max(s.last_time, log_time_ns);
  ++s.message_count;
  ++s.channel_message_counts[channel_id];
  if (s.chunk.size() >= s.options.chunk_size_bytes) s.CloseChunk();
}

void McapWriter::WriteMetadata(const std::string& name, const std::map<std::string, std::string>& entries) {
  State& s = *state_;
  s.scratch.clear();
  const size_t content = BeginRecord(&s.scratch, mcap::kMetadata);
  AppendString(&s.scratch, name);
  AppendStringMap(&s.scratch, entries);
  EndRecord(&s.scratch, content);
  const uint64_t at = s.offset;
  const uint64_t length = s.scratch.size();
  s.Emit(s.scratch);

  std::string index;
  const size_t index_content = BeginRecord(&index, mcap::kMetadataIndex);
  AppendLe<uint64_t>(&index, at);
  AppendLe<uint64_t>(&index, length);
  AppendString(&index, name);
  EndRecord(&index, index_content);
  s.metadata_index_records.push_back(std::move(index));
}

void McapWriter::Commit() {
  State& s = *state_;
  UWB_CHECK_MSG(!s.committed, "McapWriter::Commit called twice");
  s.CloseChunk();
  s.WriteSummaryAndFooter();
  s.file.Commit();
  s.committed = true;
}

long McapWriter::messages_written() const { return state_->message_count; }

}  // namespace uwb::io

// The MCAP reader (io/mcap.h: ParseMcap, ReadMcap, IsMcapFile). Every length in the file is untrusted: it
// is checked against the bytes that hold it (mcap::Cursor) before anything is read or allocated, and a
// chunk's uncompressed size is bounded (kMcapMaxChunkUncompressedBytes, kMcapMaxCompressionRatio).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"
#include "io/internal/mcap_compression.h"
#include "io/internal/mcap_format.h"
#include "io/mcap.h"

namespace uwb::io {

namespace {

using mcap::Cursor;

struct Record {
  uint8_t opcode = 0;
  uint64_t offset = 0;  // of the opcode byte in the file
  Cursor content{nullptr, nullptr};
};

struct ChunkIndexEntry {
  uint64_t chunk_offset = 0, chunk_length = 0;
  std::vector<uint64_t> message_index_offsets;
};

std::string Plural(long n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string Hex(unsigned value) {
  char s[8];
  std::snprintf(s, sizeof(s), "0x%02X", value);
  return s;
}

bool ParseStringMap(Cursor* c, std::map<std::string, std::string>* out) {
  Cursor entries(nullptr, nullptr);
  if (!c->TakeLengthPrefixed(&entries)) return false;
  while (entries.left() > 0) {
    std::string key, value;
    if (!entries.ReadString(&key) || !entries.ReadString(&value)) return false;
    (*out)[key] = std::move(value);
  }
  return true;
}

bool ParseSchema(Cursor c, McapSchema* s) {
  return c.Read(&s->id) && c.ReadString(&s->name) && c.ReadString(&s->encoding) && c.ReadString(&s->data);
}

bool ParseChannel(Cursor c, McapChannel* ch) {
  return c.Read(&ch->id) && c.Read(&ch->schema_id) && c.ReadString(&ch->topic) && c.ReadString(&ch->message_encoding) &&
         ParseStringMap(&c, &ch->metadata);
}

bool ParseMessage(Cursor c, McapMessage* m) {
  if (!(c.Read(&m->channel_id) && c.Read(&m->sequence) && c.Read(&m->log_time_ns) && c.Read(&m->publish_time_ns))) {
    return false;
  }
  m->data.assign(c.position(), c.position() + c.left());
  return true;
}

bool ParseMetadata(Cursor c, McapMetadata* m) { return c.ReadString(&m->name) && ParseStringMap(&c, &m->entries); }

bool ParseAttachment(Cursor c, McapAttachment* a) {
  uint64_t size = 0;
  Cursor data(nullptr, nullptr);
  if (!(c.Read(&a->log_time_ns) && c.Read(&a->create_time_ns) && c.ReadString(&a->name) &&
        c.ReadString(&a->media_type) && c.Read(&size) && c.Take(size, &data))) {
    return false;
  }
  a->data.assign(data.position(), data.position() + data.left());
  return true;
}

// The number of entries of a MessageIndex record's content, or -1 when it does not parse.
long MessageIndexEntries(Cursor c) {
  uint16_t channel = 0;
  Cursor entries(nullptr, nullptr);
  if (!c.Read(&channel) || !c.TakeLengthPrefixed(&entries)) return -1;
  return static_cast<long>(entries.left() / 16);
}

// The next record at `*c`, whose first byte is at file offset `offset`. False when fewer than the prefix's
// 9 bytes are left or the length runs past the end; *c is then unchanged.
bool NextRecord(Cursor* c, uint64_t offset, Record* r, uint64_t* length) {
  Cursor probe = *c;
  *length = 0;
  if (!probe.Read(&r->opcode) || !probe.Read(length) || !probe.Take(*length, &r->content)) return false;
  r->offset = offset;
  *c = probe;
  return true;
}

class Parser {
 public:
  Parser(const uint8_t* data, size_t size, const std::string& source) : data_(data), size_(size), source_(source) {}

  McapFile Run() {
    ReadMagicAndHeader();
    std::vector<ChunkIndexEntry> chunks;
    std::vector<std::pair<uint64_t, uint64_t>> metadata_records, attachment_records;
    if (ReadSummary(&chunks, &metadata_records, &attachment_records)) {
      file_.stats.summary_used = true;
      for (const ChunkIndexEntry& chunk : chunks) ReadIndexedChunk(chunk);
      for (const auto& [offset, length] : metadata_records) ReadIndexedRecord(offset, length, mcap::kMetadata);
      for (const auto& [offset, length] : attachment_records) ReadIndexedRecord(offset, length, mcap::kAttachment);
      // A summary without an index of a kind does not say there is none: look for them between the chunks.
      if (metadata_records.empty() || attachment_records.empty()) {
        WalkDataSection(metadata_records.empty(), attachment_records.empty());
      }
    } else {
      LinearScan();
    }
    std::stable_sort(file_.messages.begin(), file_.messages.end(),
                     [](const McapMessage& a, const McapMessage& b) { return a.log_time_ns < b.log_time_ns; });
    McapReadStats& stats = file_.stats;
    stats.messages = static_cast<long>(file_.messages.size());
    if (stats.messages == 0 && (stats.chunks_bad_crc + stats.chunks_undecodable > 0 || stats.truncated_tail_bytes > 0 ||
                                stats.ends_before_data_end)) {
      core::ThrowInputError(source_, "no intact MCAP message (" + stats.Summary() + ")");
    }
    return std::move(file_);
  }

 private:
  [[noreturn]] void Fail(uint64_t offset, const std::string& what) const {
    core::ThrowInputError(source_, "byte " + std::to_string(offset) + ": " + what);
  }

  Cursor At(uint64_t offset) const { return Cursor(data_ + offset, data_ + size_); }

  void ReadMagicAndHeader() {
    if (size_ < mcap::kMagicSize || std::memcmp(data_, mcap::kMagic, mcap::kMagicSize) != 0) {
      core::ThrowInputError(source_, "not an MCAP file: bad magic (expected the 8 bytes 89 4D 43 41 50 30 0D 0A)");
    }
    Cursor c = At(mcap::kMagicSize);
    Record header;
    uint64_t length = 0;
    if (!NextRecord(&c, mcap::kMagicSize, &header, &length)) {
      if (c.left() < mcap::kRecordPrefixSize) {
        Fail(mcap::kMagicSize, "bad header record: truncated (" + std::to_string(c.left()) +
                                   " bytes after the magic, a record prefix needs 9)");
      }
      Fail(mcap::kMagicSize, "bad header record: length " + std::to_string(length) + " runs past the end of the file (" +
                                 std::to_string(c.left() - mcap::kRecordPrefixSize) + " bytes left)");
    }
    if (header.opcode != mcap::kHeader) {
      Fail(mcap::kMagicSize, "bad header record: expected opcode 0x01, got " + Hex(header.opcode));
    }
    if (!header.content.ReadString(&file_.profile) || !header.content.ReadString(&file_.library)) {
      Fail(mcap::kMagicSize, "bad header record: its profile and library strings run past its length " +
                                 std::to_string(length));
    }
    data_start_ = mcap::kMagicSize + mcap::kRecordPrefixSize + length;
  }

  // ---- Through the summary -------------------------------------------------------------------------------

  // Finds the chunks and metadata through footer -> summary. False, with stats.summary_problem set, when the
  // footer or summary is missing, damaged or does not match the file: the caller then scans linearly.
  bool ReadSummary(std::vector<ChunkIndexEntry>* chunks, std::vector<std::pair<uint64_t, uint64_t>>* metadata,
                   std::vector<std::pair<uint64_t, uint64_t>>* attachments) {
    std::string& problem = file_.stats.summary_problem;
    const uint64_t footer_size = mcap::kRecordPrefixSize + mcap::kFooterContentSize;
    if (size_ < data_start_ + footer_size + mcap::kMagicSize ||
        std::memcmp(data_ + size_ - mcap::kMagicSize, mcap::kMagic, mcap::kMagicSize) != 0) {
      problem = "no closing magic";
      return false;
    }
    const uint64_t footer_at = size_ - mcap::kMagicSize - footer_size;
    Cursor c = At(footer_at);
    uint8_t opcode = 0;
    uint64_t length = 0, summary_start = 0, summary_offset_start = 0;
    uint32_t summary_crc = 0;
    if (!c.Read(&opcode) || !c.Read(&length) || opcode != mcap::kFooter || length != mcap::kFooterContentSize) {
      problem = "no footer record before the closing magic";
      return false;
    }
    c.Read(&summary_start);
    c.Read(&summary_offset_start);
    c.Read(&summary_crc);
    if (summary_start == 0) {
      problem = "the footer points at no summary section";
      return false;
    }
    if (summary_start < data_start_ || summary_start > footer_at ||
        (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at))) {
      problem = "the footer's summary offsets lie outside the file";
      return false;
    }
    const uint64_t crc_end = footer_at + mcap::kRecordPrefixSize + 16;
    if (summary_crc != 0 && mcap::Crc32Update(0, data_ + summary_start, crc_end - summary_start) != summary_crc) {
      problem = "summary CRC mismatch";
      return false;
    }
    summary_start_ = summary_start;
    const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_at;
    if (!ParseSummaryRecords(summary_start, summary_end, chunks, metadata, attachments)) {
      problem = "a summary record does not parse";
      return false;
    }
    if (chunks->empty()) {
      problem = "the summary indexes no chunk";
      return false;
    }
    for (const ChunkIndexEntry& chunk : *chunks) {
      if (!IsChunkRecordAt(chunk.chunk_offset, chunk.chunk_length, summary_start)) {
        problem = "a chunk index points at no chunk record (byte " + std::to_string(chunk.chunk_offset) + ")";
        return false;
      }
    }
    return true;
  }

  bool ParseSummaryRecords(uint64_t begin, uint64_t end, std::vector<ChunkIndexEntry>* chunks,
                           std::vector<std::pair<uint64_t, uint64_t>>* metadata,
                           std::vector<std::pair<uint64_t, uint64_t>>* attachments) {
    Cursor c(data_ + begin, data_ + end);
    while (c.left() > 0) {
      Record r;
      uint64_t length = 0;
      if (!NextRecord(&c, 0, &r, &length)) return false;
      if (r.opcode == mcap::kSchema) {
        McapSchema s;
        if (!ParseSchema(r.content, &s)) return false;
        file_.schemas[s.id] = std::move(s);
      } else if (r.opcode == mcap::kChannel) {
        McapChannel ch;
        if (!ParseChannel(r.content, &ch)) return false;
        file_.channels[ch.id] = std::move(ch);
      } else if (r.opcode == mcap::kChunkIndex) {
        ChunkIndexEntry e;
        if (!ParseChunkIndex(r.content, &e)) return false;
        chunks->push_back(std::move(e));
      } else if (r.opcode == mcap::kMetadataIndex) {
        uint64_t offset = 0, record_length = 0;
        if (!r.content.Read(&offset) || !r.content.Read(&record_length)) return false;
        metadata->emplace_back(offset, record_length);
      } else if (r.opcode == mcap::kAttachmentIndex) {
        uint64_t offset = 0, record_length = 0;
        if (!r.content.Read(&offset) || !r.content.Read(&record_length)) return false;
        attachments->emplace_back(offset, record_length);
      }
    }
    std::stable_sort(chunks->begin(), chunks->end(),
                     [](const ChunkIndexEntry& a, const ChunkIndexEntry& b) { return a.chunk_offset < b.chunk_offset; });
    return true;
  }

  static bool ParseChunkIndex(Cursor c, ChunkIndexEntry* e) {
    uint64_t start_time = 0, end_time = 0;
    Cursor offsets(nullptr, nullptr);
    if (!c.Read(&start_time) || !c.Read(&end_time) || !c.Read(&e->chunk_offset) || !c.Read(&e->chunk_length) ||
        !c.TakeLengthPrefixed(&offsets)) {
      return false;
    }
    while (offsets.left() > 0) {
      uint16_t channel = 0;
      uint64_t offset = 0;
      if (!offsets.Read(&channel) || !offsets.Read(&offset)) return false;
      e->message_index_offsets.push_back(offset);
    }
    return true;
  }

  bool IsChunkRecordAt(uint64_t offset, uint64_t length, uint64_t data_end) const {
    if (offset < data_start_ || offset > data_end || length > data_end - offset || length < mcap::kRecordPrefixSize) {
      return false;
    }
    Cursor c = At(offset);
    uint8_t opcode = 0;
    uint64_t content_length = 0;
    c.Read(&opcode);
    c.Read(&content_length);
    return opcode == mcap::kChunk && content_length == length - mcap::kRecordPrefixSize;
  }

  void ReadIndexedChunk(const ChunkIndexEntry& chunk) {
    Cursor c(data_ + chunk.chunk_offset + mcap::kRecordPrefixSize, data_ + chunk.chunk_offset + chunk.chunk_length);
    if (DecodeChunk(c)) return;
    for (uint64_t offset : chunk.message_index_offsets) {
      Cursor at = offset < size_ ? At(offset) : Cursor(nullptr, nullptr);
      Record r;
      uint64_t length = 0;
      if (NextRecord(&at, offset, &r, &length) && r.opcode == mcap::kMessageIndex) {
        file_.stats.messages_in_bad_chunks += std::max(0L, MessageIndexEntries(r.content));
      }
    }
  }

  // A Metadata or Attachment record (`opcode`) that the summary indexes at `offset`, `length` bytes long.
  void ReadIndexedRecord(uint64_t offset, uint64_t length, uint8_t opcode) {
    Record r;
    uint64_t content_length = 0;
    Cursor c = offset < size_ && length <= size_ - offset ? Cursor(data_ + offset, data_ + offset + length)
                                                           : Cursor(nullptr, nullptr);
    if (!NextRecord(&c, offset, &r, &content_length) || r.opcode != opcode || !ReadLooseRecord(r)) {
      ++file_.stats.bad_records;
    }
  }

  // The Metadata (`metadata`) and Attachment (`attachments`) records of the data section, by a walk over its
  // records from the Header to DataEnd or the summary; chunks are stepped over, not decoded.
  void WalkDataSection(bool metadata, bool attachments) {
    Cursor c(data_ + data_start_, data_ + summary_start_);
    while (c.left() > 0) {
      Record r;
      uint64_t length = 0;
      if (!NextRecord(&c, static_cast<uint64_t>(c.position() - data_), &r, &length) || r.opcode == mcap::kDataEnd) {
        return;
      }
      if ((metadata && r.opcode == mcap::kMetadata) || (attachments && r.opcode == mcap::kAttachment)) {
        if (!ReadLooseRecord(r)) ++file_.stats.bad_records;
      }
    }
  }

  // ---- Linear scan -----------------------------------------------------------------------------------------

  void LinearScan() {
    McapReadStats& stats = file_.stats;
    Cursor c = At(data_start_);
    bool after_bad_chunk = false;  // MessageIndex records that follow a skipped chunk count its lost messages
    while (c.left() > 0) {
      const uint64_t offset = static_cast<uint64_t>(c.position() - data_);
      Record r;
      uint64_t length = 0;
      if (!NextRecord(&c, offset, &r, &length)) {
        if (file_.messages.empty() && c.left() >= mcap::kRecordPrefixSize) {
          Fail(offset, "record (opcode " + Hex(c.position()[0]) + ") length " + std::to_string(length) +
                           " runs past the end of the file (" + std::to_string(c.left() - mcap::kRecordPrefixSize) +
                           " bytes left)");
        }
        stats.truncated_tail_bytes = static_cast<long>(c.left());
        stats.ends_before_data_end = true;
        return;
      }
      if (r.opcode == mcap::kDataEnd || r.opcode == mcap::kFooter) return;  // the data section is over
      if (r.opcode == mcap::kMessageIndex) {
        if (after_bad_chunk) stats.messages_in_bad_chunks += std::max(0L, MessageIndexEntries(r.content));
        continue;
      }
      after_bad_chunk = false;
      if (r.opcode == mcap::kChunk) {
        after_bad_chunk = !DecodeChunk(r.content);
      } else if (!ReadLooseRecord(r)) {
        ++stats.bad_records;
      }
    }
    stats.ends_before_data_end = true;  // the last record was whole, but the data section never ended: cut
  }

  // A record outside chunks; false when it is one this reader knows and it does not parse.
  bool ReadLooseRecord(const Record& r) {
    switch (r.opcode) {
      case mcap::kMetadata: {
        McapMetadata m;
        if (!ParseMetadata(r.content, &m)) return false;
        file_.metadata.push_back(std::move(m));
        return true;
      }
      case mcap::kAttachment: {
        McapAttachment a;
        if (!ParseAttachment(r.content, &a)) return false;
        file_.attachments.push_back(std::move(a));
        return true;
      }
      case mcap::kHeader:
      case mcap::kAttachmentIndex:
      case mcap::kChunkIndex:
      case mcap::kStatistics:
      case mcap::kMetadataIndex:
      case mcap::kSummaryOffset:
        return true;
      default:
        return ReadContentRecord(r, &file_);
    }
  }

  // Schema, Channel and Message records (inside a chunk or not) into `into`; unknown opcodes are counted in
  // into->stats and ignored. False when a known record does not parse.
  static bool ReadContentRecord(const Record& r, McapFile* into) {
    if (r.opcode == mcap::kSchema) {
      McapSchema s;
      if (!ParseSchema(r.content, &s)) return false;
      into->schemas.emplace(s.id, std::move(s));
    } else if (r.opcode == mcap::kChannel) {
      McapChannel ch;
      if (!ParseChannel(r.content, &ch)) return false;
      into->channels.emplace(ch.id, std::move(ch));
    } else if (r.opcode == mcap::kMessage) {
      into->messages.emplace_back();
      if (!ParseMessage(r.content, &into->messages.back())) {
        into->messages.pop_back();
        return false;
      }
    } else {
      ++into->stats.unknown_records;
    }
    return true;
  }

  // ---- Chunks ----------------------------------------------------------------------------------------------

  // Decodes one Chunk record's content and, when all of it is intact, adds its records. False (and the chunk
  // counted as skipped) otherwise.
  bool DecodeChunk(Cursor c) {
    McapReadStats& stats = file_.stats;
    uint64_t start_time = 0, end_time = 0, uncompressed_size = 0, records_size = 0;
    uint32_t crc = 0;
    std::string compression, why;
    Cursor records(nullptr, nullptr);
    mcap::ChunkCompression kind = mcap::ChunkCompression::kNone;
    const bool framed = c.Read(&start_time) && c.Read(&end_time) && c.Read(&uncompressed_size) && c.Read(&crc) &&
                        c.ReadString(&compression) && c.Read(&records_size) && c.Take(records_size, &records);
    if (!framed || !ParseCompression(compression, &kind) || !PlausibleSize(uncompressed_size, records.left()) ||
        !mcap::DecompressChunk(kind, records.position(), records.left(), uncompressed_size, &chunk_bytes_, &why)) {
      ++stats.chunks_undecodable;
      return false;
    }
    if (crc != 0 && mcap::Crc32Update(0, chunk_bytes_.data(), chunk_bytes_.size()) != crc) {
      ++stats.chunks_bad_crc;
      return false;
    }
    chunk_ = McapFile();
    const auto* begin = reinterpret_cast<const uint8_t*>(chunk_bytes_.data());
    Cursor inner(begin, begin + chunk_bytes_.size());
    while (inner.left() > 0) {
      Record r;
      uint64_t length = 0;
      if (!NextRecord(&inner, 0, &r, &length) || !ReadContentRecord(r, &chunk_)) {
        ++stats.chunks_undecodable;
        stats.messages_in_bad_chunks += static_cast<long>(chunk_.messages.size());
        return false;
      }
    }
    file_.schemas.merge(chunk_.schemas);
    file_.channels.merge(chunk_.channels);
    std::move(chunk_.messages.begin(), chunk_.messages.end(), std::back_inserter(file_.messages));
    stats.unknown_records += chunk_.stats.unknown_records;
    ++stats.chunks;
    return true;
  }

  static bool ParseCompression(const std::string& name, mcap::ChunkCompression* kind) {
    if (name.empty()) {
      *kind = mcap::ChunkCompression::kNone;
    } else if (name == "zstd") {
      *kind = mcap::ChunkCompression::kZstd;
    } else if (name == "lz4") {
      *kind = mcap::ChunkCompression::kLz4;
    } else {
      return false;
    }
    return true;
  }

  static bool PlausibleSize(uint64_t uncompressed_size, uint64_t compressed_size) {
    return uncompressed_size <= kMcapMaxChunkUncompressedBytes &&
           uncompressed_size <= kMcapMaxCompressionRatio * compressed_size + (uint64_t{1} << 20);
  }

  const uint8_t* data_;
  size_t size_;
  const std::string& source_;
  uint64_t data_start_ = 0;     // just after the Header record
  uint64_t summary_start_ = 0;  // of a usable summary section (ReadSummary)
  McapFile file_;
  std::string chunk_bytes_;  // the chunk being decoded, reused
  McapFile chunk_;            // its records until the whole chunk is known intact
};

}  // namespace

std::string McapReadStats::Summary() const {
  std::string s = "read " + Plural(messages, "message", "messages") + " in " + Plural(chunks, "chunk", "chunks");
  std::vector<std::string> skipped;
  if (chunks_bad_crc > 0) skipped.push_back(Plural(chunks_bad_crc, "chunk", "chunks") + " with a bad CRC");
  if (chunks_undecodable > 0) skipped.push_back(Plural(chunks_undecodable, "chunk", "chunks") + " that did not decode");
  if (!skipped.empty() && messages_in_bad_chunks > 0) {
    skipped.back() += " (" + Plural(messages_in_bad_chunks, "message", "messages") + ")";
  }
  if (truncated_tail_bytes > 0) skipped.push_back("a truncated tail of " + Plural(truncated_tail_bytes, "byte", "bytes"));
  if (bad_records > 0) skipped.push_back(Plural(bad_records, "unreadable record", "unreadable records"));
  if (unknown_records > 0) {
    skipped.push_back(Plural(unknown_records, "record", "records") + " with an unknown opcode");
  }
  for (size_t i = 0; i < skipped.size(); ++i) s += (i == 0 ? "; skipped: " : ", ") + skipped[i];
  if (messages == 0 && ends_before_data_end) s += "; the file ends before its first message (cut short: no DataEnd record)";
  if (!summary_used) {
    s += summary_problem.empty() ? "; read by a linear scan" : "; no usable summary: " + summary_problem + " (read by a linear scan)";
  }
  return s;
}

McapFile ParseMcap(const uint8_t* data, size_t size, const std::string& source) {
  return Parser(data, size, source).Run();
}

McapFile ReadMcap(const std::string& path) {
  const std::string bytes = core::ReadWholeFile(path);
  return ParseMcap(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), path);
}

bool IsMcapFile(const std::string& path) {
  const std::string suffix = ".mcap";
  if (path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) return true;
  if (!core::IsRegularFile(path)) return false;
  std::ifstream in(path, std::ios::binary);
  char head[mcap::kMagicSize] = {};
  return in.read(head, sizeof(head)) && std::memcmp(head, mcap::kMagic, mcap::kMagicSize) == 0;
}

}  // namespace uwb::io

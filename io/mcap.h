#pragma once
// MCAP container files (https://mcap.dev/spec, format version 0, magic "\x89MCAP0\r\n"), the rosbag2
// default storage: schemas, channels and messages as bytes. This layer knows nothing of ROS message
// layouts (io/ros2_messages.h encodes those). zstd and lz4 (frame format) chunk compression stay PRIVATE.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace uwb::io {

// ---- Writer -----------------------------------------------------------------------------------------

enum class McapCompression { kNone, kZstd, kLz4 };

// "none", "zstd", "lz4" (the names a CLI flag takes; the Chunk record stores "", "zstd", "lz4").
const char* McapCompressionName(McapCompression c);
// Parses "none", "zstd" or "lz4" into *c; false for anything else (*c unchanged).
bool ParseMcapCompression(const std::string& name, McapCompression* c);

struct McapWriterOptions {
  std::string profile = "ros2";          // Header.profile
  std::string library = "uwbsim";        // Header.library (e.g. "uwbsim 0.1.0")
  McapCompression compression = McapCompression::kZstd;
  uint64_t chunk_size_bytes = 1 << 20;   // uncompressed record bytes per chunk before it is closed
  // False (with the reason in *why) when chunk_size_bytes is outside [1 KiB, 256 MiB].
  bool IsValid(std::string* why) const;
};

// Streams an MCAP file through core::AtomicFile: nothing appears under `path` before Commit(), and a
// writer destroyed without Commit() leaves nothing. Memory stays bounded by one chunk. The same calls give
// the same bytes (no clocks, no pointers in the output).
class McapWriter {
 public:
  // Throws core::InputError when the options are invalid or `path`'s directory is not writable.
  explicit McapWriter(const std::string& path, const McapWriterOptions& options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Registers a schema (e.g. name "sensor_msgs/msg/Range", encoding "ros2msg", data = the .msg text).
  // Returns its id; ids count from 1 (0 means "no schema" in MCAP).
  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  // Registers a channel on a schema returned by AddSchema (or 0 for none), e.g. topic "/uwb/range",
  // message_encoding "cdr". Returns its id; ids count from 0. Throws InputError for an unknown schema id.
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  // Appends one message on a channel returned by AddChannel. Times are nanoseconds (ROS time: since the
  // Unix epoch, or since the start of a simulated run). Throws InputError for an unknown channel id or a
  // write failure.
  void WriteMessage(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                    const uint8_t* data, size_t size);
  // Appends a Metadata record (outside chunks), indexed in the summary.
  void WriteMetadata(const std::string& name, const std::map<std::string, std::string>& entries);
  // Closes the last chunk, writes DataEnd, the summary section, the summary offsets, the footer and the
  // closing magic, then renames the file onto `path`. Further calls are invalid.
  void Commit();

  long messages_written() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// ---- Reader -----------------------------------------------------------------------------------------

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};
struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::vector<uint8_t> data;
};
struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> entries;
};
struct McapAttachment {
  std::string name, media_type;
  uint64_t log_time_ns = 0, create_time_ns = 0;
  std::vector<uint8_t> data;
};

// What reading found and skipped.
struct McapReadStats {
  long messages = 0;                // intact messages returned
  long chunks = 0;                  // intact chunks read
  long chunks_bad_crc = 0;          // chunks skipped whole: CRC mismatch
  long chunks_undecodable = 0;      // chunks skipped whole: bad compression, bad size, bad records inside
  long messages_in_bad_chunks = 0;  // messages lost in skipped chunks (from their MessageIndex/ChunkIndex)
  long truncated_tail_bytes = 0;    // bytes after the last whole record that do not form one
  long bad_records = 0;             // Schema/Channel/Message/Metadata records outside chunks that did not parse
  long unknown_records = 0;         // records with an opcode this reader does not know (ignored, as the spec says)
  bool ends_before_data_end = false;  // a linear scan reached the end of the file before a DataEnd record
  bool summary_used = false;        // read through footer -> summary -> ChunkIndex; false: a linear scan
  std::string summary_problem;      // why the summary was not used ("no footer", "summary CRC mismatch", ...)
  // One line, only the parts that apply, e.g. "read 3000 messages in 4 chunks; skipped: 1 chunk with a bad
  // CRC (750 messages), a truncated tail of 1234 bytes; no summary section (read by a linear scan)".
  std::string Summary() const;
};

struct McapFile {
  std::string profile, library;
  std::map<uint16_t, McapSchema> schemas;
  std::map<uint16_t, McapChannel> channels;
  std::vector<McapMessage> messages;   // every intact message, ordered by log_time (stable)
  std::vector<McapMetadata> metadata;       // in file order
  std::vector<McapAttachment> attachments;  // in file order
  McapReadStats stats;
};

// Limits on untrusted lengths (documented in io/README.md): a chunk may not claim an uncompressed size over
// kMcapMaxChunkUncompressedBytes, nor more than kMcapMaxCompressionRatio x its compressed size + 1 MiB.
constexpr uint64_t kMcapMaxChunkUncompressedBytes = uint64_t{1} << 30;  // 1 GiB
constexpr uint64_t kMcapMaxCompressionRatio = 100;

// Parses a whole MCAP file held in memory; `source` names it in errors. With an intact footer and summary
// the chunks are found through the ChunkIndex records; otherwise by a linear scan of the records from byte 8.
// Either way the messages are the same. Metadata and Attachment records are read through the summary's
// MetadataIndex / AttachmentIndex records, or, when the summary indexes none of a kind (writers may index
// chunks but not metadata), by a walk over the data section's records that skips chunks undecoded.
// Throws core::InputError "<source>: not an MCAP file: bad magic ...", "<source>: byte <offset>: <what was
// expected>" (a bad or truncated Header record, a record running past the end of the file) when the damage
// comes before any intact message, and "<source>: no intact MCAP message (<stats>)" when damage left none,
// or when the file ends before any message and before its DataEnd record (a bag cut short). Damage after
// intact messages is counted in stats, never thrown: a chunk with a bad CRC or one that does not decode is
// skipped whole; a truncated tail ends the scan.
McapFile ParseMcap(const uint8_t* data, size_t size, const std::string& source);

// Reads a whole file (ParseMcap on its bytes). Throws core::InputError naming the file when it cannot be
// read, or as ParseMcap does.
McapFile ReadMcap(const std::string& path);

// True when `path`'s name ends in ".mcap" or its first 8 bytes are the MCAP magic.
bool IsMcapFile(const std::string& path);

}  // namespace uwb::io

// MCAP bags (io/mcap.h): the writer's records read back by the reader, the same bytes for the same calls,
// atomic output, and a damage table for the reader (what throws, what is skipped and counted).
#include "io/mcap.h"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/internal/mcap_compression.h"
#include "io/internal/mcap_format.h"
#include "tests/testing/testing.h"

namespace uwb::io {
namespace {

using core::InputError;

// ---- A small bag ---------------------------------------------------------------------------------------

struct Bag {
  std::vector<McapMessage> messages;  // in writing order
};

std::vector<uint8_t> Payload(int i) {
  std::vector<uint8_t> data(40 + (i * 7) % 90);
  for (size_t k = 0; k < data.size(); ++k) data[k] = static_cast<uint8_t>(i * 31 + k);
  return data;
}

// Two schemas, three channels (one with metadata), `count` messages spread over the channels, two metadata
// records. Channel 2 gets every third message.
Bag WriteBag(const std::string& path, McapCompression compression, int count, uint64_t chunk_size = 1024) {
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = chunk_size;
  options.library = "uwbsim test";
  McapWriter writer(path, options);
  const uint16_t range = writer.AddSchema("sensor_msgs/msg/Range", "ros2msg", "float32 range\n");
  const uint16_t pose = writer.AddSchema("geometry_msgs/msg/PoseStamped", "ros2msg", "geometry_msgs/Pose pose\n");
  const uint16_t channels[3] = {writer.AddChannel(range, "/uwb/range", "cdr", {{"offered_qos_profiles", "- history: 3"}}),
                                writer.AddChannel(pose, "/uwb/pose", "cdr"),
                                writer.AddChannel(range, "/uwb/range_nlos", "cdr")};
  writer.WriteMetadata("rosbag2", {{"ros_distro", "humble"}});
  Bag bag;
  for (int i = 0; i < count; ++i) {
    McapMessage m;
    m.channel_id = channels[i % 3 == 2 ? 2 : i % 2];
    m.sequence = static_cast<uint32_t>(i);
    m.log_time_ns = 1'000'000'000ull + 20'000'000ull * static_cast<uint64_t>(i);
    m.publish_time_ns = m.log_time_ns - 5;
    m.data = Payload(i);
    writer.WriteMessage(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data.data(), m.data.size());
    bag.messages.push_back(std::move(m));
  }
  writer.WriteMetadata("uwbsim", {{"seed", "7"}, {"scene", "office"}});
  EXPECT_EQ(writer.messages_written(), count);
  writer.Commit();
  return bag;
}

void ExpectSameMessages(const std::vector<McapMessage>& got, const std::vector<McapMessage>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].channel_id, want[i].channel_id) << i;
    EXPECT_EQ(got[i].sequence, want[i].sequence) << i;
    EXPECT_EQ(got[i].log_time_ns, want[i].log_time_ns) << i;
    EXPECT_EQ(got[i].publish_time_ns, want[i].publish_time_ns) << i;
    EXPECT_EQ(got[i].data, want[i].data) << i;
  }
}

McapFile Parse(const std::string& bytes, const std::string& source = "bag.mcap") {
  return ParseMcap(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), source);
}

uint64_t LoadU64(const std::string& bytes, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(bytes[at + i]);
  return v;
}
void StoreU64(std::string* bytes, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) (*bytes)[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

// The data section's chunks, walked record by record from byte 8 (independently of the reader).
struct ChunkAt {
  size_t offset = 0, length = 0;  // of the whole Chunk record
  long messages = 0;              // entries of the MessageIndex records after it
};
struct Layout {
  size_t data_start = 0;  // after the Header record
  std::vector<ChunkAt> chunks;
};
Layout Walk(const std::string& bytes) {
  Layout layout;
  size_t at = 8 + 9 + LoadU64(bytes, 9);
  layout.data_start = at;
  while (at + 9 <= bytes.size()) {
    const auto opcode = static_cast<uint8_t>(bytes[at]);
    const size_t length = LoadU64(bytes, at + 1);
    if (opcode == mcap::kDataEnd) break;
    if (opcode == mcap::kChunk) layout.chunks.push_back({at, 9 + length, 0});
    if (opcode == mcap::kMessageIndex) {
      uint32_t array = 0;
      std::memcpy(&array, bytes.data() + at + 9 + 2, 4);
      layout.chunks.back().messages += array / 16;
    }
    at += 9 + length;
  }
  return layout;
}

// ---- Basics --------------------------------------------------------------------------------------------

TEST(McapCrc32, MatchesZlibCheckValueAndIsIncremental) {
  const char* text = "123456789";
  EXPECT_EQ(mcap::Crc32Update(0, text, 9), 0xCBF43926u);
  EXPECT_EQ(mcap::Crc32Update(mcap::Crc32Update(0, text, 4), text + 4, 5), 0xCBF43926u);
  EXPECT_EQ(mcap::Crc32Update(0, text, 0), 0u);
}

TEST(McapCrc32, CombineEqualsTheCrcOfTheConcatenation) {
  std::string bytes(70001, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 2654435761u) >> 13);
  const uint32_t whole = mcap::Crc32Update(0, bytes.data(), bytes.size());
  for (size_t split : {size_t{0}, size_t{1}, size_t{17}, size_t{4096}, size_t{70000}, bytes.size()}) {
    const uint32_t a = mcap::Crc32Update(0, bytes.data(), split);
    const uint32_t b = mcap::Crc32Update(0, bytes.data() + split, bytes.size() - split);
    EXPECT_EQ(mcap::Crc32Combine(a, b, bytes.size() - split), whole) << split;
  }
}

// A chunk that claims another size than its frame header is refused before the claimed size is allocated.
TEST(McapChunkDecompression, AFrameWhoseHeaderSizeDiffersFromTheChunksIsRefusedUnread) {
  const std::string records(5000, 'r');
  for (auto kind : {mcap::ChunkCompression::kZstd, mcap::ChunkCompression::kLz4}) {
    mcap::ChunkCompressor compressor(kind);
    const std::string frame = compressor.Compress(records);
    const auto* data = reinterpret_cast<const uint8_t*>(frame.data());
    std::string out, why;
    ASSERT_TRUE(mcap::DecompressChunk(kind, data, frame.size(), records.size(), &out, &why)) << why;
    EXPECT_EQ(out, records);
    out.clear();
    EXPECT_FALSE(mcap::DecompressChunk(kind, data, frame.size(), 900000, &out, &why));
    const std::string name = kind == mcap::ChunkCompression::kZstd ? "zstd" : "lz4";
    EXPECT_EQ(why, name + ": the frame holds 5000 bytes, the chunk says 900000");
    EXPECT_TRUE(out.empty()) << name << ": allocated " << out.size() << " bytes for a size the frame contradicts";
  }
  std::string out, why;
  EXPECT_FALSE(mcap::DecompressChunk(mcap::ChunkCompression::kZstd, reinterpret_cast<const uint8_t*>("garbage!"), 8, 8,
                                     &out, &why));
  EXPECT_EQ(why, "zstd: not a zstd frame");
}

TEST(McapCompressionNames, ParseWhatTheyPrint) {
  for (McapCompression c : {McapCompression::kNone, McapCompression::kZstd, McapCompression::kLz4}) {
    McapCompression parsed = c == McapCompression::kNone ? McapCompression::kZstd : McapCompression::kNone;
    ASSERT_TRUE(ParseMcapCompression(McapCompressionName(c), &parsed)) << McapCompressionName(c);
    EXPECT_EQ(parsed, c);
  }
  McapCompression c = McapCompression::kLz4;
  EXPECT_FALSE(ParseMcapCompression("gzip", &c));
  EXPECT_EQ(c, McapCompression::kLz4);
}

TEST(McapWriterOptions, ChunkSizeMustBeBetween1KiBAnd256MiB) {
  McapWriterOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why));
  options.chunk_size_bytes = 1023;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why, "MCAP chunk size: expected 1 KiB .. 256 MiB (1024 .. 268435456 bytes), got 1023");
  options.chunk_size_bytes = (uint64_t{256} << 20) + 1;
  EXPECT_FALSE(options.IsValid(&why));
  const std::string path = testing::MakeTempDir() + "/bad.mcap";
  try {
    McapWriter writer(path, options);
    FAIL() << "accepted a 256 MiB + 1 chunk";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": MCAP chunk size: expected 1 KiB .. 256 MiB (1024 .. 268435456 bytes), got 268435457");
  }
  EXPECT_FALSE(testing::FileExists(path));
}

TEST(McapWriter, RefusesAnUnwritableDirectoryWithAnInputError) {
  const std::string path = testing::MakeTempDir() + "/no/such/dir/run.mcap";
  try {
    McapWriter writer(path);
    FAIL() << "opened " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/no/such/dir"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_FALSE(testing::FileExists(path));
}

TEST(McapWriter, RefusesUnknownSchemaAndChannelIds) {
  const std::string path = testing::MakeTempDir() + "/ids.mcap";
  McapWriter writer(path);
  EXPECT_THROW(writer.AddChannel(1, "/t", "cdr"), InputError);
  const uint16_t schema = writer.AddSchema("s", "ros2msg", "");
  EXPECT_EQ(schema, 1);
  EXPECT_EQ(writer.AddChannel(schema, "/t", "cdr"), 0);
  const uint8_t byte = 0;
  try {
    writer.WriteMessage(1, 0, 0, 0, &byte, 1);
    FAIL() << "accepted channel 1";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": MCAP message: unknown channel id 1");
  }
}

TEST(McapWriter, NothingUnderTheFinalNameBeforeCommitNorAfterAnAbandonedWriter) {
  const std::string dir = testing::MakeTempDir();
  {
    McapWriter writer(dir + "/abandoned.mcap");
    const uint16_t ch = writer.AddChannel(0, "/t", "cdr");
    const uint8_t byte = 1;
    writer.WriteMessage(ch, 0, 1, 1, &byte, 1);
    EXPECT_FALSE(testing::FileExists(dir + "/abandoned.mcap"));
  }
  EXPECT_TRUE(testing::ListDir(dir).empty()) << "a temporary was left: " << testing::ListDir(dir)[0];
  McapWriter writer(dir + "/kept.mcap");
  writer.AddChannel(0, "/t", "cdr");
  EXPECT_FALSE(testing::FileExists(dir + "/kept.mcap"));
  writer.Commit();
  EXPECT_TRUE(testing::FileExists(dir + "/kept.mcap"));
}

TEST(McapWriter, StartsWithMagicAndHeaderAndEndsWithFooterAndMagic) {
  const std::string path = testing::MakeTempDir() + "/layout.mcap";
  WriteBag(path, McapCompression::kNone, 10);
  const std::string bytes = testing::ReadFile(path);
  ASSERT_GT(bytes.size(), 8u + 9 + 29 + 8);
  EXPECT_EQ(bytes.substr(0, 8), std::string(mcap::kMagic, 8));
  EXPECT_EQ(bytes.substr(bytes.size() - 8), std::string(mcap::kMagic, 8));
  EXPECT_EQ(bytes[8], mcap::kHeader);
  const size_t footer = bytes.size() - 8 - 29;
  EXPECT_EQ(bytes[footer], mcap::kFooter);
  const uint64_t summary_start = LoadU64(bytes, footer + 9);
  const uint64_t summary_offset_start = LoadU64(bytes, footer + 17);
  EXPECT_EQ(bytes[summary_start], mcap::kSchema) << "the summary opens with the Schema group";
  EXPECT_EQ(bytes[summary_offset_start], mcap::kSummaryOffset);
  EXPECT_EQ(bytes[summary_start - 13], mcap::kDataEnd) << "DataEnd (9 + 4 bytes) ends the data section";
  uint32_t data_crc = 0;
  std::memcpy(&data_crc, bytes.data() + summary_start - 4, 4);
  EXPECT_EQ(data_crc, mcap::Crc32Update(0, bytes.data(), summary_start - 13));
}

// ---- Round trips ---------------------------------------------------------------------------------------

class McapRoundTrip : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapRoundTrip, EveryMessageComesBackThroughTheSummary) {
  const std::string path = testing::MakeTempDir() + "/run.mcap";
  const Bag bag = WriteBag(path, GetParam(), 200);
  const McapFile file = ReadMcap(path);
  EXPECT_EQ(file.profile, "ros2");
  EXPECT_EQ(file.library, "uwbsim test");
  ASSERT_EQ(file.schemas.size(), 2u);
  EXPECT_EQ(file.schemas.at(2).name, "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(file.schemas.at(2).encoding, "ros2msg");
  EXPECT_EQ(file.schemas.at(2).data, "geometry_msgs/Pose pose\n");
  ASSERT_EQ(file.channels.size(), 3u);
  EXPECT_EQ(file.channels.at(0).topic, "/uwb/range");
  EXPECT_EQ(file.channels.at(0).schema_id, 1);
  EXPECT_EQ(file.channels.at(0).message_encoding, "cdr");
  EXPECT_EQ(file.channels.at(0).metadata.at("offered_qos_profiles"), "- history: 3");
  EXPECT_EQ(file.channels.at(2).topic, "/uwb/range_nlos");
  ExpectSameMessages(file.messages, bag.messages);
  ASSERT_EQ(file.metadata.size(), 2u);
  EXPECT_EQ(file.metadata[0].name, "rosbag2");
  EXPECT_EQ(file.metadata[1].entries.at("scene"), "office");
  EXPECT_TRUE(file.stats.summary_used);
  EXPECT_GT(file.stats.chunks, 3);
  EXPECT_EQ(file.stats.Summary(), "read 200 messages in " + std::to_string(file.stats.chunks) + " chunks");
  EXPECT_EQ(static_cast<long>(Walk(testing::ReadFile(path)).chunks.size()), file.stats.chunks);
}

TEST_P(McapRoundTrip, ALinearScanReadsTheSameMessages) {
  const std::string path = testing::MakeTempDir() + "/run.mcap";
  const Bag bag = WriteBag(path, GetParam(), 120);
  std::string bytes = testing::ReadFile(path);
  bytes.resize(bytes.size() - 8 - 29);  // no footer, no closing magic
  const McapFile file = Parse(bytes);
  EXPECT_FALSE(file.stats.summary_used);
  EXPECT_EQ(file.stats.summary_problem, "no closing magic");
  ExpectSameMessages(file.messages, bag.messages);
  EXPECT_EQ(file.channels.size(), 3u);
  EXPECT_EQ(file.metadata.size(), 2u);
}

TEST_P(McapRoundTrip, SameCallsGiveTheSameBytes) {
  const std::string dir = testing::MakeTempDir();
  WriteBag(dir + "/a.mcap", GetParam(), 150);
  WriteBag(dir + "/b.mcap", GetParam(), 150);
  EXPECT_EQ(testing::ReadFile(dir + "/a.mcap"), testing::ReadFile(dir + "/b.mcap"));
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd, McapCompression::kLz4),
                         [](const auto& info) { return std::string(McapCompressionName(info.param)); });

TEST(McapReader, OrdersMessagesByLogTimeKeepingTheOrderOfEqualTimes) {
  const std::string path = testing::MakeTempDir() + "/order.mcap";
  {
    McapWriter writer(path);
    const uint16_t ch = writer.AddChannel(0, "/t", "cdr");
    const uint64_t times[] = {30, 10, 20, 10};
    for (uint32_t i = 0; i < 4; ++i) writer.WriteMessage(ch, i, times[i], 0, nullptr, 0);
    writer.Commit();
  }
  const McapFile file = ReadMcap(path);
  ASSERT_EQ(file.messages.size(), 4u);
  const uint32_t sequences[] = {1, 3, 2, 0};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(file.messages[i].sequence, sequences[i]) << i;
}

TEST(McapReader, AnEmptyBagHasNoMessagesAndNoError) {
  const std::string path = testing::MakeTempDir() + "/empty.mcap";
  McapWriter writer(path);
  writer.Commit();
  const McapFile file = ReadMcap(path);
  EXPECT_TRUE(file.messages.empty());
  EXPECT_EQ(file.stats.Summary(), "read 0 messages in 0 chunks; no usable summary: the summary indexes no chunk (read by a linear scan)");
}

TEST(McapReader, IsMcapFileByNameOrMagic) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/bag.bin", std::string(mcap::kMagic, 8) + "rest");
  testing::WriteFile(dir + "/log.csv", "t_s,anchor_id\n");
  EXPECT_TRUE(IsMcapFile(dir + "/bag.bin"));
  EXPECT_FALSE(IsMcapFile(dir + "/log.csv"));
  EXPECT_TRUE(IsMcapFile(dir + "/missing.mcap"));
  try {
    ReadMcap(dir + "/missing.mcap");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir + "/missing.mcap: ", 0), 0u) << e.what();
  }
}

TEST(McapFuzzSeeds, EachSeedIsASmallBagThatReads) {
  // tests/fuzz/corpus/mcap: this writer's bags (none, zstd, lz4), one cut without its footer, and one written by
  // the official TypeScript writer (@mcap/core 2.2.2, lz4 chunks).
  const std::string dir = testing::RepoPath("tests/fuzz/corpus/mcap");
  const std::vector<std::string> names = testing::ListDir(dir);
  ASSERT_GE(names.size(), 5u);
  for (const std::string& name : names) {
    const std::string bytes = testing::ReadFile(dir + "/" + name);
    EXPECT_LT(bytes.size(), 4096u) << name;
    const McapFile file = Parse(bytes, name);
    EXPECT_GT(file.stats.messages, 0) << name;
    EXPECT_EQ(file.stats.summary_used, name.find("truncated") == std::string::npos) << name << ": " << file.stats.Summary();
  }
}

// ---- Damage --------------------------------------------------------------------------------------------

using Mutation = std::function<void(std::string* bytes, const Layout& layout)>;

struct Damage {
  std::string name;
  McapCompression compression = McapCompression::kNone;
  Mutation mutate;
  std::string error;  // the whole InputError message, "" when the file must read
  // When it reads: the chunks (1-based) whose messages come back, and what the stats count.
  std::vector<int> chunks_read;
  long bad_crc = 0, undecodable = 0;
  bool crc_or_undecodable = false;  // compressed data: a flipped byte may break the CRC or the decoder
  int lost_chunk = 0;               // the chunk whose messages count as lost (0: none)
  bool truncated = false;
  bool summary_used = false;
  std::string summary_problem;
  long unknown = 0;
};

Damage Refused(const char* name, McapCompression compression, Mutation mutate, const std::string& error) {
  Damage d;
  d.name = name;
  d.compression = compression;
  d.mutate = std::move(mutate);
  d.error = error;
  return d;
}

// A damaged file that reads: by the summary when `summary_problem` is empty, else by a linear scan.
Damage Reads(const char* name, McapCompression compression, Mutation mutate, std::vector<int> chunks_read,
             const std::string& summary_problem) {
  Damage d;
  d.name = name;
  d.compression = compression;
  d.mutate = std::move(mutate);
  d.chunks_read = std::move(chunks_read);
  d.summary_used = summary_problem.empty();
  d.summary_problem = summary_problem;
  return d;
}

// Chunk `n` (1-based) skipped: its messages counted as lost.
Damage Skips(Damage d, int n, long bad_crc, long undecodable) {
  d.lost_chunk = n;
  d.bad_crc = bad_crc;
  d.undecodable = undecodable;
  return d;
}
Damage SkipsCompressed(Damage d, int n) {
  d = Skips(std::move(d), n, 0, 0);
  d.crc_or_undecodable = true;
  return d;
}
Damage Truncated(Damage d) {
  d.truncated = true;
  return d;
}
Damage Unknown(Damage d, long unknown) {
  d.unknown = unknown;
  return d;
}

void PrintTo(const Damage& d, std::ostream* os) { *os << d.name; }

std::string Describe(const ::testing::TestParamInfo<Damage>& info) { return info.param.name; }

class McapDamage : public ::testing::TestWithParam<Damage> {};

TEST_P(McapDamage, ThrowsBeforeAnyMessageOrCountsWhatWasSkipped) {
  const Damage& d = GetParam();
  const std::string path = testing::MakeTempDir() + "/bag.mcap";
  const Bag bag = WriteBag(path, d.compression, 31);
  std::string bytes = testing::ReadFile(path);
  const Layout layout = Walk(bytes);
  ASSERT_EQ(layout.chunks.size(), 4u) << "the table expects a bag of 4 chunks";
  d.mutate(&bytes, layout);
  if (!d.error.empty()) {
    try {
      Parse(bytes, "bad.mcap");
      FAIL() << "read a file that must throw";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), d.error);
    }
    return;
  }
  const McapFile file = Parse(bytes, "bad.mcap");
  std::vector<McapMessage> expected;
  size_t first = 0;
  for (size_t c = 0; c < 4; ++c) {
    const size_t n = static_cast<size_t>(layout.chunks[c].messages);
    for (int read : d.chunks_read) {
      if (read == static_cast<int>(c) + 1) expected.insert(expected.end(), bag.messages.begin() + first, bag.messages.begin() + first + n);
    }
    first += n;
  }
  ExpectSameMessages(file.messages, expected);
  const McapReadStats& s = file.stats;
  EXPECT_EQ(s.chunks, static_cast<long>(d.chunks_read.size()));
  if (d.crc_or_undecodable) {
    EXPECT_EQ(s.chunks_bad_crc + s.chunks_undecodable, 1);
  } else {
    EXPECT_EQ(s.chunks_bad_crc, d.bad_crc);
    EXPECT_EQ(s.chunks_undecodable, d.undecodable);
  }
  EXPECT_EQ(s.messages_in_bad_chunks, d.lost_chunk == 0 ? 0 : layout.chunks[d.lost_chunk - 1].messages);
  EXPECT_EQ(s.truncated_tail_bytes > 0, d.truncated);
  EXPECT_EQ(s.summary_used, d.summary_used);
  EXPECT_EQ(s.summary_problem, d.summary_problem);
  EXPECT_EQ(s.unknown_records, d.unknown);
  EXPECT_EQ(s.Summary().find('\n'), std::string::npos);
}

// Flips a byte in the middle of chunk `n`'s records (1-based), after its fixed fields.
void CorruptChunk(std::string* bytes, const Layout& layout, int n) {
  const ChunkAt& c = layout.chunks[n - 1];
  (*bytes)[c.offset + c.length - (c.length - 60) / 2] ^= 0x5A;
}

const std::vector<int> kAll = {1, 2, 3, 4};

// The refusals use uncompressed bags, whose bytes (and so the offsets in the messages) are this writer's alone.
INSTANTIATE_TEST_SUITE_P(
    Table, McapDamage,
    ::testing::Values(
        Refused("BadMagic", McapCompression::kZstd, [](std::string* b, const Layout&) { (*b)[1] = 'X'; },
                "bad.mcap: not an MCAP file: bad magic (expected the 8 bytes 89 4D 43 41 50 30 0D 0A)"),
        Refused("Empty", McapCompression::kZstd, [](std::string* b, const Layout&) { b->clear(); },
                "bad.mcap: not an MCAP file: bad magic (expected the 8 bytes 89 4D 43 41 50 30 0D 0A)"),
        Refused("BadHeaderOpcode", McapCompression::kNone, [](std::string* b, const Layout&) { (*b)[8] = 0x05; },
                "bad.mcap: byte 8: bad header record: expected opcode 0x01, got 0x05"),
        Refused("TruncatedInsideHeaderPrefix", McapCompression::kNone, [](std::string* b, const Layout&) { b->resize(12); },
                "bad.mcap: byte 8: bad header record: truncated (4 bytes after the magic, a record prefix needs 9)"),
        Refused("TruncatedInsideHeader", McapCompression::kNone, [](std::string* b, const Layout&) { b->resize(24); },
                "bad.mcap: byte 8: bad header record: length 23 runs past the end of the file (7 bytes left)"),
        Refused("HeaderStringPastItsRecord", McapCompression::kNone, [](std::string* b, const Layout&) { (*b)[17] = 100; },
                "bad.mcap: byte 8: bad header record: its profile and library strings run past its length 23"),
        Refused("TruncatedInsideChunk1", McapCompression::kNone,
                [](std::string* b, const Layout& l) { b->resize(l.chunks[0].offset + 40); },
                "bad.mcap: byte 88: record (opcode 0x06) length 1110 runs past the end of the file (31 bytes left)"),
        Refused("AbsurdRecordLengthBeforeAnyMessage", McapCompression::kNone,
                [](std::string* b, const Layout& l) { StoreU64(b, l.chunks[0].offset + 1, uint64_t{1} << 62); },
                "bad.mcap: byte 88: record (opcode 0x06) length 4611686018427387904 runs past the end of the file (5664 bytes left)"),
        // Cut on a record boundary before the first message: whole records, but no message and no DataEnd.
        Refused("CutBeforeChunk1", McapCompression::kNone,
                [](std::string* b, const Layout& l) { b->resize(l.chunks[0].offset); },
                "bad.mcap: no intact MCAP message (read 0 messages in 0 chunks; the file ends before its first "
                "message (cut short: no DataEnd record); no usable summary: no closing magic (read by a linear scan))"),
        Refused("EveryChunkBad", McapCompression::kNone,
                [](std::string* b, const Layout& l) {
                  for (int n = 1; n <= 4; ++n) CorruptChunk(b, l, n);
                },
                "bad.mcap: no intact MCAP message (read 0 messages in 0 chunks; skipped: 4 chunks with a bad CRC (31 messages))"),
        Truncated(Reads("TruncatedTailAfterChunk2Of4", McapCompression::kZstd,
                        [](std::string* b, const Layout& l) { b->resize(l.chunks[2].offset + l.chunks[2].length / 2); },
                        {1, 2}, "no closing magic")),
        Truncated(Reads("AbsurdRecordLengthAtChunk3", McapCompression::kNone,
                        [](std::string* b, const Layout& l) { StoreU64(b, l.chunks[2].offset + 1, ~uint64_t{0}); },
                        {1, 2}, "a chunk index points at no chunk record (byte 2653)")),
        Skips(Reads("BadCrcInChunk2", McapCompression::kNone, [](std::string* b, const Layout& l) { CorruptChunk(b, l, 2); },
                    {1, 3, 4}, ""),
              2, 1, 0),
        SkipsCompressed(Reads("CorruptByteInChunk2sZstdData", McapCompression::kZstd,
                              [](std::string* b, const Layout& l) { CorruptChunk(b, l, 2); }, {1, 3, 4}, ""),
                        2),
        SkipsCompressed(Reads("CorruptByteInChunk2sLz4Data", McapCompression::kLz4,
                              [](std::string* b, const Layout& l) { CorruptChunk(b, l, 2); }, {1, 3, 4}, ""),
                        2),
        Skips(Reads("BadCrcInChunk2WithoutFooter", McapCompression::kNone,
                    [](std::string* b, const Layout& l) {
                      CorruptChunk(b, l, 2);
                      b->resize(b->size() - 37);
                    },
                    {1, 3, 4}, "no closing magic"),
              2, 1, 0),
        Skips(Reads("AbsurdUncompressedSizeInChunk2", McapCompression::kZstd,
                    [](std::string* b, const Layout& l) { StoreU64(b, l.chunks[1].offset + 9 + 16, uint64_t{1} << 40); },
                    {1, 3, 4}, ""),
              2, 0, 1),
        Reads("FooterRemoved", McapCompression::kZstd, [](std::string* b, const Layout&) { b->resize(b->size() - 37); },
              kAll, "no closing magic"),
        Reads("SummaryCrcWrong", McapCompression::kZstd, [](std::string* b, const Layout&) { (*b)[b->size() - 9] ^= 1; },
              kAll, "summary CRC mismatch"),
        Reads("SummaryByteChanged", McapCompression::kLz4,
              [](std::string* b, const Layout&) { (*b)[LoadU64(*b, b->size() - 37 + 9) + 20] ^= 1; }, kAll,
              "summary CRC mismatch"),
        Unknown(Reads("UnknownOpcodeRecordInserted", McapCompression::kZstd,
                      [](std::string* b, const Layout& l) {
                        b->insert(l.data_start, std::string("\x80\x03\0\0\0\0\0\0\0abc", 12));
                      },
                      kAll, "summary CRC mismatch"),
                1)),
    Describe);

}  // namespace
}  // namespace uwb::io

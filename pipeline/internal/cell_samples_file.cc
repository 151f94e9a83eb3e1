#include "pipeline/internal/cell_samples_file.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/sha256.h"
#include "core/text.h"
#include "core/text_table.h"
#include "pipeline/messages.h"
#include "sim/robot.h"
#include "sim/scene.h"

namespace uwb::pipeline::internal {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'U', 'W', 'B', 'C', 'E', 'L', 'L', 'S'};
// 2: a SHA-256 of the payload after the header (version 1 had none, so 27 of 30 corrupted files were read).
constexpr uint32_t kVersion = 2;
constexpr size_t kDigestChars = 64;  // the payload's SHA-256, lowercase hex
constexpr uint32_t kByteOrderMark = 0x01020304;

// A file's bytes by their hash ("" for no file).
std::string FileHash(const std::string& path) {
  if (path.empty()) return "";
  return core::Hex64(core::Fnv1a64(core::ReadWholeFile(path)));
}

class Writer {
 public:
  template <typename T>
  void Put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(&bytes_[at], &v, sizeof(T));
  }
  void PutText(const std::string& s) {
    Put<uint64_t>(s.size());
    bytes_ += s;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& path, std::string bytes) : path_(path), bytes_(std::move(bytes)) {}
  // The next `n` bytes as they are.
  std::string GetBytes(size_t n, const char* what) {
    if (bytes_.size() - at_ < n) Fail(std::string("truncated in ") + what);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  // The SHA-256 of every byte from here to the end.
  std::string RestDigest() const {
    core::Sha256 sha;
    sha.Update(std::string_view(bytes_).substr(at_));
    return sha.HexDigest();
  }
  template <typename T>
  T Get(const char* what) {
    if (bytes_.size() - at_ < sizeof(T)) Fail(std::string("truncated in ") + what);
    T v;
    std::memcpy(&v, &bytes_[at_], sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  // A count of items of at least `item_bytes` each: refused when the bytes left cannot hold them.
  uint64_t Count(const char* what, size_t item_bytes) {
    const uint64_t n = Get<uint64_t>(what);
    if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes) {
      Fail(std::string(what) + " count " + std::to_string(n) + " exceeds the bytes left");
    }
    return n;
  }
  std::string GetText(const char* what) {
    const uint64_t n = Count(what, 1);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  bool AtEnd() const { return at_ == bytes_.size(); }
  [[noreturn]] void Fail(const std::string& why) const {
    core::ThrowInputError(path_, "not a valid uwbsim cells file: " + why + " (at byte " + std::to_string(at_) + ")");
  }

 private:
  std::string path_;
  std::string bytes_;
  size_t at_ = 0;
};

constexpr size_t kRowBytes = 9 * sizeof(double) + sizeof(int32_t) + sizeof(uint8_t);

// The first key=value line that differs between two fingerprints, as "key: a here, b there".
std::string FirstDifference(const std::string& expected, const std::string& got) {
  std::map<std::string, std::string> a, b;
  for (const auto* in : {&expected, &got}) {
    for (const std::string& line : core::SplitList(*in, '\n')) {
      const size_t eq = line.find('=');
      if (eq == std::string::npos) continue;
      (in == &expected ? a : b)[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    const std::string there = it == b.end() ? "(none)" : it->second;
    if (there != v) return k + " is '" + there + "' in the file, '" + v + "' in this run";
  }
  return "the fingerprints differ";
}

}  // namespace

std::string CellFingerprint(const CoverageOptions& s, const std::string& mounts_path) {
  std::string f;
  f += "uwbsim=" + std::string(Version()) + "\n";
  f += "scene=" + FileHash(sim::ScenePath(s.scene)) + "\n";
  f += "materials=" + FileHash(sim::MaterialLibraryPath()) + "\n";
  f += "robot=" + FileHash(sim::DefaultRobotPath()) + "\n";
  f += "mounts=" + FileHash(mounts_path) + "\n";
  f += "model=" + FileHash(s.model) + "\n";
  f += "method=" + std::string(core::MethodName(s.method)) + "\n";
  f += "grid_m=" + core::FormatFixed(s.grid_m, 6) + "\n";
  f += "height_m=" + core::FormatFixed(s.height_m, 6, "robot") + "\n";
  f += "dwell_s=" + core::FormatFixed(s.dwell_s, 6) + "\n";
  f += "rate_hz=" + core::FormatFixed(s.rate_hz, 6) + "\n";
  f += "draws=" + std::to_string(s.draws) + "\n";
  f += "seed=" + std::to_string(s.seed) + "\n";
  f += "people=" + std::to_string(s.people) + "\n";
  return f;
}

void WriteCellSamples(const std::string& path, const CellSamplesFile& file) {
  Writer header;
  for (char c : kMagic) header.Put(c);
  header.Put(kVersion);
  header.Put(kByteOrderMark);
  Writer w;  // the payload, after its digest
  w.PutText(file.fingerprint);
  w.Put<int32_t>(file.shard.index);
  w.Put<int32_t>(file.shard.count);
  w.Put<uint64_t>(file.total_cells);
  w.Put<uint64_t>(file.cells.size());
  for (const CellSamples& c : file.cells) {
    w.Put<uint64_t>(c.cell);
    w.Put<uint64_t>(c.draws.size());
    for (const DrawSamples& d : c.draws) {
      w.Put(d.ticks.t0_s);
      w.Put(d.ticks.rate_hz);
      w.Put<int64_t>(d.ticks.count);
      w.Put<uint8_t>(d.p_los.empty() ? 0 : 1);
      w.Put<uint64_t>(d.rows.size());
      for (size_t i = 0; i < d.rows.size(); ++i) {
        const core::Measurement& m = d.rows[i];
        for (double v : {m.t_s, m.range_m, m.rx_rssi_dbm, m.fp_rssi_dbm, m.range_std_m, m.p_WA.x(), m.p_WA.y(), m.p_WA.z(),
                         d.p_los.empty() ? core::kNaN : d.p_los[i]}) {
          w.Put(v);
        }
        w.Put<int32_t>(m.anchor_id);
        w.Put<uint8_t>(static_cast<uint8_t>(d.conditions[i]));
      }
      w.Put<uint64_t>(d.p_WT.size());
      for (const Eigen::Vector3d& p : d.p_WT) {
        for (int k = 0; k < 3; ++k) w.Put(p[k]);
      }
    }
  }
  core::Sha256 sha;
  sha.Update(w.bytes());
  core::WriteFileAtomically(path, header.bytes() + sha.HexDigest() + w.bytes());
}

CellSamplesFile ReadCellSamples(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) core::ThrowInputError(path, "is a directory, expected a cells file");
  Reader r(path, core::ReadWholeFile(path));
  for (char c : kMagic) {
    if (r.Get<char>("the header") != c) r.Fail("expected the header UWBCELLS (a file `layout-optimize --shard` wrote)");
  }
  if (const uint32_t v = r.Get<uint32_t>("the version"); v != kVersion) {
    if (v == 1) {
      r.Fail("version 1, written by an older uwbsim without a payload checksum; expected version " +
             std::to_string(kVersion) + ": simulate the cells again (layout-optimize --shard K/N)");
    }
    r.Fail("version " + std::to_string(v) + ", expected " + std::to_string(kVersion));
  }
  if (r.Get<uint32_t>("the byte order mark") != kByteOrderMark) r.Fail("written on a host of the other byte order");
  // Nothing of the payload is trusted, nor anything allocated for it, before its checksum holds.
  const std::string digest = r.GetBytes(kDigestChars, "the payload checksum");
  if (const std::string actual = r.RestDigest(); actual != digest) {
    r.Fail("the payload's SHA-256 is " + actual.substr(0, 16) + "..., the header records " +
           digest.substr(0, 16) + "...: the file is damaged");
  }
  CellSamplesFile f;
  f.fingerprint = r.GetText("the fingerprint");
  f.shard.index = r.Get<int32_t>("the shard");
  f.shard.count = r.Get<int32_t>("the shard");
  if (f.shard.count < 1 || f.shard.index < 1 || f.shard.index > f.shard.count) r.Fail("shard " + f.shard.ToString());
  f.total_cells = r.Get<uint64_t>("the cell total");
  const uint64_t n = r.Count("cells", 2 * sizeof(uint64_t));
  for (uint64_t c = 0; c < n; ++c) {
    CellSamples cell;
    cell.cell = r.Get<uint64_t>("a cell");
    const uint64_t draws = r.Count("draws", 3 * sizeof(double));
    for (uint64_t k = 0; k < draws; ++k) {
      DrawSamples d;
      d.ticks.t0_s = r.Get<double>("a tick schedule");
      d.ticks.rate_hz = r.Get<double>("a tick schedule");
      d.ticks.count = static_cast<long>(r.Get<int64_t>("a tick schedule"));
      if (!(d.ticks.rate_hz > 0.0) || d.ticks.count < 1) r.Fail("a tick schedule without ticks");
      const bool has_p_los = r.Get<uint8_t>("a draw") != 0;
      const uint64_t rows = r.Count("rows", kRowBytes);
      d.rows.resize(rows);
      d.conditions.resize(rows);
      if (has_p_los) d.p_los.resize(rows);
      for (uint64_t i = 0; i < rows; ++i) {
        core::Measurement& m = d.rows[i];
        double v[9];
        for (double& x : v) x = r.Get<double>("a row");
        m.t_s = v[0];
        m.range_m = v[1];
        m.rx_rssi_dbm = v[2];
        m.fp_rssi_dbm = v[3];
        m.range_std_m = v[4];
        m.p_WA = Eigen::Vector3d(v[5], v[6], v[7]);
        if (has_p_los) d.p_los[i] = v[8];
        m.anchor_id = r.Get<int32_t>("a row");
        const uint8_t condition = r.Get<uint8_t>("a row");
        if (condition > static_cast<uint8_t>(core::Condition::kNlosHard)) r.Fail("a row's condition " + std::to_string(condition));
        d.conditions[i] = static_cast<core::Condition>(condition);
      }
      const uint64_t ticks = r.Count("tag positions", 3 * sizeof(double));
      // One tag position per tick: the tick count sizes the evaluation's per-tick tables.
      if (ticks != static_cast<uint64_t>(d.ticks.count)) {
        r.Fail(std::to_string(ticks) + " tag positions for a tick schedule of " + std::to_string(d.ticks.count) + " ticks");
      }
      d.p_WT.resize(ticks);
      for (Eigen::Vector3d& p : d.p_WT) {
        for (int k = 0; k < 3; ++k) p[k] = r.Get<double>("a tag position");
      }
      cell.draws.push_back(std::move(d));
    }
    f.cells.push_back(std::move(cell));
  }
  if (!r.AtEnd()) r.Fail("bytes after the last cell");
  return f;
}

std::vector<CellSamples> LoadCellShards(const std::vector<std::string>& paths, const std::string& fingerprint) {
  if (paths.empty()) core::ThrowInputError("cells", "expected at least one cells file");
  std::vector<CellSamples> cells;
  std::map<int, std::string> shard_files;
  int count = 0;
  size_t total = 0;
  for (const std::string& path : paths) {
    CellSamplesFile f = ReadCellSamples(path);
    if (f.fingerprint != fingerprint) {
      core::ThrowInputError(path, "simulated with other inputs than this run: " + FirstDifference(fingerprint, f.fingerprint));
    }
    if (count == 0) {
      count = f.shard.count;
      total = f.total_cells;
    } else if (f.shard.count != count || f.total_cells != total) {
      core::ThrowInputError(path, "shard " + f.shard.ToString() + " of another split than " + paths[0] + "'s (" +
                                      std::to_string(count) + " shards)");
    }
    const auto [it, fresh] = shard_files.emplace(f.shard.index, path);
    if (!fresh) core::ThrowInputError(path, "holds shard " + f.shard.ToString() + ", as " + it->second + " does");
    for (CellSamples& c : f.cells) cells.push_back(std::move(c));
  }
  std::string missing;
  for (int k = 1; k <= count; ++k) {
    if (!shard_files.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(count);
  }
  if (!missing.empty()) core::ThrowInputError("cells", "shard(s) " + missing + " missing: expected every shard of the simulation");
  std::sort(cells.begin(), cells.end(), [](const CellSamples& a, const CellSamples& b) { return a.cell < b.cell; });
  for (size_t i = 1; i < cells.size(); ++i) {
    if (cells[i].cell == cells[i - 1].cell) core::ThrowInputError("cells", "cell " + std::to_string(cells[i].cell) + " is in two files");
  }
  if (cells.size() != total) {
    core::ThrowInputError("cells", "the files hold " + std::to_string(cells.size()) + " cells, expected " + std::to_string(total));
  }
  return cells;
}

}  // namespace uwb::pipeline::internal

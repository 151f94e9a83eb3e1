#pragma once
// Simulated coverage cells on disk, so that the costly half of `layout-optimize` (ray casting every cell with
// every candidate mount) can run as shards on several hosts (`--shard K/N` writes one file) and be searched
// once, or several times with other counts and objectives, from the files (`--cells a,b,...`).
//
// The file: "UWBCELLS", a format version (2) and a byte-order mark, then the SHA-256 of everything after it
// (64 lowercase hex digits), then that payload: the simulation's fingerprint (key=value lines: every input that
// changes the rows, each file by the hash of its bytes), the shard K/N, the number of cells of the whole
// simulation, then each of this shard's cells: its index, and per draw its tick schedule, rows (time, anchor,
// range, powers, range STD, anchor position, condition, P(LOS)) and true tag positions. Numbers are written in
// the host's byte order (little-endian on x86-64 and arm64, the only hosts uwbsim builds on); the file is
// refused elsewhere by its byte-order mark. Written atomically.
#include <string>
#include <vector>

#include "pipeline/internal/coverage_cells.h"
#include "pipeline/shard.h"

namespace uwb::pipeline::internal {

struct CellSamplesFile {
  std::string fingerprint;     // key=value lines (CellFingerprint)
  ShardSpec shard;             // which shard of the simulation's cells this file holds
  size_t total_cells = 0;      // cells of the whole simulation (every shard)
  std::vector<CellSamples> cells;
};

// The fingerprint of a simulation: the scene, mounts and model files by the FNV-1a hash of their bytes (a
// built-in scene by its file under sim::DataDir()), and the sampling options, as "key=value" lines.
std::string CellFingerprint(const CoverageOptions& sampling, const std::string& mounts_path);

void WriteCellSamples(const std::string& path, const CellSamplesFile& file);

// Throws core::InputError naming the file for a file that is not a cells file, of another version (version 1,
// which had no checksum, by name) or byte order, whose payload is not the SHA-256 its header records (any
// corrupted byte), or inconsistent (a count beyond the bytes left, a tick count other than its tag positions).
// Nothing is allocated for the payload before its checksum holds.
CellSamplesFile ReadCellSamples(const std::string& path);

// The cells of all `paths` (the shards of one simulation, in any order), in cell order. Throws
// core::InputError naming the file when one's fingerprint differs from `fingerprint` (naming the first key
// that differs), when two files hold the same shard or a cell twice, or when shards are missing (naming them).
std::vector<CellSamples> LoadCellShards(const std::vector<std::string>& paths, const std::string& fingerprint);

}  // namespace uwb::pipeline::internal

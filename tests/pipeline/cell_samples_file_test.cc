// pipeline::internal cells files (.uwbcells): a round trip keeps every value, and every corruption of a
// written file (any byte flipped, any truncation, bytes appended) is refused as bad input naming the file,
// never read as other cells or as a count to allocate. An older version's file gets a clear message.
#include "pipeline/internal/cell_samples_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::pipeline::internal {
namespace {

// Two cells of two draws each, one with P(LOS), one without: every field of the format is present.
CellSamplesFile SmallFile() {
  CellSamplesFile f;
  f.fingerprint = "uwbsim=test\nseed=1\n";
  f.shard = ParseShard("2/3");
  f.total_cells = 6;
  for (size_t cell : {1u, 4u}) {
    CellSamples c;
    c.cell = cell;
    for (int k = 0; k < 2; ++k) {
      DrawSamples d;
      d.ticks.t0_s = 0.5 * k;
      d.ticks.rate_hz = 10.0;
      d.ticks.count = 2;
      for (int i = 0; i < 2; ++i) {
        core::Measurement m;
        m.t_s = 0.1 * i;
        m.anchor_id = 3 + i;
        m.range_m = 4.25 + i;
        m.rx_rssi_dbm = -80.5;
        m.fp_rssi_dbm = -83.0;
        m.range_std_m = 0.01;
        m.p_WA = Eigen::Vector3d(1.0, 2.0 + i, 2.5);
        d.rows.push_back(m);
        d.conditions.push_back(i == 0 ? core::Condition::kLos : core::Condition::kNlosSoft);
        if (k == 0) d.p_los.push_back(0.25 + 0.5 * i);
        d.p_WT.push_back(Eigen::Vector3d(0.5 * i, 1.0, 0.3));
      }
      c.draws.push_back(d);
    }
    f.cells.push_back(c);
  }
  return f;
}

std::string ErrorOf(const std::string& path) {
  return testing::WhatOf<core::InputError>([&] { ReadCellSamples(path); });
}

TEST(CellSamplesFile, RoundTripKeepsEveryValue) {
  const std::string path = testing::MakeTempDir() + "/a.uwbcells";
  const CellSamplesFile f = SmallFile();
  WriteCellSamples(path, f);
  const CellSamplesFile g = ReadCellSamples(path);
  EXPECT_EQ(g.fingerprint, f.fingerprint);
  EXPECT_EQ(g.shard.ToString(), "2/3");
  EXPECT_EQ(g.total_cells, 6u);
  ASSERT_EQ(g.cells.size(), 2u);
  EXPECT_EQ(g.cells[1].cell, 4u);
  ASSERT_EQ(g.cells[1].draws.size(), 2u);
  const DrawSamples& d = g.cells[1].draws[0];
  ASSERT_EQ(d.rows.size(), 2u);
  EXPECT_EQ(d.rows[1].anchor_id, 4);
  EXPECT_EQ(d.rows[1].range_m, 5.25);
  EXPECT_EQ(d.rows[1].p_WA.y(), 3.0);
  EXPECT_EQ(d.conditions[1], core::Condition::kNlosSoft);
  ASSERT_EQ(d.p_los.size(), 2u);
  EXPECT_EQ(d.p_los[1], 0.75);
  EXPECT_TRUE(g.cells[1].draws[1].p_los.empty());
  EXPECT_EQ(d.ticks.count, 2);
  EXPECT_EQ(d.p_WT[1].x(), 0.5);
}

TEST(CellSamplesFile, EveryFlippedByteIsRefusedNamingTheFile) {
  const std::string dir = testing::MakeTempDir();
  const std::string good_path = dir + "/good.uwbcells";
  WriteCellSamples(good_path, SmallFile());
  const std::string good = testing::ReadFile(good_path);
  ASSERT_GT(good.size(), 200u);
  const std::string path = dir + "/bad.uwbcells";
  int refused = 0;
  for (size_t at = 0; at < good.size(); ++at) {
    for (unsigned char flip : {0x01, 0x80}) {
      std::string bad = good;
      bad[at] = static_cast<char>(bad[at] ^ flip);
      testing::WriteFile(path, bad);
      const std::string error = ErrorOf(path);
      EXPECT_EQ(error.rfind(path + ": not a valid uwbsim cells file: ", 0), 0u)
          << "byte " << at << " ^ " << int(flip) << " gave '" << error << "'";
      refused += !error.empty();
    }
  }
  EXPECT_EQ(refused, static_cast<int>(2 * good.size()));
}

TEST(CellSamplesFile, TruncatedOrExtendedFilesAreRefused) {
  const std::string dir = testing::MakeTempDir();
  const std::string good_path = dir + "/good.uwbcells";
  WriteCellSamples(good_path, SmallFile());
  const std::string good = testing::ReadFile(good_path);
  const std::string path = dir + "/bad.uwbcells";
  for (size_t keep = 0; keep < good.size(); keep += 7) {
    testing::WriteFile(path, good.substr(0, keep));
    EXPECT_FALSE(ErrorOf(path).empty()) << "kept " << keep << " of " << good.size() << " bytes";
  }
  testing::WriteFile(path, good + "x");
  EXPECT_NE(ErrorOf(path).find("the file is damaged"), std::string::npos) << ErrorOf(path);
}

TEST(CellSamplesFile, AnOlderVersionIsNamed) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/old.uwbcells";
  WriteCellSamples(path, SmallFile());
  std::string bytes = testing::ReadFile(path);
  const uint32_t one = 1;
  std::memcpy(&bytes[8], &one, sizeof one);
  testing::WriteFile(path, bytes);
  EXPECT_NE(ErrorOf(path).find("version 1, written by an older uwbsim without a payload checksum"), std::string::npos)
      << ErrorOf(path);
}

TEST(CellSamplesFile, ATickCountOtherThanItsTagPositionsIsRefused) {
  // Checksummed but inconsistent (as a writer bug would make it): the tick count sizes per-tick tables, so
  // it must agree with the tag positions the file holds.
  const std::string path = testing::MakeTempDir() + "/ticks.uwbcells";
  CellSamplesFile f = SmallFile();
  f.cells[0].draws[0].ticks.count = 1L << 40;
  WriteCellSamples(path, f);
  EXPECT_NE(ErrorOf(path).find("2 tag positions for a tick schedule of 1099511627776 ticks"), std::string::npos)
      << ErrorOf(path);
}

}  // namespace
}  // namespace uwb::pipeline::internal

// core::Sha256 and core::DigestFile: FIPS 180-4's "abc" example, a file read in pieces gives the digest
// of its whole bytes, and an unreadable file is bad input naming it.
#include "core/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "tests/testing/testing.h"

namespace uwb::core {
namespace {

TEST(Sha256, TheFipsExampleAbc) {
  Sha256 sha;
  sha.Update("a");
  sha.Update("bc");
  EXPECT_EQ(sha.HexDigest(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(IsSha256Hex(sha.HexDigest()));
  EXPECT_FALSE(IsSha256Hex("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD"));
  EXPECT_FALSE(IsSha256Hex("ba78"));
}

TEST(DigestFile, AFileLargerThanOnePieceHasItsWholeBytesDigest) {
  const std::string path = testing::MakeTempDir() + "/big.bin";
  std::string bytes(200000, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7 + 3);
  testing::WriteFile(path, bytes);
  Sha256 whole;
  whole.Update(bytes);
  const FileDigest d = DigestFile(path);
  EXPECT_EQ(d.bytes, bytes.size());
  EXPECT_EQ(d.sha256, whole.HexDigest());
  bytes[123456] ^= 1;  // one bit, same size
  testing::WriteFile(path, bytes);
  EXPECT_NE(DigestFile(path), d);
}

TEST(DigestFile, AMissingFileIsNamed) {
  const std::string path = testing::MakeTempDir() + "/none.bin";
  try {
    DigestFile(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot open the file", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace uwb::core

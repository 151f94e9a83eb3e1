#pragma once
// SHA-256 (FIPS 180-4) over bytes fed in pieces, by OpenSSL's libcrypto (EVP digests), and the digest of a
// whole file. No OpenSSL type appears here: libcrypto stays PRIVATE to uwb_core. Used for the training-data
// fingerprint of a model, and for the files a run's sidecar, a job record or a dataset manifest vouches for
// (resume and merge keep or copy a file only when its size and digest match).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace uwb::core {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  // Appends `bytes` to the message.
  void Update(std::string_view bytes);
  // The digest of everything fed so far as 64 lowercase hex digits; more may still be fed after it.
  std::string HexDigest() const;

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

// A file's size and SHA-256, as the records that vouch for it store them.
struct FileDigest {
  uint64_t bytes = 0;
  std::string sha256;  // 64 lowercase hex digits

  bool operator==(const FileDigest& o) const { return bytes == o.bytes && sha256 == o.sha256; }
  bool operator!=(const FileDigest& o) const { return !(*this == o); }
};

// The size and SHA-256 of the regular file at `path`, read in pieces. Throws InputError "<path>: cannot
// open the file" when it cannot be opened or read.
FileDigest DigestFile(const std::string& path);

// True when `text` is 64 lowercase hex digits (the form HexDigest and DigestFile give).
bool IsSha256Hex(std::string_view text);

}  // namespace uwb::core

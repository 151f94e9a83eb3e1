#pragma once
// SHA-256 (FIPS 180-4) over bytes fed in pieces, by OpenSSL's libcrypto (EVP digests). No OpenSSL type
// appears here: libcrypto stays PRIVATE to uwb_model. Internal to model/.
#include <memory>
#include <string>
#include <string_view>

namespace uwb::model {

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

}  // namespace uwb::model

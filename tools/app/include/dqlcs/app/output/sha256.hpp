#pragma once
// SHA-256, for recording which scenario bytes a sweep ran: a result names its input. The hash is
// OpenSSL's (libcrypto's EVP interface; Debian: libssl-dev), not ours: a cryptographic hash is
// not a thing to write by hand.
#include <memory>
#include <string>
#include <string_view>

struct evp_md_ctx_st; // OpenSSL's EVP_MD_CTX (openssl/types.h), kept out of this header

namespace dqlcs::app {

/// A digest fed piece by piece (a file as it is written); hex() may be asked at any point.
class Sha256 {
public:
  Sha256();
  Sha256(const Sha256& other);
  Sha256& operator=(const Sha256& other);
  Sha256(Sha256&&) noexcept = default;
  Sha256& operator=(Sha256&&) noexcept = default;
  ~Sha256() = default;

  Sha256& update(std::string_view bytes);
  /// The digest of every byte so far, as 64 lowercase hex digits (the state is not changed).
  [[nodiscard]] std::string hex() const;

private:
  struct Free {
    void operator()(evp_md_ctx_st* ctx) const noexcept;
  };
  std::unique_ptr<evp_md_ctx_st, Free> ctx_; ///< null only when moved from
};

/// The digest of `bytes` as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

} // namespace dqlcs::app

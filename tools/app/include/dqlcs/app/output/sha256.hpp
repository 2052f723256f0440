#pragma once
// SHA-256 (FIPS 180-4), for recording which scenario bytes a sweep ran: a result names its input.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace dqlcs::app {

/// A digest fed piece by piece (a file as it is written); hex() may be asked at any point.
class Sha256 {
public:
  Sha256& update(std::string_view bytes);
  /// The digest of every byte so far, as 64 lowercase hex digits (the state is not changed).
  [[nodiscard]] std::string hex() const;

private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                     0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<std::uint8_t, 64> pending_{}; ///< the bytes of the block being filled
  std::size_t fill_ = 0;
  std::uint64_t bytes_ = 0;
};

/// The digest of `bytes` as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

} // namespace dqlcs::app

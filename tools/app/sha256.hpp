#pragma once
// SHA-256 (FIPS 180-4), for recording which scenario bytes a sweep ran: a result names its input.
#include <string>
#include <string_view>

namespace dqlcs::app {

/// The digest of `bytes` as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

} // namespace dqlcs::app

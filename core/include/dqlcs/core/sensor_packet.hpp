#pragma once
// The sensor packet of §5.1.3 (Fig. 5.8), shared by the command computer (which packs it) and the
// host computer (which decodes it). One byte per sensor group: the scaled range in the left nibble,
// then the Goal #1 bit, the Goal #2 bit and the obstacle (bumper) bit; bit 0 is unused (0).
// Each byte travels as two ASCII hex characters, high nibble first.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dqlcs {

/// The most sensor groups a robot may carry (Curly has three: left, middle, right).
inline constexpr std::size_t kMaxSensorGroups = 8;

/// One group's readings as the host sees them after decoding.
struct GroupReading {
  std::uint8_t range = 0; ///< scaled range, 0 .. 2^range_bits - 1 (range_bits in 2..4)
  bool goal1 = false;     ///< "Goal #1" IR detector sees a beacon of its frequency
  bool goal2 = false;     ///< "Goal #2" IR detector sees a beacon of its frequency
  bool obstacle = false;  ///< bumper obstacle sensor
  bool operator==(const GroupReading&) const = default;
};

/// Packs one group into its byte (Fig. 5.8). `range` must fit in four bits.
std::uint8_t pack_group(const GroupReading& g);
/// Inverse of pack_group for a byte whose bit 0 is 0.
GroupReading unpack_group(std::uint8_t byte);

/// '0'..'9', 'A'..'F' for a nibble 0..15.
char hex_digit(std::uint8_t nibble);
/// The nibble of an upper-case ASCII hex digit; nullopt for any other character. Inline, as is
/// hex4_value: a std::optional returned from a call comes back through memory, its flag stored as
/// a byte and read back in a wider load the store buffer cannot forward (#32).
inline std::optional<std::uint8_t> hex_value(char c) {
  if (c >= '0' && c <= '9') return static_cast<std::uint8_t>(c - '0');
  if (c >= 'A' && c <= 'F') return static_cast<std::uint8_t>(c - 'A' + 10);
  return std::nullopt;
}
/// Both ASCII characters of a byte, high nibble first.
std::array<char, 2> byte_to_hex(std::uint8_t byte);
/// Four upper-case hex digits, as in the B12 `TV`/`RV` commands.
std::string hex4(std::uint16_t value);
/// hex4's four digits written at out[0..3], in place (a command's own buffer, #32).
void write_hex4(std::uint16_t value, char* out);
/// The inverse of hex4: exactly four upper-case hex digits ("00E6"), else nullopt.
inline std::optional<std::uint16_t> hex4_value(std::string_view digits) {
  if (digits.size() != 4) return std::nullopt;
  std::uint16_t value = 0;
  for (const char c : digits) {
    const auto nib = hex_value(c);
    if (!nib) return std::nullopt;
    value = static_cast<std::uint16_t>((value << 4) | *nib);
  }
  return value;
}

/// The decoded sensor message of one clock cycle: what the learner may see, nothing more.
struct Percept {
  std::array<GroupReading, kMaxSensorGroups> groups{};
  std::uint8_t group_count = 0;
  bool operator==(const Percept&) const = default;
};

} // namespace dqlcs

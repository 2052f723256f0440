#include "dqlcs/core/sensor_packet.hpp"

#include <cassert>

namespace dqlcs {

std::uint8_t pack_group(const GroupReading& g) {
  assert(g.range < 16);
  return static_cast<std::uint8_t>((g.range << 4) | (g.goal1 ? 0x8 : 0) | (g.goal2 ? 0x4 : 0) | (g.obstacle ? 0x2 : 0));
}

GroupReading unpack_group(std::uint8_t byte) {
  return GroupReading{static_cast<std::uint8_t>(byte >> 4), (byte & 0x8) != 0, (byte & 0x4) != 0, (byte & 0x2) != 0};
}

char hex_digit(std::uint8_t nibble) {
  assert(nibble < 16);
  return static_cast<char>(nibble < 10 ? '0' + nibble : 'A' + (nibble - 10));
}

std::array<char, 2> byte_to_hex(std::uint8_t byte) {
  return {hex_digit(static_cast<std::uint8_t>(byte >> 4)), hex_digit(static_cast<std::uint8_t>(byte & 0xF))};
}

void write_hex4(std::uint16_t value, char* out) {
  for (int i = 3; i >= 0; --i) {
    out[i] = hex_digit(static_cast<std::uint8_t>(value & 0xF));
    value = static_cast<std::uint16_t>(value >> 4);
  }
}

std::string hex4(std::uint16_t value) {
  std::string s(4, '0');
  write_hex4(value, s.data());
  return s;
}

} // namespace dqlcs

#include "dqlcs/core/sensor_packet.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

TEST_CASE("sensor packet: range in the left nibble - goal - goal - obstacle bits in the right (Fig. 5.8)", "[core]") {
  CHECK(pack_group(GroupReading{5, false, false, false}) == 0x50);
  CHECK(pack_group(GroupReading{0, true, false, false}) == 0x08);
  CHECK(pack_group(GroupReading{0, false, true, false}) == 0x04);
  CHECK(pack_group(GroupReading{0, false, false, true}) == 0x02);
  CHECK(pack_group(GroupReading{15, true, true, true}) == 0xFE);
}

TEST_CASE("sensor packet: every group reading survives pack - hex and back", "[core]") {
  for (int range = 0; range < 16; ++range)
    for (int bits = 0; bits < 8; ++bits) {
      const GroupReading g{static_cast<std::uint8_t>(range), (bits & 4) != 0, (bits & 2) != 0, (bits & 1) != 0};
      const auto hex = byte_to_hex(pack_group(g));
      const auto hi = hex_value(hex[0]);
      const auto lo = hex_value(hex[1]);
      REQUIRE(hi);
      REQUIRE(lo);
      CHECK(unpack_group(static_cast<std::uint8_t>((*hi << 4) | *lo)) == g);
    }
}

TEST_CASE("sensor packet: hex digits are 0-9 and A-F only", "[core]") {
  CHECK(byte_to_hex(0x3C) == std::array<char, 2>{'3', 'C'});
  CHECK(hex4(0x00DC) == "00DC");
  CHECK(hex4(0xBEEF) == "BEEF");
  CHECK_FALSE(hex_value('a'));
  CHECK_FALSE(hex_value('G'));
  CHECK_FALSE(hex_value('!'));
  CHECK(*hex_value('F') == 15);
}

TEST_CASE("sensor packet: four hex digits read back what hex4 writes, and nothing else", "[core]") {
  for (const int v : {0, 0x1E, 0xDC, 0xE6, 0xFFFF}) CHECK(hex4_value(hex4(static_cast<std::uint16_t>(v))) == v);
  CHECK_FALSE(hex4_value("00e6")); // upper case only, as the B12 manual writes them
  CHECK_FALSE(hex4_value("0E6"));
  CHECK_FALSE(hex4_value("00E6 "));
  CHECK_FALSE(hex4_value("00G6"));
}

#include "dqlcs/core/sim_time.hpp"

#include <catch2/catch.hpp>

using dqlcs::SimTime;

TEST_CASE("sim time: named constructors agree on nanoseconds", "[core]") {
  CHECK(SimTime::from_ms(10).ns() == 10'000'000);
  CHECK(SimTime::from_us(3).ns() == 3'000);
  CHECK(SimTime::from_s(2) == SimTime::from_ms(2000));
  CHECK(SimTime::from_seconds(0.0041666666666).ns() == 4'166'667);
  CHECK(SimTime::from_seconds(1.5) == SimTime::from_ms(1500));
}

TEST_CASE("sim time: arithmetic and scaling round to the nanosecond", "[core]") {
  CHECK(SimTime::from_ms(3) + SimTime::from_ms(4) == SimTime::from_ms(7));
  CHECK(SimTime::from_ms(3) * 4 == SimTime::from_ms(12));
  CHECK(SimTime::from_ns(3).scaled(0.5).ns() == 2); // 1.5 rounds away from zero
  CHECK(SimTime::from_s(1).scaled(2.5) == SimTime::from_ms(2500));
  CHECK(SimTime::from_ms(1) < SimTime::from_ms(2));
}

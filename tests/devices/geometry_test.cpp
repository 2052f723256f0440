#include "dqlcs/devices/geometry.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace dqlcs::devices;

TEST_CASE("geometry: a disc ahead is at centre distance minus radius", "[devices]") {
  const Cone c{Vec2(0, 0), 0.0, deg(15)};
  auto d = cone_distance(c, Vec2(3, 0), 0.5);
  REQUIRE(d);
  CHECK(*d == Approx(2.5));
  CHECK(*cone_distance(c, Vec2(0.2, 0), 0.5) == 0.0); // apex inside the disc
}

TEST_CASE("geometry: a disc beside the cone is met by the cone's edge ray", "[devices]") {
  const Cone c{Vec2(0, 0), 0.0, deg(15)};
  // Centre at bearing 20°, outside the cone; radius large enough to reach the 15° edge.
  const Vec2 centre = 3.0 * Vec2(std::cos(deg(20)), std::sin(deg(20)));
  auto d = cone_distance(c, centre, 0.5);
  REQUIRE(d);
  CHECK(*d > 2.5);
  CHECK(*d < 3.0);
  CHECK_FALSE(cone_distance(c, centre, 0.1));      // too small to reach the edge
  CHECK_FALSE(cone_distance(c, Vec2(-3, 0), 0.5)); // behind
}

TEST_CASE("geometry: a wall across the cone is at its perpendicular distance - one beside it at the edge",
          "[devices]") {
  const Cone c{Vec2(0, 0), 0.0, deg(15)};
  CHECK(*cone_distance(c, Vec2(2, -1), Vec2(2, 1)) == Approx(2.0));
  // A wall from (2, 1) to (2, 3): only its lower end region is inside the 15° cone's upper edge.
  auto d = cone_distance(c, Vec2(2, 0.3), Vec2(2, 3));
  REQUIRE(d);
  CHECK(*d == Approx(std::hypot(2.0, 0.3)));
  CHECK_FALSE(cone_distance(c, Vec2(2, 1), Vec2(2, 3))); // entirely above 15°
}

TEST_CASE("geometry: clearance and line of sight", "[devices]") {
  WorldMap m;
  m.circles.push_back({"c", Vec2(2, 0), 0.5});
  m.walls.push_back({"w", Vec2(0, 3), Vec2(4, 3)});
  CHECK(clearance(m, Vec2(0, 0), 0.2) == Approx(1.3));
  CHECK(line_of_sight_blocked(m, Vec2(0, 0), Vec2(4, 0)));
  CHECK_FALSE(line_of_sight_blocked(m, Vec2(0, 1), Vec2(4, 1)));
  CHECK(line_of_sight_blocked(m, Vec2(1, 2), Vec2(1, 4)));
  CHECK(wrap_angle(deg(190)) == Approx(deg(-170)));
  CHECK(wrap_angle(deg(-180)) == Approx(deg(180)));
}

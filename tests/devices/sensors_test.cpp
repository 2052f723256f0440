#include "dqlcs/devices/sensors.hpp"

#include "dqlcs/core/rng.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <optional>

using namespace dqlcs::devices;

namespace {
WorldMap beacon_at_bearing(double bearing_deg, double dist, int frequency = 2, double radius = 0.01) {
  WorldMap m;
  m.beacons.push_back({"b", dist * Vec2(std::cos(deg(bearing_deg)), std::sin(deg(bearing_deg))), frequency, radius});
  return m;
}
} // namespace

TEST_CASE("sonar: the 30° cone sees an object at 14.5° and not at 15.5°", "[devices]") {
  const SonarDef s; // fov 30°
  const Pose at{};
  CHECK(sonar_distance(beacon_at_bearing(14.5, 2.0, 2, 0.001), at, s));
  CHECK_FALSE(sonar_distance(beacon_at_bearing(15.5, 2.0, 2, 0.001), at, s));
  CHECK_FALSE(sonar_distance(beacon_at_bearing(0.0, 10.0), at, s)); // beyond 30 ft
}

TEST_CASE("sonar: ranges scale to units - saturate - and read the blind zone as its edge", "[devices]") {
  SonarDef s; // 1 ft units, 3 bits
  CHECK(scale_range(0.61, s) == 2);
  CHECK(scale_range(0.10, s) == 1); // under ~1 ft reads as 1 ft (§5.1.2)
  CHECK(scale_range(2.0, s) == 6);
  CHECK(scale_range(5.0, s) == 7);
  CHECK(scale_range(std::nullopt, s) == 7);
  s.range_bits = 4;
  CHECK(scale_range(4.0, s) == 13);
  s.range_bits = 2;
  CHECK(scale_range(4.0, s) == 3);
}

TEST_CASE("sonar: the echo arrives after the time of flight 2d/c", "[devices]") {
  const SonarDef s;
  CHECK(echo_time_s(1.715, s) == Approx(0.01));
  CHECK(echo_time_s(std::nullopt, s) == Approx(2 * 9.144 / 343.0));
}

TEST_CASE("IR detector: the 45° cone sees its beacon at 22° and not at 23°", "[devices]") {
  const IrDetectorDef d{deg(45), 7.0, 2};
  const Pose at{};
  CHECK(ir_detects(beacon_at_bearing(22.0, 3.0), at, d));
  CHECK(ir_detects(beacon_at_bearing(-22.0, 3.0), at, d));
  CHECK_FALSE(ir_detects(beacon_at_bearing(23.0, 3.0), at, d));
  CHECK_FALSE(ir_detects(beacon_at_bearing(0.0, 7.5), at, d)); // out of range
}

TEST_CASE("IR detector: sees only beacons of its frequency - and not through walls", "[devices]") {
  const IrDetectorDef d{deg(45), 7.0, 2};
  const Pose at{};
  CHECK_FALSE(ir_detects(beacon_at_bearing(0.0, 3.0, 1), at, d));
  WorldMap m = beacon_at_bearing(0.0, 3.0, 2);
  m.walls.push_back({"w", Vec2(1.5, -1), Vec2(1.5, 1)});
  CHECK_FALSE(ir_detects(m, at, d));
}

TEST_CASE("bumper: reports an object within its 5 in range", "[devices]") {
  const BumperDef b;
  CHECK(bumper_detects(beacon_at_bearing(0.0, 0.12, 2, 0.01), Pose{}, b));
  CHECK_FALSE(bumper_detects(beacon_at_bearing(0.0, 0.2, 2, 0.01), Pose{}, b));
}

TEST_CASE("sensor groups: the mount pose turns with the robot", "[devices]") {
  SensorGroupDef g;
  g.offset_m = Vec2(0.15, 0.06);
  g.angle_rad = deg(35);
  const Pose p = mount_pose(Pose{Vec2(1, 1), deg(90)}, g);
  CHECK(p.position.x() == Approx(1 - 0.06));
  CHECK(p.position.y() == Approx(1 + 0.15));
  CHECK(p.heading_rad == Approx(deg(125)));
}

namespace {
/// The nearest object in the cone the plain way: every object's cone distance, the least kept.
std::optional<double> nearest_every_object(const WorldMap& map, const Cone& cone) {
  std::optional<double> best;
  const auto keep = [&](std::optional<double> d) {
    if (d && (!best || *d < *best)) best = d;
  };
  for (const auto& b : map.beacons) keep(cone_distance(cone, b.position, b.radius_m).optional());
  for (const auto& c : map.circles) keep(cone_distance(cone, c.center, c.radius_m).optional());
  for (const auto& w : map.walls) keep(cone_distance(cone, w.from, w.to).optional());
  return best;
}
/// A room of random objects: beacons (of frequencies 1 and 2 in turn), circles and walls, their
/// centres and ends within ±half_m (walls' ends within ±(half_m + 2)).
WorldMap random_room(dqlcs::RngStream& rng, int beacons, int circles, int walls, double half_m) {
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); };
  const double h = half_m, wh = half_m + 2.0;
  WorldMap map;
  for (int i = 0; i < beacons; ++i) map.beacons.push_back({"b", Vec2(u(-h, h), u(-h, h)), 1 + i % 2, u(0.01, 0.3)});
  for (int i = 0; i < circles; ++i) map.circles.push_back({"c", Vec2(u(-h, h), u(-h, h)), u(0.05, 1.0)});
  for (int i = 0; i < walls; ++i)
    map.walls.push_back({"w", Vec2(u(-wh, wh), u(-wh, wh)), Vec2(u(-wh, wh), u(-wh, wh))});
  return map;
}
} // namespace

TEST_CASE("sensor groups: a group read at once reads what each of its sensors reads alone, bit for bit", "[devices]") {
  // sample_group shares the mount's axis among the four cones, takes their cosines from the rig
  // and leaves untried the objects that cannot be nearer than the best so far or the range (#32):
  // none of that may change a bit of what each cone, worked out afresh over every object, gives.
  dqlcs::RngStream rng(17, "maps");
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); };
  int seen = 0, missed_all = 0;
  for (int k = 0; k < 4000; ++k) {
    const WorldMap map = random_room(rng, 3, 4, 4, 6.0);
    SensorGroupDef g;
    g.offset_m = Vec2(u(-0.2, 0.2), u(-0.2, 0.2));
    g.angle_rad = deg(u(-90, 90));
    g.sonar.max_range_m = u(0.5, 9.0);
    g.bumper.range_m = u(0.05, 2.0);
    const Pose robot{Vec2(u(-3, 3), u(-3, 3)), u(-4, 4)};
    const Pose at = mount_pose(robot, g);
    const GroupSample s = sample_group(map, robot, g, false);

    auto sonar = nearest_every_object(map, Cone{at.position, at.heading_rad, g.sonar.fov_rad / 2.0});
    if (sonar && *sonar > g.sonar.max_range_m) sonar.reset();
    CHECK(s.distance.optional() == sonar);
    CHECK(s.reading.range == scale_range(OptionalReal(sonar), g.sonar));
    const auto bump = nearest_every_object(map, Cone{at.position, at.heading_rad, g.bumper.fov_rad / 2.0});
    CHECK(s.reading.obstacle == (bump && *bump <= g.bumper.range_m));
    CHECK(s.reading.goal1 == ir_detects(map, at, g.goal1));
    CHECK(s.reading.goal2 == ir_detects(map, at, g.goal2));
    seen += sonar.has_value();
    missed_all += !sonar.has_value();
  }
  CHECK(seen > 1000); // both kinds of reading are common enough to matter
  CHECK(missed_all > 100);
}

TEST_CASE("sensor groups: a group's kept axis and edge rays read, bit for bit, what fresh ones do as the robot "
          "stands and turns",
          "[devices]") {
  // A rig keeps each group's optics from one reading to the next: the mount axis's cosine and sine
  // and the edge rays, reused while the heading repeats bit for bit (#32). In rooms that change
  // every reading, a robot that keeps its heading half the time and turns otherwise must read what
  // optics worked out afresh give.
  dqlcs::RngStream rng(23, "kept");
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); };
  SensorGroupDef g;
  g.offset_m = Vec2(0.1, -0.05);
  g.angle_rad = deg(35);
  g.sonar.max_range_m = 6.0;
  g.bumper.range_m = 1.5;
  GroupOptics kept(g);
  double heading = 0.3;
  int stood = 0, alike = 0;
  for (int k = 0; k < 3000; ++k) {
    const WorldMap map = random_room(rng, 2, 3, 3, 5.0);
    if (rng.bernoulli(0.5))
      heading = u(-4, 4);
    else
      ++stood;
    const Pose robot{Vec2(u(-2, 2), u(-2, 2)), heading};
    const GroupSample a = sample_mount(map, mount_pose(robot, g), g, kept, false);
    const GroupSample b = sample_group(map, robot, g, false);
    const bool same_distance = a.distance.has_value() == b.distance.has_value() &&
        (!a.distance || std::bit_cast<std::uint64_t>(*a.distance) == std::bit_cast<std::uint64_t>(*b.distance));
    alike += same_distance && a.reading.range == b.reading.range && a.reading.goal1 == b.reading.goal1 &&
        a.reading.goal2 == b.reading.goal2 && a.reading.obstacle == b.reading.obstacle;
  }
  CHECK(alike == 3000);
  CHECK(stood > 1000); // the kept values were used often
}

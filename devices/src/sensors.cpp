#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace dqlcs::devices {

Pose mount_pose(const Pose& robot, const SensorGroupDef& g) {
  HeadingTrig heading;
  heading.of(robot.heading_rad);
  return mount_pose(robot, g, heading);
}

Pose mount_pose(const Pose& robot, const SensorGroupDef& g, const HeadingTrig& heading) {
  assert(heading.holds(robot.heading_rad));
  const double c = heading.cos;
  const double s = heading.sin;
  const Vec2 offset(c * g.offset_m.x() - s * g.offset_m.y(), s * g.offset_m.x() + c * g.offset_m.y());
  return Pose{robot.position + offset, robot.heading_rad + g.angle_rad};
}

namespace {
/// A sensor's viewing cone: at its pose, half its full cone angle `fov_rad` either side.
Cone sensor_cone(const Pose& sensor, double fov_rad) {
  return Cone{sensor.position, sensor.heading_rad, fov_rad / 2.0};
}

OptionalReal sonar_distance(const WorldMap& map, const ConeSight& cone, const SonarDef& s) {
  return nearest_in_cone(map, cone, s.max_range_m);
}

bool ir_detects(const WorldMap& map, const ConeSight& cone, const IrDetectorDef& d) {
  for (const auto& b : map.beacons) {
    if (b.frequency != d.frequency) continue;
    const Vec2 v = b.position - cone.apex();
    if (v.norm() > d.range_m || !cone.contains_direction(v)) continue;
    if (!line_of_sight_blocked(map, cone.apex(), b.position)) return true;
  }
  return false;
}

bool bumper_detects(const WorldMap& map, const ConeSight& cone, const BumperDef& b) {
  return nearest_in_cone(map, cone, b.range_m).has_value();
}
} // namespace

OptionalReal sonar_distance(const WorldMap& map, const Pose& sensor, const SonarDef& s) {
  return sonar_distance(map, ConeSight(sensor_cone(sensor, s.fov_rad)), s);
}

std::uint8_t scale_range(OptionalReal distance_m, const SonarDef& s) {
  const auto top = static_cast<std::uint8_t>((1U << s.range_bits) - 1U);
  if (!distance_m) return top;
  const double units = std::floor(std::max(*distance_m, s.min_range_m) / s.range_unit_m);
  return units >= top ? top : static_cast<std::uint8_t>(units);
}

double echo_time_s(OptionalReal distance_m, const SonarDef& s) {
  return 2.0 * (distance_m ? *distance_m : s.max_range_m) / s.speed_of_sound_mps;
}

bool ir_detects(const WorldMap& map, const Pose& sensor, const IrDetectorDef& d) {
  return ir_detects(map, ConeSight(sensor_cone(sensor, d.fov_rad)), d);
}

bool bumper_detects(const WorldMap& map, const Pose& sensor, const BumperDef& b) {
  return bumper_detects(map, ConeSight(sensor_cone(sensor, b.fov_rad)), b);
}

std::array<Sector, 4> sensed_sectors(const Pose& mount, const SensorGroupDef& g) {
  const auto cone = [&](double fov_rad, double range_m) { return Sector{sensor_cone(mount, fov_rad), range_m}; };
  return {cone(g.sonar.fov_rad, g.sonar.max_range_m), cone(g.goal1.fov_rad, g.goal1.range_m),
          cone(g.goal2.fov_rad, g.goal2.range_m), cone(g.bumper.fov_rad, g.bumper.range_m)};
}

GroupOptics::GroupOptics(const SensorGroupDef& g)
    : sonar_cos_half(std::cos(g.sonar.fov_rad / 2.0)), goal1_cos_half(std::cos(g.goal1.fov_rad / 2.0)),
      goal2_cos_half(std::cos(g.goal2.fov_rad / 2.0)), bumper_cos_half(std::cos(g.bumper.fov_rad / 2.0)) {}

GroupSample sample_group(const WorldMap& map, const Pose& robot, const SensorGroupDef& g, bool missed) {
  GroupOptics optics(g);
  return sample_mount(map, mount_pose(robot, g), g, optics, missed);
}

GroupSample sample_mount(const WorldMap& map, const Pose& at, const SensorGroupDef& g, GroupOptics& optics,
                         bool missed) {
  // The four cones share the mount's axis: its unit vector once for all of them, and once for as
  // many readings as the heading stays put.
  optics.axis.of(at.heading_rad);
  const Vec2 axis(optics.axis.cos, optics.axis.sin);
  GroupSample s;
  s.distance = missed
      ? OptionalReal()
      : sonar_distance(map,
                       ConeSight(sensor_cone(at, g.sonar.fov_rad), axis, optics.sonar_cos_half, &optics.sonar_edges),
                       g.sonar);
  s.reading.range = scale_range(s.distance, g.sonar);
  s.reading.goal1 = ir_detects(map, ConeSight(sensor_cone(at, g.goal1.fov_rad), axis, optics.goal1_cos_half), g.goal1);
  s.reading.goal2 = ir_detects(map, ConeSight(sensor_cone(at, g.goal2.fov_rad), axis, optics.goal2_cos_half), g.goal2);
  s.reading.obstacle = bumper_detects(
      map, ConeSight(sensor_cone(at, g.bumper.fov_rad), axis, optics.bumper_cos_half, &optics.bumper_edges), g.bumper);
  return s;
}

SimTime longest_echoes(const std::vector<SensorGroupDef>& groups) {
  SimTime t{};
  for (const auto& g : groups) t += SimTime::from_seconds(echo_time_s(std::nullopt, g.sonar));
  return t;
}

} // namespace dqlcs::devices

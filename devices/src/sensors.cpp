#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace dqlcs::devices {

Pose mount_pose(const Pose& robot, const SensorGroupDef& g) {
  const double c = std::cos(robot.heading_rad);
  const double s = std::sin(robot.heading_rad);
  const Vec2 offset(c * g.offset_m.x() - s * g.offset_m.y(), s * g.offset_m.x() + c * g.offset_m.y());
  return Pose{robot.position + offset, robot.heading_rad + g.angle_rad};
}

std::optional<double> sonar_distance(const WorldMap& map, const Pose& sensor, const SonarDef& s) {
  const Cone cone{sensor.position, sensor.heading_rad, s.fov_rad / 2.0};
  return nearest_in_cone(map, cone, s.max_range_m);
}

std::uint8_t scale_range(std::optional<double> distance_m, const SonarDef& s) {
  const auto top = static_cast<std::uint8_t>((1U << s.range_bits) - 1U);
  if (!distance_m) return top;
  const double units = std::floor(std::max(*distance_m, s.min_range_m) / s.range_unit_m);
  return units >= top ? top : static_cast<std::uint8_t>(units);
}

double echo_time_s(std::optional<double> distance_m, const SonarDef& s) {
  return 2.0 * (distance_m ? *distance_m : s.max_range_m) / s.speed_of_sound_mps;
}

bool ir_detects(const WorldMap& map, const Pose& sensor, const IrDetectorDef& d) {
  const Cone cone{sensor.position, sensor.heading_rad, d.fov_rad / 2.0};
  for (const auto& b : map.beacons) {
    if (b.frequency != d.frequency) continue;
    const Vec2 v = b.position - sensor.position;
    if (v.norm() > d.range_m || !cone.contains_direction(v)) continue;
    if (!line_of_sight_blocked(map, sensor.position, b.position)) return true;
  }
  return false;
}

bool bumper_detects(const WorldMap& map, const Pose& sensor, const BumperDef& b) {
  const Cone cone{sensor.position, sensor.heading_rad, b.fov_rad / 2.0};
  return nearest_in_cone(map, cone, b.range_m).has_value();
}

std::array<Sector, 4> sensed_sectors(const Pose& mount, const SensorGroupDef& g) {
  const auto cone = [&](double fov_rad, double range_m) {
    return Sector{Cone{mount.position, mount.heading_rad, fov_rad / 2.0}, range_m};
  };
  return {cone(g.sonar.fov_rad, g.sonar.max_range_m), cone(g.goal1.fov_rad, g.goal1.range_m),
          cone(g.goal2.fov_rad, g.goal2.range_m), cone(g.bumper.fov_rad, g.bumper.range_m)};
}

GroupSample sample_group(const WorldMap& map, const Pose& robot, const SensorGroupDef& g, bool missed) {
  return sample_mount(map, mount_pose(robot, g), g, missed);
}

GroupSample sample_mount(const WorldMap& map, const Pose& at, const SensorGroupDef& g, bool missed) {
  GroupSample s;
  s.distance = missed ? std::nullopt : sonar_distance(map, at, g.sonar);
  s.reading.range = scale_range(s.distance, g.sonar);
  s.reading.goal1 = ir_detects(map, at, g.goal1);
  s.reading.goal2 = ir_detects(map, at, g.goal2);
  s.reading.obstacle = bumper_detects(map, at, g.bumper);
  return s;
}

SimTime longest_echoes(const std::vector<SensorGroupDef>& groups) {
  SimTime t{};
  for (const auto& g : groups) t += SimTime::from_seconds(echo_time_s(std::nullopt, g.sonar));
  return t;
}

} // namespace dqlcs::devices

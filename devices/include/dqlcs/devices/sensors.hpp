#pragma once
// Curly's sensor groups (§5.1.2, Fig. 5.6): per group one ultrasonic ranger, two IR goal-beacon
// detectors ("Goal #1", "Goal #2") and one bumper obstacle sensor, at a mount offset and angle.
#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/core/sim_time.hpp"
#include "dqlcs/devices/geometry.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dqlcs::devices {

struct SonarDef {
  double fov_rad = deg(30);          ///< full cone angle of the main lobe (Fig. 5.5)
  double min_range_m = 0.3048;       ///< nearer objects read as this range (~1 ft, §5.1.2)
  double max_range_m = 9.144;        ///< depth of view (~30 ft); beyond it no echo returns
  double range_unit_m = 0.3048;      ///< one unit of the scaled range (ours: 1 ft)
  std::uint8_t range_bits = 3;       ///< scaled range width: 2, 3 or 4 bits (§5.1.3)
  double speed_of_sound_mps = 343.0; ///< time of flight = 2 d / c
  double miss_probability = 0.0;     ///< chance a ping misses every object (ours; own RNG stream)
};

struct IrDetectorDef {
  double fov_rad = deg(45); ///< full cone angle, blinders removed (§5.1.2)
  double range_m = 7.0;     ///< depth of view (~20-25 ft)
  int frequency = 2;        ///< the beacon frequency channel this detector is tuned to
};

struct BumperDef {
  double fov_rad = deg(60); ///< full cone angle of the low obstacle sensor (ours)
  double range_m = 0.127;   ///< 4-6 in (§5.1.2): 5 in
};

struct SensorGroupDef {
  std::string name;             ///< "left", "middle", "right"
  Vec2 offset_m = Vec2::Zero(); ///< mount position in the robot frame (x forward, y left)
  double angle_rad = 0.0;       ///< mount direction, CCW from the robot's heading
  SonarDef sonar;
  IrDetectorDef goal1{deg(45), 7.0, 1};
  IrDetectorDef goal2{deg(45), 7.0, 2};
  BumperDef bumper;
};

/// Where a group's sensors sit in the world when the robot is at `robot`.
Pose mount_pose(const Pose& robot, const SensorGroupDef& g);
/// The same, with the cosine and sine of the robot's heading at hand.
Pose mount_pose(const Pose& robot, const SensorGroupDef& g, const HeadingTrig& heading);

/// The true distance to the nearest reflecting object in the sonar cone, if within max range.
OptionalReal sonar_distance(const WorldMap& map, const Pose& sensor, const SonarDef& s);
/// The range the command computer packs: floor(max(d, min range) / unit), saturated at all ones;
/// all ones as well when no echo returned.
std::uint8_t scale_range(OptionalReal distance_m, const SonarDef& s);
/// Time from ping to echo (2d/c), or to giving up (2·max/c) when nothing answers.
double echo_time_s(OptionalReal distance_m, const SonarDef& s);

/// True when a beacon of the detector's frequency is inside its cone, in range and in sight.
bool ir_detects(const WorldMap& map, const Pose& sensor, const IrDetectorDef& d);
/// True when any object lies inside the bumper's cone within its range.
bool bumper_detects(const WorldMap& map, const Pose& sensor, const BumperDef& b);

/// What a group mounted at `mount` can see: its sonar's, both goal detectors' and its bumper's
/// cones to their depths. Nothing outside them changes the group's reading.
std::array<Sector, 4> sensed_sectors(const Pose& mount, const SensorGroupDef& g);

/// The longest a ping of every group takes, summed: each waiting out its maximum range (no echo).
SimTime longest_echoes(const std::vector<SensorGroupDef>& groups);

/// One group read at once: what the command computer packs, and the distance the ping answered.
struct GroupSample {
  GroupReading reading;
  OptionalReal distance; ///< none: no echo
};
/// Reads group `g` with the robot at `robot`; `missed`: the ping misses every object.
GroupSample sample_group(const WorldMap& map, const Pose& robot, const SensorGroupDef& g, bool missed);
/// A group's four cones' half-angle cosines, worked out once a rig (#32): cos(fov / 2) of its
/// sonar, goal detectors and bumper, the very calls a Cone of theirs makes. And what its last
/// reading worked out of the mount's heading, kept while that heading repeats bit for bit (a robot
/// that did not turn): the axis's cosine and sine, the sonar's and bumper's edge rays.
struct GroupOptics {
  explicit GroupOptics(const SensorGroupDef& g);
  double sonar_cos_half, goal1_cos_half, goal2_cos_half, bumper_cos_half;
  HeadingTrig axis;
  KeptEdges sonar_edges, bumper_edges;
};
/// The same, with the group's mount pose (mount_pose) and optics already worked out.
GroupSample sample_mount(const WorldMap& map, const Pose& mount, const SensorGroupDef& g, GroupOptics& optics,
                         bool missed);

} // namespace dqlcs::devices

#pragma once
// The room as a figure: walls, obstacles and beacons with their names and IR channels, the start
// poses, and a metre grid with ticks, at one scale on both axes. path.svg draws the robot's paths
// over it, `dqlcs draw` the robot's sensor cones at a start, a replay the robot as it moved.
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/robot_world.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace dqlcs::app {

/// Metres to pixels: x to the right, y up, the same scale on both axes.
struct RoomView {
  double x0 = -1.0, y0 = -1.0, x1 = 1.0, y1 = 1.0; ///< the extent drawn, metres
  double s = 1.0;                                  ///< pixels per metre
  double left = 52.0, top = 46.0;                  ///< pixel position of the corner (x0, y1)
  [[nodiscard]] double X(double x) const { return left + (x - x0) * s; }
  [[nodiscard]] double Y(double y) const { return top + (y1 - y) * s; }
  [[nodiscard]] double bottom() const { return Y(y0); } ///< of the room; its tick labels lie below
  [[nodiscard]] double right() const { return X(x1); }
  [[nodiscard]] double canvas_width() const { return right() + 20.0; }
};

/// The view of the map and of every start pose of `m` (each robot of a group's, at its radius),
/// grown to hold `extra` points (metres) a robot's radius round, with a margin; 760 px wide at most
/// 900 px tall.
RoomView room_view(const dsl::ScenarioModel& m, const std::vector<devices::Vec2>& extra = {});

/// The colour of robot `i` of a group, or of trial `i` of a robot alone's paths.
const std::string& series_color(std::size_t i);

/// An <svg> element `height_px` tall, as wide as the view, with the title.
std::string svg_open(const RoomView& v, double height_px, const std::string& title);

/// What room_svg writes beside each start pose.
enum class StartLabels {
  none,  ///< its name in a tooltip only (a path figure: the paths are the point)
  trials ///< its name, and the trials that start there ("start a: trials 1-50")
};

/// The room within the view, clipped to it: frame, 1 m grid with ticks in metres, walls,
/// obstacles, beacons (name and IR channel), each start pose with its heading (a group's in its
/// robot's colour).
std::string room_svg(const dsl::ScenarioModel& m, const RoomView& v, StartLabels labels);

/// The trials of `plan` that start at start pose `index`: "trials 1-50, 101-150", "trial 3",
/// "no trial".
std::string start_trials(const ExperimentPlan& plan, std::uint32_t index);

/// The sensor cones of robot `r` at `pose` in `map`, as its sensors would read there: each sensor
/// group's sonar lobe to its echo (to its depth of view, unfilled, without one), the goal
/// detectors (filled when one sees its beacon) and the bumper (filled on contact), and the
/// E-stop's clearance round the footprint; clipped to the room.
std::string sensor_cones_svg(const devices::RobotDef& r, const devices::Pose& pose, const devices::WorldMap& map,
                             const RoomView& v);

/// `dqlcs draw`: the room with every start pose, its heading and trials, and the sensor cones of
/// robot `robot` (a group's index; 0 for a robot alone) at its start pose `start`, with a legend
/// of what each cone is, its angle and its depth.
std::string draw_scenario(const dsl::ScenarioModel& m, std::size_t robot, std::uint32_t start);

} // namespace dqlcs::app

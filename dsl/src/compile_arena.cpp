// The compile step's arena and timing: the room, the starts a robot can begin from, how far a
// cycle carries it, and whether a trial can last its cycles.
#include "compiler.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl::compiling {

/// Motion per cycle is velocity × cycle time, and the cycle is the whole execution cycle of
/// §5.1.6 (closed form, at the longest pings, one motor command), not hold_s alone.
void Compiler::motion_per_cycle(ScenarioModel& m) {
  if (!s_.translation || m.world.starts.empty()) return;
  const SimTime cycle = devices::closed_form_cycle(m.world.timing, m.world.robot.groups.size(),
                                                   devices::longest_echoes(m.world.robot.groups), 1, 0);
  double nearest = std::numeric_limits<double>::infinity();
  std::string start_name;
  for (std::size_t i = 0; i < m.world.starts.size(); ++i) {
    const auto& st = m.world.starts[i];
    const double gap = devices::clearance(m.world.map, st.pose.position, m.world.robot.radius_m);
    if (gap < nearest) {
      nearest = gap;
      start_name = st.name.empty() ? fmt::format("start {}", i + 1) : fmt::format("start '{}'", st.name);
    }
  }
  if (!std::isfinite(nearest) || nearest <= 0.0) return;
  for (const auto& a : s_.translation->value) {
    const auto counts = hex4_value(a.velocity.value);
    if (!counts) continue;
    const double v = *counts * m.world.robot.base.translation_mps_per_count;
    const double step = v * cycle.seconds();
    if (step > kStepWarning * nearest)
      d_.warning(a.velocity.loc,
                 fmt::format("translation '{}' carries the robot {:.2f} m a cycle ({:.3f} m/s × {:.2f} s, the whole "
                             "execution cycle, not hold_s alone): more than half the {:.2f} m from {} to "
                             "the nearest object, so the E-stop may end many trials",
                             a.label.value, step, v, cycle.seconds(), nearest, start_name),
                 m.warnings);
  }
  // A turn wider, in one cycle, than the goal detectors' joint field of view can carry a beacon
  // from one side of it to the other between two looks.
  if (!s_.rotation) return;
  double view = std::numeric_limits<double>::infinity();
  for (const auto& b : m.world.map.beacons) view = std::min(view, detector_view(m, b.frequency));
  if (!std::isfinite(view)) return;
  for (const auto& a : s_.rotation->value) {
    const auto counts = hex4_value(a.velocity.value);
    if (!counts) continue;
    const double w = *counts * m.world.robot.base.rotation_radps_per_count;
    const double turn = w * cycle.seconds();
    if (turn > view)
      d_.warning(a.velocity.loc,
                 fmt::format("rotation '{}' turns the robot {:.0f}° a cycle ({:.1f}°/s × {:.2f} s, the whole "
                             "execution cycle): more than the {:.0f}° the goal detectors see together, so a "
                             "beacon can pass from one side to the other between two looks",
                             a.label.value, devices::to_deg(turn), devices::to_deg(w), cycle.seconds(),
                             devices::to_deg(view)),
                 m.warnings);
  }
}

/// The widest angle, about the robot, that the goal detectors tuned to `frequency` see without
/// a gap (their cones merged); infinity when no detector is tuned to it.
double Compiler::detector_view(const ScenarioModel& m, int frequency) {
  std::vector<std::pair<double, double>> cones;
  for (const auto& g : m.world.robot.groups)
    for (const auto* d : {&g.goal1, &g.goal2})
      if (d->frequency == frequency) cones.emplace_back(g.angle_rad - d->fov_rad / 2, g.angle_rad + d->fov_rad / 2);
  if (cones.empty()) return std::numeric_limits<double>::infinity();
  std::sort(cones.begin(), cones.end());
  double widest = 0.0;
  auto [lo, hi] = cones.front();
  for (const auto& [a, b] : cones) {
    if (a > hi) {
      widest = std::max(widest, hi - lo);
      lo = a;
    }
    hi = std::max(hi, b);
  }
  return std::max(widest, hi - lo);
}

// ---------------------------------------------------------------- world and robot
void Compiler::check_world() {
  std::vector<std::string> names;
  for (const auto& b : s_.map.beacons) names.push_back(b.name);
  std::sort(names.begin(), names.end());
  if (auto it = std::adjacent_find(names.begin(), names.end()); it != names.end())
    d_.error(s_.name.loc, fmt::format("two beacons are named '{}'", *it));
  // A beacon's housing cut by a wall: its light would come from inside the wall.
  for (std::size_t i = 0; i < s_.map.beacons.size(); ++i) {
    const auto& b = s_.map.beacons[i];
    for (const auto& w : s_.map.walls) {
      const double d = devices::distance_to_segment(b.position, w.from, w.to);
      if (d < b.radius_m)
        d_.error(i < s_.beacon_locs.size() ? s_.beacon_locs[i] : s_.name.loc,
                 fmt::format("beacon '{}' at ({:.2f}, {:.2f}) m is inside wall '{}': its housing (radius {:.2f} m) "
                             "reaches {:.2f} m past the wall's line",
                             b.name, b.position.x(), b.position.y(), w.name, b.radius_m, b.radius_m - d));
    }
  }
}

/// A start the robot cannot begin a trial from, an error at `at`: its footprint inside a wall,
/// an obstacle or a beacon's housing, or (wherever its jitter puts it) within the E-stop's
/// clearance of one, so that every trial from it would end at cycle 0.
void Compiler::check_start(const devices::StartPose& st, const SourceLoc& at, const std::string& who) {
  check_start(st, at, who, s_.robot);
}

void Compiler::check_start(const devices::StartPose& st, const SourceLoc& at, const std::string& who,
                           const devices::RobotDef& robot) {
  const double radius = robot.radius_m, reach = robot.estop.clearance_m;
  const double gap = devices::clearance(s_.map, st.pose.position, radius); // negative: overlap
  const double spread = std::sqrt(2.0) * st.jitter_m;                      // the farthest jitter reaches
  if (!std::isfinite(gap) || gap - spread >= reach) return;
  const std::string object = devices::object_name(s_.map, devices::nearest_object(s_.map, st.pose.position, radius));
  const std::string name = st.name.empty() ? who : fmt::format("{} '{}'", who, st.name);
  if (gap < 0.0)
    d_.error(at,
             fmt::format("{} at ({:.2f}, {:.2f}) m puts the robot inside {}: its footprint (radius {:.2f} m) "
                         "overlaps it by {:.2f} m, so every trial from it would end at once; move it",
                         name, st.pose.position.x(), st.pose.position.y(), object, radius, -gap));
  else
    d_.error(at,
             fmt::format("{} at ({:.2f}, {:.2f}) m is within the E-stop's clearance ({:.2f} m) of {}: the "
                         "robot's edge is {:.2f} m from it{}, so the E-stop would end every trial from it at "
                         "cycle 0; move it",
                         name, st.pose.position.x(), st.pose.position.y(), reach, object, gap,
                         spread > 0.0 ? fmt::format(", {:.2f} m at the farthest of its jitter", gap - spread)
                                      : std::string()));
}

/// Every session's worst-case trial fits in [timing] trial_limit_s, so a trial that outlasts
/// it is a stuck protocol, never a scenario's long but legitimate trial.
void Compiler::trial_duration(const ScenarioModel& m) {
  const auto& t = m.world.timing;
  const SimTime echoes = devices::longest_echoes(m.world.robot.groups);
  for (std::size_t i = 0; i < m.plan.sessions.size(); ++i) {
    const Session& session = m.plan.sessions[i];
    const std::uint32_t max_cycles = m.learning[i].max_cycles;
    const double worst = devices::worst_case_trial_seconds(t, m.world.robot.groups.size(), echoes, max_cycles);
    if (worst <= t.trial_limit.seconds()) continue;
    d_.error(s_.has_trials ? s_.implicit.loc : s_.sessions[i].loc,
             fmt::format("session '{}': a trial of up to {} cycles can last {:.4g} s of simulated time (every cycle "
                         "at its longest{}, the hold stretched by a stall counter rising every cycle), more than "
                         "[timing] trial_limit_s = {:g}: lower max_cycles, hold_s or stall_factor, or raise "
                         "trial_limit_s (at most 1e6)",
                         session.name, max_cycles, worst, t.faults.enabled() ? ", retransmissions included" : "",
                         t.trial_limit.seconds()));
  }
}

} // namespace dqlcs::dsl::compiling

#include "dqlcs/app/figures/room.hpp"

#include "dqlcs/app/output/text.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>

namespace dqlcs::app {
namespace {

/// Each start pose drawn: whose (empty for a robot alone), its index and pose, and the radius of
/// the robot that starts there.
struct DrawnStart {
  std::string robot;
  std::size_t member = 0;
  std::uint32_t index = 0;
  const devices::StartPose* start = nullptr;
  double radius_m = 0.0;
};

std::vector<DrawnStart> drawn_starts(const dsl::ScenarioModel& m) {
  std::vector<DrawnStart> out;
  if (m.robots.empty())
    for (std::uint32_t k = 0; k < m.world.starts.size(); ++k)
      out.push_back({"", 0, k, &m.world.starts[k], m.world.robot.radius_m});
  for (std::size_t i = 0; i < m.robots.size(); ++i)
    for (std::uint32_t k = 0; k < m.robots[i].starts.size(); ++k)
      out.push_back({m.robots[i].name, i, k, &m.robots[i].starts[k], m.member(i).world.robot.radius_m});
  return out;
}

/// The tick spacing, metres: 1, 2 or 5 times a power of ten, at least `min_px` apart.
double tick_step(double px_per_m, double min_px) {
  for (double decade = 1.0;; decade *= 10.0)
    for (const double k : {1.0, 2.0, 5.0})
      if (k * decade * px_per_m >= min_px) return k * decade;
}

/// A cone as a filled wedge: apex, axis (CCW from +x), half angle, depth; y is flipped on screen,
/// so the arc from axis - half to axis + half runs counter-clockwise there (sweep flag 0).
std::string wedge(const RoomView& v, const devices::Vec2& apex, double axis_rad, double half_rad, double depth_m,
                  const std::string& style, const std::string& title) {
  const double a0 = axis_rad - half_rad, a1 = axis_rad + half_rad;
  return fmt::format("<path d=\"M{:.1f},{:.1f}L{:.1f},{:.1f}A{:.1f},{:.1f} 0 0 0 {:.1f},{:.1f}Z\" {}><title>{}</title>"
                     "</path>\n",
                     v.X(apex.x()), v.Y(apex.y()), v.X(apex.x() + depth_m * std::cos(a0)),
                     v.Y(apex.y() + depth_m * std::sin(a0)), depth_m * v.s, depth_m * v.s,
                     v.X(apex.x() + depth_m * std::cos(a1)), v.Y(apex.y() + depth_m * std::sin(a1)), style,
                     xml_escape(title));
}

/// The styles of the cones, as sensor_cones_svg draws them and the legend names them.
constexpr const char* kSonarStyle = "fill=\"#1f77b4\" fill-opacity=\"0.07\" stroke=\"#1f77b4\" stroke-opacity=\"0.5\"";
constexpr const char* kSonarMissStyle =
    "fill=\"none\" stroke=\"#1f77b4\" stroke-opacity=\"0.5\" stroke-dasharray=\"2 4\"";
constexpr const char* kGoalStyle = "fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"1.5\" stroke-dasharray=\"6 3\"";
constexpr const char* kGoalSeesStyle = "fill=\"#ff7f0e\" fill-opacity=\"0.15\" stroke=\"#ff7f0e\" stroke-width=\"1.5\"";
constexpr const char* kBumperStyle = "fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"1.5\"";
constexpr const char* kBumperHitStyle = "fill=\"#2ca02c\" fill-opacity=\"0.7\" stroke=\"#2ca02c\"";
constexpr const char* kEstopStyle = "fill=\"none\" stroke=\"#d62728\" stroke-dasharray=\"2 2\"";

/// A nested <svg> over the room's rectangle, in the figure's own coordinates, that cuts what is
/// drawn in it at the room's edge (not a clipPath: its id would clash between the figures of one
/// page, and a page's reader takes `url(` for a fetch). Closed by "</svg>".
std::string clipped_to_room(const RoomView& v, const char* cls) {
  const double w = (v.x1 - v.x0) * v.s, h = (v.y1 - v.y0) * v.s;
  return fmt::format("<svg class=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                     "viewBox=\"{:.1f} {:.1f} {:.1f} {:.1f}\" overflow=\"hidden\">\n",
                     cls, v.left, v.top, w, h, v.left, v.top, w, h);
}

} // namespace

const std::string& series_color(std::size_t i) {
  static const std::array<std::string, 5> colors = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b"};
  return colors[i % colors.size()];
}

RoomView room_view(const dsl::ScenarioModel& m, const std::vector<devices::Vec2>& extra) {
  const devices::WorldMap& map = m.world.map;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r);
    x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r);
    y1 = std::max(y1, y + r);
  };
  for (const auto& b : map.beacons) grow(b.position.x(), b.position.y(), b.radius_m);
  for (const auto& c : map.circles) grow(c.center.x(), c.center.y(), c.radius_m);
  for (const auto& w : map.walls) {
    grow(w.from.x(), w.from.y(), 0.0);
    grow(w.to.x(), w.to.y(), 0.0);
  }
  for (const auto& d : drawn_starts(m)) grow(d.start->pose.position.x(), d.start->pose.position.y(), d.radius_m);
  for (const auto& p : extra) grow(p.x(), p.y(), m.world.robot.radius_m);
  if (!std::isfinite(x0)) x0 = y0 = -1.0, x1 = y1 = 1.0;
  const double margin = 0.05 * std::max(x1 - x0, y1 - y0) + 0.2;
  RoomView v;
  v.x0 = x0 - margin, v.y0 = y0 - margin, v.x1 = x1 + margin, v.y1 = y1 + margin;
  const double width_px = 760.0, max_height_px = 900.0;
  v.s = std::min(width_px / (v.x1 - v.x0), max_height_px / (v.y1 - v.y0));
  return v;
}

std::string svg_open(const RoomView& v, double height_px, const std::string& title) {
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
                     "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\" font-size=\"12\">\n"
                     "<text x=\"20\" y=\"24\" font-size=\"15\">{2}</text>\n",
                     std::max(v.canvas_width(), 420.0), height_px, xml_escape(title));
}

std::string room_svg(const dsl::ScenarioModel& m, const RoomView& v, StartLabels labels) {
  const devices::WorldMap& map = m.world.map;
  std::string out = fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fafafa\" stroke=\"#ccc\"/>\n",
      v.X(v.x0), v.Y(v.y1), (v.x1 - v.x0) * v.s, (v.y1 - v.y0) * v.s);
  // A 1 m grid (coarser where 1 m would be under 6 px), and ticks in metres along the bottom and left.
  const double grid = tick_step(v.s, 6.0), tick = tick_step(v.s, 40.0);
  for (double gx = std::ceil(v.x0 / grid) * grid; gx <= v.x1; gx += grid)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#eee\"/>\n", v.X(gx),
                       v.Y(v.y1), v.bottom());
  for (double gy = std::ceil(v.y0 / grid) * grid; gy <= v.y1; gy += grid)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#eee\"/>\n",
                       v.X(v.x0), v.Y(gy), v.right());
  out += "<g class=\"ticks\" fill=\"#666\" font-size=\"11\">";
  for (double tx = std::ceil(v.x0 / tick) * tick; tx <= v.x1; tx += tick)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#999\"/>"
                       "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4:g}</text>",
                       v.X(tx), v.bottom(), v.bottom() + 4, v.bottom() + 15, tx + 0.0);
  for (double ty = std::ceil(v.y0 / tick) * tick; ty <= v.y1; ty += tick)
    out +=
        fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#999\"/>"
                    "<text x=\"{3:.1f}\" y=\"{1:.1f}\" text-anchor=\"end\" dominant-baseline=\"middle\">{4:g}</text>",
                    v.X(v.x0) - 4, v.Y(ty), v.X(v.x0), v.X(v.x0) - 6, ty + 0.0);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">x, m</text>", v.right(), v.bottom() + 28);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">y, m</text></g>\n", v.X(v.x0) - 6,
                     v.Y(v.y1) - 6);
  out += clipped_to_room(v, "room");
  for (const auto& w : map.walls)
    out += fmt::format("<line class=\"wall\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\" "
                       "stroke-width=\"4\"><title>wall {}</title></line>\n",
                       v.X(w.from.x()), v.Y(w.from.y()), v.X(w.to.x()), v.Y(w.to.y()), xml_escape(w.name));
  for (const auto& c : map.circles)
    out += fmt::format("<circle class=\"obstacle\" cx=\"{0:.1f}\" cy=\"{1:.1f}\" r=\"{2:.1f}\" fill=\"#999\"><title>"
                       "obstacle {3}</title></circle><text x=\"{0:.1f}\" y=\"{4:.1f}\" text-anchor=\"middle\" "
                       "fill=\"#555\">{3}</text>\n",
                       v.X(c.center.x()), v.Y(c.center.y()), c.radius_m * v.s, xml_escape(c.name),
                       v.Y(c.center.y()) + c.radius_m * v.s + 13);
  for (const auto& b : map.beacons) {
    const double r = std::max(3.0, b.radius_m * v.s);
    out += fmt::format(
        "<circle class=\"beacon\" cx=\"{0:.1f}\" cy=\"{1:.1f}\" r=\"{2:.1f}\" fill=\"#d62728\"/><text x=\"{0:.1f}\" "
        "y=\"{3:.1f}\" text-anchor=\"middle\">{4} (beacon, IR {5})</text>\n",
        v.X(b.position.x()), v.Y(b.position.y()), r, v.Y(b.position.y()) - r - 5, xml_escape(b.name), b.frequency);
  }
  std::string text; // the starts' labels
  for (const auto& d : drawn_starts(m)) {
    const devices::StartPose& st = *d.start;
    const double x = st.pose.position.x(), y = st.pose.position.y();
    const double reach = d.radius_m + 0.15; // the heading's tick, past the footprint
    const std::string color = d.robot.empty() ? "#888" : series_color(d.member);
    const std::string name = d.robot.empty() ? st.name : d.robot + ": " + st.name;
    std::string trials = start_trials(m.plan, d.index);
    if (st.jitter_m > 0.0 || st.jitter_rad > 0.0)
      trials += fmt::format(", jitter ±{:g} m, ±{:g}°", st.jitter_m, devices::to_deg(st.jitter_rad));
    if (st.jitter_m > 0.0) // where the start's jitter may put the centre
      out +=
          fmt::format("<rect class=\"jitter\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                      "fill=\"none\" stroke=\"{}\" stroke-opacity=\"0.6\" stroke-dasharray=\"1 2\"/>\n",
                      v.X(x - st.jitter_m), v.Y(y + st.jitter_m), 2 * st.jitter_m * v.s, 2 * st.jitter_m * v.s, color);
    out += fmt::format(
        "<g class=\"start\"><circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"{}\" "
        "stroke-dasharray=\"3 3\"/><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"2\"/><title>start {}: {}</title></g>\n",
        v.X(x), v.Y(y), d.radius_m * v.s, color, v.X(x), v.Y(y), v.X(x + reach * std::cos(st.pose.heading_rad)),
        v.Y(y + reach * std::sin(st.pose.heading_rad)), color, xml_escape(name), trials);
    // The label beside the start, on the side with room for it; outside the clip, so never cut.
    const bool east = v.X(x) < v.left + 0.6 * (v.right() - v.left);
    if (labels == StartLabels::trials)
      text += fmt::format(
          "<text class=\"start-label\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\" text-anchor=\"{}\">{}: {}</text>\n",
          east ? v.X(x + d.radius_m) + 4 : v.X(x - d.radius_m) - 4, v.Y(y - d.radius_m) + 12,
          color == "#888" ? "#555" : color, east ? "start" : "end", xml_escape(name), trials);
  }
  return out + "</svg>\n" + text;
}

std::string start_trials(const ExperimentPlan& plan, std::uint32_t index) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs; // consecutive trials from this start
  std::uint32_t t = 0;
  for (const auto& s : plan.sessions)
    for (std::uint32_t k = 1; k <= s.trials; ++k) {
      ++t;
      if (s.start_for(k) != index) continue;
      if (!runs.empty() && runs.back().second + 1 == t)
        runs.back().second = t;
      else
        runs.emplace_back(t, t);
    }
  if (runs.empty()) return "no trial";
  std::string out = runs.size() == 1 && runs[0].first == runs[0].second ? "trial " : "trials ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i == 3 && runs.size() > 4) return out + fmt::format(", … ({} runs of trials)", runs.size());
    out += (i == 0 ? "" : ", ") +
        (runs[i].first == runs[i].second ? std::to_string(runs[i].first)
                                         : fmt::format("{}-{}", runs[i].first, runs[i].second));
  }
  return out;
}

std::string sensor_cones_svg(const devices::RobotDef& r, const devices::Pose& pose, const devices::WorldMap& map,
                             const RoomView& v) {
  std::string out = clipped_to_room(v, "sensors"), labels;
  for (const auto& g : r.groups) {
    const devices::Pose at = devices::mount_pose(pose, g);
    // The sonar lobe to the echo it would get here; to its depth of view, unfilled, without one.
    const devices::OptionalReal echo = devices::sonar_distance(map, at, g.sonar);
    out += wedge(v, at.position, at.heading_rad, g.sonar.fov_rad / 2.0, echo.value_or(g.sonar.max_range_m),
                 echo ? kSonarStyle : kSonarMissStyle,
                 echo ? fmt::format("{} sonar: an echo from {:.2f} m, range {}", g.name, *echo,
                                    devices::scale_range(echo, g.sonar))
                      : fmt::format("{} sonar: no echo within {:g} m", g.name, g.sonar.max_range_m));
    // The goal detectors, filled when one sees a beacon of its channel; drawn once when both share a cone.
    const bool sees1 = devices::ir_detects(map, at, g.goal1), sees2 = devices::ir_detects(map, at, g.goal2);
    auto seen = [](bool sees) { return sees ? "sees its beacon" : "sees none"; };
    if (g.goal1.fov_rad == g.goal2.fov_rad && g.goal1.range_m == g.goal2.range_m) {
      out += wedge(v, at.position, at.heading_rad, g.goal1.fov_rad / 2.0, g.goal1.range_m,
                   sees1 || sees2 ? kGoalSeesStyle : kGoalStyle,
                   fmt::format("{} goal detectors: #1 (IR {}) {}, #2 (IR {}) {}", g.name, g.goal1.frequency,
                               seen(sees1), g.goal2.frequency, seen(sees2)));
    } else {
      for (const auto& [d, sees, k] : {std::tuple(g.goal1, sees1, 1), std::tuple(g.goal2, sees2, 2)})
        out += wedge(v, at.position, at.heading_rad, d.fov_rad / 2.0, d.range_m, sees ? kGoalSeesStyle : kGoalStyle,
                     fmt::format("{} goal detector #{} (IR {}) {}", g.name, k, d.frequency, seen(sees)));
    }
    const bool bumps = devices::bumper_detects(map, at, g.bumper);
    out += wedge(v, at.position, at.heading_rad, g.bumper.fov_rad / 2.0, g.bumper.range_m,
                 bumps ? kBumperHitStyle : kBumperStyle,
                 fmt::format("{} bumper: {}", g.name, bumps ? "touches something" : "clear"));
    // Its name and echo 0.7 m out along its axis, kept within the room (drawn after the clip).
    labels +=
        fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"middle\">{}{}</text>\n",
                    std::clamp(v.X(at.position.x() + 0.7 * std::cos(at.heading_rad)), v.left + 40, v.right() - 40),
                    std::clamp(v.Y(at.position.y() + 0.7 * std::sin(at.heading_rad)), v.top + 12, v.bottom() - 4),
                    xml_escape(g.name), echo ? fmt::format(" {:.2f} m", *echo) : std::string(" no echo"));
  }
  out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" {}><title>E-stop: within {:g} m of the "
                     "footprint</title></circle>\n",
                     v.X(pose.position.x()), v.Y(pose.position.y()), (r.radius_m + r.estop.clearance_m) * v.s,
                     kEstopStyle, r.estop.clearance_m);
  return out + "</svg>\n" + labels;
}

std::string draw_scenario(const dsl::ScenarioModel& m, std::size_t robot, std::uint32_t start) {
  const RoomView v = room_view(m);
  const bool group = !m.robots.empty();
  const devices::RobotDef& r = m.member(robot).world.robot;
  const devices::StartPose& st = group ? m.robots.at(robot).starts.at(start) : m.world.starts.at(start);
  const std::string who = group ? "robot " + m.robots[robot].name + "'s" : "the robot's";
  const std::string title = fmt::format("{}: the room, its start poses, and {} sensors at start {}", m.name, who,
                                        st.name.empty() ? std::to_string(start) : "'" + st.name + "'");
  // The legend: a row each kind of cone, with its angle and depth (the first group's, and a note
  // when groups differ), then the E-stop.
  const auto& g0 = r.groups.empty() ? devices::SensorGroupDef{} : r.groups.front();
  auto cone = [&](auto field) {
    const bool same =
        std::all_of(r.groups.begin(), r.groups.end(), [&](const auto& g) { return field(g) == field(g0); });
    const auto [fov, depth] = field(g0);
    return fmt::format("{:g}° wide, {:g} m deep{}", devices::to_deg(fov), depth,
                       same ? "" : " (the first group's; a cone's tooltip gives its own)");
  };
  struct Row {
    std::string style, text;
  };
  std::vector<Row> rows;
  if (!r.groups.empty()) {
    rows.push_back({kSonarStyle,
                    "sonar lobe, to the echo it gets here (dotted: none, to its depth): " +
                        cone([](const auto& g) { return std::pair(g.sonar.fov_rad, g.sonar.max_range_m); })});
    const std::string cone1 = cone([](const auto& g) { return std::pair(g.goal1.fov_rad, g.goal1.range_m); });
    const std::string cone2 = cone([](const auto& g) { return std::pair(g.goal2.fov_rad, g.goal2.range_m); });
    rows.push_back({kGoalSeesStyle,
                    fmt::format("goal detectors #1 (IR {}) and #2 (IR {}), filled when one sees its "
                                "beacon: {}",
                                g0.goal1.frequency, g0.goal2.frequency,
                                cone1 == cone2 ? "both " + cone1 : cone1 + " and " + cone2)});
    rows.push_back({kBumperHitStyle, "bumper, filled when it touches something: " + cone([](const auto& g) {
                                       return std::pair(g.bumper.fov_rad, g.bumper.range_m);
                                     })});
  }
  rows.push_back(
      {kEstopStyle,
       fmt::format("E-stop: trips within {:g} m of the footprint (radius {:g} m)", r.estop.clearance_m, r.radius_m)});
  const double legend_top = v.bottom() + 44.0;
  const double height = legend_top + 18.0 * static_cast<double>(rows.size()) + 40.0;
  std::string out = svg_open(v, height, title);
  out += room_svg(m, v, StartLabels::trials);
  // In a shared arena the others stand at their own starts of the same index, where the sensors see them.
  devices::WorldMap map = m.world.map;
  for (std::size_t i = 0; i < m.robots.size(); ++i) {
    if (i == robot || !m.shared_arena || start >= m.robots[i].starts.size()) continue;
    const auto& other = m.robots[i];
    const devices::Vec2 at = other.starts[start].pose.position;
    const double radius = m.member(i).world.robot.radius_m;
    if (other.beacon_frequency)
      map.beacons.push_back({"robot " + other.name, at, *other.beacon_frequency, radius, true});
    else
      map.circles.push_back({"robot " + other.name, at, radius, true});
  }
  out += sensor_cones_svg(r, st.pose, map, v);
  double y = legend_top;
  for (const Row& row : rows) {
    out += fmt::format("<g class=\"legend\"><rect x=\"20\" y=\"{:.1f}\" width=\"24\" height=\"10\" {}/><text x=\"52\" "
                       "y=\"{:.1f}\" dominant-baseline=\"middle\">{}</text></g>\n",
                       y - 5, row.style, y, xml_escape(row.text));
    y += 18.0;
  }
  out += fmt::format("<text x=\"20\" y=\"{:.1f}\" fill=\"#666\">Grid: {:g} m. A dashed circle is a start pose, its "
                     "line the heading, a dotted square the jitter of its position.</text>\n",
                     y + 6, tick_step(v.s, 6.0));
  out += fmt::format(
      "<text x=\"20\" y=\"{:.1f}\" fill=\"#666\">The sensors read the room{}; the cones are clipped "
      "to the drawing.</text>\n",
      y + 22, m.robots.size() > 1 && m.shared_arena ? " with the other robots at their starts of this index" : "");
  return out + "</svg>\n";
}

} // namespace dqlcs::app

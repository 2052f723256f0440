#include "dqlcs/app/figures/robot_path.hpp"

#include "dqlcs/app/figures/room.hpp"

#include "dqlcs/app/output/text.hpp"

#include "dqlcs/core/classifier.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dqlcs::app {

void PathRecorder::record(const devices::TraceEvent& e) {
  using devices::Phase;
  if (e.phase == Phase::time_of_flight && e.index == 0) sensed_ = e;
  if (e.phase == Phase::decide) {
    PathPoint p;
    p.cycle = ++decisions_;
    p.time = sensed_.start;
    p.x_m = sensed_.x_m;
    p.y_m = sensed_.y_m;
    p.heading_rad = sensed_.heading_rad;
    // The condition and action of the module that moved the robot (the driver, a peer, a delegate).
    p.condition = bit_string(e.state, m_.arch.condition_bits(e.module));
    p.action = bit_string(e.action_bits, m_.arch.modules[e.module].output_bits);
    trial_.push_back(std::move(p));
  }
}

std::vector<PathPoint> PathRecorder::end_trial(const TrialRecord& t, const devices::Pose& final_pose,
                                               const std::optional<devices::EstopContact>& estop) {
  std::vector<PathPoint> points = std::exchange(trial_, {});
  for (auto& d : points) d.trial = t.trial;
  PathPoint end;
  end.trial = t.trial;
  end.cycle = t.result.cycles;
  end.time = t.result.duration;
  end.x_m = final_pose.position.x();
  end.y_m = final_pose.position.y();
  end.heading_rad = final_pose.heading_rad;
  end.outcome = std::string(to_string(t.result.outcome));
  if (estop) end.estop_cause = estop->object;
  points.push_back(std::move(end));
  decisions_ = 0;
  return points;
}

std::string path_row(const PathPoint& p, std::string_view robot) {
  return fmt::format("{}{},{},{},{},{},{},{},{},{}\n", trial_columns(p.trial, robot), p.cycle, exact_seconds(p.time),
                     p.x_m, p.y_m, devices::to_deg(p.heading_rad) + 0.0, p.condition, p.action, p.outcome,
                     csv_field(p.estop_cause));
}

std::string path_csv(const std::vector<PathPoint>& points) {
  std::string s(kPathCsvHeader);
  for (const auto& p : points) s += path_row(p);
  return s;
}

std::string path_svg(const dsl::ScenarioModel& m, const std::vector<PathPoint>& points,
                     const std::vector<std::uint32_t>& trials, const std::string& title) {
  std::vector<const PathPoint*> drawn;
  std::vector<devices::Vec2> at;
  for (const auto& p : points)
    if (std::find(trials.begin(), trials.end(), p.trial) != trials.end()) {
      drawn.push_back(&p);
      at.emplace_back(p.x_m, p.y_m);
    }
  const RoomView v = room_view(m, at);
  std::size_t line_count = trials.size(); // the legend's rows: a trial, or each robot's in it
  if (!m.robots.empty()) {
    std::vector<std::pair<std::uint32_t, std::string>> seen;
    for (const auto* p : drawn)
      if (std::find(seen.begin(), seen.end(), std::make_pair(p->trial, p->robot)) == seen.end())
        seen.emplace_back(p->trial, p->robot);
    line_count = std::max(line_count, seen.size());
  }
  const double legend_top = v.bottom() + 44.0;
  std::string out = svg_open(v, legend_top + 18.0 * static_cast<double>(line_count) + 24.0, title);
  out += room_svg(m, v, StartLabels::none);
  // The lines: a trial of the robot alone, or each robot of a group in a trial, in robot order.
  struct Line {
    std::uint32_t trial;
    std::string robot;
    std::size_t k; ///< the trial's place in `trials`
  };
  std::vector<Line> lines;
  for (std::size_t k = 0; k < trials.size(); ++k) {
    std::vector<std::string> robots;
    for (const auto* p : drawn)
      if (p->trial == trials[k] && std::find(robots.begin(), robots.end(), p->robot) == robots.end())
        robots.push_back(p->robot);
    if (robots.empty()) robots.emplace_back();
    for (const auto& r : robots) lines.push_back({trials[k], r, k});
  }
  double legend_y = legend_top;
  for (const Line& line : lines) {
    // A robot alone: a colour a trial. A group: a colour a robot, later trials dashed.
    std::size_t robot = 0;
    while (robot < m.robots.size() && m.robots[robot].name != line.robot) ++robot;
    const std::string& color = series_color(m.robots.empty() ? line.k : robot);
    const std::string dash =
        !m.robots.empty() && line.k > 0 ? fmt::format(" stroke-dasharray=\"{} 3\"", 8 - 2 * (line.k % 3)) : "";
    std::string poly;
    const PathPoint* end = nullptr;
    std::size_t decisions = 0;
    for (const auto* p : drawn) {
      if (p->trial != line.trial || p->robot != line.robot) continue;
      poly += fmt::format("{}{:.1f},{:.1f}", poly.empty() ? "" : " ", v.X(p->x_m), v.Y(p->y_m));
      if (p->outcome.empty()) {
        ++decisions;
        out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"><title>trial {} cycle {}: "
                           "condition {}, action {}</title></circle>\n",
                           v.X(p->x_m), v.Y(p->y_m), color, p->trial, p->cycle, p->condition, p->action);
      } else {
        end = p;
      }
    }
    if (!poly.empty())
      out += fmt::format(
          "<polyline data-trial=\"{}\"{} points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n",
          line.trial, line.robot.empty() ? std::string() : fmt::format(" data-robot=\"{}\"", xml_escape(line.robot)),
          poly, color, dash);
    std::string note = "not in this run";
    if (end != nullptr) {
      note = fmt::format("{} decisions, {}", decisions, end->outcome);
      if (!end->estop_cause.empty()) {
        note += " (" + end->estop_cause + ")";
        const double cx = v.X(end->x_m), cy = v.Y(end->y_m);
        out += fmt::format("<path d=\"M{:.1f},{:.1f}L{:.1f},{:.1f}M{:.1f},{:.1f}L{:.1f},{:.1f}\" stroke=\"#d62728\" "
                           "stroke-width=\"3\"/>\n",
                           cx - 6, cy - 6, cx + 6, cy + 6, cx - 6, cy + 6, cx + 6, cy - 6);
      }
    }
    out += fmt::format("<line x1=\"20\" y1=\"{0:.1f}\" x2=\"44\" y2=\"{0:.1f}\" stroke=\"{1}\" stroke-width=\"2\"{4}/>"
                       "<text x=\"50\" y=\"{0:.1f}\" dominant-baseline=\"middle\">trial {2}: {3}</text>\n",
                       legend_y, color,
                       line.robot.empty() ? std::to_string(line.trial)
                                          : fmt::format("{}, robot {}", line.trial, xml_escape(line.robot)),
                       xml_escape(note), dash);
    legend_y += 18.0;
  }
  out += fmt::format("<text x=\"20\" y=\"{:.1f}\" fill=\"#666\">A dot is the robot when its sensors were read, a "
                     "cross an E-stop; the dashed circles are the start poses.</text>\n",
                     legend_y + 6);
  return out + "</svg>\n";
}

std::string paths_figure(const dsl::ScenarioModel& m, const std::vector<PathPoint>& points,
                         const std::vector<std::uint32_t>& path_trials, std::uint32_t trials_run) {
  std::vector<std::uint32_t> shown;
  for (const std::uint32_t t : path_trials) {
    const auto trial = t == 0 ? trials_run : t;
    if (trial >= 1 && trial <= trials_run && std::find(shown.begin(), shown.end(), trial) == shown.end())
      shown.push_back(trial);
  }
  std::string which;
  for (std::size_t i = 0; i < shown.size(); ++i)
    which += (i == 0 ? "" : i + 1 == shown.size() ? " and " : ", ") + std::to_string(shown[i]);
  return path_svg(m, points, shown,
                  fmt::format("{}: paths of {}trial{} {} (Fig. 6.6)", m.name, m.robots.empty() ? "" : "group ",
                              shown.size() == 1 ? "" : "s", which));
}

} // namespace dqlcs::app

#include "dqlcs/app/figures/robot_path.hpp"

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

std::string path_row(const PathPoint& p) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{}\n", p.trial, p.cycle, exact_seconds(p.time), p.x_m, p.y_m,
                     devices::to_deg(p.heading_rad) + 0.0, p.condition, p.action, p.outcome, csv_field(p.estop_cause));
}

std::string path_csv(const std::vector<PathPoint>& points) {
  std::string s(kPathCsvHeader);
  for (const auto& p : points) s += path_row(p);
  return s;
}

std::string path_svg(const dsl::ScenarioModel& m, const std::vector<PathPoint>& points,
                     const std::vector<std::uint32_t>& trials, const std::string& title) {
  const devices::WorldMap& map = m.world.map;
  // The extent: every object, start and drawn point, with a margin.
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto grow = [&](double x, double y, double r = 0.0) {
    x0 = std::min(x0, x - r);
    x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r);
    y1 = std::max(y1, y + r);
  };
  for (const auto& b : map.beacons) grow(b.position.x(), b.position.y(), b.radius_m);
  for (const auto& c : map.circles) grow(c.center.x(), c.center.y(), c.radius_m);
  for (const auto& w : map.walls) {
    grow(w.from.x(), w.from.y());
    grow(w.to.x(), w.to.y());
  }
  // Every robot's starts: the scenario's, or a group's robots' own.
  std::vector<std::pair<std::string, const devices::StartPose*>> starts;
  if (m.robots.empty())
    for (const auto& st : m.world.starts) starts.emplace_back("", &st);
  for (const auto& r : m.robots)
    for (const auto& st : r.starts) starts.emplace_back(r.name, &st);
  for (const auto& [who, st] : starts) grow(st->pose.position.x(), st->pose.position.y(), m.world.robot.radius_m);
  std::vector<const PathPoint*> drawn;
  for (const auto& p : points)
    if (std::find(trials.begin(), trials.end(), p.trial) != trials.end()) {
      drawn.push_back(&p);
      grow(p.x_m, p.y_m, m.world.robot.radius_m);
    }
  if (!std::isfinite(x0)) x0 = y0 = -1.0, x1 = y1 = 1.0;
  const double margin = 0.05 * std::max(x1 - x0, y1 - y0) + 0.2;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  const double width_px = 760.0, plot_top = 46.0;
  const double scale = width_px / (x1 - x0);
  const double height_px = std::min(900.0, (y1 - y0) * scale);
  const double s = std::min(scale, height_px / (y1 - y0)); // pixels per metre, equal on both axes
  auto X = [&](double x) { return 20.0 + (x - x0) * s; };
  auto Y = [&](double y) { return plot_top + (y1 - y) * s; };
  std::size_t line_count = trials.size(); // the legend's rows: a trial, or each robot's in it
  if (!m.robots.empty()) {
    std::vector<std::pair<std::uint32_t, std::string>> seen;
    for (const auto* p : drawn)
      if (std::find(seen.begin(), seen.end(), std::make_pair(p->trial, p->robot)) == seen.end())
        seen.emplace_back(p->trial, p->robot);
    line_count = std::max(line_count, seen.size());
  }
  const double total_h = plot_top + (y1 - y0) * s + 34.0 + 18.0 * static_cast<double>(line_count);

  std::string out = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
                                "viewBox=\"0 0 {:.0f} {:.0f}\" font-family=\"sans-serif\" font-size=\"12\">\n",
                                width_px + 40, total_h, width_px + 40, total_h);
  out += fmt::format("<text x=\"20\" y=\"24\" font-size=\"15\">{}</text>\n", xml_escape(title));
  out += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fafafa\" stroke=\"#ccc\"/>\n", X(x0),
      Y(y1), (x1 - x0) * s, (y1 - y0) * s);
  // A 1 m grid, for scale.
  for (double gx = std::ceil(x0); gx <= x1; gx += 1.0)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#eee\"/>\n", X(gx),
                       Y(y1), Y(y0));
  for (double gy = std::ceil(y0); gy <= y1; gy += 1.0)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#eee\"/>\n", X(x0),
                       Y(gy), X(x1));
  for (const auto& w : map.walls)
    out += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\" "
                       "stroke-width=\"4\"><title>wall {}</title></line>\n",
                       X(w.from.x()), Y(w.from.y()), X(w.to.x()), Y(w.to.y()), xml_escape(w.name));
  for (const auto& c : map.circles)
    out += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"#999\"><title>obstacle {}</title></circle>\n",
        X(c.center.x()), Y(c.center.y()), c.radius_m * s, xml_escape(c.name));
  for (const auto& b : map.beacons)
    out += fmt::format(
        "<circle cx=\"{0:.1f}\" cy=\"{1:.1f}\" r=\"{2:.1f}\" fill=\"#d62728\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" "
        "text-anchor=\"middle\">{4} (beacon, {5})</text>\n",
        X(b.position.x()), Y(b.position.y()), std::max(3.0, b.radius_m * s),
        Y(b.position.y()) - std::max(3.0, b.radius_m * s) - 5, xml_escape(b.name),
        b.frequency == 1 ? "goal #1" : "goal #2");
  for (const auto& [who, start] : starts) {
    const devices::StartPose& st = *start;
    const double hx = st.pose.position.x() + 0.35 * std::cos(st.pose.heading_rad);
    const double hy = st.pose.position.y() + 0.35 * std::sin(st.pose.heading_rad);
    out += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#888\" stroke-dasharray=\"3 3\"/>"
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#888\"><title>start "
        "{}</title></line>\n",
        X(st.pose.position.x()), Y(st.pose.position.y()), m.world.robot.radius_m * s, X(st.pose.position.x()),
        Y(st.pose.position.y()), X(hx), Y(hy), xml_escape(who.empty() ? st.name : who + ": " + st.name));
  }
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
  const std::vector<std::string> colors = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b"};
  double legend_y = plot_top + (y1 - y0) * s + 22.0;
  for (const Line& line : lines) {
    // A robot alone: a colour a trial. A group: a colour a robot, later trials dashed.
    std::size_t robot = 0;
    while (robot < m.robots.size() && m.robots[robot].name != line.robot) ++robot;
    const std::string& color = colors[(m.robots.empty() ? line.k : robot) % colors.size()];
    const std::string dash =
        !m.robots.empty() && line.k > 0 ? fmt::format(" stroke-dasharray=\"{} 3\"", 8 - 2 * (line.k % 3)) : "";
    std::string poly;
    const PathPoint* end = nullptr;
    std::size_t decisions = 0;
    for (const auto* p : drawn) {
      if (p->trial != line.trial || p->robot != line.robot) continue;
      poly += fmt::format("{}{:.1f},{:.1f}", poly.empty() ? "" : " ", X(p->x_m), Y(p->y_m));
      if (p->outcome.empty()) {
        ++decisions;
        out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"><title>trial {} cycle {}: "
                           "condition {}, action {}</title></circle>\n",
                           X(p->x_m), Y(p->y_m), color, p->trial, p->cycle, p->condition, p->action);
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
        const double cx = X(end->x_m), cy = Y(end->y_m);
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
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\" fill=\"#666\">grid: 1 m; dots: the robot "
                     "when its sensors were read</text>\n",
                     width_px + 20, plot_top + (y1 - y0) * s + 22.0);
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

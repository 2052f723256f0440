// `dqlcs draw`: the room of a scenario as an SVG, before anything runs: walls, obstacles and
// beacons with their names and IR channels, every start pose with its heading and trials, and
// one robot's sensor cones at one of its starts.
#include "cli/command.hpp"
#include "cli/scenarios.hpp"
#include "dqlcs/app/figures/room.hpp"
#include "dqlcs/app/output/output_dir.hpp"
#include "dqlcs/dsl/suggest.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dqlcs::cli {
namespace {

struct DrawArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::string robot; ///< a group's robot, by name; empty: the first
  std::string start; ///< a start pose's name or index; empty: the first
  std::string plot;  ///< the SVG's file; empty: stdout
};

/// The index of the start called `text`, or numbered `text` (as trials.csv's start_index); nullopt,
/// with the names there are printed, when there is none.
std::optional<std::uint32_t> find_start(const std::vector<devices::StartPose>& starts, const std::string& text,
                                        const std::string& whose) {
  if (text.empty()) return 0;
  std::vector<std::string> names;
  for (std::uint32_t k = 0; k < starts.size(); ++k) {
    if (starts[k].name == text) return k;
    names.push_back(starts[k].name);
  }
  std::uint32_t k = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), k);
  if (ec == std::errc() && end == text.data() + text.size() && k < starts.size()) return k;
  std::cerr << fmt::format(
      "dqlcs draw: error: --start: {} has no start pose '{}'{} (its starts are '{}', or 0 to {})\n", whose, text,
      dsl::did_you_mean(text, names), fmt::join(names, "', '"), starts.size() - 1);
  return std::nullopt;
}

int draw(const DrawArgs& a) {
  const auto model = load(a.scenario, a.sets, true);
  if (!model) return kBadInput;
  const dsl::ScenarioModel& m = *model;
  std::size_t robot = 0;
  if (!a.robot.empty()) {
    std::vector<std::string> names;
    for (const auto& r : m.robots) names.push_back(r.name);
    while (robot < names.size() && names[robot] != a.robot) ++robot;
    if (robot == names.size()) {
      std::cerr << (names.empty() ? fmt::format("dqlcs draw: error: --robot: {} has no [[robots]]; it is one robot, "
                                                "drawn without --robot\n",
                                                a.scenario)
                                  : fmt::format("dqlcs draw: error: --robot: no robot is named '{}'{} (the robots are "
                                                "{})\n",
                                                a.robot, dsl::did_you_mean(a.robot, names), fmt::join(names, ", ")));
      return kBadInput;
    }
  }
  const auto& starts = m.robots.empty() ? m.world.starts : m.robots[robot].starts;
  const auto start =
      find_start(starts, a.start, m.robots.empty() ? a.scenario : fmt::format("robot '{}'", m.robots[robot].name));
  if (!start) return kBadInput;
  const std::string svg = app::draw_scenario(m, robot, *start);
  if (a.plot.empty())
    std::cout << svg;
  else
    app::write_output_file(a.plot, svg);
  return kOk;
}

} // namespace

Command add_draw(CLI::App& parent, const Invocation& /*invocation*/) {
  auto a = std::make_shared<DrawArgs>();
  auto* cmd = parent.add_subcommand(
      "draw",
      "Draw a scenario's room as an SVG before it runs: walls, obstacles, beacons and their IR channels, "
      "start poses with headings and trials, and a robot's sensor cones");
  cmd->add_option("scenario", a->scenario, "Scenario file (TOML)")->type_name("FILE")->required();
  add_set_option(*cmd, a->sets, "Draw with a key overridden, KEY=VALUE (repeatable), as run takes it");
  cmd->add_option("--plot,-o", a->plot, "Write the SVG to FILE (default: standard output)")
      ->type_name("FILE")
      ->check(writable_file());
  cmd->add_option("--start", a->start,
                  "The start pose whose sensor cones are drawn, by name or index (default: the first)")
      ->type_name("NAME");
  cmd->add_option("--robot", a->robot, "A group's robot whose sensors are drawn, by name (default: the first)")
      ->type_name("NAME");
  return {cmd, [a] { return draw(*a); }};
}

} // namespace dqlcs::cli

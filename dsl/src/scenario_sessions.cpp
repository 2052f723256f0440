// The parse step's trials: [trials] and [[sessions]] with their counts and starts, [costs] and
// [goal] (Table 6.1), and a group's [[robots]] and [sharing] (§4.2.1).
#include "scenario_sections.hpp"

#include <fmt/ranges.h>

#include <cmath>
#include <limits>

namespace dqlcs::dsl {

namespace {

using devices::deg;

/// The largest cost a scenario may name (an E-stop, a penalty, per unit): with at most 10^6
/// cycles a trial, a few terms and range values under 16, a trial's total stays near 1e20.
constexpr double kMaxCost = 1e12;

/// A start pose's position, heading and jitter (of [trials].starts and [[robots]].starts).
void read_pose(TableReader& st, devices::StartPose& pose) {
  if (auto v = st.vec2("position_m", true)) pose.pose.position = v->value;
  double h = 0.0;
  if (st.number_into("heading_deg", h, -360.0, 360.0)) pose.pose.heading_rad = devices::wrap_angle(deg(h));
  st.number_into("jitter_m", pose.jitter_m, 0.0, 100.0);
  double jd = 0.0;
  if (st.number_into("jitter_deg", jd, 0.0, 180.0)) pose.jitter_rad = deg(jd);
}

} // namespace

namespace sections {

CostsSpec read_costs(TableReader& r) {
  CostsSpec c;
  c.loc = r.loc();
  r.number_into("estop", c.estop, 0.0, kMaxCost);
  r.each_table("terms", [&](const toml::table& t, const std::string& p) {
    TableReader tr(t, p, r.diags());
    PenaltySpec spec;
    spec.loc = tr.loc();
    if (auto v = tr.string("name")) spec.name = v->value;
    if (auto v = tr.string("sensor", true)) spec.sensor = *v;
    spec.per_unit = tr.number("per_unit");
    spec.when = tr.integer("when");
    spec.cost = tr.number("cost");
    for (const auto& [key, x] : {std::pair{"per_unit", &spec.per_unit}, std::pair{"cost", &spec.cost}})
      if (*x && (*x)->value > kMaxCost)
        r.diags().error((*x)->loc,
                        fmt::format("{} = {:g} is out of range: a penalty is at most {:g}, so that a "
                                    "trial's total cost and every Q-value stay finite",
                                    tr.name(key), (*x)->value, kMaxCost));
    if (auto v = tr.strings("modules")) spec.modules = v->value;
    for (const auto* x : {&spec.per_unit, &spec.cost})
      if (*x && (*x)->value < 0.0)
        r.diags().error((*x)->loc,
                        fmt::format("{}: a penalty must not be negative (all reinforcement is a cost, §5.3.6)", p));
    c.terms.push_back(spec);
  });
  return c;
}

Located<std::vector<GoalClauseSpec>> read_goal(TableReader& r) {
  Located<std::vector<GoalClauseSpec>> goal;
  goal.loc = r.loc();
  if (const toml::node* n = r.node("all")) goal.loc = loc_of(*n);
  r.each_table(
      "all",
      [&](const toml::table& t, const std::string& p) {
        TableReader g(t, p, r.diags());
        GoalClauseSpec c;
        c.loc = g.loc();
        if (auto v = g.string("sensor", true)) c.sensor = *v;
        c.equals = g.integer("equals");
        c.at_least = g.integer("at_least");
        c.at_most = g.integer("at_most");
        goal.value.push_back(c);
      },
      true);
  return goal;
}

void read_starts(TableReader& r, Located<std::vector<StartSpec>>& starts) {
  starts.loc = r.loc();
  if (const toml::node* n = r.node("starts")) starts.loc = loc_of(*n);
  r.each_table(
      "starts",
      [&](const toml::table& t, const std::string& p) {
        TableReader st(t, p, r.diags());
        StartSpec spec;
        spec.loc = st.loc();
        if (auto v = st.string("name")) spec.name = v->value;
        spec.pose.name = spec.name;
        if (const toml::node* n = st.node("trials")) {
          const toml::array* a = n->as_array();
          if (a == nullptr || a->size() != 2 || !(*a)[0].is_integer() || !(*a)[1].is_integer())
            r.diags().error(loc_of(*n), fmt::format("{}.trials must be [first, last], two trial numbers", p));
          else
            spec.trials = {{(*a)[0].as_integer()->get(), (*a)[1].as_integer()->get()}, loc_of(*n)};
        } else {
          st.missing("trials");
        }
        read_pose(st, spec.pose);
        starts.value.push_back(spec);
      },
      true);
}

void read_sharing(TableReader& r, devices::SharingDef& d) {
  r.boolean_into("at_trial_end", d.at_trial_end);
  std::int64_t v = d.every_cycles;
  if (r.integer_into("every_cycles", v, 0, 1'000'000)) d.every_cycles = static_cast<std::uint32_t>(v);
  v = d.best;
  if (r.integer_into("best", v, 1, 64)) d.best = static_cast<std::uint32_t>(v);
  if (auto m = r.choice("merge", {"replace_if_better", "average", "adopt_unvisited"}))
    d.merge = m->value == "average"     ? MergeRule::average
        : m->value == "adopt_unvisited" ? MergeRule::adopt_unvisited
                                        : MergeRule::replace_if_better;
}

void read_robots(TableReader& top, ScenarioSpec& s) {
  if (const toml::node* n = top.node("robots")) s.robots_loc = loc_of(*n);
  top.each_table("robots", [&](const toml::table& t, const std::string& numbered) {
    // A robot is named by its name, as --set addresses it (robots.b), when it has one.
    const auto own = t["name"].value<std::string>();
    const bool plain = own && !own->empty() && own->find_first_of(". \"'") == std::string::npos &&
        std::none_of(own->begin(), own->end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
    const std::string p = own && plain ? "robots." + *own : numbered;
    TableReader r(t, p, top.diags());
    r.on_unknown_say(fmt::format("a robot of [[robots]] sets its name, starts, beacon, down and seed, and may give "
                                 "its own {}; the rest it takes from the scenario",
                                 fmt::join(kRobotOwnKeys, ", ")));
    RobotSpec robot;
    robot.loc = r.loc();
    if (auto v = r.string("name", true)) robot.name = *v;
    if (auto v = r.integer("seed")) {
      if (v->value < 0)
        r.diags().error(v->loc, fmt::format("{} = {} is out of range: a seed is >= 0", r.name("seed"), v->value));
      else
        robot.seed = *v;
    }
    for (const char* key : kRobotOwnKeys) // read with the robot's scenario (parse_scenario)
      if (const toml::node* n = r.node(key)) robot.own_keys.push_back({key, loc_of(*n)});
    r.each_table("starts", [&](const toml::table& st_table, const std::string& sp) {
      TableReader st(st_table, sp, r.diags());
      StartSpec spec;
      spec.loc = st.loc();
      if (auto v = st.string("name", true)) spec.name = v->value;
      spec.pose.name = spec.name;
      robot.start_jitter.push_back(st.has("jitter_m") || st.has("jitter_deg"));
      read_pose(st, spec.pose);
      robot.starts.push_back(spec);
    });
    if (const toml::table* b = r.table("beacon")) {
      TableReader br(*b, p + ".beacon", r.diags());
      std::int64_t f = 0;
      if (br.integer_into("frequency", f, 1, 15, true)) robot.beacon = Located<std::int64_t>{f, br.loc()};
    }
    const toml::table* dn = r.table("down");
    if (dn != nullptr && (dn->contains("from_s") || dn->contains("to_s"))) { // a span of the group's clock
      TableReader dr(*dn, p + ".down", r.diags());
      double from = 0.0, to = 0.0;
      const bool has_from = dr.number_into("from_s", from, 0.0, 1e9, false, true);
      const bool has_to = dr.number_into("to_s", to, 0.0, 1e9, false, true);
      if (dn->contains("from_trial") || dn->contains("to_trial"))
        r.diags().error(dr.loc(),
                        fmt::format("{}.down: a span of trials (from_trial, to_trial) or of simulated time "
                                    "(from_s, to_s), not both",
                                    p));
      else if (has_from && has_to && to <= from)
        r.diags().error(dr.loc(), fmt::format("{}.down: to_s ({}) is not after from_s ({})", p, to, from));
      else if (has_from && has_to)
        robot.down_time = Located<std::pair<double, double>>{{from, to}, dr.loc()};
    } else if (dn != nullptr) {
      TableReader dr(*dn, p + ".down", r.diags());
      std::int64_t from = 0, to = 0;
      // Both read, so that both are reported when both are missing.
      const bool has_from = dr.integer_into("from_trial", from, 1, std::numeric_limits<std::int32_t>::max(), true);
      const bool has_to = dr.integer_into("to_trial", to, 1, std::numeric_limits<std::int32_t>::max(), true);
      if (has_from && has_to) {
        if (to < from)
          r.diags().error(dr.loc(), fmt::format("{}.down: to_trial ({}) is before from_trial ({})", p, to, from));
        else
          robot.down = Located<std::pair<std::int64_t, std::int64_t>>{{from, to}, dr.loc()};
      }
    }
    s.robots.push_back(std::move(robot));
  });
}

void read_trial_count(TableReader& r, std::string_view key, Located<std::int64_t>& count) {
  if (auto v = r.integer(key, true)) {
    if (v->value < 1 || v->value > 10'000'000)
      r.diags().error(v->loc,
                      fmt::format("{} = {} is out of range: must be between 1 and 10000000", r.name(key), v->value));
    else
      count = *v;
  }
}

void read_max_cycles(TableReader& r, std::uint32_t& max_cycles) {
  std::int64_t mc = max_cycles;
  if (r.integer_into("max_cycles", mc, 1, 1'000'000)) max_cycles = static_cast<std::uint32_t>(mc);
}

void read_session(TableReader& r, SessionSpec& s) {
  s.loc = r.loc();
  if (auto v = r.string("name", true)) s.name = v->value;
  read_trial_count(r, "trials", s.trials);
  s.drive = r.string("drive");
  s.learn = r.strings("learn");
  if (auto v = r.choice("frozen", {"greedy", "epsilon"})) s.frozen = *v;
  s.frozen_ties = r.choice("frozen_ties", {"first", "random", "fixed_random", "unused"});
  if (auto v = r.choice("credit", {"holistic", "routed"})) s.credit = *v;
  if (const toml::node* n = r.node("delegate")) {
    double d = 0.0;
    if (r.number_into("delegate", d, 0.0, 1.0)) s.delegate = Located<double>{d, loc_of(*n)};
  }
  s.delegates = r.strings("delegates");
  read_max_cycles(r, s.max_cycles);
  if (auto t = r.table("costs")) {
    TableReader c(*t, r.name("costs"), r.diags());
    s.costs = read_costs(c);
  }
  if (auto t = r.table("goal")) {
    TableReader g(*t, r.name("goal"), r.diags());
    s.goal = read_goal(g);
  }
  read_starts(r, s.starts);
}

} // namespace sections

} // namespace dqlcs::dsl

// The compile step's costs (Table 6.1) and goal tests.
#include "compiler.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl::compiling {

// ---------------------------------------------------------------- sessions
CostModel Compiler::costs(const CostsSpec& c, ScenarioModel& m) {
  CostModel out;
  out.estop_cost = c.estop;
  for (const auto& p : c.terms) {
    PenaltyTerm t;
    t.name = p.name.empty() ? p.sensor.value : p.name;
    if (auto r = sensor(p.sensor)) t.sensor = *r;
    if (p.per_unit && !p.when && !p.cost) {
      t.kind = PenaltyTerm::Kind::per_unit;
      t.amount = p.per_unit->value;
    } else if (!p.per_unit && p.when && p.cost) {
      t.kind = PenaltyTerm::Kind::when_equal;
      t.amount = p.cost->value;
      if (p.when->value < 0 || p.when->value > 15)
        d_.error(p.when->loc,
                 fmt::format("costs.terms: when = {} can never be read (sensor values are 0..15)", p.when->value));
      t.value = static_cast<std::uint32_t>(std::clamp<std::int64_t>(p.when->value, 0, 15));
    } else {
      d_.error(p.loc,
               "a cost term needs either per_unit = <cost per unit of the sensor value>, or both "
               "when = <value> and cost = <cost>");
    }
    for (const auto& n : p.modules) {
      if (auto mi = m.module_index(n.value))
        t.modules.push_back(*mi);
      else
        no_module(n, "costs.terms");
    }
    out.terms.push_back(t);
  }
  estop_outweighs(c, out, m);
  return out;
}

/// Warns, once a [costs] table, when its E-stop costs less than one step into the dearest state
/// the terms can price: an action into it costs more than crashing, whatever the discount, so a
/// learner is taught to crash where those are its choices (docs/scenario-reference.md, "Cost
/// scales"). The bound with the discount, step / (1 - gamma), would flag the thesis's scenarios
/// (70 / 0.05 = 1400 > 1000 for approach_goal), which settle; it stays advice, in the reference.
/// The dearest state: for each sensor the terms read, the value whose terms cost most.
void Compiler::estop_outweighs(const CostsSpec& c, const CostModel& model, ScenarioModel& m) {
  if (std::find(warned_costs_.begin(), warned_costs_.end(), &c) != warned_costs_.end()) return;
  warned_costs_.push_back(&c);
  double dearest = 0.0;
  std::string where;
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < model.terms.size(); ++i) {
    const std::string& name = c.terms[i].sensor.value;
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
    seen.push_back(name);
    double most = 0.0;
    std::uint32_t at = 0;
    const std::uint32_t top = (std::uint32_t{1} << width(model.terms[i].sensor)) - 1;
    for (std::uint32_t v = 0; v <= top; ++v) {
      double cost = 0.0;
      for (std::size_t k = i; k < model.terms.size(); ++k)
        if (c.terms[k].sensor.value == name)
          cost += model.terms[k].kind == PenaltyTerm::Kind::per_unit ? model.terms[k].amount * v
              : model.terms[k].value == v                            ? model.terms[k].amount
                                                                     : 0.0;
      if (cost > most) most = cost, at = v;
    }
    if (most <= 0.0) continue;
    dearest += most;
    where += fmt::format("{}{} = {} costs {:g}", where.empty() ? "" : ", ", name, at, most);
  }
  if (c.estop >= dearest || d_.included(c.loc)) return;
  d_.warning(c.loc,
             fmt::format("costs.estop = {:g} is below {:g}, the cost of one step into the dearest state ({}): "
                         "an action into it costs more than one that trips the E-stop, so where those are the "
                         "choices the learner is taught to crash; give estop more than {:g} (see \"Cost scales\" "
                         "in the reference)",
                         c.estop, dearest, where, dearest),
             m.warnings);
}

GoalTest Compiler::goal(const Located<std::vector<GoalClauseSpec>>& spec) {
  GoalTest g;
  if (spec.value.empty()) d_.error(spec.loc, "goal.all must hold at least one condition");
  for (const auto& c : spec.value) {
    GoalClause clause;
    auto r = sensor(c.sensor);
    if (!r) continue;
    clause.sensor = *r;
    const std::int64_t top = (std::int64_t{1} << width(*r)) - 1;
    std::int64_t lo = 0;
    std::int64_t hi = top;
    if (c.equals) {
      if (c.at_least || c.at_most) d_.error(c.loc, "a goal condition takes equals, or at_least/at_most, not both");
      lo = hi = c.equals->value;
    }
    if (c.at_least) lo = c.at_least->value;
    if (c.at_most) hi = c.at_most->value;
    if (!c.equals && !c.at_least && !c.at_most)
      d_.error(c.loc, "a goal condition needs equals = <value>, or at_least / at_most");
    if (c.equals || c.at_least || c.at_most) {
      const std::string& name = c.sensor.value;
      if (lo > hi)
        d_.error(c.loc,
                 fmt::format("goal condition on '{}' can never hold: at_least {} is above at_most {}", name, lo, hi));
      else if (hi < 0 || lo > top)
        d_.error(c.loc, fmt::format("goal condition on '{}' can never hold: its values are 0..{}", name, top));
      else if (lo <= 0 && hi >= top)
        d_.error(c.loc,
                 fmt::format("goal condition on '{}' always holds: its values are 0..{}, and {}..{} takes them all",
                             name, top, lo, hi));
      else if (lo < 0 || hi > top)
        d_.error(c.loc,
                 fmt::format("goal condition on '{}' reaches past its values 0..{}: say {} = {}", name, top,
                             hi > top ? "at_most" : "at_least", hi > top ? top : 0));
    }
    clause.lo = static_cast<std::uint32_t>(std::clamp<std::int64_t>(lo, 0, top));
    clause.hi = static_cast<std::uint32_t>(std::clamp<std::int64_t>(hi, 0, top));
    g.clauses.push_back(clause);
  }
  return g;
}

} // namespace dqlcs::dsl::compiling

// The parse step's learners: [learner] or a module of [[modules]] with its learner kind's keys
// (QLCS, bucket brigade, XCS, rule discovery), action tables and labels, [architecture] and
// [expert].
#include "scenario_sections.hpp"

#include <cmath>
#include <limits>

namespace dqlcs::dsl {

namespace {

/// The keys of one learner kind that the others do not read (learning is every kind's; the QLCS
/// and the bucket brigade share rule discovery's keys; XCS reads gamma, crossover, mutation and
/// cover_hash too, with the same meaning).
constexpr const char* kQlcsKeys[] = {"alpha", "gamma", "epsilon", "q_init", "structural_weight", "structural_distance"};

constexpr const char* kBbaKeys[] = {
    "board_size",       "bid",           "head_tax",    "bid_tax",  "producer_tax",    "environment_suppliers",
    "initial_strength", "payoff_offset", "goal_payoff", "chaining", "chaining_couples"};

constexpr const char* kDiscoveryKeys[] = {"capacity", "cover_hash", "ga_period", "crossover", "mutation"};

constexpr const char* kXcsKeys[] = {"population",
                                    "beta",
                                    "accuracy_alpha",
                                    "epsilon0",
                                    "nu",
                                    "theta_ga",
                                    "theta_del",
                                    "delta",
                                    "theta_sub",
                                    "p_init",
                                    "error_init",
                                    "fitness_init",
                                    "p_explore",
                                    "theta_mna",
                                    "ga_subsumption",
                                    "action_set_subsumption",
                                    "reward_offset",
                                    "goal_reward"};

/// The largest strength, payoff or payoff offset: far from overflow over 10^6-cycle trials.
constexpr double kMaxStrength = 1e12;

/// A bucket-brigade module's keys (§3.4–§3.7; bba.hpp and learner.hpp give their meaning).
void read_bba(TableReader& r, BbaModuleParams& b) {
  BbaParams& e = b.economy;
  std::int64_t q = e.board_size;
  if (r.integer_into("board_size", q, 1, 64)) e.board_size = static_cast<std::uint32_t>(q);
  if (auto v = r.number("bid")) {
    if (!(v->value > 0.0 && v->value < 1.0))
      r.diags().error(v->loc,
                      fmt::format("{} = {} is out of range: the bid fraction b of eq. 3.3 is > 0 and < 1",
                                  r.name("bid"), v->value));
    else
      e.bid = v->value;
  }
  r.number_into("head_tax", e.head_tax, 0.0, 1.0);
  if (auto v = r.number("bid_tax")) {
    if (v->value < 0.0 || e.head_tax + v->value > 1.0)
      r.diags().error(v->loc,
                      fmt::format("{} = {} is out of range: must be >= 0, and head_tax + bid_tax <= 1 "
                                  "(here head_tax is {})",
                                  r.name("bid_tax"), v->value, e.head_tax));
    else
      e.bid_tax = v->value;
  }
  r.number_into("producer_tax", e.producer_tax, 0.0, 1.0);
  r.boolean_into("environment_suppliers", e.environment_suppliers);
  r.boolean_into("learning", e.learning);
  r.number_into("initial_strength", b.initial_strength, 0.0, kMaxStrength, true);
  e.initial_strength = b.initial_strength;
  r.number_into("payoff_offset", b.payoff_offset, -kMaxStrength, kMaxStrength);
  r.number_into("goal_payoff", b.goal_payoff, -kMaxStrength, kMaxStrength);
  // The first slot of the board is the effectors' (bba.hpp): an internal message needs a second.
  if (r.number_into("chaining", e.chaining, 0.0, 1.0) && e.chaining > 0.0 && e.board_size < 2)
    r.diags().error(r.number("chaining")->loc,
                    fmt::format("{} = {} needs board_size >= 2: the chaining operator's classifiers post internal "
                                "messages, and the board's first slot is the effectors'",
                                r.name("chaining"), e.chaining));
  r.boolean_into("chaining_couples", e.chaining_couples);
}

/// An XCS module's keys: Butz and Wilson's parameters (xcs.hpp gives their symbols and defaults)
/// and the cost-to-reward transform (learner.hpp).
void read_xcs(TableReader& r, XcsModuleParams& x) {
  XcsParams& p = x.xcs;
  const auto count = [&](const char* key, std::uint32_t& dst, std::int64_t lo, std::int64_t hi) {
    std::int64_t v = dst;
    if (r.integer_into(key, v, lo, hi)) dst = static_cast<std::uint32_t>(v);
  };
  count("population", p.population, 1, 1'000'000);
  r.number_into("beta", p.beta, 0.0, 1.0, true);
  r.number_into("accuracy_alpha", p.alpha, 0.0, 1.0, true);
  r.number_into("epsilon0", p.epsilon0, 1e-6, kMaxStrength);
  r.number_into("nu", p.nu, 0.0, 100.0);
  r.number_into("gamma", p.gamma, 0.0, 1.0);
  count("theta_ga", p.theta_ga, 0, 1'000'000'000);
  r.number_into("crossover", p.chi, 0.0, 1.0);
  r.number_into("mutation", p.mu, 0.0, 1.0);
  count("theta_del", p.theta_del, 0, 1'000'000'000);
  r.number_into("delta", p.delta, 0.0, 1.0);
  count("theta_sub", p.theta_sub, 0, 1'000'000'000);
  r.number_into("cover_hash", p.p_hash, 0.0, 1.0);
  r.number_into("p_init", p.p_init, -kMaxStrength, kMaxStrength);
  r.number_into("error_init", p.epsilon_init, 0.0, kMaxStrength);
  r.number_into("fitness_init", p.fitness_init, 0.0, kMaxStrength);
  r.number_into("p_explore", p.p_explore, 0.0, 1.0);
  count("theta_mna", p.theta_mna, 0, std::int64_t{1} << kMaxActionBits);
  r.boolean_into("ga_subsumption", p.ga_subsumption);
  r.boolean_into("action_set_subsumption", p.action_set_subsumption);
  r.number_into("reward_offset", x.reward_offset, -kMaxStrength, kMaxStrength);
  r.number_into("goal_reward", x.goal_reward, -kMaxStrength, kMaxStrength);
  r.boolean_into("learning", x.learning);
}

/// Rule discovery's keys (§3.7), the same for both learner kinds.
void read_discovery(TableReader& r, RuleDiscovery& d) {
  std::int64_t n = d.capacity;
  if (r.integer_into("capacity", n, 0, static_cast<std::int64_t>(kMaxEnumeratedRules)))
    d.capacity = static_cast<std::uint32_t>(n);
  r.number_into("cover_hash", d.cover_hash, 0.0, 1.0);
  std::int64_t period = d.ga_period;
  if (r.integer_into("ga_period", period, 0, 1'000'000'000)) {
    d.ga_period = static_cast<std::uint32_t>(period);
    // The genetic algorithm replaces the weakest (§3.7.2): without a bound the list would only grow.
    if (period > 0 && d.capacity == 0)
      r.diags().error(r.integer("ga_period")->loc,
                      fmt::format("{} = {} needs capacity = N: the genetic algorithm's offspring replace the "
                                  "weakest classifiers of a list of at most N",
                                  r.name("ga_period"), period));
  }
  r.number_into("crossover", d.crossover, 0.0, 1.0);
  r.number_into("mutation", d.mutation, 0.0, 1.0);
}

void read_rules(TableReader& r, ModuleSpec& m) {
  if (auto v = r.choice("rules", {"all", "cover"})) m.rules = *v;
}

} // namespace

namespace sections {

std::optional<Located<std::vector<ActionSpec>>> read_action_table(TableReader& r, std::string_view key) {
  if (!r.has(key)) {
    r.node(key);
    r.shape(key, "tables"); // the key table's entry, as each_table would make it
    return std::nullopt;
  }
  Located<std::vector<ActionSpec>> out;
  if (const toml::node* n = r.node(key)) out.loc = loc_of(*n);
  r.each_table(key, [&](const toml::table& t, const std::string& p) {
    TableReader a(t, p, r.diags());
    ActionSpec spec;
    if (auto v = a.string("label", true)) spec.label = *v;
    if (auto v = a.string("command", true)) spec.command = *v;
    if (auto v = a.string("velocity", true)) spec.velocity = *v;
    out.value.push_back(spec);
  });
  return out;
}

void read_labels(TableReader& r, ModuleSpec& m) {
  if (auto v = r.string("condition")) m.condition_template = v->value;
  if (KeyShape* k = r.shape("conditions")) k->kinds = {"labels"}; // its keys are the user's
  if (auto t = r.table("conditions")) {
    for (auto&& [k, v] : *t) {
      if (auto str = v.as_string()) {
        if (r.printable(k.str(), str->get(), loc_of(v)))
          m.condition_labels.push_back({{std::string(k.str()), loc_of(k.source())}, str->get()});
      } else
        r.diags().error(loc_of(v), fmt::format("{}.conditions.{} must be a string", r.path(), k.str()));
    }
  }
}

/// [learner] or one entry of [[modules]].
void read_module(TableReader& r, ModuleSpec& m, bool in_modules) {
  m.loc = r.loc();
  if (auto v = r.string("name", in_modules)) m.name = *v;
  if (auto v = r.strings("inputs", true)) m.inputs = *v;
  m.actions = r.strings("actions", !in_modules);
  if (in_modules) {
    if (auto v = r.integer("output_bits")) {
      if (v->value < 1 || v->value > kMaxActionBits)
        r.diags().error(v->loc,
                        fmt::format("{} = {} is out of range: must be between 1 and {}", r.name("output_bits"),
                                    v->value, kMaxActionBits));
      else
        m.output_bits = *v;
    }
    if (auto t = r.table("labels")) {
      TableReader l(*t, r.name("labels"), r.diags());
      read_labels(l, m);
    }
    m.message = r.choice("message", {"action", "action_and_condition"});
  }
  if (auto v = r.choice("learner", {"qlcs", "bba", "xcs"})) m.learner = *v;
  // Keys of `owner` this learner kind does not read, but for those in `read`.
  const auto unread = [&](const auto& keys, const char* owner, std::initializer_list<const char*> read = {}) {
    for (const char* key : keys)
      if (std::find_if(read.begin(), read.end(), [&](const char* k) { return std::string_view(k) == key; }) ==
          read.end())
        if (auto at = r.unread(key)) m.unread.push_back({Located<std::string>{key, *at}, owner});
  };
  if (m.learner.value == "xcs") {
    read_xcs(r, m.xcs);
    unread(kQlcsKeys, "qlcs", {"gamma"});
    unread(kBbaKeys, "bba");
    unread(kDiscoveryKeys, "qlcs", {"crossover", "mutation", "cover_hash"});
    return read_rules(r, m);
  }
  unread(kXcsKeys, "xcs");
  if (m.learner.value == "bba") {
    read_bba(r, m.bba);
    read_discovery(r, m.bba.economy.discovery);
    unread(kQlcsKeys, "qlcs");
  } else {
    r.number_into("alpha", m.qlcs.alpha, 0.0, 1.0);
    r.number_into("gamma", m.qlcs.gamma, 0.0, 1.0);
    r.number_into("epsilon", m.qlcs.epsilon, 0.0, 1.0);
    r.number_into("q_init", m.qlcs.q_init, 0.0, 1e12);
    r.boolean_into("learning", m.qlcs.learning);
    r.number_into("structural_weight", m.qlcs.structural_weight, 0.0, 1.0);
    std::int64_t distance = m.qlcs.structural_distance;
    if (r.integer_into("structural_distance", distance, 1, kMaxConditionBits))
      m.qlcs.structural_distance = static_cast<std::uint32_t>(distance);
    read_discovery(r, m.qlcs.discovery);
    unread(kBbaKeys, "bba");
  }
  read_rules(r, m);
}

void read_architecture(TableReader& r, ScenarioSpec& s) {
  if (auto v = r.choice("kind", {"dol", "peer"}, true)) s.architecture = *v;
  if (auto v = r.strings("members")) s.peer_members = *v;
  r.number_into("mediator_epsilon", s.mediator_epsilon, 0.0, 1.0);
}

void read_expert(TableReader& r, ScenarioSpec& s) {
  r.each_table("rules", [&](const toml::table& t, const std::string& p) {
    TableReader e(t, p, r.diags());
    ExpertRuleSpec rule;
    if (auto v = e.string("condition", true)) rule.condition = *v;
    if (auto v = e.string("action", true)) rule.action = *v;
    s.expert.push_back(rule);
  });
}

/// When a module's table `over` names another learner kind than `base`'s, the parameters of the
/// kind it had are not its: only the kind-neutral keys (name, inputs, actions, rules, labels, ...)
/// carry over.
void drop_other_kind(toml::table& base, const toml::table& over) {
  const auto kind = [](const toml::table& t) { return t["learner"].value_or(std::string("qlcs")); };
  if (!over.contains("learner") || kind(base) == kind(over)) return;
  const auto drop = [&](const auto& keys) {
    for (const char* k : keys) base.erase(k);
  };
  drop(kQlcsKeys);
  drop(kBbaKeys);
  drop(kDiscoveryKeys);
  drop(kXcsKeys);
  base.erase("learning");
}

} // namespace sections

} // namespace dqlcs::dsl

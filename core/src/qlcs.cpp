#include "dqlcs/core/qlcs.hpp"

#include <algorithm>
#include <cassert>

namespace dqlcs {

Qlcs::Qlcs(std::string name, RuleBase rules, QlcsParams params, RngStream rng)
    : name_(std::move(name)), rules_(std::move(rules)), params_(params), rng_(rng) {}

void Qlcs::eligible_or_cover(std::uint32_t state) {
  rules_.eligible(state, eligible_);
  if (rules_.dense()) return; // every action is there
  const std::uint32_t actions = 1U << rules_.action_bits();
  std::vector<bool>& offered = offered_; // scratch kept from cycle to cycle: no allocation
  offered.assign(actions, false);
  std::uint32_t missing = actions;
  for (const auto i : eligible_)
    if (!offered[rules_[i].action]) offered[rules_[i].action] = true, --missing;
  if (missing == 0) return;
  const RuleDiscovery& d = params_.discovery;
  Condition condition = Condition::exact(state, rules_.condition_bits());
  if (d.cover_hash > 0.0)
    for (int b = rules_.condition_bits() - 1; b >= 0; --b)
      if (rng_.uniform01() < d.cover_hash) condition.care &= ~(1U << b), condition.bits &= ~(1U << b);
  std::vector<std::uint32_t> keep = eligible_;
  for (std::uint32_t a = 0; a < actions; ++a)
    if (!offered[a]) keep.push_back(place(Classifier{condition, a, params_.q_init, 0}, keep));
  rules_.eligible(state, eligible_);
  assert(!eligible_.empty());
}

std::uint32_t Qlcs::place(Classifier c, const std::vector<std::uint32_t>& keep) {
  const std::uint32_t capacity = params_.discovery.capacity;
  std::optional<std::uint32_t> weakest;
  if (capacity != 0 && rules_.size() >= capacity) {
    std::vector<bool> kept(rules_.size(), false);
    for (const auto i : keep) kept[i] = true;
    for (const auto i : awaiting_) kept[i] = true;
    for (std::uint32_t i = 0; i < rules_.size(); ++i) {
      if (kept[i]) continue;
      const Classifier& k = rules_[i];
      if (!weakest || k.visits < rules_[*weakest].visits ||
          (k.visits == rules_[*weakest].visits && k.q > rules_[*weakest].q))
        weakest = i;
    }
  }
  if (!weakest) {
    rules_.add(c);
    return static_cast<std::uint32_t>(rules_.size() - 1);
  }
  rules_.replace(*weakest, c);
  return *weakest;
}

void Qlcs::begin_trial() {
  selections_ = 0;
  awaiting_.clear();
}

void Qlcs::withdraw(std::uint32_t rule) {
  const auto it = std::find(awaiting_.begin(), awaiting_.end(), rule);
  if (it != awaiting_.end()) awaiting_.erase(it);
}

std::uint32_t Qlcs::select(std::uint32_t state) {
  const std::uint32_t rule = choose(state);
  awaiting_.push_back(rule);
  if (!params_.learning) return rule;
  const std::uint32_t period = params_.discovery.ga_period;
  if (period > 0 && ++selections_ % period == 0) genetic_step(state);
  return rule;
}

std::optional<std::uint32_t> Qlcs::own_string(std::uint32_t state) const {
  if (params_.ties != TieBreak::unused_string) return std::nullopt;
  const auto it = std::lower_bound(own_string_.begin(), own_string_.end(), std::make_pair(state, 0U));
  if (it == own_string_.end() || it->first != state) return std::nullopt;
  return it->second;
}

std::uint32_t Qlcs::choose(std::uint32_t state) {
  eligible_or_cover(state);
  const bool explore = rng_.bernoulli(params_.epsilon);
  if (explore) return eligible_[rng_.below(eligible_.size())];
  double lowest = rules_[eligible_.front()].q;
  for (const auto i : eligible_) lowest = std::min(lowest, rules_[i].q);
  best_.clear();
  for (const auto i : eligible_)
    if (rules_[i].q == lowest) best_.push_back(i);
  switch (params_.ties) {
  case TieBreak::random: return best_.size() == 1 ? best_.front() : best_[rng_.below(best_.size())];
  case TieBreak::first: return best_.front();
  case TieBreak::fixed_random: {
    if (best_.size() == 1) return best_.front();
    RngStream draw(SplitMix64(fixed_seed_ ^ (0x9E3779B97F4A7C15ULL * (std::uint64_t{state} + 1))).next());
    return best_[draw.below(best_.size())];
  }
  case TieBreak::unused_string: {
    if (const auto own = own_string(state))
      for (const auto i : eligible_)
        if (rules_[i].action == *own) return i;
    return best_.front();
  }
  }
  return best_.front();
}

void Qlcs::genetic_step(std::uint32_t state) {
  const RuleDiscovery& d = params_.discovery;
  std::vector<std::uint32_t> visited;
  std::vector<double> strength;
  for (const auto i : eligible_)
    if (rules_[i].visits > 0) {
      visited.push_back(i);
      strength.push_back(1.0 / (1.0 + rules_[i].q));
    }
  if (visited.size() < 2) return;
  const std::size_t first = roulette_wheel(strength, rng_.uniform01());
  const std::uint32_t p1 = visited[first];
  visited.erase(visited.begin() + static_cast<std::ptrdiff_t>(first));
  strength.erase(strength.begin() + static_cast<std::ptrdiff_t>(first));
  const std::uint32_t p2 = visited[roulette_wheel(strength, rng_.uniform01())];
  // Genomes: the condition's symbols, then the action's bits.
  const std::uint8_t cbits = rules_.condition_bits(), abits = rules_.action_bits();
  const auto genome = [&](const Classifier& c) { return c.condition.to_string() + bit_string(c.action, abits); };
  std::string g1 = genome(rules_[p1]), g2 = genome(rules_[p2]);
  if (rng_.uniform01() < d.crossover && g1.size() >= 2) {
    const auto point =
        std::min(g1.size() - 1, 1 + static_cast<std::size_t>(rng_.uniform01() * static_cast<double>(g1.size() - 1)));
    for (std::size_t k = point; k < g1.size(); ++k) std::swap(g1[k], g2[k]);
  }
  const std::string own = bit_string(state, cbits);
  const double q = (rules_[p1].q + rules_[p2].q) / 2.0;
  std::vector<std::uint32_t> keep = eligible_;
  keep.push_back(p1);
  keep.push_back(p2);
  for (std::string* g : {&g1, &g2}) {
    for (std::size_t k = 0; k < g->size(); ++k) {
      if (!(rng_.uniform01() < d.mutation)) continue;
      char& x = (*g)[k];
      x = k < cbits ? (x == '#' ? own[k] : '#') : (x == '0' ? '1' : '0');
    }
    Classifier c{*Condition::parse(g->substr(0, cbits)), 0, q, 0};
    for (std::size_t k = cbits; k < g->size(); ++k) c.action = (c.action << 1) | ((*g)[k] == '1' ? 1U : 0U);
    const auto& list = rules_.rules();
    if (std::any_of(list.begin(), list.end(),
                    [&](const Classifier& k) { return k.condition == c.condition && k.action == c.action; }))
      continue;
    keep.push_back(place(c, keep));
  }
}

void Qlcs::set_ties(TieBreak t, std::uint64_t fixed_seed) {
  params_.ties = t;
  fixed_seed_ = fixed_seed;
  own_string_.clear();
  if (t != TieBreak::unused_string) return;
  // Per exact condition, in ascending order: whether a rule of it was updated, and its best rule's action.
  struct Seen {
    bool updated = false;
    double q = 0.0;
    std::uint32_t action = 0;
  };
  std::vector<std::pair<std::uint32_t, Seen>> conditions;
  const std::uint32_t all = (1U << rules_.condition_bits()) - 1U;
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    const Classifier& c = rules_[i];
    if (c.condition.care != all) continue; // a general condition (a loaded '#') takes no part
    auto it = std::lower_bound(conditions.begin(), conditions.end(), c.condition.bits,
                               [](const auto& a, std::uint32_t b) { return a.first < b; });
    if (it == conditions.end() || it->first != c.condition.bits)
      it = conditions.insert(it, {c.condition.bits, Seen{false, c.q, c.action}});
    else if (c.q < it->second.q)
      it->second.q = c.q, it->second.action = c.action;
    it->second.updated = it->second.updated || c.visits > 0;
  }
  std::vector<bool> used(std::size_t{1} << rules_.action_bits(), false);
  for (const auto& [state, seen] : conditions)
    if (seen.updated) used[seen.action] = true;
  std::uint32_t next = 0;
  for (const auto& [state, seen] : conditions) {
    if (seen.updated) continue;
    while (next < used.size() && used[next]) ++next;
    if (next == used.size()) break;
    own_string_.emplace_back(state, next++);
  }
}

double Qlcs::value(std::uint32_t state) {
  eligible_or_cover(state);
  double lowest = rules_[eligible_.front()].q;
  for (const auto i : eligible_) lowest = std::min(lowest, rules_[i].q);
  return lowest;
}

QUpdate Qlcs::update(std::uint32_t rule, double cost, std::optional<std::uint32_t> next_state) {
  assert(rule < rules_.size());
  QUpdate u;
  u.rule = rule;
  u.cost = cost;
  u.next_value = next_state ? value(*next_state) : 0.0;
  Classifier& c = rules_[rule];
  withdraw(rule); // its update is here
  u.q_before = c.q;
  const double target = cost + params_.gamma * u.next_value;
  const double updated = std::max(0.0, (1.0 - params_.alpha) * c.q + params_.alpha * target);
  if (params_.learning) {
    c.q = updated;
    ++c.visits;
  }
  u.q_after = c.q;
  if (params_.learning && params_.structural_weight > 0.0) {
    const double rate = params_.structural_weight * params_.alpha;
    const Condition& updated_condition = rules_[rule].condition;
    const std::uint32_t action = rules_[rule].action;
    for (std::size_t i = 0; i < rules_.size(); ++i) {
      Classifier& k = rules_[i];
      if (i == rule || k.action != action) continue;
      const int d = symbol_distance(k.condition, updated_condition);
      if (d >= 1 && d <= static_cast<int>(params_.structural_distance))
        k.q = std::max(0.0, k.q + rate * (target - k.q));
    }
  }
  return u;
}

int symbol_distance(const Condition& a, const Condition& b) {
  const std::uint32_t differ = (a.care ^ b.care) | (a.care & b.care & (a.bits ^ b.bits));
  return __builtin_popcount(differ);
}

} // namespace dqlcs

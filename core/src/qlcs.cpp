#include "dqlcs/core/qlcs.hpp"

#include <algorithm>
#include <cassert>

namespace dqlcs {

Qlcs::Qlcs(std::string name, RuleBase rules, QlcsParams params, RngStream rng)
    : name_(std::move(name)), rules_(std::move(rules)), params_(params), rng_(rng) {}

void Qlcs::eligible_or_cover(std::uint32_t state) {
  rules_.eligible(state, eligible_);
  if (eligible_.empty()) {
    rules_.cover(state, params_.q_init);
    rules_.eligible(state, eligible_);
  }
  assert(!eligible_.empty());
}

std::uint32_t Qlcs::select(std::uint32_t state) {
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
    const auto it = std::lower_bound(own_string_.begin(), own_string_.end(), std::make_pair(state, 0U));
    if (it != own_string_.end() && it->first == state)
      for (const auto i : eligible_)
        if (rules_[i].action == it->second) return i;
    return best_.front();
  }
  }
  return best_.front();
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

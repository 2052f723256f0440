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
  if (best_.size() == 1 || params_.first_on_ties) return best_.front();
  return best_[rng_.below(best_.size())];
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
  return u;
}

} // namespace dqlcs

#include "dqlcs/core/sharing.hpp"

#include <algorithm>
#include <numeric>

namespace dqlcs {

const char* merge_rule_name(MergeRule r) {
  switch (r) {
  case MergeRule::replace_if_better: return "replace_if_better";
  case MergeRule::average: return "average";
  case MergeRule::adopt_unvisited: return "adopt_unvisited";
  }
  return "?";
}

SharingCounters& SharingCounters::operator+=(const SharingCounters& o) {
  offered += o.offered;
  received += o.received;
  merged += o.merged;
  kept += o.kept;
  unmatched += o.unmatched;
  return *this;
}

std::vector<SharedClassifier> best_classifiers(const RuleBase& rules, std::uint32_t module, std::uint32_t m) {
  std::vector<std::size_t> visited;
  for (std::size_t i = 0; i < rules.size(); ++i)
    if (rules[i].visits > 0) visited.push_back(i);
  std::stable_sort(visited.begin(), visited.end(),
                   [&](std::size_t a, std::size_t b) { return rules[a].q < rules[b].q; });
  if (visited.size() > m) visited.resize(m);
  std::vector<SharedClassifier> out;
  for (const std::size_t i : visited)
    out.push_back({module, rules[i].condition, rules[i].action, rules.action_bits(), rules[i].q, rules[i].visits, {}});
  return out;
}

std::uint32_t SharedClassifier::payload_bits() const {
  if (!bba) return 8U + 2U * condition.length + action_bits + 64U;
  std::uint32_t bits = 8U + 4U + 2U * bba->action.length + 1U + 64U;
  for (const auto& k : bba->conditions) bits += 2U + 2U * k.length;
  return bits;
}

double merged_value(MergeRule rule, double ours, double theirs, bool fresh, bool theirs_better) {
  switch (rule) {
  case MergeRule::replace_if_better: return fresh || theirs_better ? theirs : ours;
  case MergeRule::average: return fresh ? theirs : 0.5 * (ours + theirs);
  case MergeRule::adopt_unvisited: return fresh ? theirs : ours;
  }
  return ours;
}

MergeOutcome merge_classifier(RuleBase& rules, const SharedClassifier& c, MergeRule rule) {
  for (std::size_t i = 0; i < rules.size(); ++i) {
    Classifier& own = rules[i];
    if (own.action != c.action || own.condition.care != c.condition.care || own.condition.bits != c.condition.bits ||
        own.condition.length != c.condition.length)
      continue;
    const double q = merged_value(rule, own.q, c.q, own.visits == 0, c.q < own.q); // lower cost is better
    if (q == own.q) return MergeOutcome::kept;
    own.q = q;
    return MergeOutcome::merged;
  }
  return MergeOutcome::unmatched;
}

std::vector<SharedClassifier> best_classifiers(const BucketBrigade& economy, std::uint32_t module, std::uint32_t m) {
  const auto& list = economy.classifiers();
  std::vector<std::size_t> tested;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].wins > 0) tested.push_back(i);
  std::stable_sort(tested.begin(), tested.end(),
                   [&](std::size_t a, std::size_t b) { return list[a].strength > list[b].strength; });
  if (tested.size() > m) tested.resize(m);
  std::vector<SharedClassifier> out;
  for (const std::size_t i : tested) {
    SharedClassifier c;
    c.module = module;
    c.bba = SharedBbaClassifier{list[i].conditions, list[i].action, list[i].external, list[i].strength, list[i].wins};
    out.push_back(std::move(c));
  }
  return out;
}

MergeOutcome merge_classifier(BucketBrigade& economy, const SharedClassifier& c, MergeRule rule) {
  if (!c.bba) return MergeOutcome::unmatched;
  const SharedBbaClassifier& theirs = *c.bba;
  const auto& list = economy.classifiers();
  for (std::uint32_t i = 0; i < list.size(); ++i) {
    const BbaClassifier& own = list[i];
    if (own.external != theirs.external || own.conditions != theirs.conditions || own.action != theirs.action) continue;
    // A higher strength is better.
    const double s = merged_value(rule, own.strength, theirs.strength, own.wins == 0, theirs.strength > own.strength);
    if (s == own.strength) return MergeOutcome::kept;
    economy.receive_strength(i, s);
    return MergeOutcome::merged;
  }
  return MergeOutcome::unmatched;
}

} // namespace dqlcs
